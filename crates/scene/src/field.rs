//! Field locations (`linkbot[1].theta_c`): what an error names, and what [`crate::locate`]
//! looks up to find the line.

use linkbots_sim::scene::Scene;

/// A field location: table, optional array index, optional key.
#[derive(Debug, Clone)]
pub(crate) struct FieldPath {
    pub(crate) table: Option<&'static str>,
    pub(crate) index: Option<usize>,
    pub(crate) key: Option<String>,
}

impl FieldPath {
    pub(crate) fn table(t: &'static str) -> Self {
        FieldPath {
            table: Some(t),
            index: None,
            key: None,
        }
    }
    pub(crate) fn key(t: &'static str, k: &str) -> Self {
        FieldPath {
            table: Some(t),
            index: None,
            key: Some(k.into()),
        }
    }
    pub(crate) fn item(t: &'static str, i: usize, k: &str) -> Self {
        FieldPath {
            table: Some(t),
            index: Some(i),
            key: (!k.is_empty()).then(|| k.to_string()),
        }
    }
    pub(crate) fn top(k: &str) -> Self {
        FieldPath {
            table: None,
            index: None,
            key: (!k.is_empty()).then(|| k.to_string()),
        }
    }
    pub(crate) fn display(&self) -> String {
        let mut s = String::new();
        if let Some(t) = self.table {
            s.push_str(t);
        }
        if let Some(i) = self.index {
            s.push_str(&format!("[{i}]"));
        }
        if let Some(k) = &self.key {
            if !s.is_empty() {
                s.push('.');
            }
            s.push_str(k);
        }
        s
    }
}

/// Path to the table a chain came from: chains from `[[linkbot]]` come first, then `[[bot]]`.
pub(crate) fn chain_path(scene: &Scene, i: usize) -> FieldPath {
    let chains = scene.linkbots.iter().filter(|c| c.n > 1).count();
    if i < chains {
        FieldPath::item("linkbot", i, "position")
    } else {
        FieldPath::item("bot", i - chains, "position")
    }
}

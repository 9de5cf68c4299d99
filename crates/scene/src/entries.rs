//! The `[[wall]]` entries of a scene document as written, one per entry and in file order.
//!
//! The engine sees walls after a gap has been cut out of its segment (one entry, two engine
//! walls); events and analyses need the entry itself: the line a chain crosses when it goes
//! through the gap, and the gap's width and place. This is the one reader of those entries, for
//! the ensemble's crossing events and the analysis's geometry alike, so "wall w" means the same
//! `[[wall]]` everywhere.

use toml::{Table, Value};

/// One `[[wall]]` entry of a validated scene document.
#[derive(Debug, Clone, PartialEq)]
pub enum WallEntry {
    /// A straight segment `a`-`b` (before any gap is cut out), with its gap.
    Segment {
        /// One end (cm).
        a: [f64; 2],
        /// The other end (cm).
        b: [f64; 2],
        /// Gap width (cm), 0 when none.
        gap: f64,
        /// Where the gap's centre lies along `a`-`b` (fraction of the length).
        gap_at: f64,
    },
    /// A circular arc (or circle) of centre `c` and radius `r` (cm).
    Arc {
        /// Centre (cm).
        c: [f64; 2],
        /// Radius (cm).
        r: f64,
    },
}

fn num(v: Option<&Value>) -> Option<f64> {
    match v? {
        Value::Float(f) => Some(*f),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

fn pt(v: Option<&Value>) -> Option<[f64; 2]> {
    match v? {
        Value::Array(a) if a.len() == 2 => Some([num(a.first())?, num(a.get(1))?]),
        _ => None,
    }
}

/// Every `[[wall]]` entry of `doc`, in file order. `doc` must have passed [`crate::parse`]
/// (it is the document a point file records): an entry that is neither a segment nor an arc
/// cannot occur and is skipped.
pub fn wall_entries(doc: &Table) -> Vec<WallEntry> {
    let Some(Value::Array(walls)) = doc.get("wall") else {
        return Vec::new();
    };
    walls
        .iter()
        .filter_map(|w| {
            let Value::Table(t) = w else { return None };
            if let Some(Value::Array(ab)) = t.get("segment") {
                return Some(WallEntry::Segment {
                    a: pt(ab.first())?,
                    b: pt(ab.get(1))?,
                    gap: num(t.get("gap")).unwrap_or(0.0),
                    gap_at: num(t.get("gap_at")).unwrap_or(0.5),
                });
            }
            let Some(Value::Table(arc)) = t.get("arc") else {
                return None;
            };
            Some(WallEntry::Arc {
                c: pt(arc.get("center")).unwrap_or([0.0, 0.0]),
                r: num(arc.get("radius"))?,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entries_keep_gaps_and_file_order() {
        let doc: Table = "[[wall]]\nsegment = [[-10, 0], [10, 0]]\ngap = 3\n\n[[wall]]\narc = { center = [1, 2], radius = 5 }\n\n[[wall]]\nsegment = [[0, 1], [0, 2.5]]\n"
            .parse()
            .unwrap_or_default();
        assert_eq!(
            wall_entries(&doc),
            vec![
                WallEntry::Segment {
                    a: [-10.0, 0.0],
                    b: [10.0, 0.0],
                    gap: 3.0,
                    gap_at: 0.5
                },
                WallEntry::Arc {
                    c: [1.0, 2.0],
                    r: 5.0
                },
                WallEntry::Segment {
                    a: [0.0, 1.0],
                    b: [0.0, 2.5],
                    gap: 0.0,
                    gap_at: 0.5
                },
            ]
        );
        assert!(wall_entries(&Table::new()).is_empty());
    }
}

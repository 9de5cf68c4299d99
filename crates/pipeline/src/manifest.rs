//! The manifest: profiles and stages, validated into a graph.

use crate::Error;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use toml::{Table, Value};

/// One stage of the pipeline.
#[derive(Debug, Clone, PartialEq)]
pub struct Stage {
    /// Unique name.
    pub name: String,
    /// What runs it (the executor dispatches on this).
    pub kind: String,
    /// Files or directories it reads, relative to the manifest's root.
    pub inputs: Vec<String>,
    /// Files or directories it writes, relative to the manifest's root.
    pub outputs: Vec<String>,
    /// Every other key of the stage table (its parameters).
    pub params: Table,
    /// `params` as canonical TOML text (part of the stage's hash).
    pub params_text: String,
}

/// A validated manifest.
#[derive(Debug, Clone, PartialEq)]
pub struct Manifest {
    /// The manifest file.
    pub path: PathBuf,
    /// Directory every stage path is relative to.
    pub root: PathBuf,
    /// `[profile.NAME]` tables.
    pub profiles: BTreeMap<String, Table>,
    /// Stages in file order.
    pub stages: Vec<Stage>,
    lock: PathBuf,
}

fn strings(v: Option<&Value>, path: &Path, stage: &str, key: &str) -> Result<Vec<String>, Error> {
    let not_list = |item_not_string| Error::NotPathList {
        path: path.to_path_buf(),
        stage: stage.to_string(),
        key: key.to_string(),
        item_not_string,
    };
    match v {
        None => Ok(Vec::new()),
        Some(Value::Array(a)) => a
            .iter()
            .map(|x| x.as_str().map(str::to_string).ok_or_else(|| not_list(true)))
            .collect(),
        Some(_) => Err(not_list(false)),
    }
}

/// Reads and validates a manifest file.
pub fn load(path: &Path) -> Result<Manifest, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::ReadManifest {
        path: path.to_path_buf(),
        source,
    })?;
    parse(&text, path)
}

/// Parses and validates manifest text (`path` locates relative paths and names errors).
pub fn parse(text: &str, path: &Path) -> Result<Manifest, Error> {
    let file = || path.to_path_buf();
    let t: Table = text.parse().map_err(|source| Error::Syntax {
        path: file(),
        source,
    })?;
    for k in t.keys() {
        if !["root", "lock", "profile", "stage", "description"].contains(&k.as_str()) {
            return Err(Error::UnknownKey {
                path: file(),
                key: k.clone(),
            });
        }
    }
    let dir = path.parent().unwrap_or(Path::new("."));
    let root = dir.join(t.get("root").and_then(Value::as_str).unwrap_or(".."));
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or("pipeline".into());
    let lock = dir.join(
        t.get("lock")
            .and_then(Value::as_str)
            .map(str::to_string)
            .unwrap_or(format!("{stem}.lock")),
    );
    let mut profiles = BTreeMap::new();
    if let Some(p) = t.get("profile") {
        let Value::Table(p) = p else {
            return Err(Error::ProfilesNotTables { path: file() });
        };
        for (name, v) in p {
            let Value::Table(vals) = v else {
                return Err(Error::ProfileNotTable {
                    path: file(),
                    profile: name.clone(),
                });
            };
            profiles.insert(name.clone(), vals.clone());
        }
    }
    if profiles.is_empty() {
        return Err(Error::NoProfile { path: file() });
    }
    let Some(Value::Array(raw)) = t.get("stage") else {
        return Err(Error::NoStages { path: file() });
    };
    let mut stages = Vec::new();
    for (i, s) in raw.iter().enumerate() {
        let Value::Table(s) = s else {
            return Err(Error::StageNotTable {
                path: file(),
                index: i,
            });
        };
        let name = s
            .get("name")
            .and_then(Value::as_str)
            .ok_or_else(|| Error::StageWithoutName {
                path: file(),
                index: i,
            })?
            .to_string();
        let kind = s
            .get("kind")
            .and_then(Value::as_str)
            .ok_or_else(|| Error::StageWithoutKind {
                path: file(),
                stage: name.clone(),
            })?
            .to_string();
        let inputs = strings(s.get("inputs"), path, &name, "inputs")?;
        let outputs = strings(s.get("outputs"), path, &name, "outputs")?;
        if outputs.is_empty() {
            return Err(Error::NoOutputs {
                path: file(),
                stage: name,
            });
        }
        let mut params = s.clone();
        for k in ["name", "kind", "inputs", "outputs"] {
            params.remove(k);
        }
        let params_text = Value::Table(params.clone()).to_string();
        stages.push(Stage {
            name,
            kind,
            inputs,
            outputs,
            params,
            params_text,
        });
    }
    let m = Manifest {
        path: path.to_path_buf(),
        root,
        profiles,
        stages,
        lock,
    };
    m.validate()?;
    Ok(m)
}

impl Manifest {
    /// Absolute path of a stage path.
    pub fn resolve(&self, rel: &str) -> PathBuf {
        self.root.join(rel)
    }

    /// The lock file.
    pub fn lock_path(&self) -> PathBuf {
        self.lock.clone()
    }

    /// Index of the stage producing `path`, if any.
    fn producer(&self, path: &str) -> Option<usize> {
        self.stages
            .iter()
            .position(|s| s.outputs.iter().any(|o| o == path))
    }

    /// Stages whose outputs stage `i` reads.
    pub fn upstream(&self, i: usize) -> Vec<usize> {
        let mut v: Vec<usize> = self.stages[i]
            .inputs
            .iter()
            .filter_map(|p| self.producer(p))
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    }

    fn validate(&self) -> Result<(), Error> {
        let mut names = BTreeMap::new();
        let mut outs: BTreeMap<&str, &str> = BTreeMap::new();
        for s in &self.stages {
            if names.insert(s.name.as_str(), ()).is_some() {
                return Err(Error::DuplicateStage {
                    path: self.path.clone(),
                    stage: s.name.clone(),
                });
            }
            for o in &s.outputs {
                if let Some(other) = outs.insert(o.as_str(), s.name.as_str()) {
                    return Err(Error::DuplicateOutput {
                        path: self.path.clone(),
                        first: other.to_string(),
                        second: s.name.clone(),
                        output: o.clone(),
                    });
                }
            }
        }
        for s in &self.stages {
            for inp in &s.inputs {
                if self.producer(inp).is_none() && !self.resolve(inp).exists() {
                    return Err(Error::UnmadeInput {
                        path: self.path.clone(),
                        stage: s.name.clone(),
                        input: inp.clone(),
                        resolved: self.resolve(inp),
                    });
                }
            }
        }
        self.order().map(|_| ())
    }

    /// Stages in an order where every stage comes after the stages it reads from; an error
    /// naming a stage on a cycle otherwise.
    pub fn order(&self) -> Result<Vec<usize>, Error> {
        let n = self.stages.len();
        // 0 = new, 1 = on the stack, 2 = done.
        let mut state = vec![0u8; n];
        let mut out = Vec::with_capacity(n);
        fn visit(
            m: &Manifest,
            i: usize,
            state: &mut [u8],
            out: &mut Vec<usize>,
        ) -> Result<(), Error> {
            match state[i] {
                2 => return Ok(()),
                1 => {
                    return Err(Error::Cycle {
                        path: m.path.clone(),
                        stage: m.stages[i].name.clone(),
                    });
                }
                _ => {}
            }
            state[i] = 1;
            for u in m.upstream(i) {
                visit(m, u, state, out)?;
            }
            state[i] = 2;
            out.push(i);
            Ok(())
        }
        for i in 0..n {
            visit(self, i, &mut state, &mut out)?;
        }
        Ok(out)
    }
}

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
    /// Files or directories it reads, relative to the manifest's root (or, for what another
    /// stage writes, to the profile's work directory; see [`Manifest::paths`]).
    pub inputs: Vec<String>,
    /// Files or directories it writes, relative to the manifest's root or the profile's work
    /// directory.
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
    /// `[profile.NAME]` tables, without `workdir` (where a profile writes is not one of the
    /// values its stages run with, so it is neither hashed nor passed to the executor).
    pub profiles: BTreeMap<String, Table>,
    /// Stages in file order.
    pub stages: Vec<Stage>,
    /// The `lock` setting resolved against the manifest's directory (default
    /// `<manifest stem>.lock`): the base name of the per-profile locks, and the shared lock of
    /// manifests written before locks were per profile.
    lock: PathBuf,
    /// `workdir` of each profile that sets one, resolved against the manifest's directory.
    workdirs: BTreeMap<String, PathBuf>,
}

/// The profile whose lock was the shared lock (`<manifest stem>.lock`) before each profile had
/// its own: the long runs that wrote it were `paper` runs, so that profile takes it over instead
/// of recomputing them. Adopting a lock last written by another profile is harmless: the profile
/// is part of every stage's hash, so those stages are just stale.
pub(crate) const LEGACY_LOCK_PROFILE: &str = "paper";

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

/// The 1-based line of a TOML error (its span's start; line 1 when it has none). The parser's
/// own `Display` quotes the line with a caret under it, several lines: messages here are one.
fn line_of(text: &str, e: &toml::de::Error) -> usize {
    linkbots_message::line_at(text, e.span().map_or(0, |s| s.start))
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
    let t: Table = text.parse().map_err(|e: toml::de::Error| Error::Syntax {
        path: file(),
        line: line_of(text, &e),
        message: e.message().to_string(),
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
    let mut workdirs = BTreeMap::new();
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
            let mut vals = vals.clone();
            match vals.remove("workdir") {
                None => {}
                Some(Value::String(w)) => {
                    workdirs.insert(name.clone(), dir.join(w));
                }
                Some(_) => {
                    return Err(Error::WorkdirNotString {
                        path: file(),
                        profile: name.clone(),
                    });
                }
            }
            profiles.insert(name.clone(), vals);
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
        workdirs,
    };
    m.validate()?;
    Ok(m)
}

impl Manifest {
    /// Absolute path of a source path (one no stage writes): always under the root.
    pub fn resolve(&self, rel: &str) -> PathBuf {
        self.root.join(rel)
    }

    /// Where `profile` writes: `workdir` when given (the `--workdir` of the command line),
    /// else the profile's `workdir` setting; `None` means the root.
    pub fn workdir(&self, profile: &str, workdir: Option<&Path>) -> Option<PathBuf> {
        workdir
            .map(Path::to_path_buf)
            .or_else(|| self.workdirs.get(profile).cloned())
    }

    /// The resolved inputs and outputs of `stage` for a run writing to `workdir` (`None`: the
    /// root). Outputs go under the work directory; an input that another stage writes (or that
    /// lies inside a directory another stage writes) is read from there too, and every other
    /// input is a source, read from the root. The one place paths are mapped, so what a stage is
    /// hashed with is what its executor reads.
    pub fn paths(&self, stage: &Stage, workdir: Option<&Path>) -> (Vec<PathBuf>, Vec<PathBuf>) {
        let made = workdir.unwrap_or(&self.root);
        let inputs = stage
            .inputs
            .iter()
            .map(|p| match self.producer(p) {
                Some(_) => made.join(p),
                None => self.resolve(p),
            })
            .collect();
        let outputs = stage.outputs.iter().map(|p| made.join(p)).collect();
        (inputs, outputs)
    }

    /// The lock file of `profile` for a run writing to `workdir`: `<stem>.<profile>.lock`, where
    /// `<stem>` is the stem of the manifest's `lock` setting (default: of the manifest file),
    /// beside that setting, or in the work directory when there is one. One lock per profile
    /// and place, so running one profile never makes another's stages stale.
    pub fn lock_path(&self, profile: &str, workdir: Option<&Path>) -> PathBuf {
        let stem = self
            .lock
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or("pipeline".into());
        let name = format!("{stem}.{profile}.lock");
        match workdir {
            Some(w) => w.join(name),
            None => self.lock.with_file_name(name),
        }
    }

    /// The shared lock of before per-profile locks, which a [`LEGACY_LOCK_PROFILE`] run writing
    /// to the root takes over when it has no lock of its own yet.
    pub(crate) fn legacy_lock(&self, profile: &str, workdir: Option<&Path>) -> Option<PathBuf> {
        (profile == LEGACY_LOCK_PROFILE && workdir.is_none()).then(|| self.lock.clone())
    }

    /// Index of the stage writing `path`, or a directory `path` lies in, if any.
    fn producer(&self, path: &str) -> Option<usize> {
        let path = Path::new(path);
        self.stages
            .iter()
            .position(|s| s.outputs.iter().any(|o| path.starts_with(o)))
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

    /// Which stages a run of `only` covers (by index): the named stages and every stage upstream
    /// of them; every stage when `only` is empty. An unknown name is an error listing the names
    /// close to it, or every stage name when none is.
    pub fn select(&self, only: &[String]) -> Result<Vec<bool>, Error> {
        if only.is_empty() {
            return Ok(vec![true; self.stages.len()]);
        }
        let mut keep = vec![false; self.stages.len()];
        let mut todo = Vec::new();
        for name in only {
            let i = self
                .stages
                .iter()
                .position(|s| s.name == *name)
                .ok_or_else(|| Error::UnknownStage {
                    path: self.path.clone(),
                    stage: name.clone(),
                    close: self.close_names(name),
                    defined: self.stages.iter().map(|s| s.name.clone()).collect(),
                })?;
            todo.push(i);
        }
        while let Some(i) = todo.pop() {
            if !keep[i] {
                keep[i] = true;
                todo.extend(self.upstream(i));
            }
        }
        Ok(keep)
    }

    /// Stage names containing `name`, or within two edits of it (a typo, a missing `s`).
    fn close_names(&self, name: &str) -> Vec<String> {
        let want = name.to_lowercase();
        self.stages
            .iter()
            .map(|s| &s.name)
            .filter(|s| s.to_lowercase().contains(&want) || edits(&s.to_lowercase(), &want) <= 2)
            .cloned()
            .collect()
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

/// Levenshtein distance between two strings, by characters.
fn edits(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diag = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let next = (diag + usize::from(ca != *cb))
                .min(row[j] + 1)
                .min(row[j + 1] + 1);
            diag = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

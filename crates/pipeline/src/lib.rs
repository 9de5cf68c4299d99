//! linkbots-pipeline: run what is stale, and only that.
//!
//! A manifest (`pipelines/paper.toml`) lists stages, each with a kind (what runs it), its own
//! parameters, and the files or directories it reads and writes. Stages are chained by those
//! declarations, not by their order in the file. A stage is stale when the content hash of its
//! inputs, its parameters, the profile, or the code version of its kind changed since the hashes
//! recorded in the lock file, or when an output is missing or was changed; the lock is rewritten
//! after every finished stage, so an interrupted run resumes where it stopped (as DVC does with
//! `dvc.lock`). What a kind does is not known here: the caller passes an executor, which keeps
//! this crate free of the engine, the analysis and the plots.
//!
//! # Where a profile writes, and its lock
//!
//! Stage paths are relative. Sources (inputs no stage writes: sweep files, scenes, labels) are
//! always read from the manifest's `root`. Outputs, and inputs that another stage writes (or
//! that lie inside a directory another stage writes), are under the profile's work directory:
//! `workdir = "DIR"` in `[profile.NAME]` (relative to the manifest's directory, like `root`),
//! replaced by [`Options::workdir`] (`linkbots reproduce --workdir DIR`); without either, the
//! root. So a small profile can run beside the real study without overwriting it.
//! [`Manifest::paths`] is the one mapping, used both for hashing and for the executor.
//!
//! Each profile has its own lock, `<stem>.<profile>.lock`: `<stem>` is the stem of the manifest's
//! `lock` setting (default: the manifest file's stem, so `pipelines/paper.toml` gives
//! `paper.paper.lock` and `paper.quick.lock`). It lies in the work directory when the run has
//! one, else beside the `lock` setting (default: beside the manifest). A shared lock
//! `<stem>.lock` left by an older version (one lock for every profile) is taken over, by
//! renaming, by the first `paper` run that writes to the root, so the stages it recorded are not
//! recomputed; a dry run reads it where it is.

mod error;
mod hash;
mod manifest;

pub use error::Error;
pub use hash::hash_path;
pub use manifest::{Manifest, Stage, load, parse};

use linkbots_fingerprint::{fnv1a, hex};
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Runs one stage: the stage, the profile's values, the resolved paths of its inputs (in the
/// stage's order) and of the outputs to write ([`Manifest::paths`]).
pub type Executor<'a> =
    dyn Fn(&Stage, &toml::Table, &[PathBuf], &[PathBuf]) -> Result<(), String> + Sync + 'a;

/// What `reproduce` did or would do with a stage.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Action {
    /// Up to date: skipped.
    Fresh,
    /// Ran (or, in a dry run, would run), with the reason.
    Run(String),
}

/// One line of the report.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Report {
    /// Stage name.
    pub stage: String,
    /// What happened.
    pub action: Action,
}

/// The lock file: per stage, the hash of everything it depended on and of its outputs.
#[derive(Debug, Clone, Default, PartialEq)]
struct Lock {
    entries: BTreeMap<String, (String, String)>,
}

impl Lock {
    fn read(path: &Path) -> Result<Lock, Error> {
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Lock::default()),
            Err(source) => {
                return Err(Error::ReadLock {
                    path: path.to_path_buf(),
                    source,
                });
            }
        };
        let table: toml::Table = text.parse().map_err(|source| Error::CorruptLock {
            path: path.to_path_buf(),
            source,
        })?;
        let mut entries = BTreeMap::new();
        for (name, v) in table {
            let deps = v.get("deps").and_then(|x| x.as_str());
            let outs = v.get("outs").and_then(|x| x.as_str());
            if let (Some(d), Some(o)) = (deps, outs) {
                entries.insert(name, (d.to_string(), o.to_string()));
            }
        }
        Ok(Lock { entries })
    }

    fn write(&self, path: &Path) -> Result<(), Error> {
        let mut text = String::from(
            "# Written by `linkbots reproduce`: hashes of what each stage last ran with.\n",
        );
        for (name, (d, o)) in &self.entries {
            text.push_str(&format!("\n[\"{name}\"]\ndeps = \"{d}\"\nouts = \"{o}\"\n"));
        }
        let tmp = path.with_extension("lock.partial");
        std::fs::write(&tmp, text)
            .and_then(|()| std::fs::rename(&tmp, path))
            .map_err(|source| {
                // A full disk leaves no partial lock behind; the old lock stays whole.
                let _ = std::fs::remove_file(&tmp);
                Error::WriteLock {
                    path: path.to_path_buf(),
                    source,
                }
            })
    }
}

/// Options of a reproduce run.
pub struct Options<'a> {
    /// Profile name (a `[profile.NAME]` table of the manifest).
    pub profile: &'a str,
    /// Stages run at once where the graph allows.
    pub jobs: usize,
    /// Only report what would run.
    pub dry_run: bool,
    /// Work directory replacing the profile's `workdir` (see the crate docs).
    pub workdir: Option<&'a Path>,
    /// Run only these stages and what they depend on ([`Manifest::select`]); empty: all.
    pub only: &'a [String],
    /// Code version of each stage kind (e.g. a hash of the sources that implement it).
    pub code_version: &'a (dyn Fn(&str) -> String + Sync),
}

fn outputs_hash(outs: &[PathBuf]) -> Option<String> {
    let mut h = String::new();
    for o in outs {
        h.push_str(&hash_path(o).ok()??);
        h.push(';');
    }
    Some(hex(fnv1a(h.as_bytes())))
}

/// The hash of everything stage `i` depends on: kind, parameters, profile, code version and the
/// content of each input. A missing input is an error, or `(not yet made)` when `missing_ok`.
fn deps_hash(
    m: &Manifest,
    opts: &Options,
    profile_text: &str,
    i: usize,
    missing_ok: bool,
) -> Result<String, Error> {
    let st = &m.stages[i];
    let workdir = m.workdir(opts.profile, opts.workdir);
    let (ins, _) = m.paths(st, workdir.as_deref());
    let mut deps = format!(
        "kind={}\nparams={}\nprofile={}\ncode={}\n",
        st.kind,
        st.params_text,
        profile_text,
        (opts.code_version)(&st.kind)
    );
    // Inputs are named by their manifest path, not the resolved one, so the hash does not
    // depend on where the run writes (and locks of before work directories stay valid).
    for (inp, p) in st.inputs.iter().zip(&ins) {
        let h = match hash_path(p) {
            Ok(Some(h)) => h,
            Ok(None) if missing_ok => "(not yet made)".into(),
            Ok(None) => {
                return Err(Error::MissingInput {
                    stage: st.name.clone(),
                    input: p.clone(),
                });
            }
            Err(e) => {
                return Err(Error::HashInput {
                    stage: st.name.clone(),
                    source: Box::new(e),
                });
            }
        };
        deps.push_str(&format!("in {inp}={h}\n"));
    }
    Ok(hex(fnv1a(deps.as_bytes())))
}

/// Why a stage is stale, or `None` when the lock's record matches what it depends on now.
fn staleness(
    recorded: Option<&(String, String)>,
    deps_hash: &str,
    outs: Option<String>,
) -> Option<String> {
    match (recorded, outs) {
        (_, None) => Some("an output is missing".to_string()),
        (None, _) => Some("never run".to_string()),
        (Some((d, _)), _) if *d != deps_hash => {
            Some("inputs, parameters, profile or code changed".to_string())
        }
        (Some((_, o)), Some(now)) if *o != now => Some("an output was changed".to_string()),
        _ => None,
    }
}

/// The profile `opts` names, or an error listing the defined ones.
fn profile<'m>(m: &'m Manifest, opts: &Options) -> Result<&'m toml::Table, Error> {
    m.profiles
        .get(opts.profile)
        .ok_or_else(|| Error::UnknownProfile {
            path: m.path.clone(),
            profile: opts.profile.to_string(),
            defined: m.profiles.keys().cloned().collect(),
        })
}

fn profile_text(m: &Manifest, opts: &Options) -> Result<String, Error> {
    Ok(toml::Value::Table(profile(m, opts)?.clone()).to_string())
}

/// The lock to read: the profile's, or the legacy shared lock it would adopt.
fn lock_to_read(m: &Manifest, opts: &Options) -> PathBuf {
    let workdir = m.workdir(opts.profile, opts.workdir);
    let lock_path = m.lock_path(opts.profile, workdir.as_deref());
    match m.legacy_lock(opts.profile, workdir.as_deref()) {
        Some(old) if old.exists() && !lock_path.exists() => old,
        _ => lock_path,
    }
}

/// The stages an executor that queues the whole graph at once (a cluster) must run: every
/// selected stage in topological order with the reason it is stale, or `None` when fresh. A
/// stage after a stale one is stale too ("after NAME"): its inputs will be remade, and it cannot
/// be hashed before they are.
pub fn plan(m: &Manifest, opts: &Options) -> Result<Vec<(usize, Option<String>)>, Error> {
    let profile_text = profile_text(m, opts)?;
    let lock = Lock::read(&lock_to_read(m, opts))?;
    let selected = m.select(opts.only)?;
    let workdir = m.workdir(opts.profile, opts.workdir);
    let mut stale: Vec<Option<String>> = vec![None; m.stages.len()];
    let mut out = Vec::new();
    for i in m.order()? {
        if !selected[i] {
            continue;
        }
        let st = &m.stages[i];
        let after = m.upstream(i).into_iter().find(|&u| stale[u].is_some());
        stale[i] = match after {
            Some(u) => Some(format!("after {}", m.stages[u].name)),
            None => {
                let (_, outs) = m.paths(st, workdir.as_deref());
                let d = deps_hash(m, opts, &profile_text, i, false)?;
                staleness(lock.entries.get(&st.name), &d, outputs_hash(&outs))
            }
        };
        out.push((i, stale[i].clone()));
    }
    Ok(out)
}

/// What stage `i` depends on now and what it wrote: (deps hash, outputs hash or `None` when an
/// output is missing). A job that ran the stage elsewhere records these; the call that adopts
/// its result compares them with a fresh computation before [`record`]ing it.
pub fn stage_hashes(
    m: &Manifest,
    opts: &Options,
    i: usize,
) -> Result<(String, Option<String>), Error> {
    let profile_text = profile_text(m, opts)?;
    let workdir = m.workdir(opts.profile, opts.workdir);
    let (_, outs) = m.paths(&m.stages[i], workdir.as_deref());
    Ok((
        deps_hash(m, opts, &profile_text, i, false)?,
        outputs_hash(&outs),
    ))
}

/// The writer lock of a profile: `{stem}.{profile}.writer.lock` beside its lock, held (flock)
/// for as long as the returned file lives. The kernel releases it when the process ends, however
/// it ends (SIGKILL included), so it never goes stale. A file system without `flock` (Lustre
/// mounted without it) runs unlocked, as before.
pub fn hold(m: &Manifest, opts: &Options) -> Result<Option<std::fs::File>, Error> {
    let workdir = m.workdir(opts.profile, opts.workdir);
    let lock = m.lock_path(opts.profile, workdir.as_deref());
    let name = lock
        .file_name()
        .map(|n| n.to_string_lossy().replace(".lock", ".writer.lock"))
        .unwrap_or("pipeline.writer.lock".into());
    let path = lock.with_file_name(name);
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|source| Error::CreateDir {
            stage: "(lock)".into(),
            dir: dir.to_path_buf(),
            source,
        })?;
    }
    let opened = std::fs::OpenOptions::new()
        .create(true)
        .read(true)
        .write(true)
        .truncate(false)
        .open(&path);
    let file = match opened {
        Ok(f) => f,
        // A read-only checkout (an archived study, a read-only mount) still reproduces when
        // nothing is stale: lock an existing file through a read-only descriptor, or run
        // unlocked; a stage that has to write fails on its own, naming its file.
        Err(e)
            if matches!(
                e.kind(),
                std::io::ErrorKind::ReadOnlyFilesystem | std::io::ErrorKind::PermissionDenied
            ) =>
        {
            match std::fs::File::open(&path) {
                Ok(f) => f,
                Err(_) => return Ok(None),
            }
        }
        Err(source) => return Err(Error::Hold { path, source }),
    };
    match file.try_lock() {
        Ok(()) => Ok(Some(file)),
        Err(std::fs::TryLockError::WouldBlock) => Err(Error::Busy { path }),
        // No locks on this file system (ENOLCK 37, ENOSYS 38, EOPNOTSUPP 95): run unlocked.
        Err(std::fs::TryLockError::Error(e))
            if e.kind() == std::io::ErrorKind::Unsupported
                || matches!(e.raw_os_error(), Some(37 | 38 | 95)) =>
        {
            Ok(None)
        }
        Err(std::fs::TryLockError::Error(source)) => Err(Error::Hold { path, source }),
    }
}

/// Records stages that finished elsewhere (name, deps hash, outputs hash) in the profile's lock,
/// in one write: the lock stays the single source of truth of what is done.
pub fn record(
    m: &Manifest,
    opts: &Options,
    done: &[(String, String, String)],
) -> Result<(), Error> {
    let _writer = hold(m, opts)?;
    let workdir = m.workdir(opts.profile, opts.workdir);
    let lock_path = m.lock_path(opts.profile, workdir.as_deref());
    let mut lock = Lock::read(&lock_to_read(m, opts))?;
    for (name, d, o) in done {
        lock.entries.insert(name.clone(), (d.clone(), o.clone()));
    }
    if let Some(dir) = lock_path.parent() {
        std::fs::create_dir_all(dir).map_err(|source| Error::CreateDir {
            stage: "(lock)".into(),
            dir: dir.to_path_buf(),
            source,
        })?;
    }
    lock.write(&lock_path)
}

/// Runs every stale stage of `manifest` (of those `opts.only` selects) in dependency order and
/// returns what happened to each selected stage, in topological order. Upstream outputs are
/// hashed after they are (re)made, so a downstream stage reruns exactly when something it reads
/// changed.
pub fn reproduce(m: &Manifest, opts: &Options, exec: &Executor) -> Result<Vec<Report>, Error> {
    let profile = profile(m, opts)?;
    let order = m.order()?;
    let selected = m.select(opts.only)?;
    let workdir = m.workdir(opts.profile, opts.workdir);
    let workdir = workdir.as_deref();
    let lock_path = m.lock_path(opts.profile, workdir);
    // Held until every stage is done: a second reproduce of this profile is refused rather than
    // left to delete what this one writes.
    let _writer = if opts.dry_run { None } else { hold(m, opts)? };
    let mut read_from = lock_path.clone();
    if let Some(old) = m.legacy_lock(opts.profile, workdir)
        && old.exists()
        && !lock_path.exists()
    {
        if opts.dry_run {
            read_from = old;
        } else {
            std::fs::rename(&old, &lock_path).map_err(|source| Error::AdoptLock {
                from: old,
                to: lock_path.clone(),
                source,
            })?;
        }
    }
    let lock = Mutex::new(Lock::read(&read_from)?);
    let reports: Mutex<HashMap<usize, Report>> = Mutex::new(HashMap::new());
    let done: Mutex<Vec<bool>> = Mutex::new(vec![false; m.stages.len()]);
    let failed: Mutex<Option<Error>> = Mutex::new(None);
    let deps_of: Vec<Vec<usize>> = (0..m.stages.len()).map(|i| m.upstream(i)).collect();
    // Stages outside the selection start claimed, so no worker takes them; none of them is
    // upstream of a selected stage.
    let claimed: Mutex<Vec<bool>> = Mutex::new(selected.iter().map(|&s| !s).collect());
    let profile_text = profile_text(m, opts)?;

    // One stage: hash what it depends on, compare with the lock, run if stale.
    let process = |i: usize| -> Result<(), Error> {
        let st = &m.stages[i];
        let (ins, outs) = m.paths(st, workdir);
        let deps_hash = deps_hash(m, opts, &profile_text, i, opts.dry_run)?;
        let recorded = lock
            .lock()
            .map_err(|_| Error::Poisoned("lock poisoned"))?
            .entries
            .get(&st.name)
            .cloned();
        let reason = staleness(recorded.as_ref(), &deps_hash, outputs_hash(&outs));
        let action = match reason {
            None => Action::Fresh,
            Some(why) => {
                if !opts.dry_run {
                    for o in &outs {
                        if let Some(parent) = o.parent() {
                            std::fs::create_dir_all(parent).map_err(|source| Error::CreateDir {
                                stage: st.name.clone(),
                                dir: parent.to_path_buf(),
                                source,
                            })?;
                        }
                    }
                    exec(st, profile, &ins, &outs).map_err(|message| Error::StageFailed {
                        stage: st.name.clone(),
                        message,
                    })?;
                    let Some(oh) = outputs_hash(&outs) else {
                        return Err(Error::OutputsNotWritten {
                            stage: st.name.clone(),
                            outputs: st.outputs.clone(),
                        });
                    };
                    let mut l = lock.lock().map_err(|_| Error::Poisoned("lock poisoned"))?;
                    l.entries.insert(st.name.clone(), (deps_hash, oh));
                    l.write(&lock_path)?;
                }
                Action::Run(why)
            }
        };
        reports
            .lock()
            .map_err(|_| Error::Poisoned("poisoned"))?
            .insert(
                i,
                Report {
                    stage: st.name.clone(),
                    action,
                },
            );
        Ok(())
    };

    // A small scheduler: workers take any stage whose upstream stages are done. In a dry run
    // everything is "done" in topological order so downstream stages can be reported.
    let next = || -> Option<usize> {
        let done = done.lock().ok()?;
        let mut claimed = claimed.lock().ok()?;
        let i = order
            .iter()
            .copied()
            .find(|&i| !claimed[i] && deps_of[i].iter().all(|&u| done[u]))?;
        claimed[i] = true;
        Some(i)
    };
    let jobs = if opts.dry_run { 1 } else { opts.jobs.max(1) };
    std::thread::scope(|s| {
        for _ in 0..jobs {
            s.spawn(|| {
                loop {
                    if failed.lock().map(|f| f.is_some()).unwrap_or(true) {
                        return;
                    }
                    let Some(i) = next() else {
                        // Nothing ready: finished, or waiting on running stages.
                        let all = claimed.lock().map(|c| c.iter().all(|&x| x)).unwrap_or(true);
                        if all {
                            return;
                        }
                        std::thread::sleep(std::time::Duration::from_millis(5));
                        continue;
                    };
                    match process(i) {
                        Ok(()) => {
                            if let Ok(mut d) = done.lock() {
                                d[i] = true;
                            }
                        }
                        Err(e) => {
                            if let Ok(mut f) = failed.lock() {
                                f.get_or_insert(e);
                            }
                            return;
                        }
                    }
                }
            });
        }
    });
    if let Some(e) = failed
        .into_inner()
        .map_err(|_| Error::Poisoned("poisoned"))?
    {
        return Err(e);
    }
    let mut reports = reports
        .into_inner()
        .map_err(|_| Error::Poisoned("poisoned"))?;
    Ok(order.iter().filter_map(|i| reports.remove(i)).collect())
}

#[cfg(test)]
mod tests;

//! `linkbots reproduce --executor slurm`: the stale part of the stage graph queued on a Slurm
//! cluster at once, and reconciled by a later call.
//!
//! Submitting: every stale stage (and every stage after one) becomes jobs: an ensemble is an
//! array of shards plus a stage job that merges it; analysis, figures, the index and the claims
//! are one stage job each; each waits for its upstream stages' jobs (`afterok`). The call
//! returns once everything is queued.
//!
//! Completion: a stage job runs the stage exactly as the local executor does, then writes a
//! completion record (the hashes of what the stage read and wrote) into the state directory
//! beside the lock. Jobs never touch the lock. A later call reconciles: it recomputes each
//! finished stage's hashes, and where they match its record, records the stage in the lock in
//! one write, so the lock stays the single source of truth and a stage finished on the cluster
//! is not rerun locally. Stages whose jobs are gone without a record failed (cancelled, time
//! limit, node failure): they and the unfinished stages after them are resubmitted; an
//! ensemble's resubmission queues only the shards with unfinished blocks.

use crate::kinds::{self, prepare_ensemble_dir, run_stage, stage_sweep};
use crate::slurm::ensemble::{ArraySubmit, job_name, submit_array};
use crate::slurm::jobs as slurm_jobs;
use linkbots_ensemble::slurm::{ArrayScript, Cluster, array_script, sh_quote};
use linkbots_pipeline::{Manifest, Options};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Where `reproduce` runs stages.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Default)]
pub enum Executor {
    /// Here, in this process.
    #[default]
    Local,
    /// Queued on a Slurm cluster; call again to reconcile.
    Slurm,
}

/// The executor options of `linkbots reproduce`.
#[derive(Clone, Debug, Default)]
pub struct ClusterArgs {
    /// Where stages run: here, or queued on a Slurm cluster; a later call with the Slurm
    /// executor reports progress, records finished stages and resubmits failed ones
    /// (docs/slurm.md).
    pub executor: Executor,
    /// Cluster settings for the Slurm executor (default: slurm.toml beside the manifest when it
    /// exists, else the cluster's defaults).
    pub cluster: Option<PathBuf>,
    /// Run one stage as a cluster job and write its completion record (used by the jobs that
    /// the Slurm executor queues).
    pub stage_job: Option<String>,
    /// With `stage_job`: run shard I/N of the ensemble stage only.
    pub shard: Option<String>,
    /// With `stage_job`: threads of the shard.
    pub threads: Option<usize>,
}

/// `linkbots reproduce`: the local executor, a cluster submission or reconciliation, or one
/// stage job.
pub fn run(manifest: &Path, args: &kinds::Run, c: &ClusterArgs) -> Result<(), String> {
    kinds::check_engine_version()?;
    if let Some(stage) = &c.stage_job {
        return stage_job(manifest, args, stage, c.shard.as_deref(), c.threads);
    }
    if c.executor == Executor::Local || args.dry_run {
        return kinds::run(manifest, args);
    }
    let cluster_file = c.cluster.clone().or_else(|| {
        let f = manifest
            .parent()
            .unwrap_or(Path::new("."))
            .join("slurm.toml");
        f.exists().then_some(f)
    });
    let cluster = match &cluster_file {
        Some(f) => linkbots_ensemble::slurm::load_cluster(f).map_err(|e| e.to_string())?,
        None => Cluster::default(),
    };
    Graph::new(manifest, args, cluster, cluster_file)?.submit_or_reconcile()
}

fn options<'a>(args: &'a kinds::Run<'a>) -> Options<'a> {
    Options {
        profile: args.profile,
        jobs: 1,
        dry_run: false,
        workdir: args.workdir,
        only: args.only,
        code_version: &kinds::code_version,
    }
}

/// The state directory beside the profile's lock: completion records, submission record,
/// scripts and job logs (never inside a stage's outputs, whose hashes they would change).
fn state_dir(m: &Manifest, args: &kinds::Run) -> PathBuf {
    let workdir = m.workdir(args.profile, args.workdir);
    m.lock_path(args.profile, workdir.as_deref())
        .with_extension("slurm")
}

fn stage_index(m: &Manifest, name: &str) -> Result<usize, String> {
    m.stages.iter().position(|s| s.name == name).ok_or_else(|| {
        format!(
            "{}: no stage \"{name}\" (was the manifest edited since the jobs were queued?)",
            m.path.display()
        )
    })
}

/// A stage's completion record.
fn done_path(state: &Path, stage: &str) -> PathBuf {
    state.join(format!("{}.done", job_name(stage)))
}

fn profile_table<'m>(m: &'m Manifest, profile: &str) -> Result<&'m toml::Table, String> {
    m.profiles
        .get(profile)
        .ok_or_else(|| format!("{}: no profile \"{profile}\"", m.path.display()))
}

/// One stage as a cluster job: an ensemble shard, or the whole stage and its completion record.
fn stage_job(
    manifest: &Path,
    args: &kinds::Run,
    name: &str,
    shard: Option<&str>,
    threads: Option<usize>,
) -> Result<(), String> {
    let m = linkbots_pipeline::load(manifest).map_err(|e| e.to_string())?;
    let i = stage_index(&m, name)?;
    let st = &m.stages[i];
    let profile = profile_table(&m, args.profile)?;
    let workdir = m.workdir(args.profile, args.workdir);
    let (ins, outs) = m.paths(st, workdir.as_deref());
    if let Some(shard) = shard {
        let (si, n) = crate::ensemble::parse_shard(shard)?;
        let sweep_file = ins
            .first()
            .ok_or_else(|| format!("stage \"{name}\": --shard is for ensemble stages"))?;
        let sweep = stage_sweep(args.profile, st, profile, sweep_file)?;
        return crate::ensemble::run_loaded(&sweep, &outs[0], threads, Some((si, n)));
    }
    for o in &outs {
        if let Some(p) = o.parent() {
            std::fs::create_dir_all(p)
                .map_err(|e| format!("cannot create {}: {e}", p.display()))?;
        }
    }
    run_stage(args.profile, st, profile, &ins, &outs)?;
    let (deps, outs_hash) =
        linkbots_pipeline::stage_hashes(&m, &options(args), i).map_err(|e| e.to_string())?;
    let outs_hash = outs_hash.ok_or_else(|| {
        format!(
            "stage \"{name}\" did not write all of {}",
            st.outputs.join(", ")
        )
    })?;
    let state = state_dir(&m, args);
    slurm_jobs::write_record(
        &done_path(&state, name),
        &format!(
            "# completion record of a cluster job (linkbots reproduce --executor slurm)\ndeps = \"{deps}\"\nouts = \"{outs_hash}\"\n"
        ),
    )?;
    println!("stage {name}: done, completion record written");
    Ok(())
}

/// Reads a completion record: (deps, outs).
fn read_done(path: &Path) -> Option<(String, String)> {
    let t: toml::Table = std::fs::read_to_string(path).ok()?.parse().ok()?;
    Some((
        t.get("deps")?.as_str()?.to_string(),
        t.get("outs")?.as_str()?.to_string(),
    ))
}

/// The manifest, the run's options and the cluster: what submitting and reconciling need.
struct Graph<'a> {
    m: Manifest,
    manifest: PathBuf,
    args: &'a kinds::Run<'a>,
    cluster: Cluster,
    cluster_file: Option<PathBuf>,
    state: PathBuf,
    exe: PathBuf,
}

/// `STATE/submission.toml`: stage name -> the job whose success means the stage is done.
const SUBMISSION: &str = "submission.toml";

impl<'a> Graph<'a> {
    fn new(
        manifest: &Path,
        args: &'a kinds::Run<'a>,
        cluster: Cluster,
        cluster_file: Option<PathBuf>,
    ) -> Result<Self, String> {
        let m = linkbots_pipeline::load(manifest).map_err(|e| e.to_string())?;
        let state = state_dir(&m, args);
        std::fs::create_dir_all(&state)
            .map_err(|e| format!("cannot create {}: {e}", state.display()))?;
        let abs = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
        Ok(Graph {
            manifest: abs(manifest),
            state: abs(&state),
            m,
            args,
            cluster,
            cluster_file,
            exe: std::env::current_exe()
                .map_err(|e| format!("cannot find the linkbots executable: {e}"))?,
        })
    }

    fn read_submission(&self) -> Result<BTreeMap<String, String>, String> {
        let path = self.state.join(SUBMISSION);
        let Ok(text) = std::fs::read_to_string(&path) else {
            return Ok(BTreeMap::new());
        };
        let t: toml::Table = text.parse().map_err(|_| {
            format!(
                "{}: not valid TOML (delete it to forget the submission)",
                path.display()
            )
        })?;
        Ok(t.iter()
            .filter_map(|(k, v)| Some((k.clone(), v.as_str()?.to_string())))
            .collect())
    }

    fn write_submission(&self, s: &BTreeMap<String, String>) -> Result<(), String> {
        let path = self.state.join(SUBMISSION);
        if s.is_empty() {
            let _ = std::fs::remove_file(&path);
            return Ok(());
        }
        let mut t = String::from(
            "# stage = the job whose success completes it (linkbots reproduce --executor slurm)\n",
        );
        for (k, v) in s {
            t.push_str(&format!("{} = \"{v}\"\n", toml::Value::String(k.clone())));
        }
        slurm_jobs::write_record(&path, &t)
    }

    /// The command of a stage job (`shard`: the task's shard expression).
    fn stage_cmd(&self, stage: &str, shard: Option<usize>) -> String {
        let mut c = format!(
            "{} reproduce {} --profile {}",
            sh_quote(&self.exe.display().to_string()),
            sh_quote(&self.manifest.display().to_string()),
            sh_quote(self.args.profile)
        );
        if let Some(w) = self.m.workdir(self.args.profile, self.args.workdir) {
            let w = std::fs::canonicalize(&w).unwrap_or(w);
            c.push_str(&format!(
                " --workdir {}",
                sh_quote(&w.display().to_string())
            ));
        }
        c.push_str(&format!(" --stage-job {}", sh_quote(stage)));
        if let Some(n) = shard {
            c.push_str(&format!(" --shard \"$SHARD/{n}\" --threads \"$THREADS\""));
        }
        c
    }

    fn resubmit_cmd(&self) -> String {
        let mut c = format!(
            "{} reproduce {} --profile {} --executor slurm",
            self.exe.display(),
            self.manifest.display(),
            self.args.profile
        );
        if let Some(w) = self.args.workdir {
            c.push_str(&format!(" --workdir {}", w.display()));
        }
        if let Some(f) = &self.cluster_file {
            c.push_str(&format!(" --cluster {}", f.display()));
        }
        c
    }

    /// Queues stage `i` after the jobs `after`; returns the job whose success completes it.
    fn submit_stage(&self, i: usize, after: &[String]) -> Result<String, String> {
        let st = &self.m.stages[i];
        let safe = job_name(&st.name);
        let _ = std::fs::remove_file(done_path(&self.state, &st.name));
        let log = self.state.join(format!("{safe}-%j.log"));
        let name = format!("linkbots-{safe}");
        if st.kind != "ensemble" {
            let mut a = vec![
                format!("--job-name={name}"),
                format!("--output={}", log.display()),
            ];
            a.extend(self.cluster.sbatch_options());
            a.extend(slurm_jobs::after_ok(after));
            a.push(format!("--wrap={}", self.stage_cmd(&st.name, None)));
            let id = slurm_jobs::sbatch(&a)?;
            println!("  {}: submitted job {id}{}", st.name, deps_text(after));
            return Ok(id);
        }
        let profile = profile_table(&self.m, self.args.profile)?;
        let workdir = self.m.workdir(self.args.profile, self.args.workdir);
        let (ins, outs) = self.m.paths(st, workdir.as_deref());
        let sweep_file = ins
            .first()
            .ok_or_else(|| format!("stage \"{}\" (ensemble) needs a sweep file", st.name))?;
        let sweep = stage_sweep(self.args.profile, st, profile, sweep_file)?;
        prepare_ensemble_dir(&sweep, &outs[0])?;
        linkbots_ensemble::store::claim(&outs[0], &sweep).map_err(|e| e.to_string())?;
        let blocks = sweep.points.len() * sweep.blocks_per_point();
        let shards = self.cluster.shards.min(blocks).max(1);
        let script = self.state.join(format!("{safe}.sbatch"));
        let text = array_script(&ArrayScript {
            name: &name,
            shards,
            cluster: &self.cluster,
            log_dir: &self.state,
            command: self.stage_cmd(&st.name, Some(shards)),
            then: format!("the stage job: {}", self.stage_cmd(&st.name, None)),
        });
        std::fs::write(&script, text)
            .map_err(|e| format!("{}: cannot write: {e}", script.display()))?;
        println!("  {}: {blocks} block(s) in {shards} shard(s)", st.name);
        submit_array(&ArraySubmit {
            dir: &outs[0],
            record: &self.state.join(format!("{safe}.jobs.toml")),
            script: &script,
            name: &name,
            cluster: &self.cluster,
            shards,
            final_cmd: &self.stage_cmd(&st.name, None),
            final_log: log,
            resubmit: self.resubmit_cmd(),
            after,
        })
    }

    /// Queues `stages` (indices in topological order) with dependencies: on the new jobs of
    /// their upstream stages among them, and on the jobs already in `ids` (stage -> job) for the
    /// others. Each new job goes into `ids` as it is queued, so a caller can record what was
    /// queued before a failing `sbatch`.
    fn submit_all(
        &self,
        stages: &[usize],
        ids: &mut BTreeMap<String, String>,
    ) -> Result<(), String> {
        for &i in stages {
            let after: Vec<String> = self
                .m
                .upstream(i)
                .iter()
                .filter_map(|&u| ids.get(&self.m.stages[u].name).cloned())
                .collect();
            let id = self.submit_stage(i, &after)?;
            ids.insert(self.m.stages[i].name.clone(), id);
        }
        Ok(())
    }

    fn submit_or_reconcile(&self) -> Result<(), String> {
        let submitted = self.read_submission()?;
        let opts = options(self.args);
        println!(
            "profile {}: cluster executor, state in {}",
            self.args.profile,
            self.state.display()
        );
        if submitted.is_empty() {
            let plan = linkbots_pipeline::plan(&self.m, &opts).map_err(|e| e.to_string())?;
            let stale: Vec<usize> = plan
                .iter()
                .filter_map(|(i, why)| why.as_ref().map(|_| *i))
                .collect();
            for (i, why) in &plan {
                if let Some(w) = why {
                    println!("  {}: stale ({w})", self.m.stages[*i].name);
                }
            }
            if stale.is_empty() {
                println!(
                    "{}: all {} stage(s) up to date, nothing to submit",
                    self.m.path.display(),
                    plan.len()
                );
                return Ok(());
            }
            // A fresh submission: records of earlier, finished submissions are forgotten.
            for &i in &stale {
                let safe = job_name(&self.m.stages[i].name);
                let _ = std::fs::remove_file(self.state.join(format!("{safe}.jobs.toml")));
            }
            let mut ids = BTreeMap::new();
            let queued = self.submit_all(&stale, &mut ids);
            // Recorded also when an sbatch failed, so the next call reconciles what is queued
            // instead of queueing it twice.
            self.write_submission(&ids)?;
            queued?;
            println!(
                "{}: submitted {} stage(s); run the same command again to see progress, record finished stages and resubmit failed ones",
                self.m.path.display(),
                stale.len()
            );
            return Ok(());
        }
        self.reconcile(&submitted, &opts)
    }

    fn reconcile(
        &self,
        submitted: &BTreeMap<String, String>,
        opts: &Options,
    ) -> Result<(), String> {
        let ids: Vec<String> = submitted.values().cloned().collect();
        let q = slurm_jobs::queued(&ids)?;
        let order = self.m.order().map_err(|e| e.to_string())?;
        let mut finished = Vec::new();
        let mut running: BTreeMap<String, String> = BTreeMap::new();
        let mut failed: BTreeSet<usize> = BTreeSet::new();
        for &i in &order {
            let name = &self.m.stages[i].name;
            let Some(job) = submitted.get(name) else {
                continue;
            };
            if let Some((d, o)) = read_done(&done_path(&self.state, name)) {
                let (dn, on) =
                    linkbots_pipeline::stage_hashes(&self.m, opts, i).map_err(|e| e.to_string())?;
                if dn == d && on.as_deref() == Some(o.as_str()) {
                    println!("  {name}: finished on the cluster (job {job}), recorded in the lock");
                    finished.push((name.clone(), d, o));
                } else {
                    println!(
                        "  {name}: its inputs or outputs changed since job {job} finished: resubmitting"
                    );
                    failed.insert(i);
                }
                continue;
            }
            match slurm_jobs::is_queued(&q, job) {
                Some(x) if !x.stuck() => {
                    println!(
                        "  {name}: {} (job {job}, {}){}",
                        x.state.to_lowercase(),
                        x.reason,
                        self.progress(i)
                    );
                    running.insert(name.clone(), job.clone());
                }
                Some(_) => {
                    println!("  {name}: job {job} waits on a failed job: cancelled, resubmitting");
                    failed.insert(i);
                }
                None => {
                    println!(
                        "  {name}: failed: job {job} ended without a readable completion record (see {}){}",
                        self.state
                            .join(format!("{}-{job}.log", job_name(name)))
                            .display(),
                        self.progress(i)
                    );
                    failed.insert(i);
                }
            }
        }
        if !finished.is_empty() {
            linkbots_pipeline::record(&self.m, opts, &finished).map_err(|e| e.to_string())?;
        }
        // What to resubmit: the failed stages and every unfinished stage after one (its jobs
        // wait on a failed job and would never run).
        let done: BTreeSet<&str> = finished.iter().map(|f| f.0.as_str()).collect();
        let mut redo: Vec<usize> = Vec::new();
        for &i in &order {
            let name = self.m.stages[i].name.as_str();
            if !submitted.contains_key(name) || done.contains(name) {
                continue;
            }
            let after_failed = self.m.upstream(i).iter().any(|u| redo.contains(u));
            if failed.contains(&i) || after_failed {
                redo.push(i);
            }
        }
        let mut cancel = Vec::new();
        for &i in &redo {
            let name = &self.m.stages[i].name;
            running.remove(name);
            // Ensemble arrays keep their running tasks (submit_array cancels the old stage job).
            if self.m.stages[i].kind != "ensemble"
                && let Some(j) = submitted.get(name)
                && slurm_jobs::is_queued(&q, j).is_some()
            {
                cancel.push(j.clone());
            }
        }
        slurm_jobs::cancel(&cancel)?;
        let mut now = running;
        let queued = self.submit_all(&redo, &mut now);
        if queued.is_err() {
            // Keep the failed stages' old jobs in the record: the next call retries them.
            for (k, v) in submitted {
                if !done.contains(k.as_str()) {
                    now.entry(k.clone()).or_insert_with(|| v.clone());
                }
            }
        }
        self.write_submission(&now)?;
        queued?;
        let total = submitted.len();
        if now.is_empty() {
            println!(
                "{}: every submitted stage finished on the cluster and is recorded in the lock",
                self.m.path.display()
            );
        } else {
            println!(
                "{}: {} of {total} stage(s) finished, {} queued or running, {} resubmitted; run the same command again later",
                self.m.path.display(),
                done.len(),
                now.len() - redo.len(),
                redo.len()
            );
        }
        Ok(())
    }

    /// `: B of T blocks done` for an ensemble stage.
    fn progress(&self, i: usize) -> String {
        let st = &self.m.stages[i];
        if st.kind != "ensemble" {
            return String::new();
        }
        let workdir = self.m.workdir(self.args.profile, self.args.workdir);
        let (_, outs) = self.m.paths(st, workdir.as_deref());
        match outs.first().map(|o| linkbots_ensemble::status::status(o)) {
            Some(Ok(s)) => format!(": {} of {} block(s) done", s.blocks_done, s.blocks()),
            _ => String::new(),
        }
    }
}

fn deps_text(after: &[String]) -> String {
    if after.is_empty() {
        String::new()
    } else {
        format!(" (after {})", after.join(", "))
    }
}

//! linkbots-accuracy: work-precision of the integrators.
//!
//! For one scene, every (scheme, dt) setting runs the same replicas as a fine reference
//! (Euler-Maruyama at the smallest dt). The consistent and sub-stepped schemes run at
//! dt = c dt_ref with `noise_substeps = c`, so they use exactly the reference's Brownian
//! increments, summed: their error against the reference is then measured run by run (paired),
//! which is what makes errors far below the Monte Carlo spread of a statistic visible. The
//! paper's map has its own noise model, so its error is unpaired (the difference of two means).
//! Wall time is the median of repeated single-thread runs after a warm-up.
//!
//! Statistics (centre bot of the first chain; the scene's wall runs along x):
//! - `wall_speed`: time-averaged |dx/dt| after the transient (cm/s);
//! - `msd_1s`: time-origin-averaged mean squared displacement at a 1 s lag (cm^2);
//! - `link_error`: mean |r - L| / L over links and frames (a constraint violation);
//! - `p_travel`: fraction of runs whose net displacement along the wall after the transient
//!   exceeds 1 cm/s times the time (a translation-gait probability; issue 4 brings the full
//!   gait classifier).

pub mod error;

pub use error::Error;
use linkbots_sim::scene::{ClosingWalls, Increments, Scene, Scheme};
use linkbots_sim::{Plan, Track, run_batch};
use std::time::Instant;

/// Names of the statistics, in column order.
pub const STATS: [&str; 4] = ["wall_speed", "msd_1s", "link_error", "p_travel"];

/// Recording interval (s): a multiple of every time step of the study.
pub const FRAME: f64 = 0.04;

/// One integrator setting.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    /// Dynamics.
    pub scheme: Scheme,
    /// Time step (s).
    pub dt: f64,
    /// Stiff sub-steps (`Scheme::Substep` only).
    pub substeps: u64,
    /// Noise increments (the opt-in uniform ones cannot share the reference's normals, so a
    /// setting with them is compared unpaired, like the paper map).
    pub increments: Increments,
    /// The closing wall projection.
    pub closing_walls: ClosingWalls,
}

impl Setting {
    /// A short label, e.g. `substep(4)`, `consistent+uniform`, `consistent+closing-walls-off`.
    pub fn method(&self) -> String {
        let mut m = match self.scheme {
            Scheme::Substep => format!("substep({})", self.substeps),
            s => s.name().to_string(),
        };
        if self.increments != Increments::Normal {
            m.push_str(&format!("+{}", self.increments.name()));
        }
        if self.closing_walls != ClosingWalls::On {
            m.push_str(&format!("+closing-walls-{}", self.closing_walls.name()));
        }
        m
    }

    /// Whether the setting runs on the reference's Brownian increments (summed), so that its
    /// error is measured run by run.
    pub fn paired(&self) -> bool {
        self.scheme != Scheme::Paper && self.increments == Increments::Normal
    }
}

/// What to run.
#[derive(Debug, Clone)]
pub struct Study {
    /// The scene (its integrator section is overridden per setting).
    pub scene: Scene,
    /// Replicas per setting.
    pub replicas: u64,
    /// Simulated time per run (s).
    pub duration: f64,
    /// Discarded start of every run (s).
    pub transient: f64,
    /// Time step of the reference (s); every consistent/sub-stepped dt is a multiple of it.
    pub reference_dt: f64,
    /// Settings compared with the reference.
    pub settings: Vec<Setting>,
    /// Timed repeats per setting (median reported).
    pub repeats: usize,
    /// Seed shared by every setting.
    pub seed: u64,
}

impl Study {
    /// The default study: EM at 2.5e-4 to 1e-3 s, sub-stepping at 1e-3 to 8e-3 s, the paper's
    /// map at 2.5e-4 to 1e-3 s, and EM at 1e-3 s with each opt-in engine option and both,
    /// against EM at 1.25e-4 s.
    pub fn standard(scene: Scene) -> Study {
        let setting = |scheme, dt, substeps| Setting {
            scheme,
            dt,
            substeps,
            increments: Increments::Normal,
            closing_walls: ClosingWalls::On,
        };
        let em = |dt| setting(Scheme::Consistent, dt, 1);
        let sub = |dt, m| setting(Scheme::Substep, dt, m);
        let paper = |dt| setting(Scheme::Paper, dt, 1);
        let em_with = |increments, closing_walls| Setting {
            increments,
            closing_walls,
            ..em(1e-3)
        };
        Study {
            scene,
            replicas: 64,
            duration: 12.0,
            transient: 2.0,
            reference_dt: 1.25e-4,
            settings: vec![
                em(2.5e-4),
                em(5e-4),
                em(1e-3),
                sub(1e-3, 4),
                sub(2e-3, 4),
                sub(4e-3, 4),
                sub(8e-3, 8),
                paper(2.5e-4),
                paper(5e-4),
                paper(1e-3),
                em_with(Increments::Uniform, ClosingWalls::On),
                em_with(Increments::Normal, ClosingWalls::Off),
                em_with(Increments::Uniform, ClosingWalls::Off),
            ],
            repeats: 3,
            seed: 11,
        }
    }
}

/// One run's value of every statistic, in [`STATS`] order.
type PerRun = [f64; 4];

/// One statistic of one setting against the reference.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// Ensemble mean.
    pub value: f64,
    /// Its standard error.
    pub se: f64,
    /// Mean minus the reference mean (paired where the noise is shared).
    pub error: f64,
    /// Standard error of `error`.
    pub error_se: f64,
}

/// One row of the result table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The setting.
    pub setting: Setting,
    /// Median wall time of one ensemble (s), single thread.
    pub wall_s: f64,
    /// Per statistic, in [`STATS`] order.
    pub cells: Vec<Cell>,
    /// Runs that went unstable (excluded from the statistics).
    pub failed: usize,
}

/// The result: reference values and one row per setting.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Reference means and standard errors, in [`STATS`] order.
    pub reference: Vec<(f64, f64)>,
    /// Reference wall time (s).
    pub reference_wall_s: f64,
    /// Rows.
    pub rows: Vec<Row>,
    /// Replicas behind every mean (the reference's and each setting's).
    pub replicas: u64,
}

fn mean_se(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let m = v.iter().sum::<f64>() / n;
    if v.len() < 2 {
        return (m, f64::NAN);
    }
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, (var / n).sqrt())
}

/// The statistics of one run (see the crate docs).
fn run_stats(plan: &Plan, t: &Track, transient: f64) -> PerRun {
    let nb = plan.topo.bots;
    let centre = plan.topo.centre_bot(0);
    let frames = t.frames();
    let first = (transient / FRAME).round() as usize;
    let cx = |f: usize| t.x[f * nb + centre];
    let cy = |f: usize| t.y[f * nb + centre];
    let mut speed = 0.0;
    for f in first..frames - 1 {
        speed += (cx(f + 1) - cx(f)).abs() / FRAME;
    }
    speed /= (frames - 1 - first) as f64;
    let lag = (1.0 / FRAME).round() as usize;
    let mut msd = 0.0;
    for f in first..frames - lag {
        msd += (cx(f + lag) - cx(f)).powi(2) + (cy(f + lag) - cy(f)).powi(2);
    }
    msd /= (frames - lag - first) as f64;
    let mut link = 0.0;
    let mut count = 0.0_f64;
    for f in first..frames {
        for l in &plan.topo.links {
            let (a, b) = (f * nb + l.inner, f * nb + l.outer);
            let r = ((t.x[b] - t.x[a]).powi(2) + (t.y[b] - t.y[a]).powi(2)).sqrt();
            link += (r - l.rest).abs() / l.rest;
            count += 1.0;
        }
    }
    link /= count.max(1.0);
    let span = (frames - 1 - first) as f64 * FRAME;
    let travel = f64::from(u8::from((cx(frames - 1) - cx(first)).abs() > 1.0 * span));
    [speed, msd, link, travel]
}

/// Runs one setting: per-run statistics (None for failed runs) and the median wall time.
fn run_setting(
    study: &Study,
    setting: &Setting,
    noise_substeps: usize,
) -> Result<(Vec<Option<PerRun>>, f64), Error> {
    let (scheme, dt) = (setting.scheme, setting.dt);
    let mut scene = study.scene.clone();
    scene.integrator.scheme = scheme;
    scene.integrator.dt = dt;
    scene.integrator.duration = study.duration;
    scene.integrator.substeps = setting.substeps;
    scene.integrator.increments = setting.increments;
    scene.integrator.closing_walls = setting.closing_walls;
    let mut plan = Plan::compile(&scene);
    let lim = plan.stability_limit();
    if dt >= lim.dt_max {
        return Err(Error::Unstable {
            dt,
            dt_max: lim.dt_max,
            effect: lim.effect,
            scheme,
        });
    }
    let every = (FRAME / dt).round() as u64;
    if ((every as f64) * dt - FRAME).abs() > 1e-9 {
        return Err(Error::Frame { dt, frame: FRAME });
    }
    let reps: Vec<u64> = (0..study.replicas).collect();
    // Timing uses the production noise (one draw per slot and step): summing fine increments
    // for the coupled statistics below costs extra normals a real run never draws. One
    // untimed warm-up, then the timed repeats.
    let mut times = Vec::new();
    for k in 0..=study.repeats {
        let t0 = Instant::now();
        run_batch(&plan, study.seed + 1, &reps, every)?;
        if k > 0 {
            times.push(t0.elapsed().as_secs_f64());
        }
    }
    times.sort_by(f64::total_cmp);
    let wall = times.get(times.len() / 2).copied().unwrap_or(f64::NAN);
    plan.noise_substeps = noise_substeps;
    let tracks = run_batch(&plan, study.seed, &reps, every)?;
    let stats = tracks
        .iter()
        .map(|t| {
            t.failure
                .is_none()
                .then(|| run_stats(&plan, t, study.transient))
        })
        .collect();
    Ok((stats, wall))
}

/// Runs the study.
pub fn run(study: &Study) -> Result<Outcome, Error> {
    let reference_setting = Setting {
        scheme: Scheme::Consistent,
        dt: study.reference_dt,
        substeps: 1,
        increments: Increments::Normal,
        closing_walls: ClosingWalls::On,
    };
    let (reference, reference_wall_s) = run_setting(study, &reference_setting, 1)?;
    let ref_col = |k: usize| -> Vec<f64> { reference.iter().flatten().map(|s| s[k]).collect() };
    let reference_means: Vec<(f64, f64)> = (0..4).map(|k| mean_se(&ref_col(k))).collect();
    let mut rows = Vec::new();
    for s in &study.settings {
        let coupled = s.paired();
        let c = (s.dt / study.reference_dt).round() as usize;
        if coupled && ((c as f64) * study.reference_dt - s.dt).abs() > 1e-12 {
            return Err(Error::NotMultiple {
                dt: s.dt,
                reference_dt: study.reference_dt,
            });
        }
        let (stats, wall_s) = run_setting(study, s, if coupled { c } else { 1 })?;
        let failed = stats.iter().filter(|x| x.is_none()).count();
        let cells = (0..4)
            .map(|k| {
                let vals: Vec<f64> = stats.iter().flatten().map(|x| x[k]).collect();
                let (value, se) = mean_se(&vals);
                let (error, error_se) = if coupled {
                    let diffs: Vec<f64> = stats
                        .iter()
                        .zip(&reference)
                        .filter_map(|(a, r)| Some(a.as_ref()?[k] - r.as_ref()?[k]))
                        .collect();
                    mean_se(&diffs)
                } else {
                    let (rm, rse) = reference_means[k];
                    (value - rm, (se * se + rse * rse).sqrt())
                };
                Cell {
                    value,
                    se,
                    error,
                    error_se,
                }
            })
            .collect();
        rows.push(Row {
            setting: s.clone(),
            wall_s,
            cells,
            failed,
        });
    }
    Ok(Outcome {
        reference: reference_means,
        reference_wall_s,
        rows,
        replicas: study.replicas,
    })
}

/// Whether a cell's error is within `tol` (relative to the reference) with 2-sigma confidence.
pub fn within(cell: &Cell, reference: f64, tol: f64) -> bool {
    cell.error.abs() + 2.0 * cell.error_se <= tol * reference.abs()
}

impl Outcome {
    /// CSV: one line per (setting, statistic).
    pub fn csv(&self) -> String {
        let mut out = String::from(
            "method,dt,substeps,wall_s,statistic,value,se,reference,error,error_se,failed,replicas\n",
        );
        for r in &self.rows {
            for (k, c) in r.cells.iter().enumerate() {
                out.push_str(&format!(
                    "{},{},{},{:.6},{},{:.8e},{:.3e},{:.8e},{:.4e},{:.3e},{},{}\n",
                    r.setting.method(),
                    r.setting.dt,
                    r.setting.substeps,
                    r.wall_s,
                    STATS[k],
                    c.value,
                    c.se,
                    self.reference[k].0,
                    c.error,
                    c.error_se,
                    r.failed,
                    self.replicas
                ));
            }
        }
        out
    }

    /// Markdown table of relative errors (percent, +- 1 SE) and wall times.
    pub fn markdown(&self) -> String {
        let mut out = String::from("| method | dt (s) | wall (s) |");
        for s in STATS {
            out.push_str(&format!(" {s} error (%) |"));
        }
        out.push_str("\n|---|---|---|---|---|---|---|\n");
        out.push_str(&format!(
            "| reference: consistent | 1.25e-4 | {:.3} |",
            self.reference_wall_s
        ));
        for (m, se) in &self.reference {
            out.push_str(&format!(" {m:.4} +- {se:.4} |"));
        }
        out.push('\n');
        for r in &self.rows {
            out.push_str(&format!(
                "| {} | {:.2e} | {:.3} |",
                r.setting.method(),
                r.setting.dt,
                r.wall_s
            ));
            for (k, c) in r.cells.iter().enumerate() {
                let rf = self.reference[k].0.abs().max(1e-300);
                out.push_str(&format!(
                    " {:+.2} +- {:.2} |",
                    100.0 * c.error / rf,
                    100.0 * c.error_se / rf
                ));
            }
            out.push('\n');
        }
        out
    }

    /// For each statistic, the cheapest setting within `tol` and its speed-up over the
    /// cheapest paper-map setting within `tol` (or over the paper map at dt = 1e-3 s, the
    /// paper's most plausible step, when no paper setting reaches `tol`).
    pub fn cheapest(&self, tol: f64) -> Vec<String> {
        let mut out = Vec::new();
        for (k, name) in STATS.iter().enumerate() {
            let rf = self.reference[k].0;
            let ok = |r: &&Row| r.failed == 0 && within(&r.cells[k], rf, tol);
            let best = self
                .rows
                .iter()
                .filter(ok)
                .min_by(|a, b| a.wall_s.total_cmp(&b.wall_s));
            let paper_ok = self
                .rows
                .iter()
                .filter(|r| r.setting.scheme == Scheme::Paper)
                .filter(ok)
                .min_by(|a, b| a.wall_s.total_cmp(&b.wall_s));
            let line = match (best, paper_ok) {
                (None, _) => format!("{name}: no setting within {:.0} %", tol * 100.0),
                (Some(b), Some(p)) => format!(
                    "{name}: cheapest within {:.0} % is {} at dt = {:.2e} s ({:.3} s); the paper map needs dt = {:.2e} s ({:.3} s): {:.1}x faster",
                    tol * 100.0,
                    b.setting.method(),
                    b.setting.dt,
                    b.wall_s,
                    p.setting.dt,
                    p.wall_s,
                    p.wall_s / b.wall_s
                ),
                (Some(b), None) => format!(
                    "{name}: cheapest within {:.0} % is {} at dt = {:.2e} s ({:.3} s); no paper-map setting is within {:.0} % (its rates scale with dt, so it has no dt -> 0 limit)",
                    tol * 100.0,
                    b.setting.method(),
                    b.setting.dt,
                    b.wall_s,
                    tol * 100.0
                ),
            };
            out.push(line);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_shrink_with_dt_and_are_paired() {
        let mut scene = linkbots_sim::standard::standard_scenes()
            .into_iter()
            .find(|(n, _)| *n == "n7-wall")
            .map(|(_, s)| s)
            .unwrap_or_else(|| Scene::empty("none"));
        scene.linkbots[0].y = -3.0;
        let mut study = Study::standard(scene);
        study.replicas = 8;
        study.duration = 3.0;
        study.transient = 1.0;
        study.repeats = 1;
        study.settings.retain(|s| s.scheme == Scheme::Consistent);
        let out = run(&study).unwrap_or_else(|e| panic!("{e}"));
        // Link-length error: the finest EM setting is closest to the reference.
        let errs: Vec<f64> = out.rows.iter().map(|r| r.cells[2].error.abs()).collect();
        assert!(errs[0] < errs[2], "{errs:?}");
        // Paired errors resolve far below the spread of the statistic itself.
        let r = &out.rows[0].cells[0];
        assert!(r.error_se < r.se, "{r:?}");
    }
}

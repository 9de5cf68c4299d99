//! Running one block (up to [`BLOCK`](crate::BLOCK) seeds of one point in SIMD lanes) and
//! recording only what analyses need: centre-bot tracks, object tracks, full-chain tracks of the
//! first few seeds, run status and cheap events.
//!
//! Events are evaluated from the batch state at every record step (not every engine step): the
//! cost is a few distance computations per chain per frame, negligible next to the step, and
//! the time resolution is the record interval, which is also the resolution of the tracks.

use crate::pointfile::{
    Dims, NEVER, Records, STATUS_INIT_FAILED, STATUS_LINK_BROKEN, STATUS_NONFINITE, STATUS_OK,
};
use crate::sweep::{EventSpec, Point};
use linkbots_scene::WallEntry;
use linkbots_sim::geometry::{nearest_on_wall, object_gap};
use linkbots_sim::{Batch, Plan};
use toml::Table;

/// The line a scene `[[wall]]` entry lies on, for the crossing event. A wall with a gap is one
/// entry in the scene file (the engine splits it in two), so "crossed wall w" for a gap wall
/// means "went through the gap".
#[derive(Debug, Clone, PartialEq)]
pub enum CrossLine {
    /// A segment wall `a`-`b` (before any gap is cut out).
    Segment {
        /// One end.
        a: [f64; 2],
        /// Other end.
        b: [f64; 2],
    },
    /// An arc wall: the circle it lies on.
    Circle {
        /// Centre.
        c: [f64; 2],
        /// Radius.
        r: f64,
    },
}

impl CrossLine {
    /// The side of the line `p` is on (+1 or -1; on the line counts as +1).
    fn side(&self, p: [f64; 2]) -> f64 {
        let s = match self {
            CrossLine::Segment { a, b } => {
                (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
            }
            CrossLine::Circle { c, r } => {
                ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2)).sqrt() - r
            }
        };
        if s < 0.0 { -1.0 } else { 1.0 }
    }

    /// Whether `p` projects inside the segment (always true for a circle).
    fn spans(&self, p: [f64; 2]) -> bool {
        match self {
            CrossLine::Segment { a, b } => {
                let ab = [b[0] - a[0], b[1] - a[1]];
                let len2 = ab[0] * ab[0] + ab[1] * ab[1];
                let u = ((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / len2;
                (0.0..=1.0).contains(&u)
            }
            CrossLine::Circle { .. } => true,
        }
    }
}

/// The crossing line of every `[[wall]]` of a (validated) scene document, in file order.
pub fn cross_lines(doc: &Table) -> Vec<CrossLine> {
    linkbots_scene::wall_entries(doc)
        .into_iter()
        .map(|w| match w {
            WallEntry::Segment { a, b, .. } => CrossLine::Segment { a, b },
            WallEntry::Arc { c, r } => CrossLine::Circle { c, r },
        })
        .collect()
}

/// Per-lane event state.
struct LaneEvents {
    start: Vec<[f64; 2]>,
    side0: Vec<f64>,
    touching_ever: Vec<bool>,
}

/// Everything a block run needs besides the batch.
pub struct BlockJob<'a> {
    /// The compiled point.
    pub plan: &'a Plan,
    /// Crossing lines of the point's scene.
    pub lines: &'a [CrossLine],
    /// Event thresholds.
    pub events: &'a EventSpec,
    /// Sizes.
    pub dims: &'a Dims,
    /// Seeds `< full_tracks` keep full-chain tracks.
    pub full_tracks: u64,
    /// The sweep's `inject_failure` as (seed index, frame): that seed's run is made
    /// non-finite at that recorded frame and fails in the next step.
    pub inject: Option<(u64, usize)>,
}

/// Runs seed indices `seeds` of a point with engine seed `base_seed`.
///
/// Seeds whose initial condition cannot be drawn are recorded as [`STATUS_INIT_FAILED`]; the
/// others run together in one batch. Lanes never interact, so which seeds share a batch does
/// not change any trajectory.
pub fn run_block(job: &BlockJob, base_seed: u64, seeds: &[u64]) -> (Records, u64) {
    match Batch::new(job.plan, base_seed, seeds) {
        Ok(b) => run_batch(job, b, seeds),
        Err(_) => {
            let ok: Vec<u64> = seeds
                .iter()
                .copied()
                .filter(|&k| Batch::new(job.plan, base_seed, &[k]).is_ok())
                .collect();
            let (rec, work) = match Batch::new(job.plan, base_seed, &ok) {
                Ok(b) if !ok.is_empty() => run_batch(job, b, &ok),
                _ => (empty(job, 0), 0),
            };
            (interleave_init_failures(job, rec, seeds), work)
        }
    }
}

fn empty(job: &BlockJob, runs: usize) -> Records {
    let d = job.dims;
    let nan = f64::NAN;
    Records {
        seed_index: vec![0; runs],
        status: vec![STATUS_OK; runs],
        failure_step: vec![-1; runs],
        failure_bot: vec![-1; runs],
        valid_frames: vec![0; runs],
        centre: vec![nan; runs * d.frames * d.chains * 3],
        objects: vec![nan; runs * d.frames * d.objects * 3],
        object_gap: vec![nan; runs * d.frames * d.objects],
        full_runs: 0,
        full_pos: d.chain_len.iter().map(|_| Vec::new()).collect(),
        full_heading: d.chain_len.iter().map(|_| Vec::new()).collect(),
        final_pos: d
            .chain_len
            .iter()
            .map(|&n| vec![nan; runs * n * 2])
            .collect(),
        touched: vec![NEVER; runs * d.chains],
        left_surface: vec![NEVER; runs * d.chains],
        reached_boundary: vec![NEVER; runs * d.chains],
        centre_crossed: vec![NEVER; runs * d.chains * d.walls],
        chain_crossed: vec![NEVER; runs * d.chains * d.walls],
        chain_last_crossed: vec![NEVER; runs * d.chains * d.walls],
    }
}

/// Rebuilds a block's records in seed order with rows for the seeds that could not start.
fn interleave_init_failures(job: &BlockJob, ran: Records, seeds: &[u64]) -> Records {
    let d = job.dims;
    let n = seeds.len();
    let mut out = empty(job, n);
    let fc = d.frames * d.chains * 3;
    let fo = d.frames * d.objects * 3;
    let mut full_rows: Vec<Option<usize>> = vec![None; n];
    for (i, &k) in seeds.iter().enumerate() {
        out.seed_index[i] = k as i64;
        let Some(j) = ran.seed_index.iter().position(|&s| s == k as i64) else {
            out.status[i] = STATUS_INIT_FAILED;
            out.failure_step[i] = 0;
            continue;
        };
        out.status[i] = ran.status[j];
        out.failure_step[i] = ran.failure_step[j];
        out.failure_bot[i] = ran.failure_bot[j];
        out.valid_frames[i] = ran.valid_frames[j];
        out.centre[i * fc..(i + 1) * fc].copy_from_slice(&ran.centre[j * fc..(j + 1) * fc]);
        out.objects[i * fo..(i + 1) * fo].copy_from_slice(&ran.objects[j * fo..(j + 1) * fo]);
        let fg = d.frames * d.objects;
        out.object_gap[i * fg..(i + 1) * fg].copy_from_slice(&ran.object_gap[j * fg..(j + 1) * fg]);
        let c = d.chains;
        out.touched[i * c..(i + 1) * c].copy_from_slice(&ran.touched[j * c..(j + 1) * c]);
        out.left_surface[i * c..(i + 1) * c].copy_from_slice(&ran.left_surface[j * c..(j + 1) * c]);
        out.reached_boundary[i * c..(i + 1) * c]
            .copy_from_slice(&ran.reached_boundary[j * c..(j + 1) * c]);
        let cw = c * d.walls;
        out.centre_crossed[i * cw..(i + 1) * cw]
            .copy_from_slice(&ran.centre_crossed[j * cw..(j + 1) * cw]);
        out.chain_crossed[i * cw..(i + 1) * cw]
            .copy_from_slice(&ran.chain_crossed[j * cw..(j + 1) * cw]);
        out.chain_last_crossed[i * cw..(i + 1) * cw]
            .copy_from_slice(&ran.chain_last_crossed[j * cw..(j + 1) * cw]);
        for (ci, &nb) in d.chain_len.iter().enumerate() {
            out.final_pos[ci][i * nb * 2..(i + 1) * nb * 2]
                .copy_from_slice(&ran.final_pos[ci][j * nb * 2..(j + 1) * nb * 2]);
        }
        if j < ran.full_runs {
            full_rows[i] = Some(j);
        }
    }
    // Full tracks: every seed below full_tracks has a row; init failures get NaN rows.
    out.full_runs = seeds.iter().filter(|&&k| k < job.full_tracks).count();
    for (ci, &nb) in d.chain_len.iter().enumerate() {
        let (sp, sh) = (d.frames * nb * 2, d.frames * nb);
        for row in full_rows.iter().take(out.full_runs) {
            match row {
                Some(j) => {
                    out.full_pos[ci].extend_from_slice(&ran.full_pos[ci][j * sp..(j + 1) * sp]);
                    out.full_heading[ci]
                        .extend_from_slice(&ran.full_heading[ci][j * sh..(j + 1) * sh]);
                }
                None => {
                    out.full_pos[ci].extend(std::iter::repeat_n(f64::NAN, sp));
                    out.full_heading[ci].extend(std::iter::repeat_n(f64::NAN, sh));
                }
            }
        }
    }
    out
}

/// Steps a batch to the end, recording at every record step. Returns the records and the
/// bot-steps done.
pub fn run_batch(job: &BlockJob, mut b: Batch, seeds: &[u64]) -> (Records, u64) {
    let plan = job.plan;
    let d = job.dims;
    let lanes = seeds.len();
    let mut rec = empty(job, lanes);
    for (l, &k) in seeds.iter().enumerate() {
        rec.seed_index[l] = k as i64;
    }
    // Full tracks for the lanes whose seed is below `full_tracks`; seeds are ascending, so
    // these are the first lanes.
    rec.full_runs = seeds.iter().filter(|&&k| k < job.full_tracks).count();
    for (ci, &nb) in d.chain_len.iter().enumerate() {
        rec.full_pos[ci] = vec![f64::NAN; rec.full_runs * d.frames * nb * 2];
        rec.full_heading[ci] = vec![f64::NAN; rec.full_runs * d.frames * nb];
    }
    let centres: Vec<usize> = (0..d.chains).map(|c| plan.topo.centre_bot(c)).collect();
    let mut ev: Vec<LaneEvents> = (0..lanes)
        .map(|l| {
            let start: Vec<[f64; 2]> = centres.iter().map(|&cb| b.pos(cb, l)).collect();
            let side0 = start
                .iter()
                .flat_map(|&p| job.lines.iter().map(move |w| w.side(p)))
                .collect();
            LaneEvents {
                start,
                side0,
                touching_ever: vec![false; d.chains],
            }
        })
        .collect();
    let mut done = vec![false; lanes];
    let mut frame = 0usize;
    record(job, &b, &centres, &mut rec, &mut ev, &done, frame);
    let poison = |b: &mut Batch, frame: usize| {
        if let Some((k, f)) = job.inject
            && f == frame
            && let Some(l) = seeds.iter().position(|&s| s == k)
        {
            b.poison(l);
        }
    };
    poison(&mut b, frame);
    let mut work = 0u64;
    let bots = plan.topo.bots as u64;
    while b.steps_taken() < plan.steps {
        let n = b.advance_to_frame(plan, d.every);
        work += n * bots * lanes as u64;
        for (l, dl) in done.iter_mut().enumerate() {
            if !*dl && let Some(f) = b.failures()[l] {
                *dl = true;
                rec.status[l] = match f.kind {
                    linkbots_sim::batch::FailureKind::NonFinite => STATUS_NONFINITE,
                    linkbots_sim::batch::FailureKind::LinkBroken => STATUS_LINK_BROKEN,
                };
                rec.failure_step[l] = f.step as i64;
                rec.failure_bot[l] = f.bot as i64;
            }
        }
        if b.steps_taken().is_multiple_of(d.every) {
            frame += 1;
            if frame < d.frames {
                record(job, &b, &centres, &mut rec, &mut ev, &done, frame);
                poison(&mut b, frame);
            }
        }
        if done.iter().all(|&x| x) {
            break;
        }
    }
    (rec, work)
}

#[allow(clippy::too_many_arguments)]
fn record(
    job: &BlockJob,
    b: &Batch,
    centres: &[usize],
    rec: &mut Records,
    ev: &mut [LaneEvents],
    done: &[bool],
    frame: usize,
) {
    let plan = job.plan;
    let d = job.dims;
    let t = b.steps_taken() as f64 * plan.dt;
    let radius = plan.radius;
    let e = job.events;
    for l in 0..b.lanes() {
        if done[l] {
            continue;
        }
        rec.valid_frames[l] = frame as i64 + 1;
        for (ci, &cb) in centres.iter().enumerate() {
            let p = b.pos(cb, l);
            let i = ((l * d.frames + frame) * d.chains + ci) * 3;
            rec.centre[i] = p[0];
            rec.centre[i + 1] = p[1];
            rec.centre[i + 2] = b.heading(cb, l);
            let c = l * d.chains + ci;
            // Boundary: distance from the start, or outside the box.
            let s = ev[l].start[ci];
            let far = ((p[0] - s[0]).powi(2) + (p[1] - s[1]).powi(2)).sqrt() > e.boundary_radius;
            let out = e.boundary_box.is_some_and(|[lo, hi]| {
                p[0] < lo[0] || p[0] > hi[0] || p[1] < lo[1] || p[1] > hi[1]
            });
            if (far || out) && rec.reached_boundary[c] == NEVER {
                rec.reached_boundary[c] = t;
            }
            // Crossing the line of each scene wall, through the segment's span.
            for (wi, w) in job.lines.iter().enumerate() {
                let k = c * d.walls + wi;
                let side0 = ev[l].side0[ci * d.walls + wi];
                if rec.centre_crossed[k] == NEVER && w.side(p) != side0 && w.spans(p) {
                    rec.centre_crossed[k] = t;
                }
                let start = plan.topo.chain_start[ci];
                let through =
                    (start..start + d.chain_len[ci]).all(|bot| w.side(b.pos(bot, l)) != side0);
                if through {
                    if rec.chain_crossed[k] == NEVER {
                        rec.chain_crossed[k] = t;
                    }
                    rec.chain_last_crossed[k] = t;
                }
            }
            // Surface contact: the nearest approach of any bot of the chain to any wall.
            if !plan.walls.is_empty() {
                let start = plan.topo.chain_start[ci];
                let mut gap = f64::INFINITY;
                for bot in start..start + d.chain_len[ci] {
                    let q = b.pos(bot, l);
                    for w in &plan.walls {
                        let n = nearest_on_wall(q, w);
                        let r = ((q[0] - n[0]).powi(2) + (q[1] - n[1]).powi(2)).sqrt() - radius;
                        gap = gap.min(r);
                    }
                }
                if gap <= e.touch_distance {
                    if rec.touched[c] == NEVER {
                        rec.touched[c] = t;
                    }
                    ev[l].touching_ever[ci] = true;
                } else if gap > e.leave_distance
                    && ev[l].touching_ever[ci]
                    && rec.left_surface[c] == NEVER
                {
                    rec.left_surface[c] = t;
                }
            }
        }
        for o in 0..d.objects {
            let i = ((l * d.frames + frame) * d.objects + o) * 3;
            let pose = b.object(o, l);
            rec.objects[i..i + 3].copy_from_slice(&pose);
            let shape = &plan.objects[o].spec.shape;
            rec.object_gap[(l * d.frames + frame) * d.objects + o] =
                object_gap((0..b.bots()).map(|bot| b.pos(bot, l)), pose, shape, radius);
        }
        // Overwritten at every frame of a running lane, so it holds the last valid frame when
        // the run ends or fails (a failed lane is not recorded again).
        for (ci, &nb) in d.chain_len.iter().enumerate() {
            let start = plan.topo.chain_start[ci];
            for k in 0..nb {
                let q = b.pos(start + k, l);
                rec.final_pos[ci][(l * nb + k) * 2..(l * nb + k) * 2 + 2].copy_from_slice(&q);
            }
        }
        if l < rec.full_runs {
            for (ci, &nb) in d.chain_len.iter().enumerate() {
                let start = plan.topo.chain_start[ci];
                for k in 0..nb {
                    let q = b.pos(start + k, l);
                    let i = (l * d.frames + frame) * nb + k;
                    rec.full_pos[ci][i * 2] = q[0];
                    rec.full_pos[ci][i * 2 + 1] = q[1];
                    rec.full_heading[ci][i] = b.heading(start + k, l);
                }
            }
        }
    }
}

/// The job for a point.
pub fn plan_point(point: &Point) -> (Plan, Vec<CrossLine>) {
    let plan = Plan::compile(&point.scene);
    let lines = cross_lines(&point.scene_doc);
    (plan, lines)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    /// A run that goes non-finite is recorded as failed with its step and first bot, frames
    /// stop at the last finite one, and the block still completes. (The engine no longer
    /// exposes its state arrays, so the failure is provoked with a plan far above its
    /// stability limit, which the scene crate would refuse.)
    #[test]
    fn nonfinite_runs_are_recorded_as_failed() {
        // Penalty-spring links (link_iterations = 0), so raising the spring rate breaks the step.
        let text = "[integrator]\ndt = 1e-3\nduration = 0.2\nrecord_every = 10\n[physics]\nlink_iterations = 0\n[[linkbot]]\nn = 3\n[[wall]]\nsegment = [[-10, 3], [10, 3]]\n";
        let scene = linkbots_scene::parse(text, "t.toml", "t").unwrap();
        let doc: Table = text.parse().unwrap();
        let mut plan = Plan::compile(&scene);
        let lines = cross_lines(&doc);
        let dims = Dims::of(&plan, lines.len());
        let ev = EventSpec::default();
        let (clean, _) = run_block(
            &BlockJob {
                plan: &plan,
                lines: &lines,
                events: &ev,
                dims: &dims,
                full_tracks: 2,
                inject: None,
            },
            1,
            &[0, 1, 2],
        );
        assert_eq!(clean.status, vec![STATUS_OK; 3]);
        assert_eq!(clean.valid_frames, vec![21; 3]);
        assert!(clean.centre.iter().all(|v| v.is_finite()));
        plan.link_rate = 1e7;
        plan.steric_rate = 1e7;
        let job = BlockJob {
            plan: &plan,
            lines: &lines,
            events: &ev,
            dims: &dims,
            full_tracks: 2,
            inject: None,
        };
        let (rec, _) = run_block(&job, 1, &[0, 1, 2]);
        for l in 0..3 {
            assert!(
                [STATUS_NONFINITE, STATUS_LINK_BROKEN].contains(&rec.status[l]),
                "{rec:?}"
            );
            assert!(rec.failure_step[l] >= 1);
            assert!(rec.failure_bot[l] >= 0 && rec.failure_bot[l] < 3);
            let vf = rec.valid_frames[l] as usize;
            assert!(vf >= 1 && vf < dims.frames);
            let fc = dims.frames * dims.chains * 3;
            let run = &rec.centre[l * fc..(l + 1) * fc];
            assert!(run[..vf * 3].iter().all(|v| v.is_finite()));
            assert!(run[vf * 3..].iter().all(|v| v.is_nan()));
        }
        assert_eq!(lines.len(), 1);
    }
}

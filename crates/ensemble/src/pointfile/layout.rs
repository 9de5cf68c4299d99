//! The schema of block and point files: what a set of runs records ([`Records`]), the sizes
//! every file of a point shares ([`Dims`]) and the one table of datasets with their shapes,
//! types and units ([`datasets`]). The writer and both readers go through this table, so a
//! dataset is added or changed here and nowhere else (`docs/data-format.md`, "Ensembles").

use linkbots_sim::Plan;

/// Run status codes in `runs/status`.
pub const STATUS_OK: i64 = 0;
/// The run went non-finite; frames stop at the last finite one.
pub const STATUS_NONFINITE: i64 = 1;
/// No non-overlapping initial condition could be drawn for this seed.
pub const STATUS_INIT_FAILED: i64 = 2;
/// A link stretched past twice its rest length (an unstable step); frames stop there.
pub const STATUS_LINK_BROKEN: i64 = 3;

/// "Never happened" in the event datasets (times are >= 0).
pub const NEVER: f64 = -1.0;

/// The recorded output of a set of runs of one point (a block, or a whole point after a merge).
/// Every array is runs-major, so concatenating blocks in order is concatenating arrays.
#[derive(Debug, Clone, PartialEq)]
pub struct Records {
    /// Seed index of each run.
    pub seed_index: Vec<i64>,
    /// [`STATUS_OK`], [`STATUS_NONFINITE`], [`STATUS_INIT_FAILED`] or [`STATUS_LINK_BROKEN`]
    /// per run.
    pub status: Vec<i64>,
    /// Step of the first non-finite value (-1 when ok).
    pub failure_step: Vec<i64>,
    /// First non-finite bot, global index (-1 when ok or init failed).
    pub failure_bot: Vec<i64>,
    /// Frames recorded before a failure (all frames when ok).
    pub valid_frames: Vec<i64>,
    /// `[runs, frames, chains, 3]`: centre bot x, y (cm), heading (rad, unwrapped). NaN after a
    /// failure.
    pub centre: Vec<f64>,
    /// `[runs, frames, objects, 3]`: object x, y (cm), angle (rad).
    pub objects: Vec<f64>,
    /// `[runs, frames, objects]`: the gap (cm) between the object's surface and the nearest bot
    /// of any chain (surface to surface; <= 0 in contact). Transport is classified with it:
    /// whether the chain holds the object is a whole-chain question, not the centre bot's.
    pub object_gap: Vec<f64>,
    /// Seed indices that have full tracks (a prefix of the seeds).
    pub full_runs: usize,
    /// Per chain: `[full_runs, frames, n, 2]` positions (cm).
    pub full_pos: Vec<Vec<f64>>,
    /// Per chain: `[full_runs, frames, n]` headings (rad).
    pub full_heading: Vec<Vec<f64>>,
    /// Per chain: `[runs, n, 2]` positions (cm) of every bot at the last valid frame, for
    /// end-state classes of every run (through a gap at the end, blocked in it).
    pub final_pos: Vec<Vec<f64>>,
    /// `[runs, chains]`: first time some bot of the chain touched a wall (s), or [`NEVER`].
    pub touched: Vec<f64>,
    /// `[runs, chains]`: first time after touching that every bot was clear of every wall.
    pub left_surface: Vec<f64>,
    /// `[runs, chains]`: first time the centre bot was beyond the boundary.
    pub reached_boundary: Vec<f64>,
    /// `[runs, chains, walls]`: first time the centre bot crossed the line of scene wall w
    /// (within the wall's span).
    pub centre_crossed: Vec<f64>,
    /// `[runs, chains, walls]`: first time every bot of the chain was on the far side of the
    /// line of scene wall w (the side the centre bot did not start on): the whole chain is
    /// through. Passage is measured with this one.
    pub chain_crossed: Vec<f64>,
    /// `[runs, chains, walls]`: the last recorded time at which every bot of the chain was on
    /// the far side of the line of scene wall w, or [`NEVER`]. Equal to the time of the last
    /// valid frame when the chain ended through; a chain that got through and came back has an
    /// earlier time.
    pub chain_last_crossed: Vec<f64>,
}

/// Sizes shared by every file of a point: what shapes a block or point file must have.
#[derive(Debug, Clone, PartialEq)]
pub struct Dims {
    /// Recorded frames per run.
    pub frames: usize,
    /// Chains (link-bots and free bots).
    pub chains: usize,
    /// Bots per chain.
    pub chain_len: Vec<usize>,
    /// Objects.
    pub objects: usize,
    /// `[[wall]]` entries of the scene document (crossing lines).
    pub walls: usize,
    /// Steps per run.
    pub steps: u64,
    /// Record interval (steps).
    pub every: u64,
    /// Time step (s).
    pub dt: f64,
}

impl Dims {
    /// The sizes of a point whose scene has `walls` `[[wall]]` entries.
    pub fn of(plan: &Plan, walls: usize) -> Dims {
        let every = plan.scene.integrator.record_every.max(1);
        Dims {
            frames: (plan.steps / every) as usize + 1,
            chains: plan.scene.linkbots.len(),
            chain_len: plan.scene.linkbots.iter().map(|c| c.n).collect(),
            objects: plan.objects.len(),
            walls,
            steps: plan.steps,
            every,
            dt: plan.dt,
        }
    }
}

/// How a dataset's values are stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// 64-bit integers (run metadata, steps).
    I64,
    /// 64-bit floats (times, positions, events); NaN allowed.
    F64,
}

/// One dataset of a block or point file.
#[derive(Debug, Clone, PartialEq)]
pub struct DatasetSpec {
    /// Path inside the file, e.g. `centre/value`.
    pub path: String,
    /// Shape for this file's runs.
    pub shape: Vec<usize>,
    /// Element type.
    pub kind: Kind,
    /// Unit attribute, when the values have one.
    pub unit: Option<&'static str>,
}

/// Every dataset of a file of `runs` runs (`full` of them with full tracks), in file order.
pub fn datasets(d: &Dims, runs: usize, full: usize) -> Vec<DatasetSpec> {
    let ds = |path: &str, shape: Vec<usize>, kind: Kind, unit: Option<&'static str>| DatasetSpec {
        path: path.to_string(),
        shape,
        kind,
        unit,
    };
    let (i, f) = (Kind::I64, Kind::F64);
    let per_wall = vec![runs, d.chains, d.walls];
    let mut v = vec![
        ds("runs/seed_index", vec![runs], i, None),
        ds("runs/status", vec![runs], i, None),
        ds("runs/failure_step", vec![runs], i, None),
        ds("runs/failure_bot", vec![runs], i, None),
        ds("runs/valid_frames", vec![runs], i, None),
        ds("time", vec![d.frames], f, Some("s")),
        ds("step", vec![d.frames], i, None),
        ds(
            "centre/value",
            vec![runs, d.frames, d.chains, 3],
            f,
            Some("cm, cm, rad"),
        ),
        ds("events/touched_surface", vec![runs, d.chains], f, Some("s")),
        ds("events/left_surface", vec![runs, d.chains], f, Some("s")),
        ds(
            "events/reached_boundary",
            vec![runs, d.chains],
            f,
            Some("s"),
        ),
        ds("events/centre_crossed_wall", per_wall.clone(), f, Some("s")),
        ds("events/chain_crossed_wall", per_wall.clone(), f, Some("s")),
        ds("events/chain_last_crossed_wall", per_wall, f, Some("s")),
    ];
    if d.objects > 0 {
        v.push(ds(
            "objects/value",
            vec![runs, d.frames, d.objects, 3],
            f,
            Some("cm, cm, rad"),
        ));
        v.push(ds(
            "objects/gap",
            vec![runs, d.frames, d.objects],
            f,
            Some("cm"),
        ));
    }
    for (c, &n) in d.chain_len.iter().enumerate() {
        v.push(ds(
            &format!("final/linkbot{c}/position"),
            vec![runs, n, 2],
            f,
            Some("cm"),
        ));
    }
    if full > 0 {
        for (c, &n) in d.chain_len.iter().enumerate() {
            v.push(ds(
                &format!("full/linkbot{c}/position"),
                vec![full, d.frames, n, 2],
                f,
                Some("cm"),
            ));
            v.push(ds(
                &format!("full/linkbot{c}/heading"),
                vec![full, d.frames, n],
                f,
                Some("rad"),
            ));
        }
    }
    v
}

/// A dataset's values inside [`Records`].
pub(crate) enum Field<'a> {
    /// Integer values.
    I64(&'a mut Vec<i64>),
    /// Float values.
    F64(&'a mut Vec<f64>),
}

impl Records {
    /// Records of no runs for a point of these sizes (what blocks are appended to).
    pub fn empty(chains: usize) -> Records {
        Records {
            seed_index: Vec::new(),
            status: Vec::new(),
            failure_step: Vec::new(),
            failure_bot: Vec::new(),
            valid_frames: Vec::new(),
            centre: Vec::new(),
            objects: Vec::new(),
            object_gap: Vec::new(),
            full_runs: 0,
            full_pos: vec![Vec::new(); chains],
            full_heading: vec![Vec::new(); chains],
            final_pos: vec![Vec::new(); chains],
            touched: Vec::new(),
            left_surface: Vec::new(),
            reached_boundary: Vec::new(),
            centre_crossed: Vec::new(),
            chain_crossed: Vec::new(),
            chain_last_crossed: Vec::new(),
        }
    }

    /// The values behind dataset `path`; `None` for `time` and `step`, which follow from
    /// [`Dims`].
    pub(crate) fn field(&mut self, path: &str) -> Option<Field<'_>> {
        Some(match path {
            "runs/seed_index" => Field::I64(&mut self.seed_index),
            "runs/status" => Field::I64(&mut self.status),
            "runs/failure_step" => Field::I64(&mut self.failure_step),
            "runs/failure_bot" => Field::I64(&mut self.failure_bot),
            "runs/valid_frames" => Field::I64(&mut self.valid_frames),
            "centre/value" => Field::F64(&mut self.centre),
            "objects/value" => Field::F64(&mut self.objects),
            "objects/gap" => Field::F64(&mut self.object_gap),
            "events/touched_surface" => Field::F64(&mut self.touched),
            "events/left_surface" => Field::F64(&mut self.left_surface),
            "events/reached_boundary" => Field::F64(&mut self.reached_boundary),
            "events/centre_crossed_wall" => Field::F64(&mut self.centre_crossed),
            "events/chain_crossed_wall" => Field::F64(&mut self.chain_crossed),
            "events/chain_last_crossed_wall" => Field::F64(&mut self.chain_last_crossed),
            other => {
                let (c, what) = chain_key(other)?;
                Field::F64(match (other.split('/').next()?, what) {
                    ("final", "position") => self.final_pos.get_mut(c)?,
                    ("full", "position") => self.full_pos.get_mut(c)?,
                    ("full", "heading") => self.full_heading.get_mut(c)?,
                    _ => return None,
                })
            }
        })
    }

    /// Appends `b` (the next block) to these records.
    pub fn append(&mut self, b: Records) {
        let a = self;

        a.seed_index.extend(b.seed_index);
        a.status.extend(b.status);
        a.failure_step.extend(b.failure_step);
        a.failure_bot.extend(b.failure_bot);
        a.valid_frames.extend(b.valid_frames);
        a.centre.extend(b.centre);
        a.objects.extend(b.objects);
        a.object_gap.extend(b.object_gap);
        a.full_runs += b.full_runs;
        for (x, y) in a.full_pos.iter_mut().zip(b.full_pos) {
            x.extend(y);
        }
        for (x, y) in a.full_heading.iter_mut().zip(b.full_heading) {
            x.extend(y);
        }
        for (x, y) in a.final_pos.iter_mut().zip(b.final_pos) {
            x.extend(y);
        }
        a.touched.extend(b.touched);
        a.left_surface.extend(b.left_surface);
        a.reached_boundary.extend(b.reached_boundary);
        a.centre_crossed.extend(b.centre_crossed);
        a.chain_crossed.extend(b.chain_crossed);
        a.chain_last_crossed.extend(b.chain_last_crossed);
    }
}

/// `final/linkbot<c>/<what>` or `full/linkbot<c>/<what>` -> (c, what).
fn chain_key(path: &str) -> Option<(usize, &str)> {
    let mut it = path.split('/').skip(1);
    let c = it.next()?.strip_prefix("linkbot")?.parse().ok()?;
    Some((c, it.next()?))
}

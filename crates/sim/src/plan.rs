//! A scene compiled into the list of effect kernels it needs, with every derived constant.
//!
//! Compilation is where "simulate only what a scene needs" happens: a free bot gets propulsion and
//! noise, a chain without walls never runs wall code, a single chain runs no inter-chain sterics.
//! It is also where the two schemes differ: the paper's map has mobility dt, so its spring rates
//! are k*dt and its noise is a per-step velocity kick; the consistent model keeps rates fixed.

use crate::geometry::{bounding_radius, radius_of_gyration};
use crate::scene::{
    ClosingWalls, Increments, NotchForm, ObjectShape, ObjectSpec, Scene, Scheme, Wall,
};
use crate::topology::Topology;

/// One effect of the model. A plan lists its kernels in the order the step runs them, which is
/// the order of this enum: the force kernels, the terms of the position update, the
/// projections, the crest clamp ([`KernelKind`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kernel {
    /// Spring between chain neighbours (rest length L): the paper map's links, and the
    /// consistent model's when `link_iterations = 0`.
    Links,
    /// Bending force when a joint's two crest windows stop overlapping.
    Notch,
    /// Contact forces between bots and passive objects, and the objects' rigid-body motion.
    Objects,
    /// One-sided overlap repulsion between bots of the same chain.
    Sterics,
    /// One-sided overlap repulsion between bots of different chains (in the same pass over the
    /// neighbour list as [`Kernel::Sterics`]).
    InterChainSterics,
    /// Self-propulsion along the heading.
    Propulsion,
    /// Translational noise.
    TranslationalNoise,
    /// Rotational noise on the heading.
    RotationalNoise,
    /// Rigid links: every link length projected back to L (an exact tridiagonal Newton solve per
    /// chain), the displacement fed to the heading alignment like a force.
    RigidLinks,
    /// A bot and a bar of its own chain that it is not part of kept apart (no link crossing).
    LinkCrossing,
    /// A bot and a bar of another chain kept apart (chains cannot cross each other; in the same
    /// pass over the neighbour list as [`Kernel::LinkCrossing`]).
    InterChainLinks,
    /// Bars kept out of mobile objects (disc edges, polygon corners), reaction on the object.
    LinkObjects,
    /// Objects kept out of each other.
    ObjectObjects,
    /// Bars kept off the end points of walls (gap edges, free wall ends).
    LinkWalls,
    /// Bots (and objects, by their true shape) pushed out of walls.
    Walls,
    /// Heading clamped into the intersection of the crest windows of its links.
    Crest,
}

/// What a kernel may touch, which is what its function signature allows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum KernelKind {
    /// Reads the state, adds to the force buffers; runs first in every (sub)step.
    Force,
    /// A term of the position and heading update (one fused pass after the forces).
    Update,
    /// Moves the state after the update to satisfy a constraint (walls, contacts, links).
    Projection,
    /// Moves headings into their crest windows, once per step at the end.
    Clamp,
}

/// A force kernel as the step calls it: one pass that reads the state and writes forces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ForceKernel {
    /// [`Kernel::Links`].
    Links,
    /// [`Kernel::Notch`].
    Notch,
    /// [`Kernel::Objects`] (the contact forces; the objects move with the update).
    Objects,
    /// [`Kernel::Sterics`] and [`Kernel::InterChainSterics`], one pass over the neighbour list.
    Sterics,
}

/// A projection as the step calls it: one pass that moves the state after the update.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Projection {
    /// [`Kernel::RigidLinks`] (each round after a wall projection when the plan has walls).
    RigidLinks,
    /// [`Kernel::LinkCrossing`] and [`Kernel::InterChainLinks`], one pass over the neighbour list.
    BotBars,
    /// [`Kernel::LinkObjects`].
    LinkObjects,
    /// [`Kernel::ObjectObjects`].
    ObjectObjects,
    /// [`Kernel::LinkWalls`].
    LinkWalls,
    /// [`Kernel::Walls`], bots and then objects.
    Walls,
}

impl Projection {
    /// Whether its displacement stands for a contact force and turns the next headings (when the
    /// plan's projections turn headings at all).
    pub(crate) fn turns(self) -> bool {
        matches!(self, Projection::BotBars | Projection::LinkObjects)
    }
}

impl Kernel {
    /// Every kernel, in declaration order (for tests that some set of scenes runs them all).
    pub const ALL: [Kernel; 16] = [
        Kernel::Links,
        Kernel::Notch,
        Kernel::Objects,
        Kernel::Sterics,
        Kernel::InterChainSterics,
        Kernel::Propulsion,
        Kernel::TranslationalNoise,
        Kernel::RotationalNoise,
        Kernel::RigidLinks,
        Kernel::LinkCrossing,
        Kernel::InterChainLinks,
        Kernel::LinkObjects,
        Kernel::ObjectObjects,
        Kernel::LinkWalls,
        Kernel::Walls,
        Kernel::Crest,
    ];

    /// Which kind of kernel this is.
    pub fn kind(self) -> KernelKind {
        match self {
            Kernel::Links
            | Kernel::Notch
            | Kernel::Objects
            | Kernel::Sterics
            | Kernel::InterChainSterics => KernelKind::Force,
            Kernel::Propulsion | Kernel::TranslationalNoise | Kernel::RotationalNoise => {
                KernelKind::Update
            }
            Kernel::RigidLinks
            | Kernel::LinkCrossing
            | Kernel::InterChainLinks
            | Kernel::LinkObjects
            | Kernel::ObjectObjects
            | Kernel::LinkWalls
            | Kernel::Walls => KernelKind::Projection,
            Kernel::Crest => KernelKind::Clamp,
        }
    }

    /// The force pass that runs this kernel, if it is a force kernel.
    fn force(self) -> Option<ForceKernel> {
        match self {
            Kernel::Links => Some(ForceKernel::Links),
            Kernel::Notch => Some(ForceKernel::Notch),
            Kernel::Objects => Some(ForceKernel::Objects),
            Kernel::Sterics | Kernel::InterChainSterics => Some(ForceKernel::Sterics),
            _ => None,
        }
    }

    /// The projection pass that runs this kernel, if it is a projection.
    fn projection(self) -> Option<Projection> {
        match self {
            Kernel::RigidLinks => Some(Projection::RigidLinks),
            Kernel::LinkCrossing | Kernel::InterChainLinks => Some(Projection::BotBars),
            Kernel::LinkObjects => Some(Projection::LinkObjects),
            Kernel::ObjectObjects => Some(Projection::ObjectObjects),
            Kernel::LinkWalls => Some(Projection::LinkWalls),
            Kernel::Walls => Some(Projection::Walls),
            _ => None,
        }
    }

    /// Stable name used in docs, benches and logs.
    pub fn name(self) -> &'static str {
        match self {
            Kernel::Links => "links",
            Kernel::Sterics => "sterics",
            Kernel::InterChainSterics => "inter_chain_sterics",
            Kernel::Notch => "notch",
            Kernel::Objects => "objects",
            Kernel::Propulsion => "propulsion",
            Kernel::TranslationalNoise => "translational_noise",
            Kernel::RotationalNoise => "rotational_noise",
            Kernel::RigidLinks => "rigid_links",
            Kernel::LinkCrossing => "link_crossing",
            Kernel::InterChainLinks => "inter_chain_links",
            Kernel::LinkObjects => "link_objects",
            Kernel::ObjectObjects => "object_objects",
            Kernel::LinkWalls => "link_walls",
            Kernel::Walls => "walls",
            Kernel::Crest => "crest",
        }
    }
}

/// How the heading responds to forces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HeadingRule {
    /// Consistent model: the heading turns toward the deterministic velocity at rate
    /// `(u x F) / l_a` (self-aligning active particle); this is the dt-independent version of
    /// "bots do not rotate without translating".
    Align {
        /// 1 / l_a (1/cm).
        inv_length: f64,
    },
    /// Paper map: the heading is set to the direction of the full velocity every step.
    FollowVelocity,
}

/// A fixed orthogonal transform applied to every noise draw (symmetry tests only).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseFrame {
    /// Row-major 2x2 matrix applied to (eta_x, eta_y).
    pub m: [f64; 4],
    /// +1, or -1 to flip the sign of heading noise (mirror images).
    pub rot_sign: f64,
}

/// A passive object with its precomputed constants.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedObject {
    /// The scene's description.
    pub spec: ObjectSpec,
    /// Bounding radius (cm), for cheap rejection and for walls.
    pub bound: f64,
    /// Angular mobility per unit torque (1/(cm^2)), relative to a bot's translational mobility.
    pub rot_gain: f64,
    /// Body-frame corners sharp enough to reach a bar between two bots that touch the object
    /// (turning angle above [`SHARP_CORNER`]); a disc has none, its edge is handled whole.
    pub corners: Vec<[f64; 2]>,
}

/// Polygon corners turning by less than this (rad) cannot reach a bar whose bots keep d/2 from
/// the edges (docs/model.md, "Solid bodies"): an ellipse's 64-gon has none, a square has four.
pub const SHARP_CORNER: f64 = 20.0 * std::f64::consts::PI / 180.0;

/// The compiled scene.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The scene it was compiled from.
    pub scene: Scene,
    /// Chain structure.
    pub topo: Topology,
    /// Effects to run, in the order the step runs them.
    pub kernels: Vec<Kernel>,
    /// The force passes of a (sub)step, in order (from `kernels`).
    pub(crate) force_passes: Vec<ForceKernel>,
    /// The projection passes after the update, in order (from `kernels`).
    pub(crate) projections: Vec<Projection>,
    /// Time step (s).
    pub dt: f64,
    /// Number of steps.
    pub steps: u64,
    /// Propulsion speed (cm/s).
    pub v0: f64,
    /// Bot radius d/2 (cm).
    pub radius: f64,
    /// Bot diameter (cm).
    pub d: f64,
    /// Standard deviation of the translational noise displacement per step and coordinate (cm).
    pub trans_amp: f64,
    /// Standard deviation of the heading noise per step (rad).
    pub rot_amp: f64,
    /// Link spring rate used by the kernel (1/s).
    pub link_rate: f64,
    /// Steric spring rate (1/s).
    pub steric_rate: f64,
    /// Notch strength (cm^2/s).
    pub notch_rate: f64,
    /// Notch onset (rad).
    pub notch_onset: f64,
    /// Notch barrier shape.
    pub notch_form: NotchForm,
    /// Contact spring rate (1/s).
    pub contact_rate: f64,
    /// How headings follow forces.
    pub heading: HeadingRule,
    /// Same-chain bot pairs (all pairs of a chain, including neighbours).
    pub pairs: Vec<[usize; 2]>,
    /// Bot pairs of different chains.
    pub inter_pairs: Vec<[usize; 2]>,
    /// Walls.
    pub walls: Vec<Wall>,
    /// End points of the walls (segment ends, ends of arcs short of a full circle), duplicates
    /// removed: the only parts of a wall a bar can touch while its bots keep d/2 from the wall.
    pub wall_points: Vec<[f64; 2]>,
    /// Half the bar width (cm).
    pub bar_radius: f64,
    /// Rigid-link projection sweeps per step (0 when links are springs).
    pub link_iterations: usize,
    /// For every bot, the links it is part of (one or two; none for a free bot).
    pub links_of: Vec<Vec<usize>>,
    /// For every chain: its links (a range of `topo.links`), its centre bot and the radius about
    /// that bot within which all of its bars lie (with 10 % of stretch to spare).
    pub chain_reach: Vec<(std::ops::Range<usize>, usize, f64)>,
    /// Objects.
    pub objects: Vec<PlannedObject>,
    /// Optional noise transform (symmetry tests).
    pub noise_frame: Option<NoiseFrame>,
    /// Stiff sub-steps per step (1 unless the scheme is `Substep`).
    pub substeps: usize,
    /// Each step's noise is the sum of this many unit normals per slot, divided by its square
    /// root: a run at dt = c dt_f then uses exactly the summed Brownian increments of the run at
    /// dt_f with the same seed (strong-convergence studies; 1 otherwise).
    pub noise_substeps: usize,
    /// Noise increments are uniforms of variance 1 instead of normals (`[integrator]
    /// increments = "uniform"`, consistent and sub-stepped schemes only).
    pub uniform_increments: bool,
    /// Whether the step ends with a wall projection after the rigid-link solve and the
    /// contacts: false only with `[integrator] closing_walls = "off"` in a plan that has rigid
    /// links and walls (without rigid links that projection is the step's only wall pass).
    pub closing_walls: bool,
    /// Whether any force kernel runs (cached: asked every step).
    forces: bool,
    /// Which kernels run, as bits indexed by `Kernel as u32` (cached: asked every step).
    mask: u32,
}

/// Why a time step cannot be used.
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityLimit {
    /// Largest stable dt (s).
    pub dt_max: f64,
    /// The effect that sets it.
    pub effect: &'static str,
}

impl Plan {
    /// Compiles a validated scene.
    pub fn compile(scene: &Scene) -> Plan {
        let topo = Topology::new(scene);
        let ph = &scene.physics;
        let it = &scene.integrator;
        let dt = it.dt;
        let paper = it.scheme == Scheme::Paper;
        // The literal map has mobility dt: every spring rate is k*dt.
        let rate = |consistent: f64| {
            if paper {
                scene.paper.k * dt
            } else {
                consistent
            }
        };
        let mut pairs = Vec::new();
        let mut inter_pairs = Vec::new();
        for i in 0..topo.bots {
            for j in i + 1..topo.bots {
                if topo.chain_of[i] == topo.chain_of[j] {
                    pairs.push([i, j]);
                } else {
                    inter_pairs.push([i, j]);
                }
            }
        }
        let objects: Vec<PlannedObject> = scene
            .objects
            .iter()
            .map(|o| {
                let rg = radius_of_gyration(&o.shape);
                PlannedObject {
                    spec: o.clone(),
                    bound: bounding_radius(&o.shape),
                    rot_gain: o.rot_mobility * o.mobility / (rg * rg),
                    corners: sharp_corners(&o.shape),
                }
            })
            .collect();
        let (trans_amp, rot_amp, heading) = if paper {
            (scene.paper.noise * dt, 0.0, HeadingRule::FollowVelocity)
        } else {
            (
                (2.0 * ph.d_t * dt).sqrt(),
                (2.0 * ph.d_r * dt).sqrt(),
                HeadingRule::Align {
                    inv_length: 1.0 / ph.align_length,
                },
            )
        };
        // The paper map keeps its springs (k dt); the consistent model projects links rigid.
        let link_iterations = if paper {
            0
        } else {
            ph.link_iterations as usize
        };
        let chains = !topo.links.is_empty();
        let mut kernels = Vec::new();
        if chains && link_iterations == 0 {
            kernels.push(Kernel::Links);
        }
        if !topo.joints.is_empty() {
            kernels.push(Kernel::Notch);
        }
        if !objects.is_empty() {
            kernels.push(Kernel::Objects);
        }
        if !pairs.is_empty() {
            kernels.push(Kernel::Sterics);
        }
        if !inter_pairs.is_empty() {
            kernels.push(Kernel::InterChainSterics);
        }
        if ph.v0 != 0.0 {
            kernels.push(Kernel::Propulsion);
        }
        if trans_amp > 0.0 {
            kernels.push(Kernel::TranslationalNoise);
        }
        if rot_amp > 0.0 {
            kernels.push(Kernel::RotationalNoise);
        }
        if chains && link_iterations > 0 {
            kernels.push(Kernel::RigidLinks);
        }
        if chains {
            kernels.push(Kernel::LinkCrossing);
        }
        if chains && !inter_pairs.is_empty() {
            kernels.push(Kernel::InterChainLinks);
        }
        if chains && !objects.is_empty() {
            kernels.push(Kernel::LinkObjects);
        }
        if objects.len() > 1 {
            kernels.push(Kernel::ObjectObjects);
        }
        let wall_points = wall_end_points(&scene.walls);
        let chain_reach = (0..topo.chain_len.len())
            .map(|c| {
                let ks: Vec<usize> = (0..topo.links.len())
                    .filter(|&k| topo.chain_of[topo.links[k].inner] == c)
                    .collect();
                let range = ks
                    .first()
                    .map_or(0..0, |&a| a..ks.last().map_or(a, |&b| b + 1));
                // The longer arm: (n - 1) / 2 links for odd n, n / 2 for even.
                let half = (topo.chain_len[c] / 2) as f64;
                let rest = ks.first().map_or(0.0, |&k| topo.links[k].rest);
                (range, topo.centre_bot(c), 1.1 * half * rest)
            })
            .collect();
        let links_of = (0..topo.bots)
            .map(|b| {
                (0..topo.links.len())
                    .filter(|&k| topo.links[k].inner == b || topo.links[k].outer == b)
                    .collect()
            })
            .collect();
        if chains && !wall_points.is_empty() {
            kernels.push(Kernel::LinkWalls);
        }
        if !scene.walls.is_empty() {
            kernels.push(Kernel::Walls);
        }
        if !topo.links.is_empty() {
            kernels.push(Kernel::Crest);
        }
        let mut force_passes: Vec<ForceKernel> = kernels.iter().filter_map(|k| k.force()).collect();
        force_passes.dedup();
        let mut projections: Vec<Projection> =
            kernels.iter().filter_map(|k| k.projection()).collect();
        projections.dedup();
        // The closing projection can only be skipped where a wall pass runs before each
        // rigid-link solve, i.e. where the plan has both kernels.
        let closing_walls = it.closing_walls == ClosingWalls::On
            || !(kernels.contains(&Kernel::RigidLinks) && kernels.contains(&Kernel::Walls));
        Plan {
            topo,
            force_passes,
            projections,
            forces: Self::any_force_kernel(&kernels),
            mask: kernels.iter().fold(0, |m, &k| m | 1 << k as u32),
            kernels,
            dt,
            steps: it.steps(),
            v0: ph.v0,
            radius: ph.d / 2.0,
            d: ph.d,
            trans_amp,
            rot_amp,
            link_rate: rate(ph.link_rate),
            steric_rate: rate(ph.steric_rate),
            notch_rate: rate(ph.notch_rate),
            notch_onset: ph.notch_onset,
            notch_form: if paper {
                NotchForm::Literal
            } else {
                ph.notch_form
            },
            contact_rate: rate(ph.contact_rate),
            heading,
            pairs,
            inter_pairs,
            walls: scene.walls.clone(),
            wall_points,
            bar_radius: 0.5 * ph.link_width,
            link_iterations,
            links_of,
            chain_reach,
            objects,
            noise_frame: None,
            substeps: if it.scheme == Scheme::Substep {
                it.substeps.max(1) as usize
            } else {
                1
            },
            noise_substeps: 1,
            uniform_increments: !paper && it.increments == Increments::Uniform,
            closing_walls,
            scene: scene.clone(),
        }
    }

    /// Whether the plan runs a kernel.
    pub fn runs(&self, k: Kernel) -> bool {
        self.mask & (1 << k as u32) != 0
    }

    /// Whether projections that stand for contact or link forces run and turn headings (the
    /// consistent model's alignment; the paper map sets headings from velocities).
    pub fn projections_turn(&self) -> bool {
        matches!(self.heading, HeadingRule::Align { .. })
            && (self.runs(Kernel::RigidLinks)
                || self.runs(Kernel::LinkCrossing)
                || self.runs(Kernel::InterChainLinks)
                || self.runs(Kernel::LinkObjects))
    }

    /// Whether jammed replicas get extra rounds of projections (`Engine::settle` in `step.rs`): rigid links
    /// with something that can push bots across their links after the solve (walls, another
    /// chain, objects). A free chain's solve already leaves second-order errors only.
    pub fn settles(&self) -> bool {
        self.runs(Kernel::RigidLinks)
            && (self.runs(Kernel::Walls)
                || self.runs(Kernel::InterChainLinks)
                || self.runs(Kernel::LinkObjects))
    }

    /// Whether any force acts on bots (so headings can be turned by forces).
    pub fn has_forces(&self) -> bool {
        self.forces
    }

    fn any_force_kernel(kernels: &[Kernel]) -> bool {
        kernels.iter().any(|k| {
            matches!(
                k,
                Kernel::Links
                    | Kernel::Sterics
                    | Kernel::InterChainSterics
                    | Kernel::Notch
                    | Kernel::Objects
                    | Kernel::RigidLinks
                    | Kernel::LinkCrossing
                    | Kernel::InterChainLinks
                    | Kernel::LinkObjects
            )
        })
    }

    /// The kernels in run order, comma-separated: the `kernels` attribute of output files.
    pub fn kernel_names(&self) -> String {
        self.kernels
            .iter()
            .map(|k| k.name())
            .collect::<Vec<_>>()
            .join(",")
    }

    /// The explicit-Euler stability limit of the stiffest effect in the plan.
    ///
    /// Each effect is linearised as an overdamped spring system with per-bot stiffness bounded
    /// by Gershgorin's theorem: links and sterics 4x their rate (two neighbours, equal and opposite
    /// off-diagonal terms), the notch barrier 8 kappa / L^2 (gradient of a joint angle is about
    /// 1/L on each of three bots), contacts the rate times (1 + object mobility). Explicit Euler
    /// on `dx/dt = -lambda x` is stable for `lambda dt < 2`. For the paper map every rate is
    /// itself k*dt, so the condition becomes `c k dt^2 < 2`.
    pub fn stability_limit(&self) -> StabilityLimit {
        let ph = &self.scene.physics;
        let paper = self.scene.integrator.scheme == Scheme::Paper;
        let min_l = self
            .scene
            .linkbots
            .iter()
            .filter(|c| c.n > 1)
            .map(|c| c.l)
            .fold(f64::INFINITY, f64::min);
        let mut effects: Vec<(&'static str, f64, f64)> = Vec::new(); // (name, factor, rate)
        // Rigid links are a projection, stable at any dt; only spring links limit it.
        if self.runs(Kernel::Links) {
            effects.push(("links", 4.0, ph.link_rate));
        }
        if self.runs(Kernel::Sterics) || self.runs(Kernel::InterChainSterics) {
            effects.push(("sterics", 4.0, ph.steric_rate));
        }
        if self.runs(Kernel::Notch) {
            effects.push(("notch", 8.0 / (min_l * min_l), ph.notch_rate));
        }
        if self.runs(Kernel::Objects) {
            let m = self
                .objects
                .iter()
                .map(|o| o.spec.mobility)
                .fold(0.0, f64::max);
            effects.push(("objects", 1.0 + m, ph.contact_rate));
        }
        // Sub-stepping runs every stiff effect at dt / substeps.
        let sub = if self.scene.integrator.scheme == Scheme::Substep {
            self.scene.integrator.substeps.max(1) as f64
        } else {
            1.0
        };
        let mut best = StabilityLimit {
            dt_max: f64::INFINITY,
            effect: "none",
        };
        // The literal notch is a jump, not a stiffness: at the limit it kicks the three bots of
        // a joint by kappa |grad g| dt ~ kappa dt / L per step. Past about 10 % of L per step the
        // chatter breaks links (the paper map broke links at 0.9 of its spring limit), so that
        // kick is bounded too: kappa dt / L < 0.1 L, with kappa = k dt for the paper map.
        if self.runs(Kernel::Notch) && self.notch_form == NotchForm::Literal {
            let dt_max = if paper {
                min_l * (0.1 / self.scene.paper.k).sqrt()
            } else {
                0.1 * min_l * min_l / ph.notch_rate * sub
            };
            if dt_max < best.dt_max {
                best = StabilityLimit {
                    dt_max,
                    effect: "notch (literal jump)",
                };
            }
        }
        for (name, factor, rate) in effects {
            let dt_max = if paper {
                (2.0 / (factor * self.scene.paper.k)).sqrt()
            } else {
                2.0 * sub / (factor * rate)
            };
            if dt_max < best.dt_max {
                best = StabilityLimit {
                    dt_max,
                    effect: name,
                };
            }
        }
        best
    }
}

/// End points of walls, without repeats: segment ends and the ends of arcs that are not full
/// circles. Two segments meeting at a corner share one point.
fn wall_end_points(walls: &[Wall]) -> Vec<[f64; 2]> {
    let mut pts: Vec<[f64; 2]> = Vec::new();
    for w in walls {
        for p in wall_ends(w) {
            if !pts.iter().any(|q| (q[0] - p[0]).hypot(q[1] - p[1]) < 1e-9) {
                pts.push(p);
            }
        }
    }
    pts
}

/// The end points of one wall: a segment's two ends, an arc's two ends unless it is a full
/// circle.
pub fn wall_ends(w: &Wall) -> Vec<[f64; 2]> {
    match *w {
        Wall::Segment { a, b } => vec![a, b],
        Wall::Arc {
            center,
            radius,
            start,
            sweep,
        } if sweep < 2.0 * std::f64::consts::PI => [start, start + sweep]
            .iter()
            .map(|a| [center[0] + radius * a.cos(), center[1] + radius * a.sin()])
            .collect(),
        Wall::Arc { .. } => Vec::new(),
    }
}

/// The convex corners of a polygon that turn by more than [`SHARP_CORNER`] (body frame).
fn sharp_corners(shape: &ObjectShape) -> Vec<[f64; 2]> {
    let ObjectShape::Polygon { vertices: v } = shape else {
        return Vec::new();
    };
    let n = v.len();
    (0..n)
        .filter(|&i| {
            let (a, b, c) = (v[(i + n - 1) % n], v[i], v[(i + 1) % n]);
            let (e1, e2) = ([b[0] - a[0], b[1] - a[1]], [c[0] - b[0], c[1] - b[1]]);
            // Counter-clockwise polygon: a convex corner turns left (positive cross product).
            let turn = (e1[0] * e2[1] - e1[1] * e2[0]).atan2(e1[0] * e2[0] + e1[1] * e2[1]);
            turn > SHARP_CORNER
        })
        .map(|i| v[i])
        .collect()
}

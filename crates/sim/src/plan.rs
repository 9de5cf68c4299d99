//! A scene compiled into the list of effect kernels it needs, with every derived constant.
//!
//! Compilation is where "simulate only what a scene needs" happens: a free bot gets propulsion and
//! noise, a chain without walls never runs wall code, a single chain runs no inter-chain sterics.
//! It is also where the two schemes differ: the paper's map has mobility dt, so its spring rates
//! are k*dt and its noise is a per-step velocity kick; the consistent model keeps rates fixed.

use crate::geometry::{bounding_radius, radius_of_gyration};
use crate::scene::{NotchForm, ObjectSpec, Scene, Scheme, Wall};
use crate::topology::Topology;

/// One effect of the model. The step runs the kernels of a plan in this order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kernel {
    /// Spring between chain neighbours (rest length L).
    Links,
    /// One-sided overlap repulsion between bots of the same chain.
    Sterics,
    /// One-sided overlap repulsion between bots of different chains.
    InterChainSterics,
    /// Bending force when a joint's two crest windows stop overlapping.
    Notch,
    /// Contact forces between bots and passive objects, and the objects' rigid-body motion.
    Objects,
    /// Self-propulsion along the heading.
    Propulsion,
    /// Translational noise.
    TranslationalNoise,
    /// Rotational noise on the heading.
    RotationalNoise,
    /// Bots (and objects) pushed out of walls.
    Walls,
    /// Heading clamped into the intersection of the crest windows of its links.
    Crest,
}

impl Kernel {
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
}

/// The compiled scene.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The scene it was compiled from.
    pub scene: Scene,
    /// Chain structure.
    pub topo: Topology,
    /// Effects to run, in order.
    pub kernels: Vec<Kernel>,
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
    /// Whether any force kernel runs (cached: asked every step).
    forces: bool,
    /// Which kernels run, as bits indexed by `Kernel as u16` (cached: asked every step).
    mask: u16,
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
        let mut kernels = Vec::new();
        if !topo.links.is_empty() {
            kernels.push(Kernel::Links);
        }
        if !pairs.is_empty() {
            kernels.push(Kernel::Sterics);
        }
        if !inter_pairs.is_empty() {
            kernels.push(Kernel::InterChainSterics);
        }
        if !topo.joints.is_empty() {
            kernels.push(Kernel::Notch);
        }
        if !objects.is_empty() {
            kernels.push(Kernel::Objects);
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
        if !scene.walls.is_empty() {
            kernels.push(Kernel::Walls);
        }
        if !topo.links.is_empty() {
            kernels.push(Kernel::Crest);
        }
        Plan {
            topo,
            forces: Self::any_force_kernel(&kernels),
            mask: kernels.iter().fold(0, |m, &k| m | 1 << k as u16),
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
            objects,
            noise_frame: None,
            substeps: if it.scheme == Scheme::Substep {
                it.substeps.max(1) as usize
            } else {
                1
            },
            noise_substeps: 1,
            scene: scene.clone(),
        }
    }

    /// Whether the plan runs a kernel.
    pub fn runs(&self, k: Kernel) -> bool {
        self.mask & (1 << k as u16) != 0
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
            )
        })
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

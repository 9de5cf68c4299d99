//! A validated scene in internal units (cm, s, radians).
//!
//! This is the "high" half of the two-phase configuration: the scene-file crate parses and
//! checks what a user wrote, then builds one of these. Everything here is already in range, so the
//! engine never re-validates. [`Scene::rotated`] and [`Scene::mirrored`] exist because the
//! symmetry tests need exact images of a scene.

use crate::params::{Field, Fields, PARAMS};
use std::f64::consts::PI;

/// Which discrete dynamics a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// Overdamped Langevin dynamics with dt-independent parameters, Euler-Maruyama in time.
    Consistent,
    /// The paper's literal map: mobility dt, spring rates k*dt, per-step velocity noise, heading =
    /// direction of the full velocity.
    Paper,
    /// The consistent model with the stiff effects (links, sterics, notches, contacts, walls)
    /// sub-stepped `substeps` times per step and the noise and crest limits once per step
    /// (multiple time stepping; `docs/accuracy.md`).
    Substep,
}

impl Scheme {
    /// Every scheme with its scene-file name, the one place the names are spelled.
    pub const ALL: [(&'static str, Scheme); 3] = [
        ("consistent", Scheme::Consistent),
        ("paper", Scheme::Paper),
        ("substep", Scheme::Substep),
    ];

    /// The scene-file name.
    pub fn name(self) -> &'static str {
        match self {
            Scheme::Consistent => "consistent",
            Scheme::Paper => "paper",
            Scheme::Substep => "substep",
        }
    }
}

/// How the noise increments of the consistent and sub-stepped schemes are drawn. Both have mean
/// 0 and variance 1 per slot, which is all the weak (in distribution) first order of
/// Euler-Maruyama asks of them (Kloeden & Platen, *Numerical Solution of Stochastic Differential
/// Equations*, 1992, sec. 14.1: the simplified weak Euler scheme); only `Normal` gives the
/// strong (pathwise) convergence to the Brownian paths, and it is the default.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Increments {
    /// Standard normals (Box-Muller): two 64-bit draws, a logarithm, a square root, a sine and
    /// a cosine per pair.
    Normal,
    /// Uniforms on [-sqrt 3, sqrt 3) (variance 1), two from the halves of one 64-bit draw and
    /// no transcendental function: an opt-in for speed (`docs/accuracy.md` measures what it
    /// costs in accuracy).
    Uniform,
}

impl Increments {
    /// Every kind with its scene-file name, the one place the names are spelled.
    pub const ALL: [(&'static str, Increments); 2] = [
        ("normal", Increments::Normal),
        ("uniform", Increments::Uniform),
    ];

    /// The scene-file name.
    pub fn name(self) -> &'static str {
        match self {
            Increments::Normal => "normal",
            Increments::Uniform => "uniform",
        }
    }
}

/// Whether a step with rigid links and walls ends with a wall projection after the rigid-link
/// solve and the contacts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClosingWalls {
    /// Walls are projected before each rigid-link solve and once more at the end of the step,
    /// so no bot ends a step inside a wall (the default).
    On,
    /// Walls are projected before each rigid-link solve only: a bot can end a step inside a
    /// wall by what the solve and the bar contacts moved it after that projection (about one
    /// step of self-propulsion for a bot the solve pulls toward the wall; bots already on it
    /// slide along it), which the next step's first projection undoes. An opt-in for speed.
    Off,
}

impl ClosingWalls {
    /// Every setting with its scene-file name.
    pub const ALL: [(&'static str, ClosingWalls); 2] =
        [("on", ClosingWalls::On), ("off", ClosingWalls::Off)];

    /// The scene-file name.
    pub fn name(self) -> &'static str {
        match self {
            ClosingWalls::On => "on",
            ClosingWalls::Off => "off",
        }
    }
}

/// How the notch barrier grows past the limit (excess angle g, radians).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NotchForm {
    /// The paper's printed form `exp(g) H(g)`: jumps from 0 to 1 at the limit.
    Literal,
    /// `exp(g) - 1` for g > 0: continuous at the limit, so the drift is Lipschitz.
    Continuous,
}

/// Properties shared by every bot of a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Physics {
    /// Bot diameter (cm).
    pub d: f64,
    /// Self-propulsion speed (cm/s).
    pub v0: f64,
    /// Translational diffusion (cm^2/s), consistent scheme only.
    pub d_t: f64,
    /// Rotational diffusion (rad^2/s), consistent scheme only.
    pub d_r: f64,
    /// Link spring rate (1/s).
    pub link_rate: f64,
    /// Overlap spring rate (1/s).
    pub steric_rate: f64,
    /// Notch barrier strength (cm^2/s).
    pub notch_rate: f64,
    /// Barrier onset before the limit (rad).
    pub notch_onset: f64,
    /// Barrier shape.
    pub notch_form: NotchForm,
    /// Self-alignment length (cm), consistent scheme only.
    pub align_length: f64,
    /// Bot-object contact spring rate (1/s).
    pub contact_rate: f64,
    /// Width of a link's bar (cm): the bar is a capsule of radius `link_width / 2`.
    pub link_width: f64,
    /// Rigid-link projection sweeps per step (0: penalty springs only).
    pub link_iterations: u64,
}

/// The defaults of [`PARAMS`] (every numeric field is set from its spec; the zeros below are
/// overwritten).
impl Default for Physics {
    fn default() -> Self {
        Physics {
            d: 0.0,
            v0: 0.0,
            d_t: 0.0,
            d_r: 0.0,
            link_rate: 0.0,
            steric_rate: 0.0,
            notch_rate: 0.0,
            notch_onset: 0.0,
            notch_form: NotchForm::Continuous,
            align_length: 0.0,
            contact_rate: 0.0,
            link_width: 0.0,
            link_iterations: 0,
        }
        .with_defaults()
    }
}

/// Constants of the literal map.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperConstants {
    /// Spring constant k (the map's rates are k*dt).
    pub k: f64,
    /// Per-step velocity noise amplitude (cm/s).
    pub noise: f64,
}

/// The defaults of [`PARAMS`].
impl Default for PaperConstants {
    fn default() -> Self {
        PaperConstants { k: 0.0, noise: 0.0 }.with_defaults()
    }
}

/// Time stepping.
#[derive(Debug, Clone, PartialEq)]
pub struct Integrator {
    /// Dynamics.
    pub scheme: Scheme,
    /// Time step (s).
    pub dt: f64,
    /// Simulated time (s).
    pub duration: f64,
    /// Record every k-th step.
    pub record_every: u64,
    /// Stiff sub-steps per step (`Scheme::Substep` only).
    pub substeps: u64,
    /// Noise increments (consistent and sub-stepped schemes; the paper map's kick is always
    /// normal).
    pub increments: Increments,
    /// The wall projection at the end of a step with rigid links.
    pub closing_walls: ClosingWalls,
}

/// The defaults of [`PARAMS`], with the consistent scheme.
impl Default for Integrator {
    fn default() -> Self {
        Integrator {
            scheme: Scheme::Consistent,
            dt: 0.0,
            duration: 0.0,
            record_every: 0,
            substeps: 0,
            increments: Increments::Normal,
            closing_walls: ClosingWalls::On,
        }
        .with_defaults()
    }
}

impl Integrator {
    /// Number of steps covering `duration` (rounded to the nearest step).
    pub fn steps(&self) -> u64 {
        (self.duration / self.dt).round().max(1.0) as u64
    }
}

/// The initial shape of a chain before jitter.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Every link along its neutral direction: the V with all crests aligned.
    Neutral,
    /// All bots on one line perpendicular to the heading, spaced L (every link angle 180 deg).
    Straight,
    /// Bot centres given one by one (cm, bot 0 first), e.g. a chain squeezed into a channel.
    /// Position jitter translates them, heading jitter rotates them about the centre bot.
    Explicit(Vec<[f64; 2]>),
}

/// Random perturbation of an initial condition, drawn from the replica's own stream.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Jitter {
    /// Uniform offset of the whole chain in each coordinate, +-this (cm).
    pub position: f64,
    /// Uniform rotation of the whole chain, +-this (rad).
    pub heading: f64,
    /// Uniform change of every link direction, +-this (rad): random shapes.
    pub shape: f64,
}

/// One chain of bots, or a free bot when `n == 1`.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkbotSpec {
    /// Number of bots (odd; 1 for a free bot).
    pub n: usize,
    /// Link length (cm).
    pub l: f64,
    /// Centre notch angle (rad).
    pub theta_c: f64,
    /// Side notch angle (rad).
    pub theta_s: f64,
    /// Side spread angle (rad).
    pub alpha_s: f64,
    /// Links (0-based, link j joins bots j and j+1) whose notch window is mirrored.
    pub inverted: Vec<usize>,
    /// `+1` normal handedness, `-1` mirror image (left and right windows swapped).
    pub chirality: f64,
    /// Position of the centre bot (cm).
    pub x: f64,
    /// Position of the centre bot (cm).
    pub y: f64,
    /// Direction of motion of the neutral V, i.e. where its vertex points (rad).
    pub heading: f64,
    /// Initial shape.
    pub shape: Shape,
    /// Initial randomness.
    pub jitter: Jitter,
}

impl LinkbotSpec {
    /// A chain with the default link parameters at the origin, heading +y.
    pub fn default_chain() -> Self {
        LinkbotSpec {
            n: 0,
            l: 0.0,
            theta_c: 0.0,
            theta_s: 0.0,
            alpha_s: 0.0,
            inverted: Vec::new(),
            chirality: 1.0,
            x: 0.0,
            y: 0.0,
            heading: PI / 2.0,
            shape: Shape::Neutral,
            jitter: Jitter::default(),
        }
        .with_defaults()
    }

    /// A free bot (no links) at a position and heading.
    pub fn free_bot(x: f64, y: f64, heading: f64) -> Self {
        LinkbotSpec {
            n: 1,
            x,
            y,
            heading,
            ..Self::default_chain()
        }
    }

    /// The centre spread angle, alpha_c = asin(d / 2L) + theta_c / 2 (paper, "Locomotion").
    pub fn alpha_c(&self, d: f64) -> f64 {
        (d / (2.0 * self.l)).asin() + self.theta_c / 2.0
    }
}

/// A wall primitive. Walls are lines of zero thickness; a bot keeps its centre d/2 away.
#[derive(Debug, Clone, PartialEq)]
pub enum Wall {
    /// Straight segment from `a` to `b` (cm).
    Segment {
        /// One end.
        a: [f64; 2],
        /// Other end.
        b: [f64; 2],
    },
    /// Circular arc of `radius` around `center`, from angle `start` counter-clockwise by `sweep`
    /// (rad, `sweep = 2 pi` for a full circle such as the arena).
    Arc {
        /// Centre (cm).
        center: [f64; 2],
        /// Radius (cm).
        radius: f64,
        /// Start angle (rad).
        start: f64,
        /// Angular extent, counter-clockwise (rad, in (0, 2 pi]).
        sweep: f64,
    },
}

/// The shape of a passive object in its body frame (centroid at the origin).
#[derive(Debug, Clone, PartialEq)]
pub enum ObjectShape {
    /// A disc of this radius (cm).
    Disc {
        /// Radius (cm).
        radius: f64,
    },
    /// A simple polygon, counter-clockwise vertices (cm). Ellipses are 64-gons.
    Polygon {
        /// Vertices.
        vertices: Vec<[f64; 2]>,
    },
}

/// A passive mobile object: an overdamped rigid body pushed by bot contacts.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectSpec {
    /// The name written in the scene (disc, ellipse, square, ...), kept for output.
    pub kind: String,
    /// Body-frame geometry.
    pub shape: ObjectShape,
    /// Initial centroid (cm).
    pub x: f64,
    /// Initial centroid (cm).
    pub y: f64,
    /// Initial orientation (rad).
    pub angle: f64,
    /// Translational mobility relative to one bot's (1 = moves like a bot under the same force).
    pub mobility: f64,
    /// Rotational mobility relative to `mobility / radius_of_gyration^2`.
    pub rot_mobility: f64,
    /// Initial randomness of position and angle.
    pub jitter: Jitter,
}

impl ObjectSpec {
    /// A disc of `radius` centred at (x, y) with translational mobility `mobility`, unrotated,
    /// rotational mobility 1 and no jitter: the disc that scenes built in code (the standard
    /// benchmarks, the tests) place, so that each need not spell out every field.
    pub fn disc(x: f64, y: f64, radius: f64, mobility: f64) -> Self {
        ObjectSpec {
            kind: "disc".into(),
            shape: ObjectShape::Disc { radius },
            x,
            y,
            angle: 0.0,
            mobility,
            rot_mobility: 1.0,
            jitter: Jitter::default(),
        }
    }
}

/// A complete validated scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Human name (file stem).
    pub name: String,
    /// Shared bot physics.
    pub physics: Physics,
    /// Literal-map constants.
    pub paper: PaperConstants,
    /// Time stepping.
    pub integrator: Integrator,
    /// Chains and free bots, in output order.
    pub linkbots: Vec<LinkbotSpec>,
    /// Static walls.
    pub walls: Vec<Wall>,
    /// Passive mobile objects.
    pub objects: Vec<ObjectSpec>,
}

impl Scene {
    /// An empty scene with every default.
    pub fn empty(name: &str) -> Self {
        Scene {
            name: name.to_string(),
            physics: Physics::default(),
            paper: PaperConstants::default(),
            integrator: Integrator::default(),
            linkbots: Vec::new(),
            walls: Vec::new(),
            objects: Vec::new(),
        }
    }

    /// Total number of bots.
    pub fn bot_count(&self) -> usize {
        self.linkbots.iter().map(|c| c.n).sum()
    }

    /// The same scene rotated by `angle` about the origin.
    pub fn rotated(&self, angle: f64) -> Scene {
        let (s, c) = angle.sin_cos();
        let rot = |p: [f64; 2]| [c * p[0] - s * p[1], s * p[0] + c * p[1]];
        self.transformed(rot, |a| a + angle, false)
    }

    /// The mirror image of the scene in the y axis (x -> -x).
    pub fn mirrored(&self) -> Scene {
        self.transformed(|p| [-p[0], p[1]], |a| PI - a, true)
    }

    fn transformed(
        &self,
        point: impl Fn([f64; 2]) -> [f64; 2],
        angle: impl Fn(f64) -> f64,
        mirror: bool,
    ) -> Scene {
        let mut out = self.clone();
        for ch in &mut out.linkbots {
            [ch.x, ch.y] = point([ch.x, ch.y]);
            if let Shape::Explicit(p) = &mut ch.shape {
                for q in p.iter_mut() {
                    *q = point(*q);
                }
            }
            ch.heading = angle(ch.heading);
            if mirror {
                ch.chirality = -ch.chirality;
            }
        }
        for w in &mut out.walls {
            match w {
                Wall::Segment { a, b } => {
                    *a = point(*a);
                    *b = point(*b);
                }
                Wall::Arc {
                    center,
                    start,
                    sweep,
                    ..
                } => {
                    *center = point(*center);
                    if mirror {
                        // A mirrored counter-clockwise arc runs clockwise: start from its other end.
                        *start = angle(*start + *sweep);
                    } else {
                        *start = angle(*start);
                    }
                }
            }
        }
        for o in &mut out.objects {
            [o.x, o.y] = point([o.x, o.y]);
            o.angle = angle(o.angle) - if mirror { PI } else { 0.0 };
            if mirror && let ObjectShape::Polygon { vertices } = &mut o.shape {
                // Mirror the body frame too, keeping counter-clockwise order.
                for v in vertices.iter_mut() {
                    v[0] = -v[0];
                }
                vertices.reverse();
            }
        }
        out
    }
}

/// A resolved parameter value, for output metadata.
#[derive(Debug, Clone, PartialEq)]
pub enum Resolved {
    /// A number in interface units.
    Num(f64),
    /// A named choice (scheme, notch form).
    Text(&'static str),
}

/// Every resolved parameter of a scene in interface units: scene-wide ones keyed `table.key`
/// (from [`PARAMS`]), per-chain ones `linkbot<i>.key`. The one list every output file
/// records.
pub fn resolved(scene: &Scene) -> Vec<(String, Resolved)> {
    let mut v = Vec::new();
    for p in PARAMS {
        let val = match p.field {
            Field::Physics(get, _) => get(&scene.physics),
            Field::Integrator(get, _) => get(&scene.integrator),
            Field::Paper(get, _) => get(&scene.paper),
            // Per-chain parameters are listed per chain below.
            Field::Linkbot(..) => continue,
        };
        v.push((p.resolved_key(0), Resolved::Num(val)));
    }
    v.push((
        "integrator.scheme".into(),
        Resolved::Text(scene.integrator.scheme.name()),
    ));
    // The opt-in engine options are listed only where a scene sets them: files written with
    // the defaults keep the bytes they had before the options existed, which is what keeps
    // the engine probe's version (and so every committed result) unchanged.
    if scene.integrator.increments != Increments::Normal {
        v.push((
            "integrator.increments".into(),
            Resolved::Text(scene.integrator.increments.name()),
        ));
    }
    if scene.integrator.closing_walls != ClosingWalls::On {
        v.push((
            "integrator.closing_walls".into(),
            Resolved::Text(scene.integrator.closing_walls.name()),
        ));
    }
    v.push((
        "physics.notch_form".into(),
        Resolved::Text(match scene.physics.notch_form {
            NotchForm::Literal => "literal",
            NotchForm::Continuous => "continuous",
        }),
    ));
    for (i, ch) in scene.linkbots.iter().enumerate() {
        for p in PARAMS {
            if let Field::Linkbot(get, _) = p.field {
                v.push((p.resolved_key(i), Resolved::Num(get(ch))));
            }
        }
        v.push((
            format!("linkbot{i}.alpha_c"),
            Resolved::Num(ch.alpha_c(scene.physics.d).to_degrees()),
        ));
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every spec owns its own field: setting one parameter through its spec changes its
    /// resolved value, and no other, to what was set; and a default scene resolves to the
    /// specs' defaults.
    #[test]
    fn every_parameter_owns_its_field() {
        let mut base = Scene::empty("t");
        base.linkbots.push(LinkbotSpec::default_chain());
        let num = |r: &[(String, Resolved)], key: &str| match r.iter().find(|(k, _)| k == key) {
            Some((_, Resolved::Num(v))) => *v,
            _ => panic!("no resolved value {key}"),
        };
        let r0 = resolved(&base);
        for p in PARAMS {
            let key = p.resolved_key(0);
            let d = num(&r0, &key);
            assert!(
                (d - p.default).abs() <= 1e-12 * p.default.abs().max(1.0),
                "{key}: {d}"
            );
            // A value inside the range that differs from the default, integral where needed.
            let hi = if p.max.is_finite() {
                p.max
            } else {
                p.default + 1.0
            };
            let v = if p.integer {
                hi
            } else {
                (p.default + hi) / 2.0
            };
            assert_ne!(v, p.default, "{key}");
            let mut scene = base.clone();
            match p.field {
                Field::Physics(_, set) => set(&mut scene.physics, v),
                Field::Integrator(_, set) => set(&mut scene.integrator, v),
                Field::Paper(_, set) => set(&mut scene.paper, v),
                Field::Linkbot(_, set) => set(&mut scene.linkbots[0], v),
            }
            let r = resolved(&scene);
            assert_eq!(r.len(), r0.len());
            for ((k, a), (_, b)) in r0.iter().zip(&r) {
                if *k == key {
                    assert!((num(&r, k) - v).abs() <= 1e-12 * v.abs().max(1.0), "{key}");
                } else if k != "linkbot0.alpha_c" {
                    assert_eq!(a, b, "setting {key} changed {k}");
                }
            }
        }
    }
}

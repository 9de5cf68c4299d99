//! A validated scene in internal units (cm, s, radians).
//!
//! This is the "high" half of the two-phase configuration: the scene-file crate parses and
//! checks what a user wrote, then builds one of these. Everything here is already in range, so the
//! engine never re-validates. [`Scene::rotated`] and [`Scene::mirrored`] exist because the
//! symmetry tests need exact images of a scene.

use crate::params::{PARAMS, Section, default_of};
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

impl Default for Physics {
    fn default() -> Self {
        let g = |k| default_of(Section::Physics, k);
        Physics {
            d: g("d"),
            v0: g("v0"),
            d_t: g("d_t"),
            d_r: g("d_r"),
            link_rate: g("link_rate"),
            steric_rate: g("steric_rate"),
            notch_rate: g("notch_rate"),
            notch_onset: g("notch_onset").to_radians(),
            notch_form: NotchForm::Continuous,
            align_length: g("align_length"),
            contact_rate: g("contact_rate"),
            link_width: g("link_width"),
            link_iterations: g("link_iterations") as u64,
        }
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

impl Default for PaperConstants {
    fn default() -> Self {
        PaperConstants {
            k: default_of(Section::Paper, "k"),
            noise: default_of(Section::Paper, "noise"),
        }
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
}

impl Default for Integrator {
    fn default() -> Self {
        Integrator {
            scheme: Scheme::Consistent,
            dt: default_of(Section::Integrator, "dt"),
            duration: default_of(Section::Integrator, "duration"),
            record_every: default_of(Section::Integrator, "record_every") as u64,
            substeps: default_of(Section::Integrator, "substeps") as u64,
        }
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
        let g = |k| default_of(Section::Linkbot, k);
        LinkbotSpec {
            n: g("n") as usize,
            l: g("l"),
            theta_c: g("theta_c").to_radians(),
            theta_s: g("theta_s").to_radians(),
            alpha_s: g("alpha_s").to_radians(),
            inverted: Vec::new(),
            chirality: 1.0,
            x: 0.0,
            y: 0.0,
            heading: PI / 2.0,
            shape: Shape::Neutral,
            jitter: Jitter::default(),
        }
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
    let ph = &scene.physics;
    let it = &scene.integrator;
    let mut v = Vec::new();
    for p in PARAMS {
        let val = match (p.section, p.key) {
            (Section::Physics, "d") => ph.d,
            (Section::Physics, "v0") => ph.v0,
            (Section::Physics, "d_t") => ph.d_t,
            (Section::Physics, "d_r") => ph.d_r,
            (Section::Physics, "link_rate") => ph.link_rate,
            (Section::Physics, "steric_rate") => ph.steric_rate,
            (Section::Physics, "notch_rate") => ph.notch_rate,
            (Section::Physics, "notch_onset") => ph.notch_onset.to_degrees(),
            (Section::Physics, "align_length") => ph.align_length,
            (Section::Physics, "contact_rate") => ph.contact_rate,
            (Section::Physics, "link_width") => ph.link_width,
            (Section::Physics, "link_iterations") => ph.link_iterations as f64,
            (Section::Integrator, "dt") => it.dt,
            (Section::Integrator, "duration") => it.duration,
            (Section::Integrator, "record_every") => it.record_every as f64,
            (Section::Integrator, "substeps") => it.substeps as f64,
            (Section::Paper, "k") => scene.paper.k,
            (Section::Paper, "noise") => scene.paper.noise,
            // Per-chain parameters are listed per chain below.
            (Section::Linkbot, _) => continue,
            (_, other) => panic!("parameter {other} has no resolved value; add it here"),
        };
        v.push((
            format!("{}.{}", p.section.table(), p.key),
            Resolved::Num(val),
        ));
    }
    v.push(("integrator.scheme".into(), Resolved::Text(it.scheme.name())));
    v.push((
        "physics.notch_form".into(),
        Resolved::Text(match ph.notch_form {
            NotchForm::Literal => "literal",
            NotchForm::Continuous => "continuous",
        }),
    ));
    for (i, ch) in scene.linkbots.iter().enumerate() {
        let k = |name: &str| format!("linkbot{i}.{name}");
        v.push((k("n"), Resolved::Num(ch.n as f64)));
        v.push((k("l"), Resolved::Num(ch.l)));
        v.push((k("theta_c"), Resolved::Num(ch.theta_c.to_degrees())));
        v.push((k("theta_s"), Resolved::Num(ch.theta_s.to_degrees())));
        v.push((k("alpha_s"), Resolved::Num(ch.alpha_s.to_degrees())));
        v.push((k("alpha_c"), Resolved::Num(ch.alpha_c(ph.d).to_degrees())));
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_parameter_has_a_resolved_value() {
        let mut scene = Scene::empty("t");
        scene.linkbots.push(LinkbotSpec::default_chain());
        let r = resolved(&scene);
        for p in PARAMS.iter().filter(|p| p.section != Section::Linkbot) {
            let key = format!("{}.{}", p.section.table(), p.key);
            assert!(r.iter().any(|(k, _)| *k == key), "{key}");
        }
        for p in PARAMS.iter().filter(|p| p.section == Section::Linkbot) {
            let key = format!("linkbot0.{}", p.key);
            assert!(r.iter().any(|(k, _)| *k == key), "{key}");
        }
    }
}

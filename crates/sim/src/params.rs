//! The one table of model parameters: name, unit, default, allowed range, and the scene field
//! each one sets.
//!
//! Scene files, validation messages, the in-code defaults, the resolved parameters every output
//! records ([`crate::scene::resolved`]), the analysis tables' parameter columns, `linkbots
//! params` and the table in `docs/model.md` all follow from [`PARAMS`]: a parameter is added,
//! renamed or re-ranged in exactly one place. Interface units are cm, s and degrees; a spec's
//! [`Field`] converts to internal units (radians) once, when a scene is built, and back when it
//! is recorded.

use crate::scene::{Integrator, LinkbotSpec, PaperConstants, Physics};

/// Which table of a scene file a parameter lives in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Section {
    /// `[physics]`: properties shared by every bot of the scene.
    Physics,
    /// `[[linkbot]]`: one entry per link-bot; each chain has its own geometry.
    Linkbot,
    /// `[integrator]`: time stepping.
    Integrator,
    /// `[paper]`: constants of the literal discrete map, used only by `scheme = "paper"`.
    Paper,
}

impl Section {
    /// The table name as written in a scene file.
    pub fn table(self) -> &'static str {
        match self {
            Section::Physics => "physics",
            Section::Linkbot => "linkbot",
            Section::Integrator => "integrator",
            Section::Paper => "paper",
        }
    }
}

/// One numeric parameter with its unit, default and allowed interval.
#[derive(Debug, Clone, Copy)]
pub struct ParamSpec {
    /// Key in the scene file.
    pub key: &'static str,
    /// The scene field it sets, which also says the table it belongs to ([`ParamSpec::section`]).
    pub field: Field,
    /// Interface unit (cm, s, deg, 1/s, ...).
    pub unit: &'static str,
    /// Value used when the scene file omits the key.
    pub default: f64,
    /// Lower bound of the allowed interval.
    pub min: f64,
    /// Whether `min` itself is allowed.
    pub min_inclusive: bool,
    /// Upper bound of the allowed interval.
    pub max: f64,
    /// Whether `max` itself is allowed.
    pub max_inclusive: bool,
    /// Whether the value must be an integer (N, counts).
    pub integer: bool,
    /// One line on what it means and where the default comes from.
    pub doc: &'static str,
    /// Whether the analysis `points` table has a column for it (`physics.v0`, `linkbot0.n`):
    /// the parameters the figures and claims read.
    pub in_tables: bool,
}

/// Where a parameter lives in a scene: the getter and setter of its field, in interface units
/// (the setter converts to internal units, the getter back).
#[derive(Clone, Copy)]
pub enum Field {
    /// A field of [`Physics`].
    Physics(fn(&Physics) -> f64, fn(&mut Physics, f64)),
    /// A field of [`LinkbotSpec`] (each chain has its own).
    Linkbot(fn(&LinkbotSpec) -> f64, fn(&mut LinkbotSpec, f64)),
    /// A field of [`Integrator`].
    Integrator(fn(&Integrator) -> f64, fn(&mut Integrator, f64)),
    /// A field of [`PaperConstants`].
    Paper(fn(&PaperConstants) -> f64, fn(&mut PaperConstants, f64)),
}

impl std::fmt::Debug for Field {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Field::Physics(..) => "Field::Physics",
            Field::Linkbot(..) => "Field::Linkbot",
            Field::Integrator(..) => "Field::Integrator",
            Field::Paper(..) => "Field::Paper",
        })
    }
}

/// A scene struct whose numeric fields are parameters of [`PARAMS`]: the one generic way to
/// set them all (to their defaults, or to what a scene file says).
pub trait Fields: Sized {
    /// The setter of `field` when it is one of this struct's.
    fn setter(field: &Field) -> Option<fn(&mut Self, f64)>;

    /// Sets every parameter of this struct, in [`PARAMS`] order, to `value(spec)`; the first
    /// error stops it.
    fn set_all<E>(&mut self, mut value: impl FnMut(&ParamSpec) -> Result<f64, E>) -> Result<(), E> {
        for s in PARAMS {
            if let Some(set) = Self::setter(&s.field) {
                set(self, value(s)?);
            }
        }
        Ok(())
    }

    /// `self` with every parameter at its default.
    fn with_defaults(mut self) -> Self {
        let Ok(()) = self.set_all(|s| Ok::<f64, std::convert::Infallible>(s.default));
        self
    }
}

macro_rules! fields {
    ($($ty:ident => $variant:ident),*) => {$(
        impl Fields for $ty {
            fn setter(field: &Field) -> Option<fn(&mut Self, f64)> {
                match field {
                    Field::$variant(_, set) => Some(*set),
                    _ => None,
                }
            }
        }
    )*};
}

fields!(Physics => Physics, LinkbotSpec => Linkbot, Integrator => Integrator, PaperConstants => Paper);

impl ParamSpec {
    /// The table the key belongs to.
    pub fn section(&self) -> Section {
        match self.field {
            Field::Physics(..) => Section::Physics,
            Field::Linkbot(..) => Section::Linkbot,
            Field::Integrator(..) => Section::Integrator,
            Field::Paper(..) => Section::Paper,
        }
    }

    /// The key as the resolved parameters and the analysis tables name it: `table.key`, and
    /// `linkbot<i>.key` for chain `i`'s.
    pub fn resolved_key(&self, chain: usize) -> String {
        match self.section() {
            Section::Linkbot => format!("linkbot{chain}.{}", self.key),
            s => format!("{}.{}", s.table(), self.key),
        }
    }

    /// Whether `v` lies inside the allowed interval (and is an integer where required).
    pub fn allows(&self, v: f64) -> bool {
        let lo = if self.min_inclusive {
            v >= self.min
        } else {
            v > self.min
        };
        let hi = if self.max_inclusive {
            v <= self.max
        } else {
            v < self.max
        };
        v.is_finite() && lo && hi && (!self.integer || v.fract() == 0.0)
    }

    /// The allowed interval in interval notation, e.g. `(0, 180]`.
    pub fn range_text(&self) -> String {
        format!(
            "{}{}, {}{}{}",
            if self.min_inclusive { '[' } else { '(' },
            fmt_num(self.min),
            fmt_num(self.max),
            if self.max_inclusive { ']' } else { ')' },
            if self.integer { ", integer" } else { "" }
        )
    }
}

fn fmt_num(v: f64) -> String {
    if v.abs() >= 1e4 || (v != 0.0 && v.abs() < 1e-3) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

const fn p(
    key: &'static str,
    field: Field,
    unit: &'static str,
    default: f64,
    (min, min_inclusive): (f64, bool),
    (max, max_inclusive): (f64, bool),
    doc: &'static str,
) -> ParamSpec {
    ParamSpec {
        key,
        field,
        unit,
        default,
        min,
        min_inclusive,
        max,
        max_inclusive,
        integer: false,
        doc,
        in_tables: false,
    }
}

const fn int(mut s: ParamSpec) -> ParamSpec {
    s.integer = true;
    s
}

/// A parameter with a column in the analysis `points` table.
const fn tabled(mut s: ParamSpec) -> ParamSpec {
    s.in_tables = true;
    s
}

/// The [`Field`] of `Struct.name`: `as f64` (a plain number), `deg` (stored in radians), `u64` or
/// `usize` (counts; the range check has made them integers).
macro_rules! field {
    ($variant:ident, $name:ident) => {
        Field::$variant(|s| s.$name, |s, v| s.$name = v)
    };
    ($variant:ident, $name:ident, deg) => {
        Field::$variant(|s| s.$name.to_degrees(), |s, v| s.$name = v.to_radians())
    };
    ($variant:ident, $name:ident, $int:ty) => {
        Field::$variant(|s| s.$name as f64, |s, v| s.$name = v as $int)
    };
}

const OPEN: bool = false;
const CLOSED: bool = true;

/// Every numeric parameter of the model. Order is the order of the docs table, of the resolved
/// parameters every output records, and of the parameter columns of the analysis tables.
pub const PARAMS: &[ParamSpec] = &[
    tabled(p(
        "d",
        field!(Physics, d),
        "cm",
        1.5,
        (0.1, OPEN),
        (10.0, CLOSED),
        "bot diameter (paper: 1.5 cm); sterics act below this distance",
    )),
    tabled(p(
        "v0",
        field!(Physics, v0),
        "cm/s",
        8.0,
        (0.0, CLOSED),
        (100.0, CLOSED),
        "self-propulsion speed (paper: mean single-bot speed 8 cm/s)",
    )),
    tabled(p(
        "d_t",
        field!(Physics, d_t),
        "cm^2/s",
        0.02,
        (0.0, CLOSED),
        (100.0, CLOSED),
        "translational diffusion D_t (dt-consistent model); calibrated so the single-bot speed stays about v0",
    )),
    tabled(p(
        "d_r",
        field!(Physics, d_r),
        "rad^2/s",
        2.0,
        (0.0, CLOSED),
        (1000.0, CLOSED),
        "rotational diffusion D_r (dt-consistent model); ballistic-to-diffusive crossover at 1/D_r = 0.5 s",
    )),
    p(
        "link_rate",
        field!(Physics, link_rate),
        "1/s",
        200.0,
        (0.0, OPEN),
        (1.0e5, CLOSED),
        "mobility-weighted link spring rate mu*k (paper: k*dt = 2e5 * 1e-3 = 200 /s)",
    ),
    p(
        "steric_rate",
        field!(Physics, steric_rate),
        "1/s",
        200.0,
        (0.0, OPEN),
        (1.0e5, CLOSED),
        "mobility-weighted one-sided overlap spring rate between any two bots closer than d",
    ),
    p(
        "notch_rate",
        field!(Physics, notch_rate),
        "cm^2/s",
        400.0,
        (0.0, OPEN),
        (1.0e6, CLOSED),
        "notch barrier strength kappa: force -kappa*f(g)*grad(g) on the three bots of an over-bent joint",
    ),
    p(
        "notch_onset",
        field!(Physics, notch_onset, deg),
        "deg",
        0.0,
        (0.0, CLOSED),
        (30.0, CLOSED),
        "the notch barrier starts this far before the geometric limit; must stay below min(theta_c, theta_s)",
    ),
    p(
        "align_length",
        field!(Physics, align_length),
        "cm",
        2.0,
        (0.0, OPEN),
        (100.0, CLOSED),
        "self-alignment length l_a: the heading turns toward the velocity at rate (u x F)/l_a; 2 cm keeps floppy (180 deg) chains undirected",
    ),
    p(
        "contact_rate",
        field!(Physics, contact_rate),
        "1/s",
        200.0,
        (0.0, OPEN),
        (1.0e5, CLOSED),
        "mobility-weighted contact spring rate between a bot and a mobile object",
    ),
    p(
        "link_width",
        field!(Physics, link_width),
        "cm",
        0.25,
        (0.0, CLOSED),
        (1.0, CLOSED),
        "width of the solid bar between two linked bots (paper Methods: 2.5 mm); walls' end points, object corners and other bots keep half of it from the bar",
    ),
    int(p(
        "link_iterations",
        field!(Physics, link_iterations, u64),
        "-",
        1.0,
        (0.0, CLOSED),
        (16.0, CLOSED),
        "rigid links: rounds per step of (wall projection, Newton step that restores every link to length L by an exact tridiagonal solve per chain); 0: penalty springs at link_rate, as the paper map always uses",
    )),
    tabled(int(p(
        "n",
        field!(Linkbot, n, usize),
        "-",
        7.0,
        (3.0, CLOSED),
        (31.0, CLOSED),
        "number of bots in the chain (odd, paper: 3-31)",
    ))),
    p(
        "l",
        field!(Linkbot, l),
        "cm",
        1.6,
        (0.0, OPEN),
        (10.0, CLOSED),
        "link length between notches; must exceed d (paper: 1.6 cm)",
    ),
    tabled(p(
        "theta_c",
        field!(Linkbot, theta_c, deg),
        "deg",
        20.0,
        (0.0, OPEN),
        (180.0, CLOSED),
        "centre link notch angle (window width of the two centre links)",
    )),
    tabled(p(
        "theta_s",
        field!(Linkbot, theta_s, deg),
        "deg",
        60.0,
        (0.0, OPEN),
        (180.0, CLOSED),
        "side link notch angle (paper keeps 60 deg)",
    )),
    tabled(p(
        "alpha_s",
        field!(Linkbot, alpha_s, deg),
        "deg",
        15.0,
        (0.0, OPEN),
        (180.0, CLOSED),
        "side link spread angle: neutral angle between a side link and the heading",
    )),
    tabled(p(
        "dt",
        field!(Integrator, dt),
        "s",
        1.0e-3,
        (0.0, OPEN),
        (0.1, CLOSED),
        "time step; refused above the scene's stability limit",
    )),
    p(
        "duration",
        field!(Integrator, duration),
        "s",
        20.0,
        (0.0, OPEN),
        (1.0e6, CLOSED),
        "simulated time (paper runs are 20 s)",
    ),
    int(p(
        "record_every",
        field!(Integrator, record_every, u64),
        "steps",
        10.0,
        (1.0, CLOSED),
        (1.0e9, CLOSED),
        "write every k-th step to the trajectory",
    )),
    int(p(
        "substeps",
        field!(Integrator, substeps, u64),
        "-",
        4.0,
        (1.0, CLOSED),
        (64.0, CLOSED),
        "stiff sub-steps per step of scheme \"substep\" (links, sterics, notches, contacts, walls)",
    )),
    p(
        "k",
        field!(Paper, k),
        "1/s^2",
        2.0e5,
        (0.0, OPEN),
        (1.0e9, CLOSED),
        "paper spring constant; the literal map has mobility dt, so rates are k*dt",
    ),
    p(
        "noise",
        field!(Paper, noise),
        "cm/s",
        0.75,
        (0.0, CLOSED),
        (1.0e3, CLOSED),
        "per-step velocity noise amplitude of the literal map (printed value sqrt(2e3) = 44.7 randomises every step)",
    ),
];

/// Looks up a parameter by section and key.
pub fn spec(section: Section, key: &str) -> Option<&'static ParamSpec> {
    PARAMS
        .iter()
        .find(|p| p.section() == section && p.key == key)
}

/// The Markdown table of every parameter, as embedded in `docs/model.md`.
pub fn markdown_table() -> String {
    let mut out = String::from(
        "| table | key | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n",
    );
    for s in PARAMS {
        out.push_str(&format!(
            "| `[{}]` | `{}` | {} | {} | {} | {} |\n",
            s.section().table(),
            s.key,
            s.unit,
            fmt_num(s.default),
            s.range_text(),
            s.doc
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_default_is_allowed() {
        for s in PARAMS {
            assert!(s.allows(s.default), "{} default outside its range", s.key);
        }
    }

    #[test]
    fn ranges_reject_edges_as_declared() {
        let theta = spec(Section::Linkbot, "theta_c").expect("theta_c");
        assert!(!theta.allows(0.0));
        assert!(theta.allows(180.0));
        assert!(!theta.allows(180.1));
        let n = spec(Section::Linkbot, "n").expect("n");
        assert!(!n.allows(7.5));
        assert!(!n.allows(f64::NAN));
    }
}

//! The one table of model parameters: name, unit, default and allowed range.
//!
//! Scene files, validation messages, `linkbots params` and the table in `docs/model.md` are all
//! generated from [`PARAMS`], so a default or a range changes in exactly one place. Interface units
//! are cm, s and degrees; the engine converts angles to radians once, when a scene is built.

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
    /// Table the key belongs to.
    pub section: Section,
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
}

impl ParamSpec {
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
    section: Section,
    unit: &'static str,
    default: f64,
    (min, min_inclusive): (f64, bool),
    (max, max_inclusive): (f64, bool),
    doc: &'static str,
) -> ParamSpec {
    ParamSpec {
        key,
        section,
        unit,
        default,
        min,
        min_inclusive,
        max,
        max_inclusive,
        integer: false,
        doc,
    }
}

const fn int(mut s: ParamSpec) -> ParamSpec {
    s.integer = true;
    s
}

const OPEN: bool = false;
const CLOSED: bool = true;

/// Every numeric parameter of the model. Order is the order of the docs table.
pub const PARAMS: &[ParamSpec] = &[
    p(
        "d",
        Section::Physics,
        "cm",
        1.5,
        (0.1, OPEN),
        (10.0, CLOSED),
        "bot diameter (paper: 1.5 cm); sterics act below this distance",
    ),
    p(
        "v0",
        Section::Physics,
        "cm/s",
        8.0,
        (0.0, CLOSED),
        (100.0, CLOSED),
        "self-propulsion speed (paper: mean single-bot speed 8 cm/s)",
    ),
    p(
        "d_t",
        Section::Physics,
        "cm^2/s",
        0.02,
        (0.0, CLOSED),
        (100.0, CLOSED),
        "translational diffusion D_t (dt-consistent model); calibrated so the single-bot speed stays about v0",
    ),
    p(
        "d_r",
        Section::Physics,
        "rad^2/s",
        2.0,
        (0.0, CLOSED),
        (1000.0, CLOSED),
        "rotational diffusion D_r (dt-consistent model); ballistic-to-diffusive crossover at 1/D_r = 0.5 s",
    ),
    p(
        "link_rate",
        Section::Physics,
        "1/s",
        200.0,
        (0.0, OPEN),
        (1.0e5, CLOSED),
        "mobility-weighted link spring rate mu*k (paper: k*dt = 2e5 * 1e-3 = 200 /s)",
    ),
    p(
        "steric_rate",
        Section::Physics,
        "1/s",
        200.0,
        (0.0, OPEN),
        (1.0e5, CLOSED),
        "mobility-weighted one-sided overlap spring rate between any two bots closer than d",
    ),
    p(
        "notch_rate",
        Section::Physics,
        "cm^2/s",
        400.0,
        (0.0, OPEN),
        (1.0e6, CLOSED),
        "notch barrier strength kappa: force -kappa*f(g)*grad(g) on the three bots of an over-bent joint",
    ),
    p(
        "notch_onset",
        Section::Physics,
        "deg",
        0.0,
        (0.0, CLOSED),
        (30.0, CLOSED),
        "the notch barrier starts this far before the geometric limit; must stay below min(theta_c, theta_s)",
    ),
    p(
        "align_length",
        Section::Physics,
        "cm",
        2.0,
        (0.0, OPEN),
        (100.0, CLOSED),
        "self-alignment length l_a: the heading turns toward the velocity at rate (u x F)/l_a; 2 cm keeps floppy (180 deg) chains undirected",
    ),
    p(
        "contact_rate",
        Section::Physics,
        "1/s",
        200.0,
        (0.0, OPEN),
        (1.0e5, CLOSED),
        "mobility-weighted contact spring rate between a bot and a mobile object",
    ),
    p(
        "link_width",
        Section::Physics,
        "cm",
        0.25,
        (0.0, CLOSED),
        (1.0, CLOSED),
        "width of the solid bar between two linked bots (paper Methods: 2.5 mm); walls' end points, object corners and other bots keep half of it from the bar",
    ),
    int(p(
        "link_iterations",
        Section::Physics,
        "-",
        1.0,
        (0.0, CLOSED),
        (16.0, CLOSED),
        "rigid links: rounds per step of (wall projection, Newton step that restores every link to length L by an exact tridiagonal solve per chain); 0: penalty springs at link_rate, as the paper map always uses",
    )),
    int(p(
        "n",
        Section::Linkbot,
        "-",
        7.0,
        (3.0, CLOSED),
        (31.0, CLOSED),
        "number of bots in the chain (odd, paper: 3-31)",
    )),
    p(
        "l",
        Section::Linkbot,
        "cm",
        1.6,
        (0.0, OPEN),
        (10.0, CLOSED),
        "link length between notches; must exceed d (paper: 1.6 cm)",
    ),
    p(
        "theta_c",
        Section::Linkbot,
        "deg",
        20.0,
        (0.0, OPEN),
        (180.0, CLOSED),
        "centre link notch angle (window width of the two centre links)",
    ),
    p(
        "theta_s",
        Section::Linkbot,
        "deg",
        60.0,
        (0.0, OPEN),
        (180.0, CLOSED),
        "side link notch angle (paper keeps 60 deg)",
    ),
    p(
        "alpha_s",
        Section::Linkbot,
        "deg",
        15.0,
        (0.0, OPEN),
        (180.0, CLOSED),
        "side link spread angle: neutral angle between a side link and the heading",
    ),
    p(
        "dt",
        Section::Integrator,
        "s",
        1.0e-3,
        (0.0, OPEN),
        (0.1, CLOSED),
        "time step; refused above the scene's stability limit",
    ),
    p(
        "duration",
        Section::Integrator,
        "s",
        20.0,
        (0.0, OPEN),
        (1.0e6, CLOSED),
        "simulated time (paper runs are 20 s)",
    ),
    int(p(
        "record_every",
        Section::Integrator,
        "steps",
        10.0,
        (1.0, CLOSED),
        (1.0e9, CLOSED),
        "write every k-th step to the trajectory",
    )),
    int(p(
        "substeps",
        Section::Integrator,
        "-",
        4.0,
        (1.0, CLOSED),
        (64.0, CLOSED),
        "stiff sub-steps per step of scheme \"substep\" (links, sterics, notches, contacts, walls)",
    )),
    p(
        "k",
        Section::Paper,
        "1/s^2",
        2.0e5,
        (0.0, OPEN),
        (1.0e9, CLOSED),
        "paper spring constant; the literal map has mobility dt, so rates are k*dt",
    ),
    p(
        "noise",
        Section::Paper,
        "cm/s",
        0.75,
        (0.0, CLOSED),
        (1.0e3, CLOSED),
        "per-step velocity noise amplitude of the literal map (printed value sqrt(2e3) = 44.7 randomises every step)",
    ),
];

/// Looks up a parameter by section and key.
pub fn spec(section: Section, key: &str) -> Option<&'static ParamSpec> {
    PARAMS.iter().find(|p| p.section == section && p.key == key)
}

/// The default of a parameter that is known to exist (used for in-code defaults).
///
/// Panics only on a typo in engine code, which the unit tests would catch.
pub fn default_of(section: Section, key: &str) -> f64 {
    match spec(section, key) {
        Some(s) => s.default,
        None => panic!("no parameter {key} in [{}]", section.table()),
    }
}

/// The Markdown table of every parameter, as embedded in `docs/model.md`.
pub fn markdown_table() -> String {
    let mut out = String::from(
        "| table | key | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n",
    );
    for s in PARAMS {
        out.push_str(&format!(
            "| `[{}]` | `{}` | {} | {} | {} | {} |\n",
            s.section.table(),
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

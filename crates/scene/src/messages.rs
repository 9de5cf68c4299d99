//! Every scene message keeps its exact text: the expected strings were produced by the crate
//! before its errors were typed (one case per message the parser, the overrides and `load` give).
#![allow(clippy::unwrap_used)]

use super::*;
use crate::tests::GOOD;

#[test]
fn parse_messages_keep_their_text() {
    let g = GOOD;
    let after_integrator = &g[g.find("[[linkbot]]").unwrap()..];
    let cases: Vec<(String, &str)> = vec![
        (
            "[".into(),
            "bad.toml:1: (syntax): unquoted keys cannot be empty, expected letters, numbers, `-`, `_`",
        ),
        (
            "foo = 1".into(),
            "bad.toml:1: foo: unknown field `foo`; allowed here: name, description, integrator, physics, paper, linkbot, bot, wall, object",
        ),
        (
            g.replace("alpha_s = 15", "alpha_z = 15"),
            "bad.toml:9: linkbot[0].alpha_z: unknown field `alpha_z`; allowed here: n, l, theta_c, theta_s, alpha_s, inverted, position, heading, shape, positions, jitter",
        ),
        (
            g.replace("n = 7", "n = 6"),
            "bad.toml:7: linkbot[0].n: n = 6 is even; a V needs an odd number of bots, allowed: odd integers in [3, 31]",
        ),
        (
            g.replace("n = 7", "n = 99"),
            "bad.toml:7: linkbot[0].n: n = 99 is out of range; allowed: [3, 31], integer",
        ),
        (
            g.replace("n = 7", "n = \"x\""),
            "bad.toml:7: linkbot[0].n: expected a number, found string",
        ),
        (
            g.replace("theta_c = 20", "theta_c = 20\nl = 0.5"),
            "bad.toml:9: linkbot[0].l: l = 0.5 cm must exceed the bot diameter d = 1.5 cm (allowed: (1.5, 10] cm)",
        ),
        (
            g.replace("heading = 90", "heading = 900"),
            "bad.toml:11: linkbot[0].heading: heading = 900 deg is out of range; allowed: [-360, 360] deg",
        ),
        (
            g.replace("position = [0, -5]", "position = [0, 1e9]"),
            "bad.toml:10: linkbot[0].position: coordinate 1000000000 cm outside [-1e4, 1e4] cm",
        ),
        (
            g.replace("position = [0, -5]", "position = 3"),
            "bad.toml:10: linkbot[0].position: expected a point [x, y] in cm, found integer",
        ),
        (
            g.replace("position = [0, -5]", "position = [1, 2, 3]"),
            "bad.toml:10: linkbot[0].position: expected a point [x, y] in cm, found an array of 3 items",
        ),
        (
            g.replace("position = [0, -5]", "positions = 3"),
            "bad.toml:10: linkbot[0].positions: expected a list of 7 points [x, y] in cm, found integer",
        ),
        (
            g.replace("position = [0, -5]", "positions = [[0, 0], [2, 0]]"),
            "bad.toml:10: linkbot[0].positions: 2 points given, but n = 7: give one [x, y] per bot",
        ),
        (
            g.replace("position = [0, -5]", "positions = [[0, 0]]\nshape = \"straight\""),
            "bad.toml:10: linkbot[0].positions: give either shape or positions, not both",
        ),
        (
            g.replace("position = [0, -5]", "shape = \"bent\""),
            "bad.toml:10: linkbot[0].shape: unknown value \"bent\"; allowed: neutral, straight",
        ),
        (
            g.replace("position = [0, -5]", "shape = 3"),
            "bad.toml:10: linkbot[0].shape: expected a string, found integer",
        ),
        (
            g.replace("position = [0, -5]", "jitter = 3"),
            "bad.toml:10: linkbot[0].jitter: expected a table { position, heading, shape }, found integer",
        ),
        (
            g.replace("position = [0, -5]", "jitter = { size = 3 }"),
            "bad.toml:10: linkbot[0].size: unknown field `size`; allowed here: position, heading, shape",
        ),
        (
            g.replace("position = [0, -5]", "jitter = { position = 300 }"),
            "bad.toml:10: linkbot[0].position: position = 300 cm is out of range; allowed: [0, 100] cm",
        ),
        (
            g.replace("position = [0, -5]", "positions = [[-4.8, -6], [-3.2, -6], [-1.6, -6], [0, -5], [1.6, -6], [3.2, -6], [4.8, -6]]\njitter = { shape = 5 }"),
            "bad.toml:11: linkbot[0].jitter: shape jitter needs a generated shape (neutral); explicit positions take position and heading jitter only",
        ),
        (
            g.replace("position = [0, -5]", "inverted = 3"),
            "bad.toml:10: linkbot[0].inverted: expected a list of links, found integer",
        ),
        (
            g.replace("position = [0, -5]", "inverted = [\"middle\"]"),
            "bad.toml:10: linkbot[0].inverted: invalid link string; allowed: \"left_end\", \"right_end\" or link indices 0..=5 (link j joins bots j and j+1)",
        ),
        (
            g.replace("position = [0, -5]", "inverted = [9]"),
            "bad.toml:10: linkbot[0].inverted: invalid link integer; allowed: \"left_end\", \"right_end\" or link indices 0..=5 (link j joins bots j and j+1)",
        ),
        (
            g.replace("position = [0, -5]", "inverted = [[1]]"),
            "bad.toml:10: linkbot[0].inverted: invalid link an array of 1 items; allowed: \"left_end\", \"right_end\" or link indices 0..=5 (link j joins bots j and j+1)",
        ),
        (
            format!("[integrator]\nscheme = \"rk9\"\n{}", after_integrator),
            "bad.toml:2: integrator.scheme: unknown value \"rk9\"; allowed: consistent, paper, substep",
        ),
        (
            format!("[integrator]\nincrements = \"gauss\"\n{}", after_integrator),
            "bad.toml:2: integrator.increments: unknown value \"gauss\"; allowed: normal, uniform",
        ),
        (
            format!("[integrator]\nclosing_walls = true\n{}", after_integrator),
            "bad.toml:2: integrator.closing_walls: expected a string, found boolean",
        ),
        (
            format!("[integrator]\ndt = 0.5\n{}", after_integrator),
            "bad.toml:2: integrator.dt: dt = 0.5 s is out of range; allowed: (0, 0.1] s",
        ),
        (
            format!("[integrator]\ndt = 0.09\n{}", after_integrator),
            "bad.toml:2: integrator.dt: dt = 0.09 s is above the stability limit of this scene's stiffest effect (notch): dt must be below 1.6000e-3 s",
        ),
        (
            format!("[integrator]\nfoo = 0.5\n{}", after_integrator),
            "bad.toml:2: integrator.foo: unknown field `foo`; allowed here: scheme, dt, duration, record_every, substeps, increments, closing_walls",
        ),
        (
            format!("integrator = 3\n{g}"),
            "bad.toml:3: (syntax): duplicate key",
        ),
        (
            "linkbot = 3\n".into(),
            "bad.toml:1: linkbot: expected [[linkbot]] tables, found integer",
        ),
        (
            "linkbot = [3]\n".into(),
            "bad.toml: linkbot[0]: expected a table [[linkbot]], found integer",
        ),
        (
            format!("[physics]\nnotch_onset = 25\n{g}"),
            "bad.toml:2: physics.notch_onset: notch_onset = 25 deg must be below the narrowest joint of linkbot 0 (20 deg: min(theta_c, theta_s))",
        ),
        (
            format!("[physics]\nnotch_form = \"odd\"\n{g}"),
            "bad.toml:2: physics.notch_form: unknown value \"odd\"; allowed: literal, continuous",
        ),
        (
            format!("[physics]\nd = -1\n{g}"),
            "bad.toml:2: physics.d: d = -1 cm is out of range; allowed: (0.1, 10] cm",
        ),
        (
            format!("[paper]\nk = -1\n{g}"),
            "bad.toml:2: paper.k: k = -1 1/s^2 is out of range; allowed: (0, 1e9] 1/s^2",
        ),
        (
            format!("[paper]\nq = 1\n{g}"),
            "bad.toml:2: paper.q: unknown field `q`; allowed here: k, noise",
        ),
        (
            format!("name = 3\n{g}"),
            "bad.toml:1: name: expected a string, found integer",
        ),
        (
            "[integrator]\ndt = 1e-3\n".into(),
            "bad.toml: linkbot: a scene needs at least one [[linkbot]] or [[bot]]",
        ),
        (
            format!("{g}\n[[bot]]\nposition = [50, 50]\n\n[[bot]]\nposition = [50, 50.5]\n"),
            "bad.toml:14: bot[0].position: initial bots overlap: bot 0 of linkbot 1 and bot 0 of linkbot 2 overlap: centres 0.5000 cm apart, less than d = 1.5 cm",
        ),
        (
            format!("{g}\n[[bot]]\nposition = [50, 50]\ncolour = 1\n"),
            "bad.toml:15: bot[0].colour: unknown field `colour`; allowed here: position, heading, jitter",
        ),
        (
            format!("{g}\n[[linkbot]]\nn = 3\nposition = [0, -5.5]\n"),
            "bad.toml:10: linkbot[0].position: initial bots overlap: bot 1 of linkbot 0 and bot 0 of linkbot 1 overlap: centres 1.1245 cm apart, less than d = 1.5 cm",
        ),
        (
            format!("{g}\n[[linkbot]]\nn = 3\nposition = [30, 0]\n\n[[wall]]\nsegment = [[25, 0], [35, 0]]\n"),
            "bad.toml:15: linkbot[1].position: initial bots overlap: bot 1 of linkbot 1 overlaps wall 0: centre 0.0000 cm from it, less than d/2",
        ),
        (
            format!("{g}\n[[wall]]\nsegment = [[-10, 0], [10, 0]]\ngap = 4\ngap_at = 0.95\n"),
            "bad.toml:15: wall[0].gap: a gap of 4 cm at gap_at = 0.95 does not fit inside the 20 cm segment",
        ),
        (
            format!("{g}\n[[wall]]\nsegment = [[-10, 0], [-10, 0]]\n"),
            "bad.toml:14: wall[0].segment: segment has zero length; give two distinct end points",
        ),
        (
            format!("{g}\n[[wall]]\nsegment = [[-10, 0], [10, 0]]\ngap = 40\n"),
            "bad.toml:15: wall[0].gap: gap = 40 cm is out of range; allowed: [0, 20] cm",
        ),
        (
            format!("{g}\n[[wall]]\narc = {{ radius = 5 }}\ngap = 1\n"),
            "bad.toml:15: wall[0].gap: gap applies to segment walls only",
        ),
        (
            format!("{g}\n[[wall]]\narc = {{ center = [50, 50] }}\n"),
            "bad.toml:14: wall[0].arc: arc needs a radius in cm",
        ),
        (
            format!("{g}\n[[wall]]\narc = {{ radius = 5, colour = 1 }}\n"),
            "bad.toml:14: wall[0].colour: unknown field `colour`; allowed here: center, radius, start, sweep",
        ),
        (
            format!("{g}\n[[wall]]\narc = {{ radius = 5, sweep = 0 }}\n"),
            "bad.toml:14: wall[0].sweep: sweep = 0 deg is out of range; allowed: [0.000001, 360] deg",
        ),
        (
            format!("{g}\n[[wall]]\nradius = 5\n"),
            "bad.toml:14: wall[0].radius: unknown field `radius`; allowed here: segment, arc, gap, gap_at",
        ),
        (
            format!("{g}\n[[wall]]\n"),
            "bad.toml:13: wall[0]: a wall is either segment = [[x1, y1], [x2, y2]] or arc = { center, radius, start, sweep }",
        ),
        (
            format!("{g}\n[[object]]\nshape = \"blob\"\nposition = [50, 50]\n"),
            "bad.toml:14: object[0].shape: unknown shape \"blob\"; allowed: disc, ellipse, square, triangle, L, cross",
        ),
        (
            format!("{g}\n[[object]]\nsize = 1000\nposition = [50, 50]\n"),
            "bad.toml:14: object[0].size: size = 1000 cm is out of range; allowed: [0.1, 100] cm",
        ),
        (
            format!("{g}\n[[object]]\naspect = 3\nposition = [50, 50]\n"),
            "bad.toml:14: object[0].aspect: aspect = 3 - is out of range; allowed: [0.05, 1] -",
        ),
        (
            format!("{g}\n[[object]]\nshape = 3\n"),
            "bad.toml:14: object[0].shape: expected a string, found integer",
        ),
        (
            format!("{g}\n[[object]]\nposition = [0, -5]\n"),
            "bad.toml:10: linkbot[0].position: initial bots overlap: bot 2 of linkbot 0 overlaps object 0 (disc): -0.4000 cm from its surface",
        ),
        (
            format!("{g}\n[[object]]\nfoo = 1\n"),
            "bad.toml:14: object[0].foo: unknown field `foo`; allowed here: shape, size, aspect, position, angle, mobility, rot_mobility, jitter",
        ),
    ];
    for (text, want) in &cases {
        match parse(text, "bad.toml", "bad") {
            Ok(_) => panic!("accepted:\n{text}"),
            Err(e) => assert_eq!(e.to_string(), *want, "for:\n{text}"),
        }
    }
}

#[test]
fn override_and_load_messages_keep_their_text() {
    let s = parse(GOOD, "g.toml", "g").unwrap();
    let cases = [
        (
            Overrides {
                dt: Some(-1.0),
                ..Default::default()
            },
            "(command line): --dt: -1 s is out of range; allowed: (0, 0.1] s",
        ),
        (
            Overrides {
                dt: Some(0.5),
                ..Default::default()
            },
            "(command line): --dt: 0.5 s is out of range; allowed: (0, 0.1] s",
        ),
        (
            Overrides {
                dt: Some(0.09),
                ..Default::default()
            },
            "(command line): --dt: dt = 0.09 s is above the stability limit of this scene's stiffest effect (notch): dt must be below 1.6000e-3 s",
        ),
        (
            Overrides {
                duration: Some(-1.0),
                ..Default::default()
            },
            "(command line): --duration: -1 s is out of range; allowed: (0, 1e6] s",
        ),
        (
            Overrides {
                record_every: Some(0),
                ..Default::default()
            },
            "(command line): --record-every: 0 steps is out of range; allowed: [1, 1e9], integer steps",
        ),
    ];
    for (o, want) in cases {
        let e = with_overrides(s.clone(), &o).unwrap_err();
        assert_eq!(e.to_string(), want);
    }
    let e = load(std::path::Path::new("/nonexistent/x.toml")).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("/nonexistent/x.toml: (file): cannot read scene file: "),
        "{e}"
    );
}

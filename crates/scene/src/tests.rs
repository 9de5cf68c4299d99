//! Bad input: every rejected case names the file, the line, the field and the allowed range.

use super::*;
use linkbots_sim::scene::Wall;

pub(crate) const GOOD: &str = r#"
[integrator]
dt = 1e-3
duration = 2

[[linkbot]]
n = 7
theta_c = 20
alpha_s = 15
position = [0, -5]
heading = 90
"#;

fn err_of(text: &str) -> SceneError {
    match parse(text, "bad.toml", "bad") {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e,
    }
}

#[test]
fn good_scene_parses_in_radians() {
    let s = parse(GOOD, "good.toml", "good").expect("parses");
    assert_eq!(s.linkbots[0].n, 7);
    assert!((s.linkbots[0].theta_c - 20f64.to_radians()).abs() < 1e-15);
    assert!((s.linkbots[0].heading - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
}

#[test]
fn unknown_field_names_line_and_allowed() {
    let e = err_of(&GOOD.replace("alpha_s = 15", "alpha_z = 15"));
    let m = e.to_string();
    assert_eq!(e.line, Some(9), "{m}");
    assert!(
        m.starts_with("bad.toml:9: linkbot[0].alpha_z: unknown field"),
        "{m}"
    );
    assert!(m.contains("alpha_s"), "{m}");
}

#[test]
fn wrong_type() {
    let e = err_of(&GOOD.replace("theta_c = 20", "theta_c = \"twenty\""));
    assert_eq!(e.line, Some(8));
    assert!(
        e.to_string().contains("expected a number, found string"),
        "{e}"
    );
}

#[test]
fn even_and_small_n() {
    let e = err_of(&GOOD.replace("n = 7", "n = 6"));
    assert!(e.to_string().contains("odd"), "{e}");
    assert_eq!(e.line, Some(7));
    let e = err_of(&GOOD.replace("n = 7", "n = 1"));
    assert!(e.to_string().contains("allowed: [3, 31], integer"), "{e}");
}

#[test]
fn link_not_longer_than_bot() {
    let e = err_of(&GOOD.replace("n = 7", "n = 7\nl = 1.5"));
    assert!(
        e.to_string().contains("must exceed the bot diameter"),
        "{e}"
    );
    assert_eq!(e.field, "linkbot[0].l");
}

#[test]
fn angles_outside_0_180() {
    for bad in ["theta_c = 0", "theta_c = 181", "theta_c = -5"] {
        let e = err_of(&GOOD.replace("theta_c = 20", bad));
        assert!(e.to_string().contains("allowed: (0, 180] deg"), "{e}");
        assert_eq!(e.line, Some(8));
    }
}

#[test]
fn overlapping_initial_bots() {
    let text = format!("{GOOD}\n[[bot]]\nposition = [0, -5.5]\n");
    let e = err_of(&text);
    assert!(e.to_string().contains("overlap"), "{e}");
    assert!(e.line.is_some(), "{e}");
}

#[test]
fn dt_above_stability_limit_gives_the_limit() {
    let e = err_of(&GOOD.replace("dt = 1e-3", "dt = 0.02"));
    let m = e.to_string();
    assert!(
        m.contains("stability limit") && m.contains("must be below"),
        "{m}"
    );
    assert_eq!(e.line, Some(3));
    let paper = GOOD.replace("dt = 1e-3", "dt = 2e-3\nscheme = \"paper\"");
    let e = err_of(&paper);
    assert!(e.to_string().contains("1.1314e-3"), "{e}");
}

#[test]
fn syntax_error_has_a_line() {
    let e = err_of("[integrator\ndt = 1");
    assert_eq!(e.line, Some(1));
}

#[test]
fn missing_file_is_named() {
    let e = match load(Path::new("/nonexistent/scene.toml")) {
        Ok(_) => panic!("loaded a missing file"),
        Err(e) => e,
    };
    assert!(e.to_string().contains("/nonexistent/scene.toml"), "{e}");
}

#[test]
fn unknown_object_and_wall_forms() {
    let e = err_of(&format!(
        "{GOOD}\n[[object]]\nshape = \"star\"\nposition = [0, 10]\n"
    ));
    assert!(e.to_string().contains("allowed: disc, ellipse"), "{e}");
    let e = err_of(&format!("{GOOD}\n[[wall]]\nline = [[0,0],[1,1]]\n"));
    assert!(e.to_string().contains("unknown field `line`"), "{e}");
}

#[test]
fn gap_splits_a_segment() {
    let s = parse(
        &format!("{GOOD}\n[[wall]]\nsegment = [[-10, 0], [10, 0]]\ngap = 4.5\n"),
        "g.toml",
        "g",
    )
    .expect("parses");
    assert_eq!(
        s.walls,
        vec![
            Wall::Segment {
                a: [-10.0, 0.0],
                b: [-2.25, 0.0]
            },
            Wall::Segment {
                a: [2.25, 0.0],
                b: [10.0, 0.0]
            }
        ]
    );
    let e = err_of(&format!(
        "{GOOD}\n[[wall]]\nsegment = [[-10, 0], [10, 0]]\ngap = 4\ngap_at = 0.95\n"
    ));
    assert!(e.to_string().contains("does not fit"), "{e}");
}

#[test]
fn notch_onset_must_leave_aligned_joints_free() {
    let e = err_of(&format!("[physics]\nnotch_onset = 25\n{GOOD}"));
    assert!(e.to_string().contains("narrowest joint"), "{e}");
    assert_eq!(e.field, "physics.notch_onset");
}

#[test]
fn explicit_positions() {
    let text = GOOD.replace(
        "position = [0, -5]",
        "positions = [[-4.8, -6], [-3.2, -6], [-1.6, -6], [0, -5], [1.6, -6], [3.2, -6], [4.8, -6]]",
    );
    let s = parse(&text, "p.toml", "p").expect("parses");
    assert_eq!((s.linkbots[0].x, s.linkbots[0].y), (0.0, -5.0));
    let e = err_of(&GOOD.replace("position = [0, -5]", "positions = [[0, 0], [2, 0]]"));
    assert!(e.to_string().contains("2 points given, but n = 7"), "{e}");
}

#[test]
fn overlapping_bots_name_the_table_of_the_first_chain() {
    let e = err_of(&format!(
        "{GOOD}\n[[bot]]\nposition = [50, 50]\n\n[[bot]]\nposition = [50, 50.5]\n"
    ));
    assert_eq!(e.field, "bot[0].position", "{e}");
    assert!(
        matches!(*e.message, Problem::InitialOverlap { chain: 1, .. }),
        "{e}"
    );
    assert!(
        e.message
            .to_string()
            .starts_with("initial bots overlap: bot 0 of linkbot 1 and bot 0 of linkbot 2 overlap"),
        "{e}"
    );
    let e = err_of(&format!(
        "{GOOD}\n[[linkbot]]\nn = 3\nposition = [0, -5.5]\n"
    ));
    assert_eq!(e.field, "linkbot[0].position", "{e}");
    let e = err_of(&format!(
        "{GOOD}\n[[linkbot]]\nn = 3\nposition = [30, 0]\n\n[[wall]]\nsegment = [[25, 0], [35, 0]]\n"
    ));
    assert_eq!(e.field, "linkbot[1].position", "{e}");
    assert!(
        matches!(*e.message, Problem::InitialOverlap { chain: 1, .. }),
        "{e}"
    );
}

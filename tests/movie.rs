//! Movies checked by an independent decoder: `ffprobe` (Debian's ffmpeg) reads every MP4 and GIF
//! `linkbots movie` writes and reports its codec, size, frame count and duration, which must be
//! what the options ask for. A movie of a seed within the point's full tracks and the same seed
//! simulated again are the same bytes (one replay for `inspect`, `movie` and `view`). The viewer
//! command's page holds every run asked for and says what it dropped. Bad options get errors
//! naming the option and the allowed values.
//!
//! Without ffprobe the decoder checks print SKIP; under CI (env CI set) they fail instead.

mod common;

use common::{bin, fresh_dir, repo};
use std::path::Path;
use std::process::{Command, Output};

fn run(c: &mut Command) -> Output {
    let o = c.output().expect("runs");
    assert!(
        o.status.success(),
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn fails(c: &mut Command, says: &[&str]) {
    let o = c.output().expect("runs");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "should fail");
    assert!(!err.contains("panicked"), "{err}");
    for s in says {
        assert!(err.contains(s), "error {err:?} should say {s:?}");
    }
}

/// ffprobe's view of a file's first video stream: codec, width, height, decoded frames,
/// duration (s), or `None` without ffprobe (an error under CI).
fn probe(file: &Path) -> Option<(String, u32, u32, u32, f64)> {
    let have = Command::new("ffprobe").arg("-version").output().is_ok();
    if !have {
        assert!(
            std::env::var_os("CI").is_none(),
            "ffprobe missing under CI: bash scripts/setup-test-tools.sh"
        );
        eprintln!("SKIP ffprobe checks: ffprobe not installed");
        return None;
    }
    let o = run(Command::new("ffprobe")
        .args(["-v", "error", "-count_frames", "-select_streams", "v:0"])
        .args([
            "-show_entries",
            "stream=codec_name,width,height,nb_read_frames:format=duration",
            "-of",
            "default=noprint_wrappers=1",
        ])
        .arg(file));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    let get = |k: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(&format!("{k}=")))
            .unwrap_or_else(|| panic!("ffprobe gave no {k}: {text}"))
            .to_string()
    };
    Some((
        get("codec_name"),
        get("width").parse().expect("width"),
        get("height").parse().expect("height"),
        get("nb_read_frames").parse().expect("frames"),
        get("duration").parse().expect("duration"),
    ))
}

/// A 4 s run of the wall scene (one link-bot of 7 bots) as a run file.
fn run_file(dir: &Path) -> std::path::PathBuf {
    let out = dir.join("wall.h5");
    run(bin()
        .arg("simulate")
        .arg(repo("pipelines/scenes/wall.toml"))
        .args([
            "--seed",
            "3",
            "--duration",
            "4",
            "--record-every",
            "100",
            "--out",
        ])
        .arg(&out));
    out
}

#[test]
fn mp4_and_gif_decode_with_the_frames_asked_for() {
    let dir = fresh_dir("movie", "formats");
    let h5 = run_file(&dir);
    // 4 s of run at 2x is 2 s of video: 10 fps gives 21 frames (both ends).
    let mp4 = dir.join("wall.mp4");
    let o = run(bin()
        .arg("movie")
        .arg(&h5)
        .args([
            "--fps", "10", "--speed", "2", "--width", "320", "--height", "240", "--out",
        ])
        .arg(&mp4));
    assert!(String::from_utf8_lossy(&o.stdout).contains("21 frames"));
    if let Some((codec, w, h, frames, duration)) = probe(&mp4) {
        assert_eq!((codec.as_str(), w, h, frames), ("h264", 320, 240, 21));
        assert!((duration - 2.1).abs() < 0.06, "duration {duration}");
    }
    let gif = dir.join("wall.gif");
    run(bin()
        .arg("movie")
        .arg(&h5)
        .args([
            "--fps", "10", "--speed", "2", "--width", "200", "--height", "150", "--out",
        ])
        .arg(&gif));
    if let Some((codec, w, h, frames, _)) = probe(&gif) {
        assert_eq!((codec.as_str(), w, h, frames), ("gif", 200, 150, 21));
    }
}

#[test]
fn recorded_and_resimulated_seeds_make_the_same_movie() {
    let dir = fresh_dir("movie", "ensemble");
    let sweep = dir.join("sweep.toml");
    std::fs::write(
        &sweep,
        format!(
            "scene = {:?}\nseeds = 3\nbase_seed = 5\nduration = 2.0\nrecord_every = 50\nfull_tracks = 1\n[grid]\nlinkbot.0.theta_c = [40]\n",
            repo("pipelines/scenes/wall.toml").display().to_string()
        ),
    )
    .expect("sweep");
    let ens = dir.join("ens");
    run(bin()
        .args(["ensemble", "run"])
        .arg(&sweep)
        .arg("--out")
        .arg(&ens));
    let movie = |name: &str, extra: &[&str]| {
        let out = dir.join(name);
        let o = run(bin()
            .arg("movie")
            .arg(&ens)
            .args([
                "--point", "0", "--fps", "5", "--width", "160", "--height", "120",
            ])
            .args(extra)
            .arg("--out")
            .arg(&out));
        (
            std::fs::read(&out).expect("movie"),
            String::from_utf8_lossy(&o.stdout).into_owned(),
        )
    };
    let (recorded, said) = movie("rec.mp4", &["--seed", "0"]);
    assert!(said.contains("recorded"), "{said}");
    let (again, said) = movie("again.mp4", &["--seed", "0", "--resimulate"]);
    assert!(said.contains("simulated again"), "{said}");
    assert_eq!(recorded, again, "one run, one movie");
    // Seed 2 is beyond full_tracks = 1: simulated again, shown beside seed 0.
    let (both, said) = movie("both.mp4", &["--seed", "0", "--seed", "2"]);
    assert!(said.contains("seeds 2 simulated again"), "{said}");
    assert_ne!(both, recorded);

    let page = dir.join("view.html");
    let o = run(bin()
        .arg("view")
        .arg(&ens)
        .args([
            "--point",
            "0",
            "--seed",
            "0",
            "--seed",
            "1",
            "--max-frames",
            "10",
            "--out",
        ])
        .arg(&page));
    let said = String::from_utf8_lossy(&o.stdout);
    // 2 s at 50 steps a frame: 41 frames, decimated to every 5th (9 frames with the last).
    assert!(
        said.contains("2 runs") && said.contains("9 of 41 frames"),
        "{said}"
    );
    let html = std::fs::read_to_string(&page).expect("page");
    assert!(html.contains("point 0, seed 1") && !html.contains("http"));
}

#[test]
fn bad_options_are_named() {
    let dir = fresh_dir("movie", "bad");
    let h5 = run_file(&dir);
    fails(
        bin()
            .arg("movie")
            .arg(&h5)
            .arg("--out")
            .arg(dir.join("a.avi")),
        &["a.avi", ".mp4", ".gif"],
    );
    fails(
        bin()
            .arg("movie")
            .arg(&h5)
            .args(["--speed", "0", "--out"])
            .arg(dir.join("a.mp4")),
        &["--speed", "allowed"],
    );
    fails(
        bin()
            .arg("movie")
            .arg(&h5)
            .args(["--width", "321", "--height", "240", "--out"])
            .arg(dir.join("a.mp4")),
        &["321", "even"],
    );
    fails(
        bin()
            .arg("movie")
            .arg(&h5)
            .args(["--seed", "1", "--out"])
            .arg(dir.join("a.mp4")),
        &["--seed", "ensemble directory"],
    );
    fails(
        bin()
            .arg("view")
            .arg(&dir)
            .arg("--out")
            .arg(dir.join("v.html")),
        &["--point"],
    );
    fails(
        bin()
            .arg("movie")
            .arg(dir.join("missing.h5"))
            .arg("--out")
            .arg(dir.join("a.mp4")),
        &["missing.h5", "no such"],
    );
}

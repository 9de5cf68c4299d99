//! The export writers round-tripped: a run of the shipped multicomponent scene (two chains and a
//! disc) with every coordinate taken from the fuzzer's bytes (any f64: NaN, infinities,
//! subnormals, 1e300), written as GSD, XYZ and CSV, and read back by the readers below (the GSD
//! 2.x file layer as `gsd.fl` reads it; XYZ and CSV as ASE and polars read numbers). What comes
//! back must be exactly what was written: XYZ and CSV the f64 values bit for bit, GSD their
//! float32 rounding, in both cases only the frames before the first non-finite one.

use linkbots_formats::export::{Exported, Format, encode};
use linkbots_formats::replay::{FullRun, Source};
use linkbots_sim::Scene;
use std::sync::OnceLock;

fn scene() -> &'static Scene {
    static SCENE: OnceLock<Scene> = OnceLock::new();
    SCENE.get_or_init(|| {
        let path = crate::repo().join("pipelines/scenes/multicomponent.toml");
        match linkbots_scene::load(&path) {
            Ok(s) => s.scene,
            Err(e) => panic!("the export target's scene: {e}"),
        }
    })
}

/// The run the bytes describe: 1 to 4 frames, then little-endian f64s in frame order (bots'
/// x, y, heading, then objects' x, y, angle); missing bytes read as zeros.
fn run_of(data: &[u8]) -> FullRun {
    let scene = scene().clone();
    let (bots, objects) = (scene.bot_count(), scene.objects.len());
    let frames = 1 + usize::from(data.first().copied().unwrap_or(0) % 4);
    let mut words = data.get(1..).unwrap_or(&[]).chunks(8).map(|c| {
        let mut b = [0u8; 8];
        b[..c.len()].copy_from_slice(c);
        f64::from_le_bytes(b)
    });
    let mut next = || words.next().unwrap_or(0.0);
    let mut run = FullRun {
        scene,
        seed: 0,
        time: (0..frames).map(|f| f as f64 * 0.02).collect(),
        bots: Vec::new(),
        heading: Vec::new(),
        objects: Vec::new(),
        source: Source::Resimulated,
    };
    for _ in 0..frames {
        let mut b = Vec::with_capacity(bots);
        let mut h = Vec::with_capacity(bots);
        for _ in 0..bots {
            b.push([next(), next()]);
            h.push(next());
        }
        run.bots.push(b);
        run.heading.push(h);
        run.objects
            .push((0..objects).map(|_| [next(), next(), next()]).collect());
    }
    run
}

/// Particle `i` of frame `f` as the formats order them (bots, then objects).
fn pose(run: &FullRun, f: usize, i: usize) -> [f64; 3] {
    let bots = run.bots[f].len();
    if i < bots {
        let [x, y] = run.bots[f][i];
        [x, y, run.heading[f][i]]
    } else {
        run.objects[f][i - bots]
    }
}

fn finite_prefix(run: &FullRun) -> usize {
    (0..run.frames())
        .position(|f| {
            (0..run.bots[f].len() + run.objects[f].len())
                .any(|i| pose(run, f, i).iter().any(|v| !v.is_finite()))
        })
        .unwrap_or(run.frames())
}

/// The target.
pub fn round_trip(data: &[u8]) {
    let run = run_of(data);
    let finite = finite_prefix(&run);
    for format in [Format::Gsd, Format::Xyz, Format::Csv] {
        match encode(&run, format) {
            Ok((bytes, e)) => {
                assert_eq!(e.frames, finite, "{format:?}: frames written");
                match format {
                    Format::Gsd => gsd_matches(&bytes, &run, &e),
                    Format::Xyz => xyz_matches(&bytes, &run, &e),
                    Format::Csv => csv_matches(&bytes, &run, &e),
                }
            }
            Err(m) => {
                let range = format == Format::Gsd && m.contains("float32 range");
                assert!(
                    finite == 0 || range,
                    "{format:?} refused a run with {finite} finite frames: {m}"
                );
            }
        }
    }
}

fn num(s: &str) -> f64 {
    match s.parse::<f64>() {
        Ok(v) => v,
        Err(e) => panic!("not a number: {s:?}: {e}"),
    }
}

fn same(a: f64, b: f64, what: &str) {
    assert!(
        a.to_bits() == b.to_bits(),
        "{what}: wrote {b:?}, read {a:?}"
    );
}

fn xyz_matches(bytes: &[u8], run: &FullRun, e: &Exported) {
    let text = std::str::from_utf8(bytes).expect("XYZ is UTF-8");
    let mut lines = text.lines();
    let n = e.bots + e.objects;
    for f in 0..e.frames {
        let count: usize = lines.next().expect("count line").parse().expect("count");
        assert_eq!(count, n, "frame {f}: particle count");
        let comment = lines.next().expect("comment line");
        let time = comment
            .split(' ')
            .find_map(|kv| kv.strip_prefix("Time="))
            .expect("Time=");
        same(num(time), run.time[f], "time");
        for i in 0..n {
            let cols: Vec<&str> = lines.next().expect("particle line").split(' ').collect();
            assert_eq!(cols.len(), 6, "frame {f}, particle {i}: {cols:?}");
            let [x, y, a] = pose(run, f, i);
            same(num(cols[1]), x, "x");
            same(num(cols[2]), y, "y");
            same(num(cols[4]), a, "heading");
        }
    }
    assert!(lines.next().is_none(), "XYZ: lines after the last frame");
}

fn csv_matches(bytes: &[u8], run: &FullRun, e: &Exported) {
    let text = std::str::from_utf8(bytes).expect("CSV is UTF-8");
    let mut lines = text.lines().skip(1);
    for f in 0..e.frames {
        for i in 0..e.bots + e.objects {
            let cols: Vec<&str> = lines.next().expect("row").split(',').collect();
            assert_eq!(cols.len(), 7, "{cols:?}");
            let [x, y, a] = pose(run, f, i);
            same(num(cols[4]), x, "x");
            same(num(cols[5]), y, "y");
            same(num(cols[6]), a, "heading");
        }
    }
    assert!(lines.next().is_none(), "CSV: rows after the last frame");
}

fn le<const N: usize>(b: &[u8], at: usize) -> [u8; N] {
    match b.get(at..at + N) {
        Some(s) => s.try_into().unwrap_or([0; N]),
        None => panic!("GSD: {N} bytes at {at} beyond the file's {}", b.len()),
    }
}

/// The GSD 2.x file layer read as `gsd.fl` does: header, name list, index, chunks.
fn gsd_matches(bytes: &[u8], run: &FullRun, e: &Exported) {
    let u64_at = |at: usize| u64::from_le_bytes(le(bytes, at)) as usize;
    assert_eq!(u64_at(0), 0x65DF_65DF_65DF_65DF, "GSD magic");
    let (index_at, entries, names_at, blocks) = (u64_at(8), u64_at(16), u64_at(24), u64_at(32));
    assert_eq!(
        u32::from_le_bytes(le(bytes, 44)),
        2 << 16 | 1,
        "file layer 2.1"
    );
    let names: Vec<String> = bytes[names_at..names_at + 64 * blocks]
        .split(|&b| b == 0)
        .take_while(|n| !n.is_empty())
        .map(|n| String::from_utf8_lossy(n).into_owned())
        .collect();
    let n = e.bots + e.objects;
    let mut frames = 0;
    let mut positions = 0;
    for k in 0..entries {
        let at = index_at + 32 * k;
        let location = u64_at(at + 16);
        if location == 0 {
            break;
        }
        let (frame, rows) = (u64_at(at), u64_at(at + 8));
        let cols = u32::from_le_bytes(le(bytes, at + 24)) as usize;
        let id = u16::from_le_bytes(le(bytes, at + 28)) as usize;
        let ty = bytes[at + 30];
        frames = frames.max(frame + 1);
        if names[id] == "particles/position" {
            assert_eq!((rows, cols, ty), (n, 3, 9), "position chunk shape");
            for i in 0..n {
                let [x, y, _] = pose(run, frame, i);
                for (c, v) in [x, y, 0.0].into_iter().enumerate() {
                    let got = f32::from_le_bytes(le(bytes, location + 4 * (3 * i + c)));
                    assert!(got.is_finite(), "frame {frame}, particle {i}: {got}");
                    assert_eq!(
                        got.to_bits(),
                        (v as f32).to_bits(),
                        "frame {frame} particle {i}"
                    );
                }
            }
            positions += 1;
        }
    }
    assert_eq!((frames, positions), (e.frames, e.frames), "GSD frames");
}

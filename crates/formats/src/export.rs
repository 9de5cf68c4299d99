//! One run in a format other tools read natively (`linkbots export RUN.h5|DIR [--point P --seed
//! K] --format gsd|xyz|csv --out FILE`) (`docs/data-format.md`, "Exports").
//!
//! Every format is a pure function of the run ([`FullRun`], read through
//! `crate::replay` like `inspect`, `movie` and `view`), so the same run exports to the
//! same bytes, whether it came from a run file, a point file's full tracks or a re-simulation.
//! Particles are the bots in scene order (chain after chain) and then the objects, the order of
//! the run file's `/particles/all`, with the same type numbering (`run_file::species`). A run that
//! failed has non-finite frames after its failure: they are not written (no format here has a
//! way to mark them that its readers would respect), and the command says how many it dropped.

use crate::gsd::{Builder, Chunk, Values};
use crate::replay::{FullRun, load_run, load_run_file};
use crate::write_atomic;
use linkbots_sim::scene::ObjectShape;
use std::fmt::Write as _;
use std::path::Path;

/// An export format.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Format {
    /// GSD 2.1 file layer, `hoomd` schema 1.4 (HOOMD-blue's format; MDAnalysis reads it too).
    Gsd,
    /// Extended XYZ (ASE's reference reader, and most others).
    Xyz,
    /// One row per particle and frame, the columns of `inspect --csv`.
    Csv,
}

/// What [`export`] wrote.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct Exported {
    /// Frames written (the finite ones).
    pub frames: usize,
    /// Frames of the run (more than `frames` where the run failed).
    pub run_frames: usize,
    /// Bots per frame.
    pub bots: usize,
    /// Objects per frame.
    pub objects: usize,
}

/// Exports one run (see [`load_input`] for `input`, `point`, `seed`, `resimulate`) as `format`
/// to `out`, atomically.
pub fn export(
    input: &Path,
    point: Option<usize>,
    seed: Option<u64>,
    resimulate: bool,
    format: Format,
    out: &Path,
) -> Result<Exported, String> {
    let run = load_input(input, point, seed, resimulate)?;
    let (bytes, exported) =
        encode(&run, format).map_err(|e| format!("{}: {e}", input.display()))?;
    write_atomic(out, &bytes)?;
    Ok(exported)
}

/// The bytes of `run` in `format`, and what they hold: the pure half of [`export`] (the fuzz
/// harness round-trips it through readers of each format). Refused: a run without a finite
/// frame, and (GSD) a coordinate beyond float32's range, which GSD would store as infinite.
pub fn encode(run: &FullRun, format: Format) -> Result<(Vec<u8>, Exported), String> {
    let frames =
        Frames::of(run).ok_or("the run has no finite frame: nothing to export".to_string())?;
    let bytes = match format {
        Format::Gsd => {
            frames.fits_f32(run)?;
            gsd_file(run, &frames)
        }
        Format::Xyz => xyz_text(run, &frames).into_bytes(),
        Format::Csv => csv_text(run, &frames).into_bytes(),
    };
    let exported = Exported {
        frames: frames.count,
        run_frames: run.frames(),
        bots: frames.bots,
        objects: frames.objects,
    };
    Ok((bytes, exported))
}

/// The run named on the command line: a run file, or (point, seed) of an ensemble directory.
/// The one place `RUN.h5|DIR [--point P --seed K]` is resolved, for any command that shows or
/// exports a run.
pub fn load_input(
    input: &Path,
    point: Option<usize>,
    seed: Option<u64>,
    resimulate: bool,
) -> Result<FullRun, String> {
    let shown = input.display();
    if input.is_dir() {
        let (Some(point), Some(seed)) = (point, seed) else {
            return Err(format!(
                "{shown}: a directory: name one run of an ensemble with --point P --seed K"
            ));
        };
        let file = input.join(format!("point-{point:04}.h5"));
        if !file.is_file() {
            return Err(format!(
                "{}: no such point file (point {point} of {shown})",
                file.display()
            ));
        }
        return load_run(&file, seed, resimulate).map_err(|e| e.to_string());
    }
    if !input.exists() {
        return Err(format!(
            "{shown}: no such file or directory (expected a run file or an ensemble directory)"
        ));
    }
    if point.is_some() || seed.is_some() || resimulate {
        return Err(format!(
            "{shown}: a file: --point, --seed and --resimulate apply to an ensemble directory only"
        ));
    }
    load_run_file(input).map_err(|e| {
        // A point file given directly is the likely mistake; say what to type instead.
        let point_file = linkbots_h5::H5Reader::open(input)
            .map(|r| r.attr("", "seed_count").is_ok())
            .unwrap_or(false);
        if point_file {
            format!(
                "{shown}: an ensemble point file, not a run file: export one of its runs with `linkbots export DIR --point P --seed K`"
            )
        } else {
            e.to_string()
        }
    })
}

/// What every format writes: the finite frames, and the particles' types and extent.
struct Frames {
    /// Frames written: those before the first with a non-finite value.
    count: usize,
    bots: usize,
    objects: usize,
    /// Type names (`bot`, then object kinds) and each particle's type.
    types: Vec<String>,
    typeid: Vec<u32>,
    /// Each particle's diameter (cm): d for a bot, twice the circumradius for an object.
    diameter: Vec<f64>,
    /// Half the sides of a box centred at the origin that holds every particle of every written
    /// frame with room for its size (cm).
    half: [f64; 2],
    /// Step of each frame.
    step: Vec<u64>,
}

impl Frames {
    /// `None` when not even frame 0 is finite.
    fn of(run: &FullRun) -> Option<Frames> {
        let (bots, objects) = (run.scene.bot_count(), run.scene.objects.len());
        let finite = |f: usize| {
            run.bots[f].iter().flatten().all(|v| v.is_finite())
                && run.heading[f].iter().all(|v| v.is_finite())
                && run.objects[f].iter().flatten().all(|v| v.is_finite())
        };
        let count = (0..run.frames())
            .position(|f| !finite(f))
            .unwrap_or(run.frames());
        if count == 0 {
            return None;
        }
        let (names, species) = crate::run_file::species(&run.scene);
        let d = run.scene.physics.d;
        let mut diameter = vec![d; bots];
        diameter.extend(run.scene.objects.iter().map(|o| {
            match &o.shape {
                ObjectShape::Disc { radius } => 2.0 * radius,
                ObjectShape::Polygon { vertices } => {
                    2.0 * vertices
                        .iter()
                        .map(|v| v[0].hypot(v[1]))
                        .fold(0.0, f64::max)
                }
            }
        }));
        let margin = diameter.iter().copied().fold(0.0, f64::max);
        let mut half = [0.0f64; 2];
        for f in 0..count {
            let objects = run.objects[f].iter().map(|o| [o[0], o[1]]);
            for p in run.bots[f].iter().copied().chain(objects) {
                half[0] = half[0].max(p[0].abs());
                half[1] = half[1].max(p[1].abs());
            }
        }
        let every = run.scene.integrator.record_every.max(1);
        Some(Frames {
            count,
            bots,
            objects,
            types: names,
            typeid: species.iter().map(|&s| s as u32).collect(),
            diameter,
            half: [half[0] + margin, half[1] + margin],
            step: (0..count as u64).map(|f| f * every).collect(),
        })
    }

    /// Particle `i` of frame `f`: x, y (cm) and orientation (rad; a bot's heading, an object's
    /// angle).
    fn pose(&self, run: &FullRun, f: usize, i: usize) -> [f64; 3] {
        if i < self.bots {
            let [x, y] = run.bots[f][i];
            [x, y, run.heading[f][i]]
        } else {
            run.objects[f][i - self.bots]
        }
    }

    fn particles(&self) -> usize {
        self.bots + self.objects
    }

    /// GSD stores positions, the box and diameters as float32: a finite value beyond its range
    /// would be written as infinite, so such a run is refused, naming the first one.
    fn fits_f32(&self, run: &FullRun) -> Result<(), String> {
        let fits = |v: f64| (v as f32).is_finite();
        if let Some(i) = self.diameter.iter().position(|&d| !fits(d)) {
            return Err(format!(
                "particle {i}'s diameter ({:?} cm) is beyond GSD's float32 range",
                self.diameter[i]
            ));
        }
        if !fits(2.0 * self.half[0]) || !fits(2.0 * self.half[1]) {
            let margin = self.diameter.iter().copied().fold(0.0, f64::max);
            for f in 0..self.count {
                for i in 0..self.particles() {
                    let [x, y, _] = self.pose(run, f, i);
                    if !fits(2.0 * (x.abs().max(y.abs()) + margin)) {
                        return Err(format!(
                            "frame {f}, particle {i} at ({x:?}, {y:?}) cm: beyond GSD's float32 range (GSD stores positions and the box as float32)"
                        ));
                    }
                }
            }
            return Err("the box is beyond GSD's float32 range".to_string());
        }
        Ok(())
    }
}

/// GSD, HOOMD schema: per frame `configuration/step`, `particles/position` (float, cm, z = 0),
/// `particles/orientation` (the rotation by the heading about z as a unit quaternion, w first)
/// and `log/linkbots/time_s`; in frame 0 also the attributes, which GSD readers carry to later
/// frames: `configuration/dimensions` = 2, `configuration/box`, `particles/N`, `types`,
/// `typeid` and `diameter`.
fn gsd_file(run: &FullRun, fr: &Frames) -> Vec<u8> {
    let n = fr.particles();
    let mut b = Builder::new(
        &format!("linkbots {}", linkbots_sim::VERSION),
        "hoomd",
        (1, 4),
    );
    let width = fr.types.iter().map(String::len).max().unwrap_or(0) + 1;
    let mut types = Vec::with_capacity(fr.types.len() * width);
    for t in &fr.types {
        types.extend_from_slice(t.as_bytes());
        types.resize(types.len() + width - t.len(), 0);
    }
    for f in 0..fr.count {
        let mut chunks = vec![Chunk {
            name: "configuration/step",
            n: 1,
            m: 1,
            values: Values::U64(vec![fr.step[f]]),
        }];
        if f == 0 {
            chunks.extend([
                Chunk {
                    name: "configuration/dimensions",
                    n: 1,
                    m: 1,
                    values: Values::U8(vec![2]),
                },
                Chunk {
                    name: "configuration/box",
                    n: 6,
                    m: 1,
                    values: Values::F32(vec![
                        (2.0 * fr.half[0]) as f32,
                        (2.0 * fr.half[1]) as f32,
                        0.0,
                        0.0,
                        0.0,
                        0.0,
                    ]),
                },
                Chunk {
                    name: "particles/N",
                    n: 1,
                    m: 1,
                    values: Values::U32(vec![n as u32]),
                },
                Chunk {
                    name: "particles/types",
                    n: fr.types.len() as u64,
                    m: width as u32,
                    values: Values::I8(types.clone()),
                },
                Chunk {
                    name: "particles/typeid",
                    n: n as u64,
                    m: 1,
                    values: Values::U32(fr.typeid.clone()),
                },
                Chunk {
                    name: "particles/diameter",
                    n: n as u64,
                    m: 1,
                    values: Values::F32(fr.diameter.iter().map(|&d| d as f32).collect()),
                },
            ]);
        }
        let (mut pos, mut quat) = (Vec::with_capacity(3 * n), Vec::with_capacity(4 * n));
        for i in 0..n {
            let [x, y, a] = fr.pose(run, f, i);
            pos.extend([x as f32, y as f32, 0.0]);
            let h = 0.5 * a;
            quat.extend([h.cos() as f32, 0.0, 0.0, h.sin() as f32]);
        }
        chunks.extend([
            Chunk {
                name: "particles/position",
                n: n as u64,
                m: 3,
                values: Values::F32(pos),
            },
            Chunk {
                name: "particles/orientation",
                n: n as u64,
                m: 4,
                values: Values::F32(quat),
            },
            Chunk {
                name: "log/linkbots/time_s",
                n: 1,
                m: 1,
                values: Values::F64(vec![run.time[f]]),
            },
        ]);
        b.frame(chunks);
    }
    b.finish()
}

/// Extended XYZ: per frame the particle count, then a comment line of key=value pairs
/// (`Lattice` = the GSD box with a height of one bot diameter, `Origin` its corner, `pbc`,
/// `Properties`, `Time` in s, `Step`, `length_unit`, `time_unit`), then one line per particle:
/// species `X`, x, y, z = 0 (cm), heading (rad) and kind (`bot` or the object's kind). The
/// species column is ASE's dummy element `X` because ASE reads that column as chemical symbols
/// and refuses other names; the type is in `kind`. Numbers are Rust's shortest round-trip form of
/// the f64 (`{:?}`: exponent form for very small or large values), so parsing them gives back
/// the run's values exactly.
fn xyz_text(run: &FullRun, fr: &Frames) -> String {
    let n = fr.particles();
    let (lx, ly, lz) = (2.0 * fr.half[0], 2.0 * fr.half[1], run.scene.physics.d);
    let mut s = String::new();
    for f in 0..fr.count {
        let _ = writeln!(s, "{n}");
        let _ = writeln!(
            s,
            "Lattice=\"{lx:?} 0 0 0 {ly:?} 0 0 0 {lz:?}\" Origin=\"{:?} {:?} {:?}\" pbc=\"F F F\" Properties=species:S:1:pos:R:3:heading:R:1:kind:S:1 Time={:?} Step={} length_unit=cm time_unit=s",
            -0.5 * lx,
            -0.5 * ly,
            -0.5 * lz,
            run.time[f],
            fr.step[f]
        );
        for i in 0..n {
            let [x, y, a] = fr.pose(run, f, i);
            let kind = &fr.types[fr.typeid[i] as usize];
            let _ = writeln!(s, "X {x:?} {y:?} 0 {a:?} {kind}");
        }
    }
    s
}

/// CSV with the columns of `inspect --csv` (frame, time_s, bot, chain, x_cm, y_cm,
/// heading_rad). Objects follow the bots of each frame as rows with `chain = -1`, `bot` numbering
/// on after the last bot (the particle index of the other formats) and `heading_rad` = the
/// object's angle. Numbers as in the XYZ export.
fn csv_text(run: &FullRun, fr: &Frames) -> String {
    let mut chain_of = Vec::with_capacity(fr.particles());
    for (c, ch) in run.scene.linkbots.iter().enumerate() {
        chain_of.extend(std::iter::repeat_n(c as i64, ch.n));
    }
    chain_of.resize(fr.particles(), -1);
    let mut s = String::from("frame,time_s,bot,chain,x_cm,y_cm,heading_rad\n");
    for f in 0..fr.count {
        for (i, chain) in chain_of.iter().enumerate() {
            let [x, y, a] = fr.pose(run, f, i);
            let _ = writeln!(s, "{f},{:?},{i},{chain},{x:?},{y:?},{a:?}", run.time[f]);
        }
    }
    s
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::replay::Source;

    /// A free bot whose run went non-finite after `finite` of 4 frames.
    fn failed_run(finite: usize) -> FullRun {
        let scene = linkbots_scene::parse(
            "[integrator]\ndt = 1e-3\nduration = 0.003\nrecord_every = 1\n[[bot]]\nposition = [1, 2]\nheading = 0\n",
            "t.toml",
            "t",
        )
        .unwrap();
        let ok = |f: usize| f < finite;
        FullRun {
            scene,
            seed: 0,
            time: vec![0.0, 1e-3, 2e-3, 3e-3],
            bots: (0..4)
                .map(|f| vec![if ok(f) { [1.0, 2.0] } else { [f64::NAN; 2] }])
                .collect(),
            heading: (0..4)
                .map(|f| vec![if ok(f) { 0.5 } else { f64::NAN }])
                .collect(),
            objects: vec![Vec::new(); 4],
            source: Source::Resimulated,
        }
    }

    /// The frames after a failure are left out of every format, so no NaN reaches a file; a run
    /// with no finite frame exports nothing.
    #[test]
    fn frames_after_a_failure_are_not_written() {
        let run = failed_run(2);
        let fr = Frames::of(&run).unwrap();
        assert_eq!((fr.count, fr.step.clone()), (2, vec![0, 1]));
        let csv = csv_text(&run, &fr);
        assert_eq!(csv.lines().count(), 1 + 2);
        let xyz = xyz_text(&run, &fr);
        assert_eq!(xyz.lines().count(), 2 * 3);
        for text in [&csv, &xyz] {
            assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
        }
        // Two frames of GSD: the last index entry belongs to frame 1.
        let gsd = gsd_file(&run, &fr);
        let u64_at = |at: usize| u64::from_le_bytes(gsd[at..at + 8].try_into().unwrap());
        let (index, allocated) = (u64_at(8) as usize, u64_at(16) as usize);
        assert_eq!(u64_at(index + (allocated - 2) * 32), 1);
        assert!(Frames::of(&failed_run(0)).is_none());
        assert_eq!(Frames::of(&failed_run(4)).unwrap().count, 4);
    }

    /// The box is centred at the origin and holds every particle with a bot diameter to spare;
    /// a heading becomes the quaternion of that rotation about z.
    #[test]
    fn box_and_orientation() {
        let run = failed_run(4);
        let fr = Frames::of(&run).unwrap();
        let d = run.scene.physics.d;
        assert_eq!(fr.half, [1.0 + d, 2.0 + d]);
        let xyz = xyz_text(&run, &fr);
        assert!(xyz.contains(&format!(
            "Lattice=\"{:?} 0 0 0 {:?} 0 0 0 {d:?}\"",
            2.0 * (1.0 + d),
            2.0 * (2.0 + d)
        )));
        assert!(xyz.contains("X 1.0 2.0 0 0.5 bot"), "{xyz}");
    }
}

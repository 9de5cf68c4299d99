//! The engine evaluator: a batch is one generated sweep per scene (one `[[point]]` per design,
//! `seeds` seeds, the batch's engine seed), run by the ensemble runner into
//! `DIR/batches/KEY/SCENE/`, analysed point by point by the analysis crate, and counted with the
//! claims' statements. The tally is written to `DIR/batches/KEY-FINGERPRINT.tally` (write, then
//! rename; the fingerprint is of the goal text and the batch) and
//! the batch's point files are removed: a killed search resumes from the tallies it has and the
//! ensemble blocks it had written, and never mixes a batch with another goal's.

use crate::error::{Error, io};
use crate::goal::{Goal, Objective};
use crate::search::{Batch, Count, Evaluator, Moments, Tally};
use linkbots_analysis::analyze::{V, analyze_point};
use linkbots_tables::Cell;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use toml::{Table, Value};

/// Runs a goal's batches with the engine.
pub struct Engine<'a> {
    goal: &'a Goal,
    dir: PathBuf,
    threads: Option<usize>,
    costs: BTreeMap<usize, Option<u64>>,
    on_line: &'a (dyn Fn(&str) + Sync),
}

impl<'a> Engine<'a> {
    /// An evaluator writing under `dir`, with `threads` worker threads (`None`: all cores);
    /// `on_line` gets one progress line per batch.
    pub fn new(
        goal: &'a Goal,
        dir: &Path,
        threads: Option<usize>,
        on_line: &'a (dyn Fn(&str) + Sync),
    ) -> Engine<'a> {
        Engine {
            goal,
            dir: dir.to_path_buf(),
            threads,
            costs: BTreeMap::new(),
            on_line,
        }
    }

    /// The sweep text of one scene of a batch.
    fn sweep_text(&self, scene: usize, batch: &Batch) -> Result<String, Error> {
        let sc = &self.goal.scenes[scene];
        let abs =
            std::fs::canonicalize(&sc.file).map_err(io(&sc.file, "reading the scene file"))?;
        let mut root = Table::new();
        root.insert(
            "description".into(),
            Value::String(format!("design {}: {}", batch.key, sc.name)),
        );
        root.insert("scene".into(), Value::String(abs.display().to_string()));
        root.insert("seeds".into(), Value::Integer(batch.seeds as i64));
        root.insert("base_seed".into(), Value::Integer(batch.base_seed as i64));
        root.insert("duration".into(), Value::Float(sc.duration));
        root.insert(
            "record_every".into(),
            Value::Integer(sc.record_every as i64),
        );
        root.insert("full_tracks".into(), Value::Integer(0));
        if let Some(e) = &sc.events {
            root.insert("events".into(), Value::Table(e.clone()));
        }
        let points = batch
            .designs
            .iter()
            .map(|&d| {
                let mut t = Table::new();
                t.insert("name".into(), Value::String(format!("d{d}")));
                for (k, v) in sc.set.iter().cloned().chain(self.goal.space.values(d)) {
                    t.insert(k, v);
                }
                Value::Table(t)
            })
            .collect();
        root.insert("point".into(), Value::Array(points));
        Ok(root.to_string())
    }

    /// The fingerprint a batch's tally carries: the goal text and the batch.
    fn fingerprint(&self, batch: &Batch) -> String {
        let mut h = linkbots_fingerprint::Hasher::new();
        h.write(self.goal.text.as_bytes());
        h.write(
            format!(
                "\0{}\0{}\0{}\0{:?}",
                batch.key, batch.base_seed, batch.seeds, batch.designs
            )
            .as_bytes(),
        );
        h.hex()
    }
}

/// A run's value as the claims read it from runs.csv: a non-finite float is null there.
fn cell(v: &V) -> Cell<'_> {
    match v {
        V::F(x) if x.is_finite() => Cell::Float(*x),
        V::F(_) => Cell::Null,
        V::I(i) => Cell::Int(*i),
        V::S(s) => Cell::Text(s),
    }
}

impl Evaluator for Engine<'_> {
    fn cost_per_seed(&mut self, design: usize) -> Result<Option<u64>, Error> {
        if let Some(&c) = self.costs.get(&design) {
            return Ok(c);
        }
        let probe = Batch {
            key: "cost".into(),
            base_seed: 0,
            seeds: 1,
            designs: vec![design],
        };
        let mut c = 0;
        for s in 0..self.goal.scenes.len() {
            let text = self.sweep_text(s, &probe)?;
            let sweep = match linkbots_ensemble::sweep::parse(&text, &self.goal.file, None) {
                Ok(s) => s,
                // The design as a whole is not a valid scene (bots that overlap at the start).
                Err(linkbots_ensemble::Error::Rejected { field, .. })
                    if field.starts_with("point ") =>
                {
                    self.costs.insert(design, None);
                    return Ok(None);
                }
                // One value alone is out of the scene's range: the goal's mistake, named.
                Err(e @ linkbots_ensemble::Error::Rejected { .. }) => {
                    return Err(Error::Goal {
                        file: self.goal.file.clone(),
                        field: format!("space or scene[{s}].set"),
                        problem: e.to_string(),
                    });
                }
                Err(e) => return Err(e.into()),
            };
            for p in &sweep.points {
                let (plan, _) = linkbots_ensemble::record::plan_point(p);
                c += plan.steps * plan.topo.bots as u64;
            }
        }
        self.costs.insert(design, Some(c));
        Ok(Some(c))
    }

    fn run(&mut self, batch: &Batch) -> Result<Vec<Tally>, Error> {
        // The fingerprint is in the names: a rerun with another budget shares every batch it
        // makes the same decisions for, and never meets another batch's file under its key.
        let bdir = self.dir.join("batches");
        let fp = self.fingerprint(batch);
        let name = format!("{}-{fp}", batch.key);
        let tally_path = bdir.join(format!("{name}.tally"));
        if tally_path.exists() {
            return read_tally(&tally_path, &fp, batch, self.goal.targets.len());
        }
        let g = self.goal;
        let mut tallies = vec![Tally::empty(g.targets.len()); batch.designs.len()];
        let started = std::time::Instant::now();
        let mut steps = 0u64;
        for (s, sc) in g.scenes.iter().enumerate() {
            let dir = bdir.join(&name).join(&sc.name);
            std::fs::create_dir_all(&dir).map_err(io(&dir, "creating the batch directory"))?;
            let text = self.sweep_text(s, batch)?;
            let file = dir.join("sweep.toml");
            std::fs::write(&file, &text).map_err(io(&file, "writing the batch's sweep"))?;
            let sweep = linkbots_ensemble::sweep::parse(&text, &file, None)?;
            let opts = linkbots_ensemble::Options {
                threads: self.threads,
                ..Default::default()
            };
            let sum = linkbots_ensemble::run(&sweep, &dir, &opts, &|_| {})?;
            steps += sum.bot_steps;
            let targets: Vec<usize> = (0..g.targets.len())
                .filter(|&j| g.targets[j].scene == s)
                .collect();
            let mean = match &g.objective {
                Objective::Mean {
                    scene,
                    column,
                    among,
                } if *scene == s => Some((column, among)),
                _ => None,
            };
            for (p, t) in tallies.iter_mut().enumerate() {
                let pd =
                    linkbots_analysis::point::load(&linkbots_ensemble::store::point_path(&dir, p))?;
                let out = analyze_point(&pd, &linkbots_analysis::Options::default())?;
                for row in &out.runs {
                    let cells: BTreeMap<&str, Cell> =
                        row.iter().map(|(k, v)| (k.as_str(), cell(v))).collect();
                    let get = |c: &str| cells.get(c).copied().unwrap_or(Cell::Null);
                    for &j in &targets {
                        let st = &g.targets[j].statement;
                        let (among, hit) = st.classify(get);
                        let c: &mut Count = &mut t.targets[j];
                        // A mean target counts the runs with a finite value of its column.
                        if let Some(column) = &g.targets[j].mean {
                            let x = get(column).num();
                            if among && x.is_finite() {
                                c.among += 1;
                                c.moments.add(x);
                            }
                            continue;
                        }
                        if among {
                            c.among += 1;
                            c.hits += hit as u64;
                            if let [one] = st.event.as_slice() {
                                *c.cells.entry(get(&one.column).to_string()).or_default() += 1;
                            }
                        }
                    }
                    if let Some((column, among)) = mean
                        && among.iter().all(|c| c.holds(get(&c.column)))
                        && get(column).num().is_finite()
                    {
                        let x = get(column).num();
                        t.moments.add(x);
                    }
                }
            }
        }
        write_tally(&tally_path, &fp, batch, &tallies)?;
        let _ = std::fs::remove_dir_all(bdir.join(&name));
        (self.on_line)(&format!(
            "batch {}: {} designs x {} seeds, {:.3e} bot-steps in {:.1} s",
            batch.key,
            batch.designs.len(),
            batch.seeds,
            steps as f64,
            started.elapsed().as_secs_f64()
        ));
        Ok(tallies)
    }
}

/// Writes a tally file: a header with the fingerprint, then one line per design and target
/// (`d J among A hits H cells v=c;v=c`) and one per design's moments (`m D n sum sum2`).
fn write_tally(path: &Path, fp: &str, batch: &Batch, tallies: &[Tally]) -> Result<(), Error> {
    let mut s = format!("linkbots design tally {fp}\n");
    for (&d, t) in batch.designs.iter().zip(tallies) {
        for (j, c) in t.targets.iter().enumerate() {
            let cells: Vec<String> = c.cells.iter().map(|(k, v)| format!("{k}={v}")).collect();
            let _ = writeln!(s, "t {d} {j} {} {} {}", c.among, c.hits, cells.join(";"));
            if c.moments.n > 0 {
                let m = c.moments;
                let _ = writeln!(s, "v {d} {j} {} {:?} {:?}", m.n, m.sum, m.sum2);
            }
        }
        let m: Moments = t.moments;
        let _ = writeln!(s, "m {d} {} {:?} {:?}", m.n, m.sum, m.sum2);
    }
    let part = path.with_extension("tally.partial");
    std::fs::write(&part, s).map_err(io(&part, "writing the batch tally"))?;
    std::fs::rename(&part, path).map_err(io(path, "renaming the batch tally"))
}

fn read_tally(path: &Path, fp: &str, batch: &Batch, targets: usize) -> Result<Vec<Tally>, Error> {
    let bad = |problem: String| Error::Tally {
        path: path.to_path_buf(),
        problem,
    };
    let text = std::fs::read_to_string(path).map_err(io(path, "reading the batch tally"))?;
    let mut lines = text.lines();
    if lines.next() != Some(&format!("linkbots design tally {fp}")) {
        return Err(bad(
            "written for another goal file or batch (fingerprint differs)".into(),
        ));
    }
    let mut out = vec![Tally::empty(targets); batch.designs.len()];
    // Every (design, target) line and every design's moments line exactly once.
    let mut seen_t = vec![vec![false; targets]; batch.designs.len()];
    let mut seen_m = vec![false; batch.designs.len()];
    let slot = |d: &str| -> Result<usize, Error> {
        let d: usize = d
            .parse()
            .map_err(|_| bad(format!("bad design number {d}")))?;
        batch
            .designs
            .iter()
            .position(|&x| x == d)
            .ok_or_else(|| bad(format!("design {d} is not in this batch")))
    };
    for line in lines {
        let f: Vec<&str> = line.splitn(6, ' ').collect();
        let num = |s: &str| {
            s.parse::<u64>()
                .map_err(|_| bad(format!("bad count in \"{line}\"")))
        };
        match f.as_slice() {
            ["t", d, j, among, hits, cells] => {
                let i = slot(d)?;
                let j: usize = j
                    .parse()
                    .map_err(|_| bad(format!("bad target in \"{line}\"")))?;
                let c = out[i]
                    .targets
                    .get_mut(j)
                    .ok_or_else(|| bad(format!("target {j} out of range")))?;
                if std::mem::replace(&mut seen_t[i][j], true) {
                    return Err(bad(format!("design {d} target {j} is given twice")));
                }
                c.among = num(among)?;
                c.hits = num(hits)?;
                if c.hits > c.among || c.among > batch.seeds {
                    return Err(bad(format!(
                        "impossible counts in \"{line}\" (hits <= among <= {} seeds)",
                        batch.seeds
                    )));
                }
                for kv in cells.split(';').filter(|x| !x.is_empty()) {
                    let (k, v) = kv
                        .rsplit_once('=')
                        .ok_or_else(|| bad(format!("bad cell count {kv}")))?;
                    c.cells.insert(k.to_string(), num(v)?);
                }
            }
            // A mean target's values (only where it has some).
            ["v", d, j, n, sum, sum2] => {
                let i = slot(d)?;
                let j: usize = j
                    .parse()
                    .map_err(|_| bad(format!("bad target in \"{line}\"")))?;
                let fl = |s: &str| {
                    s.parse::<f64>()
                        .map_err(|_| bad(format!("bad number in \"{line}\"")))
                };
                let c = out[i]
                    .targets
                    .get_mut(j)
                    .ok_or_else(|| bad(format!("target {j} out of range")))?;
                if c.moments.n > 0 {
                    return Err(bad(format!(
                        "design {d} target {j}'s values are given twice"
                    )));
                }
                c.moments = Moments {
                    n: num(n)?,
                    sum: fl(sum)?,
                    sum2: fl(sum2)?,
                };
            }
            ["m", d, n, sum, sum2] => {
                let i = slot(d)?;
                if std::mem::replace(&mut seen_m[i], true) {
                    return Err(bad(format!("design {d}'s moments are given twice")));
                }
                let fl = |s: &str| {
                    s.parse::<f64>()
                        .map_err(|_| bad(format!("bad number in \"{line}\"")))
                };
                out[i].moments = Moments {
                    n: num(n)?,
                    sum: fl(sum)?,
                    sum2: fl(sum2)?,
                };
            }
            _ => return Err(bad(format!("unreadable line \"{line}\""))),
        }
    }
    if seen_m.iter().any(|s| !s) || seen_t.iter().flatten().any(|s| !s) {
        return Err(bad(
            "some designs or targets are missing (a truncated file)".into(),
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tallies_round_trip_and_refuse_another_batch() {
        let dir =
            std::env::temp_dir().join(format!("linkbots-design-tally-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let path = dir.join("b.tally");
        let batch = Batch {
            key: "r001-n16".into(),
            base_seed: 7,
            seeds: 16,
            designs: vec![3, 9],
        };
        let mut t = Tally::empty(2);
        t.targets[0] = Count {
            among: 15,
            hits: 4,
            cells: [("blocked".to_string(), 4), ("slid away".to_string(), 11)].into(),
            moments: Moments::default(),
        };
        // A mean target's values travel as a `v` line.
        t.targets[1].among = 2;
        t.targets[1].moments.add(2.5);
        t.targets[1].moments.add(0.1);
        t.moments.add(0.1);
        t.moments.add(1.0 / 3.0);
        let tallies = vec![t, Tally::empty(2)];
        write_tally(&path, "abc", &batch, &tallies).expect("write");
        assert_eq!(read_tally(&path, "abc", &batch, 2).expect("read"), tallies);
        let e = read_tally(&path, "abd", &batch, 2).expect_err("other fingerprint");
        assert!(e.to_string().contains("delete it to recompute"), "{e}");
        let full = std::fs::read_to_string(&path).expect("read");
        let cut: String = full.lines().take(3).map(|l| format!("{l}\n")).collect();
        std::fs::write(&path, cut).expect("truncate");
        let e = read_tally(&path, "abc", &batch, 2).expect_err("truncated");
        assert!(e.to_string().contains("missing"), "{e}");
        std::fs::write(&path, full.replace("t 3 0 15 4", "t 3 0 15 16")).expect("edit");
        let e = read_tally(&path, "abc", &batch, 2).expect_err("hits above among");
        assert!(e.to_string().contains("impossible counts"), "{e}");
        std::fs::write(&path, "linkbots design tally abc\nt 4 0 1 1 \n").expect("edit");
        let e = read_tally(&path, "abc", &batch, 2).expect_err("design not in batch");
        assert!(
            e.to_string().contains("design 4 is not in this batch"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}

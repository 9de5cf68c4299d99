//! The report of a design run: `design.md` (the answer first, then how it was found),
//! `designs.csv` (every design of the space: what the search ran and concluded),
//! `certified.csv` (the fresh-seed numbers) and `design.png`/`.svg` (the explored points over
//! the two numeric parameters with the most values, coloured by what the search concluded, the certified
//! designs marked).

use crate::error::{Error, io};
use crate::goal::{Goal, Objective};
use crate::search::Status;
use crate::{Grid, Outcome, grid_answer};
use linkbots_claims::runs::Side;
use std::fmt::Write as _;
use std::path::Path;

fn write_file(path: &Path, text: &str) -> Result<(), Error> {
    let part = path.with_extension("partial");
    std::fs::write(&part, text).map_err(io(&part, "writing"))?;
    std::fs::rename(&part, path).map_err(io(path, "renaming"))
}

/// A target's estimate: the share of hits, or the mean (NaN without runs).
fn estimate(g: &crate::goal::Target, c: &crate::search::Count) -> f64 {
    crate::search::target_interval(g, c, 0.0).0
}

fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.4}")
    } else {
        String::new()
    }
}

fn side_word(s: Side) -> String {
    match s {
        Side::Above(t) => format!(">= {t}"),
        Side::Below(t) => format!("<= {t}"),
    }
}

fn objective_words(goal: &Goal) -> String {
    match &goal.objective {
        Objective::Margin => "the smallest margin over the targets (p - threshold for `above`, threshold - p for `below`)".into(),
        Objective::Probability(j) => format!("the probability of target `{}`", goal.targets[*j].id),
        Objective::Mean { scene, column, among } => format!(
            "the mean of `{column}` over the runs of scene `{}` with {}",
            goal.scenes[*scene].name,
            among.iter().map(|c| format!("`{}`", c.text())).collect::<Vec<_>>().join(", ")
        ),
    }
}

/// `designs.csv`.
pub fn designs_csv(goal: &Goal, o: &Outcome, grid: Option<&Grid>) -> String {
    let mut s = String::from("design");
    for p in &goal.space.params {
        let _ = write!(s, ",{}", p.path);
    }
    s.push_str(",status,seeds,rounds");
    for t in &goal.targets {
        let _ = write!(s, ",{0}_among,{0}_hits,{0}_p,{0}_lo,{0}_hi", t.id);
    }
    s.push_str(",objective,objective_lo,objective_hi");
    if grid.is_some() {
        for t in &goal.targets {
            let _ = write!(s, ",grid_{0}_among,grid_{0}_p", t.id);
        }
        s.push_str(",grid_objective");
    }
    s.push_str(",certified\n");
    for (d, r) in o.search.designs.iter().enumerate() {
        let _ = write!(s, "{d}");
        for (_, v) in goal.space.values(d) {
            let v = v.to_string().replace(',', ";");
            let _ = write!(s, ",{v}");
        }
        let rounds: Vec<String> = r.rounds.iter().map(|x| x.to_string()).collect();
        let _ = write!(s, ",{},{},{}", r.status.word(), r.seeds, rounds.join(" "));
        for (j, (g, c)) in goal.targets.iter().zip(&r.tally.targets).enumerate() {
            let (lo, hi) = r.bounds.get(j).copied().unwrap_or((f64::NAN, f64::NAN));
            let p = estimate(g, c);
            let _ = write!(
                s,
                ",{},{},{},{},{}",
                c.among,
                c.hits,
                num(p),
                num(lo),
                num(hi)
            );
        }
        let (e, lo, hi) = r.objective;
        let _ = write!(s, ",{},{},{}", num(e), num(lo), num(hi));
        if let Some(g) = grid {
            let t = &g.tallies[d];
            for (g, c) in goal.targets.iter().zip(&t.targets) {
                let _ = write!(s, ",{},{}", c.among, num(estimate(g, c)));
            }
            let obj = crate::search::objective_interval(goal, t, 0.0).0;
            let _ = write!(s, ",{}", num(obj));
        }
        let cert = o.certified.iter().find(|c| c.design == d);
        let _ = writeln!(
            s,
            ",{}",
            cert.map_or("", |c| if c.meets { "meets" } else { "fails" })
        );
    }
    s
}

/// `certified.csv`: one row per certified design and target.
pub fn certified_csv(goal: &Goal, o: &Outcome) -> String {
    let mut s = String::from(
        "design,label,paper,target,side,among,hits,p,bound,corrected_p,corrected_bound,meets,design_meets,design_meets_uncorrected,objective,objective_bound\n",
    );
    for c in &o.certified {
        for (g, b) in goal.targets.iter().zip(&c.targets) {
            let _ = writeln!(
                s,
                "{},\"{}\",{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                c.design,
                goal.space.label(c.design).replace('"', "'"),
                c.paper,
                g.id,
                side_word(g.side),
                b.among,
                b.hits,
                num(b.p),
                num(b.bound),
                b.corrected.map_or(String::new(), |x| num(x.0)),
                b.corrected.map_or(String::new(), |x| num(x.1)),
                b.meets,
                c.meets,
                c.meets_raw,
                num(c.objective.0),
                num(c.objective.1)
            );
        }
        if goal.targets.is_empty() {
            let _ = writeln!(
                s,
                "{},\"{}\",{},,,,,,,,,,{},{},{},{}",
                c.design,
                goal.space.label(c.design).replace('"', "'"),
                c.paper,
                c.meets,
                c.meets_raw,
                num(c.objective.0),
                num(c.objective.1)
            );
        }
    }
    s
}

/// `design.md`.
pub fn markdown(goal: &Goal, o: &Outcome, grid: Option<&Grid>) -> String {
    let s = &goal.settings;
    let conf = s.confidence * 100.0;
    let mut m = format!("# Design: {}\n\n", goal.description);
    let _ = writeln!(m, "Goal file: `{}`.\n", goal.file.display());
    m.push_str("## Answer\n\n");
    // Every bound the certification states at its level (targets, and a mean objective's).
    let family = ((1.0 - s.confidence) / o.certify_level).round() as usize;
    match o.answer() {
        Some(a) if goal.targets.is_empty() => {
            let _ = writeln!(
                m,
                "**{}** has the largest objective estimate of the {} design(s) certified on {} fresh seeds (each objective's one-sided bound at {conf:.0} % confidence, family-wise, {:.2e} each). The designs are not ranked with a certificate: compare the bounds.\n",
                goal.space.label(a.design),
                o.certified.len(),
                s.certify_seeds,
                o.certify_level
            );
        }
        Some(a) => {
            let _ = writeln!(
                m,
                "**{}** meets every target, certified on {} fresh seeds at {conf:.0} % confidence, family-wise over the {} bound(s) of {} certified design(s) (one-sided Clopper-Pearson at {:.2e} each).\n",
                goal.space.label(a.design),
                s.certify_seeds,
                family,
                o.certified.len(),
                o.certify_level
            );
        }
        None => {
            let not_run = o
                .search
                .designs
                .iter()
                .filter(|r| r.status == Status::NotRun)
                .count();
            let _ = writeln!(
                m,
                "**No design found meets every target.** None of the {} design(s) certified on {} fresh seeds has every bound on the required side at {conf:.0} % confidence (family-wise over {} bound(s)); the search excluded {} of the {} designs it ran, each at family-wise {conf:.0} % confidence, and did not run {} ({} ruled out by the surrogate, which is not a certificate; {} proposed but cut off by the budget).\n",
                o.certified.len(),
                s.certify_seeds,
                family,
                o.search
                    .designs
                    .iter()
                    .filter(|r| r.status == Status::Excluded)
                    .count(),
                o.search.designs.iter().filter(|r| r.seeds > 0).count(),
                not_run,
                not_run - o.search.cut_by_budget,
                o.search.cut_by_budget,
            );
        }
    }
    m.push_str("| design | ");
    for t in &goal.targets {
        let _ = write!(m, "{} ({}): p, bound | ", t.id, side_word(t.side));
    }
    m.push_str("objective, bound | meets |\n|---|");
    for _ in &goal.targets {
        m.push_str("---|");
    }
    m.push_str("---|---|\n");
    for c in &o.certified {
        let _ = write!(
            m,
            "| {}{} | ",
            goal.space.label(c.design),
            if c.paper { " (the paper's)" } else { "" }
        );
        for (g, b) in goal.targets.iter().zip(&c.targets) {
            if g.mean.is_some() {
                let _ = write!(m, "mean of {} = {:.3}, {:.3}", b.among, b.p, b.bound);
            } else {
                let _ = write!(m, "{} of {} = {:.3}, {:.3}", b.hits, b.among, b.p, b.bound);
            }
            if let Some((p, bd)) = b.corrected {
                let _ = write!(m, "; corrected {p:.3}, {bd:.3}");
            }
            m.push_str(" | ");
        }
        let _ = writeln!(
            m,
            "{:.3}, {:.3} | {} |",
            c.objective.0,
            c.objective.1,
            match (c.meets, c.meets_raw) {
                (true, _) => "yes",
                (false, true) => "uncorrected only",
                _ => "no",
            }
        );
    }
    m.push('\n');
    if o.answer().is_none()
        && let Some(r) = o.certified.iter().find(|c| c.meets_raw)
    {
        let _ = writeln!(
            m,
            "By the classifier's own labels, uncorrected, **{}** meets every target; the correction for classifier error (the claims layer's, from the labelled runs in the error model) widens its bounds past the thresholds, so it is not certified. More labelled runs of that classifier are what would certify it.\n",
            goal.space.label(r.design)
        );
    }
    if goal.paper.is_some() {
        m.push_str("The paper's design is certified with the same seeds and counted in the same family, so the two rows compare directly.\n\n");
    }
    m.push_str("## Targets and objective\n\n");
    for t in &goal.targets {
        let ev: Vec<String> = t
            .statement
            .event
            .iter()
            .map(|c| format!("`{}`", c.text()))
            .collect();
        let among: Vec<String> = t
            .statement
            .among
            .iter()
            .map(|c| format!("`{}`", c.text()))
            .collect();
        let _ = writeln!(
            m,
            "- `{}` (scene `{}`): {} among {}) {}. {}",
            t.id,
            goal.scenes[t.scene].name,
            match &t.mean {
                Some(col) => format!("mean(`{col}`"),
                None => format!("P({}", ev.join(" and ")),
            },
            among.join(" and "),
            side_word(t.side),
            t.why
        );
    }
    let _ = writeln!(m, "- Objective: maximise {}.", objective_words(goal));
    m.push('\n');
    m.push_str("## How it was found\n\n");
    let sr = &o.search;
    let run = sr.designs.iter().filter(|r| r.seeds > 0).count();
    let seeds: u64 = sr.designs.iter().map(|r| r.seeds).sum();
    let _ = writeln!(
        m,
        "- Space: {} designs ({}).",
        goal.space.len(),
        goal.space
            .params
            .iter()
            .map(|p| format!("{} x {}", p.values.len(), p.short()))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        m,
        "- Search: {} rounds, {run} designs run, {seeds} runs, {:.3e} bot-steps; stopped because {}.",
        sr.rounds.len(),
        sr.bot_steps as f64,
        match sr.stop {
            crate::search::Stop::Decided =>
                "every design was decided, at max_seeds, or ruled out by the surrogate",
            crate::search::Stop::Budget => {
                "the budget ran out (the part of the next round that fit was run, the rest was not)"
            }
        }
    );
    let _ = writeln!(
        m,
        "- Certification: {:.3e} bot-steps ({} designs x {} seeds; {:.3e} were reserved before the search).",
        o.certify_bot_steps as f64,
        o.certified.len(),
        s.certify_seeds,
        o.reserve as f64
    );
    let total = sr.bot_steps + o.certify_bot_steps;
    let _ = writeln!(
        m,
        "- Against the full grid at {} seeds per design ({:.3e} bot-steps, by arithmetic): {:.1} % of its cost.",
        crate::GRID_SEEDS,
        o.grid_cost as f64,
        100.0 * total as f64 / o.grid_cost.max(1) as f64
    );
    let counts = |st: Status| sr.designs.iter().filter(|r| r.status == st).count();
    let _ = writeln!(
        m,
        "- Conclusions: {} met, {} open, {} beaten, {} excluded, {} not run, {} invalid (the scene reader rejects them: bots that overlap at the start).",
        counts(Status::Met),
        counts(Status::Open),
        counts(Status::Beaten),
        counts(Status::Excluded),
        counts(Status::NotRun),
        counts(Status::Invalid)
    );
    let _ = writeln!(
        m,
        "- Racing level per test: {:.2e} (Wilson; {conf:.0} % split over designs x targets x looks).",
        sr.alpha_race
    );
    let _ = writeln!(
        m,
        "- Seeds: search rounds use engine seeds {} + 256 r + b, the certification {} and the reference grid {}: disjoint ranges.",
        crate::search::search_seed(s.seed, 0, 0),
        crate::search::certify_seed(s.seed),
        crate::search::grid_seed(s.seed)
    );
    m.push_str("\n| round | designs new | designs refined | bot-steps |\n|---|---|---|---|\n");
    for (i, r) in sr.rounds.iter().enumerate() {
        let _ = writeln!(
            m,
            "| {i} | {} | {} | {:.3e} |",
            r.new, r.refined, r.bot_steps as f64
        );
    }
    if let Some(g) = grid {
        let (feasible, tied) = grid_answer(goal, g);
        let best = tied.first().copied().unwrap_or(0);
        // Compared by the classifier's labels on both sides: the grid has point estimates of
        // the classifier's classes, not corrected ones.
        let ans = o.answer_uncorrected().map(|a| a.design);
        let same = ans.is_some() == feasible;
        let near = ans.map(|a| {
            tied.iter()
                .map(|&t| goal.space.steps(a, t))
                .min()
                .unwrap_or(usize::MAX)
        });
        let _ = writeln!(
            m,
            "\n## Against the full grid\n\nEvery design at {} seeds ({:.3e} bot-steps, measured in the same run): {} by point estimates of the classifier's labels; best design **{}**, with {} design(s) tied with it (95 % Wilson bounds overlapping the best's). The search's verdict by the same labels (uncorrected bounds) is **{}** ({}){}. The search and its certification used **{:.1} %** of the grid's bot-steps.\n",
            g.seeds,
            g.bot_steps as f64,
            if feasible { "feasible" } else { "infeasible" },
            goal.space.label(best),
            tied.len(),
            if same { "the same" } else { "different" },
            match ans {
                Some(a) => format!("answer {}", goal.space.label(a)),
                None => "no design".into(),
            },
            match near {
                Some(0) => ", one of the grid's tied best designs".to_string(),
                Some(1) => ", within one grid step of a tied best design".to_string(),
                Some(k) => format!(", {k} grid steps from the nearest tied best design"),
                None => String::new(),
            },
            100.0 * total as f64 / g.bot_steps.max(1) as f64
        );
    }
    m.push_str("\n## Files\n\n- `designs.csv`: every design of the space, what the search ran and concluded.\n- `certified.csv`: the certification's counts and bounds.\n- `design.png`, `design.svg`: the explored designs over the two numeric parameters with the most values.\n- `batches/`: one tally per batch, `KEY-FINGERPRINT.tally` (what a resumed run reads instead of rerunning).\n\nThe method, its guarantees and their limits: docs/design.md.\n");
    m
}

/// The figure: one cell per pair of values of the two numeric parameters with the most
/// values, coloured by the best
/// conclusion over the other parameters.
pub fn figure(goal: &Goal, o: &Outcome, out: &Path) -> Result<(), Error> {
    use linkbots_report::{Axis, PhaseCell, PhaseDiagram, Plot, Style};
    // The two numeric parameters with the most values (the first of equals).
    let mut num: Vec<usize> = (0..goal.space.params.len())
        .filter(|&k| goal.space.params[k].numeric)
        .collect();
    num.sort_by_key(|&k| std::cmp::Reverse(goal.space.params[k].values.len()));
    let (kx, ky) = match num.as_slice() {
        [a, b, ..] => (*a, *b),
        _ => return Ok(()),
    };
    let classes = [
        "certified",
        "certified uncorrected only",
        "met",
        "open",
        "beaten",
        "excluded",
        "not run",
        "invalid",
    ];
    let rank = |d: usize| -> usize {
        if o.certified.iter().any(|c| c.design == d && c.meets) {
            return 0;
        }
        if o.certified.iter().any(|c| c.design == d && c.meets_raw) {
            return 1;
        }
        match o.search.designs[d].status {
            Status::Met => 2,
            Status::Open => 3,
            Status::Beaten => 4,
            Status::Excluded => 5,
            Status::NotRun => 6,
            Status::Invalid => 7,
        }
    };
    let (px, py) = (&goal.space.params[kx], &goal.space.params[ky]);
    let mut best = vec![vec![classes.len() - 1; py.values.len()]; px.values.len()];
    for d in 0..goal.space.len() {
        let c = goal.space.coords(d);
        let b = &mut best[c[kx]][c[ky]];
        *b = (*b).min(rank(d));
    }
    let mut cells = Vec::new();
    for (i, row) in best.iter().enumerate() {
        for (j, &r) in row.iter().enumerate() {
            let mut p = vec![0.0; classes.len()];
            p[r] = 1.0;
            cells.push(PhaseCell {
                x: px.number(i),
                y: py.number(j),
                probabilities: p,
            });
        }
    }
    let others = goal.space.params.len() > 2;
    let plot = Plot::PhaseDiagram(PhaseDiagram {
        title: format!(
            "{}: what the search concluded{}",
            goal.file.file_stem().map_or_else(
                || goal.description.clone(),
                |f| f.to_string_lossy().into_owned()
            ),
            if others {
                " (the best over the other parameters)"
            } else {
                ""
            }
        ),
        x: Axis::dimensionless(px.path.clone()),
        y: Axis::dimensionless(py.path.clone()),
        classes: classes.iter().map(|s| s.to_string()).collect(),
        cells,
    });
    linkbots_report::render(&plot, &Style::default(), out, "design")
        .map(|_| ())
        .map_err(|e| Error::Figure(e.to_string()))
}

/// Writes every report file into `out`.
pub fn write(goal: &Goal, o: &Outcome, grid: Option<&Grid>, out: &Path) -> Result<(), Error> {
    write_file(&out.join("designs.csv"), &designs_csv(goal, o, grid))?;
    write_file(&out.join("certified.csv"), &certified_csv(goal, o))?;
    write_file(&out.join("design.md"), &markdown(goal, o, grid))?;
    figure(goal, o, out)
}

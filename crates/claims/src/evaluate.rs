//! One claim's test: from its statement and the tables to an estimate with an interval and the
//! two one-sided p-values the verdicts are drawn from (docs/claims.md, "The tests").
//!
//! `p_support` tests "the claim is false" (a small value supports the claim); `p_contra` tests
//! "the claim is true" (a small value contradicts it). Either is 1 when the data say nothing
//! (no runs, zero variance).

use crate::correction::{self, Counts, ErrorModel, Target};
use crate::error::Error;
use crate::spec::{Combine, Measure, RangeStatistic, Selection, Statement, TrendMeasure};
use crate::tables::{Level, Point, Store, need};
use linkbots_stats::{
    binomial_at_least, binomial_at_most, clopper_pearson, jonckheere, normal_quantile, upper_tail,
    weighted_slope, z_proportions,
};
use linkbots_tables::Cell;

/// The result of one claim's test.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// What the estimate is (e.g. "P(gait == translation)").
    pub statistic: String,
    /// The estimate.
    pub estimate: f64,
    /// Its two-sided 1 - alpha interval (NaN where a test statistic, not an estimate, is shown).
    pub interval: (f64, f64),
    /// Runs (or points, for a point-level trend) the estimate uses.
    pub n: usize,
    /// One-sided p-value against the claim being false.
    pub p_support: f64,
    /// One-sided p-value against the claim being true.
    pub p_contra: f64,
    /// The per-point or per-level numbers behind the estimate.
    pub detail: String,
}

fn p1(p: f64) -> f64 {
    if p.is_nan() { 1.0 } else { p.clamp(0.0, 1.0) }
}

/// Sample of one selection for a measure: a count or values.
enum Sample {
    Count { k: usize, n: usize },
    Values(Vec<f64>),
}

impl Sample {
    fn estimate(&self) -> (f64, f64, usize) {
        match self {
            Sample::Count { k, n } => {
                let p = *k as f64 / *n as f64;
                // Agresti-Caffo: the SE of a difference from (k + 1) / (n + 2), which keeps a
                // comparison of two 0-of-1000 counts from claiming zero uncertainty.
                let q = (*k as f64 + 1.0) / (*n as f64 + 2.0);
                (p, (q * (1.0 - q) / (*n as f64 + 2.0)).sqrt(), *n)
            }
            Sample::Values(v) => {
                let n = v.len();
                let m = v.iter().sum::<f64>() / n as f64;
                let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n as f64 - 1.0);
                (m, (var / n as f64).sqrt(), n)
            }
        }
    }
}

fn runs_values(
    store: &mut Store,
    points: &[Point],
    among: &[crate::condition::Condition],
    measure: &Measure,
    id: &str,
) -> Result<Vec<f64>, Error> {
    let mut out = Vec::new();
    for p in points {
        let (runs, rows) = store.runs(p, among, id)?;
        match measure {
            Measure::Event(conds) => {
                let cols: Vec<usize> = conds
                    .iter()
                    .map(|c| need(runs, &c.column, id))
                    .collect::<Result<_, _>>()?;
                for &r in &rows {
                    let hit = conds
                        .iter()
                        .zip(&cols)
                        .all(|(c, &i)| c.holds(runs.cell(r, i)));
                    out.push(if hit { 1.0 } else { 0.0 });
                }
            }
            Measure::Value { column, scores } => {
                let c = need(runs, column, id)?;
                for &r in &rows {
                    let cell = runs.cell(r, c);
                    let v = match scores {
                        Some(s) => s.get(&cell.to_string()).copied().unwrap_or(f64::NAN),
                        None => cell.num(),
                    };
                    if v.is_finite() {
                        out.push(v);
                    }
                }
            }
        }
    }
    Ok(out)
}

fn sample(
    store: &mut Store,
    sel: &Selection,
    measure: &Measure,
    id: &str,
) -> Result<Sample, Error> {
    let points = store.points(sel, id)?;
    sample_of(store, &points, &sel.among, measure, id)
}

fn sample_of(
    store: &mut Store,
    points: &[Point],
    among: &[crate::condition::Condition],
    measure: &Measure,
    id: &str,
) -> Result<Sample, Error> {
    let v = runs_values(store, points, among, measure, id)?;
    Ok(match measure {
        Measure::Event(_) => Sample::Count {
            k: v.iter().filter(|&&x| x > 0.5).count(),
            n: v.len(),
        },
        Measure::Value { .. } => Sample::Values(v),
    })
}

fn describe(m: &Measure) -> String {
    match m {
        Measure::Event(c) => format!(
            "P({})",
            c.iter().map(|c| c.text()).collect::<Vec<_>>().join(" and ")
        ),
        Measure::Value {
            column,
            scores: None,
        } => format!("mean {column}"),
        Measure::Value {
            column,
            scores: Some(s),
        } => format!(
            "mean score of {column} ({})",
            s.iter()
                .map(|(k, v)| format!("{k} = {v}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// The points grouped by their value of `along` (equal to 1e-9 relative), in rising order.
fn levels(
    store: &mut Store,
    points: &[Point],
    along: &str,
    id: &str,
) -> Result<Vec<(f64, Vec<Point>)>, Error> {
    let mut levels: Vec<(f64, Vec<Point>)> = Vec::new();
    for p in points {
        let x = store.point_cell(p, along, id)?.num;
        match levels
            .iter_mut()
            .find(|(l, _)| (*l - x).abs() <= 1e-9 * x.abs().max(1.0))
        {
            Some((_, v)) => v.push(p.clone()),
            None => levels.push((x, vec![p.clone()])),
        }
    }
    levels.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(levels)
}

/// The exact binomial p-values of "P above (`above`) or below `threshold`" for k of n:
/// (support, contradiction); (1, 1) without runs.
fn tails(k: usize, n: usize, threshold: f64, above: bool) -> (f64, f64) {
    let (k, n) = (k as u64, n as u64);
    if n == 0 {
        return (1.0, 1.0);
    }
    let (ge, le) = (
        binomial_at_least(k, n, threshold),
        binomial_at_most(k, n, threshold),
    );
    if above {
        (p1(ge), p1(le))
    } else {
        (p1(le), p1(ge))
    }
}

/// Evaluates one statement at family level `alpha` (for the shown interval).
pub fn evaluate(st: &Statement, store: &mut Store, alpha: f64, id: &str) -> Result<Outcome, Error> {
    let zq = normal_quantile(1.0 - alpha / 2.0);
    match st {
        Statement::Probability {
            sel,
            event,
            threshold,
            above,
            combine,
        } => {
            let points = store.points(sel, id)?;
            let measure = Measure::Event(event.clone());
            let tails = |k: usize, n: usize| tails(k, n, *threshold, *above);
            let groups: Vec<Vec<Point>> = match combine {
                Combine::Pooled => vec![points.clone()],
                _ => points.iter().map(|p| vec![p.clone()]).collect(),
            };
            let mut per = Vec::new();
            for g in &groups {
                if let Sample::Count { k, n } = sample_of(store, g, &sel.among, &measure, id)? {
                    let (ps, pc) = tails(k, n);
                    per.push((g[0].clone(), k, n, ps, pc));
                }
            }
            let m = per.len() as f64;
            // The point shown: the least favourable for `each`, the most favourable for `any`.
            let pick = match combine {
                Combine::Each => per.iter().max_by(|a, b| a.3.total_cmp(&b.3)),
                _ => per.iter().min_by(|a, b| a.3.total_cmp(&b.3)),
            };
            let (ps, pc) = match combine {
                Combine::Pooled => (per[0].3, per[0].4),
                Combine::Each => (
                    per.iter().map(|x| x.3).fold(0.0, f64::max),
                    (m * per.iter().map(|x| x.4).fold(1.0, f64::min)).min(1.0),
                ),
                Combine::Any => (
                    (m * per.iter().map(|x| x.3).fold(1.0, f64::min)).min(1.0),
                    per.iter().map(|x| x.4).fold(0.0, f64::max),
                ),
            };
            let (_, k, n, _, _) = pick.cloned().unwrap_or((points[0].clone(), 0, 0, 1.0, 1.0));
            let (lo, hi) = clopper_pearson(k as u64, n as u64, alpha);
            let detail = per
                .iter()
                .map(|(p, k, n, _, _)| format!("{}#{}: {k}/{n}", p.table, p.id))
                .collect::<Vec<_>>()
                .join("; ");
            let how = match combine {
                Combine::Pooled => "",
                Combine::Each => ", every point (least favourable shown)",
                Combine::Any => ", some point (most favourable shown)",
            };
            Ok(Outcome {
                statistic: format!(
                    "{} {} {threshold}{how}",
                    describe(&measure),
                    if *above { ">" } else { "<" }
                ),
                estimate: if n == 0 {
                    f64::NAN
                } else {
                    k as f64 / n as f64
                },
                interval: (lo, hi),
                n,
                p_support: ps,
                p_contra: pc,
                detail,
            })
        }
        Statement::Ordering {
            a,
            b,
            measure,
            margin,
        } => {
            let (sa, sb) = (
                sample(store, a, measure, id)?,
                sample(store, b, measure, id)?,
            );
            let ((ea, se_a, na), (eb, se_b, nb)) = (sa.estimate(), sb.estimate());
            let d = ea - eb;
            let se = (se_a * se_a + se_b * se_b).sqrt();
            let z = match (&sa, &sb) {
                // The classic pooled test of equal proportions when the margin is 0.
                (Sample::Count { k: ka, n: na }, Sample::Count { k: kb, n: nb })
                    if *margin == 0.0 =>
                {
                    z_proportions(*kb as u64, *nb as u64, *ka as u64, *na as u64)
                }
                _ => (d - margin) / se,
            };
            let ok = na > 1 && nb > 1 && z.is_finite();
            Ok(Outcome {
                statistic: format!("{} of a minus b > {margin}", describe(measure)),
                estimate: d,
                interval: (d - zq * se, d + zq * se),
                n: na + nb,
                p_support: if ok { upper_tail(z) } else { 1.0 },
                p_contra: if ok { upper_tail(-z) } else { 1.0 },
                detail: format!("a: {ea:.4} (n = {na}); b: {eb:.4} (n = {nb})"),
            })
        }
        Statement::Trend {
            sel,
            along,
            measure,
            increasing,
        } => {
            let points = store.points(sel, id)?;
            let levels = levels(store, &points, along, id)?;
            let dir = if *increasing { "rises" } else { "falls" };
            match measure {
                TrendMeasure::Runs(m) => {
                    let mut groups = Vec::new();
                    let mut detail = Vec::new();
                    for (x, pts) in &levels {
                        let v = runs_values(store, pts, &sel.among, m, id)?;
                        let mean = v.iter().sum::<f64>() / v.len() as f64;
                        detail.push(format!("{along} = {x}: {mean:.4} (n = {})", v.len()));
                        groups.push(v);
                    }
                    let t = jonckheere(&groups);
                    Ok(Outcome {
                        statistic: format!("{} {dir} along {along} (Jonckheere z)", describe(m)),
                        estimate: t.z,
                        interval: (f64::NAN, f64::NAN),
                        n: groups.iter().map(Vec::len).sum(),
                        p_support: t.p(*increasing),
                        p_contra: t.p(!*increasing),
                        detail: detail.join("; "),
                    })
                }
                TrendMeasure::Mode(kind) => {
                    let (mut xs, mut ys, mut ses, mut detail) = (vec![], vec![], vec![], vec![]);
                    for (x, pts) in &levels {
                        for p in pts {
                            let modes = store.file(&p.table, "shape_modes", id)?;
                            let (pc, kc, yc, sc) = (
                                need(modes, "point", id)?,
                                need(modes, "kind", id)?,
                                need(modes, "per_run_amplitude_cm", id)?,
                                need(modes, "per_run_amplitude_se", id)?,
                            );
                            // The point's first (largest) mode of that kind: shape_modes.csv lists modes
                            // by falling variance, several of each kind.
                            if let Some(r) = (0..modes.height()).find(|&r| {
                                modes.cell(r, pc).int() == Some(p.id)
                                    && modes.cell(r, kc) == Cell::Text(kind)
                            }) {
                                let (y, s) = (modes.cell(r, yc).num(), modes.cell(r, sc).num());
                                detail.push(format!("{along} = {x}: {y:.4} +- {s:.4} cm"));
                                xs.push(*x);
                                ys.push(y);
                                ses.push(s);
                            }
                        }
                    }
                    let (slope, se) = weighted_slope(&xs, &ys, &ses);
                    let z = slope / se;
                    let (ps, pc) = if z.is_finite() {
                        if *increasing {
                            (upper_tail(z), upper_tail(-z))
                        } else {
                            (upper_tail(-z), upper_tail(z))
                        }
                    } else {
                        (1.0, 1.0)
                    };
                    Ok(Outcome {
                        statistic: format!(
                            "{kind} amplitude {dir} along {along} (weighted slope, cm per unit)"
                        ),
                        estimate: slope,
                        interval: (slope - zq * se, slope + zq * se),
                        n: xs.len(),
                        p_support: ps,
                        p_contra: pc,
                        detail: detail.join("; "),
                    })
                }
            }
        }
        Statement::Monotone {
            sel,
            along,
            measure,
            increasing,
            step_margin,
            effect,
        } => {
            let points = store.points(sel, id)?;
            let levels = levels(store, &points, along, id)?;
            if levels.len() < 2 {
                return Err(Error::Data {
                    id: id.to_string(),
                    path: std::path::PathBuf::from(&sel.tables[0]),
                    problem: format!("a monotone claim needs two levels of {along} or more"),
                });
            }
            let mut est = Vec::new();
            for (_, pts) in &levels {
                est.push(sample_of(store, pts, &sel.among, measure, id)?.estimate());
            }
            let sign = if *increasing { 1.0 } else { -1.0 };
            // (support, contradiction) of "d > bound", d with standard error se.
            let test = |d: f64, se: f64, bound: f64| {
                if se.is_finite() && se > 0.0 {
                    (upper_tail((d - bound) / se), upper_tail((bound - d) / se))
                } else {
                    (1.0, 1.0)
                }
            };
            let mut ps = Vec::new();
            let mut detail = Vec::new();
            for (i, w) in est.windows(2).enumerate() {
                let d = sign * (w[1].0 - w[0].0);
                let se = (w[0].1 * w[0].1 + w[1].1 * w[1].1).sqrt();
                ps.push(test(d, se, -step_margin));
                detail.push(format!(
                    "{along} {} -> {}: {:.4} -> {:.4}",
                    levels[i].0,
                    levels[i + 1].0,
                    w[0].0,
                    w[1].0
                ));
            }
            let (first, last) = (est[0], est[est.len() - 1]);
            let total = sign * (last.0 - first.0);
            let se_total = (first.1 * first.1 + last.1 * last.1).sqrt();
            ps.push(test(total, se_total, *effect));
            let k = ps.len() as f64;
            let dir = if *increasing { "rises" } else { "falls" };
            Ok(Outcome {
                statistic: format!(
                    "{} {dir} along {along} at every step (none the other way by more than {step_margin}) and by more than {effect} in all",
                    describe(measure)
                ),
                estimate: total,
                interval: (total - zq * se_total, total + zq * se_total),
                n: est.iter().map(|e| e.2).sum(),
                // Intersection-union: the claim holds only if every part does; it fails if any
                // part fails (Bonferroni over the parts).
                p_support: ps.iter().map(|p| p.0).fold(0.0, f64::max),
                p_contra: (k * ps.iter().map(|p| p.1).fold(1.0, f64::min)).min(1.0),
                detail: detail.join("; "),
            })
        }
        Statement::Equivalence {
            sel,
            across,
            reference,
            by,
            measures,
            margin,
            relative,
        } => {
            let points = store.points(sel, id)?;
            // Group points by (by level, across level).
            let mut cells: Vec<(Level, Level, Vec<Point>)> = Vec::new();
            let none = Level {
                num: f64::NAN,
                text: String::new(),
            };
            for p in &points {
                let b = match by {
                    Some(b) => store.point_cell(p, b, id)?,
                    None => none.clone(),
                };
                let a = store.point_cell(p, across, id)?;
                match cells
                    .iter_mut()
                    .find(|(cb, ca, _)| cb.same(&b) && ca.same(&a))
                {
                    Some((_, _, v)) => v.push(p.clone()),
                    None => cells.push((b, a, vec![p.clone()])),
                }
            }
            let zq2 = normal_quantile(1.0 - alpha);
            let mut comparisons = Vec::new();
            for m in measures {
                for (b, a, pts) in &cells {
                    if a.matches(reference) {
                        continue;
                    }
                    let Some((_, _, refs)) = cells
                        .iter()
                        .find(|(cb, ca, _)| cb.same(b) && ca.matches(reference))
                    else {
                        return Err(Error::Data {
                            id: id.to_string(),
                            path: std::path::PathBuf::from(&sel.tables[0]),
                            problem: format!(
                                "no point with {across} = {reference} to compare {across} = {a} with{}",
                                if b.text.is_empty() {
                                    String::new()
                                } else {
                                    format!(" at {} = {b}", by.as_deref().unwrap_or(""))
                                }
                            ),
                        });
                    };
                    let (e1, s1, n1) = sample_of(store, pts, &sel.among, m, id)?.estimate();
                    let (e0, s0, n0) = sample_of(store, refs, &sel.among, m, id)?.estimate();
                    let d = e1 - e0;
                    // A relative margin is a fraction of the reference level's estimate, taken
                    // as known (its own error is in `se` through s0).
                    let margin = if *relative {
                        margin * e0.abs()
                    } else {
                        *margin
                    };
                    let se = (s1 * s1 + s0 * s0).sqrt();
                    let ok = n1 > 1 && n0 > 1 && se.is_finite() && se > 0.0;
                    let tost = if ok {
                        upper_tail((d + margin) / se).max(upper_tail((margin - d) / se))
                    } else {
                        1.0
                    };
                    let out = if ok {
                        upper_tail((d - margin) / se).min(upper_tail((-margin - d) / se))
                    } else {
                        1.0
                    };
                    let at = if b.text.is_empty() {
                        String::new()
                    } else {
                        format!(" at {} = {b}", by.as_deref().unwrap_or(""))
                    };
                    comparisons.push((
                        d,
                        se,
                        tost,
                        out,
                        n1 + n0,
                        format!(
                            "{}: {across} = {a} vs {reference}{at}: {d:+.4}",
                            describe(m)
                        ),
                    ));
                }
            }
            if comparisons.is_empty() {
                return Err(Error::Data {
                    id: id.to_string(),
                    path: std::path::PathBuf::from(&sel.tables[0]),
                    problem: format!("no level of {across} other than the reference {reference}"),
                });
            }
            let k = comparisons.len() as f64;
            let worst = comparisons
                .iter()
                .max_by(|x, y| x.2.total_cmp(&y.2))
                .cloned()
                .unwrap_or((f64::NAN, f64::NAN, 1.0, 1.0, 0, String::new()));
            Ok(Outcome {
                statistic: format!(
                    "|difference| from {across} = {reference} < {}{margin} ({} comparisons, least favourable shown, 1 - 2 alpha interval)",
                    if *relative {
                        "the reference level's estimate x "
                    } else {
                        ""
                    },
                    comparisons.len()
                ),
                estimate: worst.0,
                interval: (worst.0 - zq2 * worst.1, worst.0 + zq2 * worst.1),
                n: comparisons.iter().map(|c| c.4).sum(),
                p_support: worst.2,
                p_contra: (k * comparisons.iter().map(|c| c.3).fold(1.0, f64::min)).min(1.0),
                detail: comparisons
                    .iter()
                    .map(|c| c.5.clone())
                    .collect::<Vec<_>>()
                    .join("; "),
            })
        }
        Statement::Range {
            sel,
            statistic,
            lo,
            hi,
        } => {
            let points = store.points(sel, id)?;
            if points.len() != 1 {
                return Err(Error::Data {
                    id: id.to_string(),
                    path: std::path::PathBuf::from(&sel.tables[0]),
                    problem: format!(
                        "a range claim needs exactly one point; select matches {}",
                        points.len()
                    ),
                });
            }
            let p = &points[0];
            let msd = store.file(&p.table, "msd", id)?;
            let (pc, lc, mc, sc, rc) = (
                need(msd, "point", id)?,
                need(msd, "lag_s", id)?,
                need(msd, "msd", id)?,
                need(msd, "msd_se", id)?,
                need(msd, "runs", id)?,
            );
            let rows: Vec<usize> = (0..msd.height())
                .filter(|&r| msd.cell(r, pc).int() == Some(p.id))
                .collect();
            let at = |t: f64| -> Result<(f64, f64, usize), Error> {
                rows.iter()
                    .find(|&&r| (msd.cell(r, lc).num() - t).abs() <= 1e-6 * t)
                    .map(|&r| {
                        (
                            msd.cell(r, mc).num(),
                            msd.cell(r, sc).num(),
                            msd.cell(r, rc).int().map_or(0, |v| v.max(0) as usize),
                        )
                    })
                    .ok_or_else(|| Error::Data {
                        id: id.to_string(),
                        path: msd.path().to_path_buf(),
                        problem: format!(
                            "no lag {t} s for point {} (lags are {})",
                            p.id,
                            rows.iter()
                                .map(|&r| msd.cell(r, lc).to_string())
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    })
            };
            let (est, se, n, what) = match *statistic {
                RangeStatistic::MsdExponent(t1, t2) => {
                    let ((m1, s1, n), (m2, s2, _)) = (at(t1)?, at(t2)?);
                    let l = (t2 / t1).ln();
                    // Conservative: the positive covariance of MSD at two lags of the same runs
                    // would shrink the variance of the log ratio; it is left out.
                    let se = ((s1 / m1).powi(2) + (s2 / m2).powi(2)).sqrt() / l;
                    (
                        (m2 / m1).ln() / l,
                        se,
                        n,
                        format!("MSD exponent between {t1} s and {t2} s"),
                    )
                }
                RangeStatistic::MsdSpeed(t) => {
                    let (m, s, n) = at(t)?;
                    (
                        m.sqrt() / t,
                        s / (2.0 * m.sqrt() * t),
                        n,
                        format!("sqrt(MSD(t)) / t at t = {t} s (cm/s)"),
                    )
                }
            };
            let ok = est.is_finite() && se.is_finite() && se > 0.0;
            let (ps, pc) = if ok {
                (
                    upper_tail((est - lo) / se).max(upper_tail((hi - est) / se)),
                    upper_tail((lo - est) / se).min(upper_tail((est - hi) / se)),
                )
            } else {
                (1.0, 1.0)
            };
            Ok(Outcome {
                statistic: format!("{what} in [{lo}, {hi}]"),
                estimate: est,
                interval: (est - zq * se, est + zq * se),
                n,
                p_support: ps,
                p_contra: pc,
                detail: format!("{} #{}: {est:.4} +- {se:.4}", p.table, p.id),
            })
        }
    }
}

/// Classifier counts of the runs of `points` that meet `among`, by the target's classes.
fn class_counts(
    store: &mut Store,
    points: &[Point],
    among: &[crate::condition::Condition],
    t: &Target,
    id: &str,
) -> Result<Counts, Error> {
    let mut cells = Vec::new();
    for p in points {
        let (runs, rows) = store.runs(p, among, id)?;
        let c = need(runs, t.column(), id)?;
        cells.extend(rows.into_iter().map(|r| runs.cell(r, c).to_string()));
    }
    Ok(t.counts(cells.iter().map(String::as_str)))
}

/// The claim's test on probabilities corrected for classifier error (`correction`), where its
/// statement is a probability, an ordering or a monotone change of an event on one
/// classifier's classes; `None` for every other claim (Jonckheere trends, which rank runs and
/// have no corrected runs to rank; equivalences, values, events the labels cannot correct).
pub fn corrected(
    st: &Statement,
    store: &mut Store,
    alpha: f64,
    id: &str,
    model: &ErrorModel,
) -> Result<Option<Outcome>, Error> {
    let labelled = |t: &Target| {
        format!(
            "corrected with the {} classifier's error rates from {} randomly drawn labelled runs",
            t.classifier(),
            t.labelled()
        )
    };
    match st {
        Statement::Probability {
            sel,
            event,
            threshold,
            above,
            combine,
        } => {
            let Some(t) = model.target(event) else {
                return Ok(None);
            };
            let points = store.points(sel, id)?;
            let groups: Vec<Vec<Point>> = match combine {
                Combine::Pooled => vec![points.clone()],
                _ => points.iter().map(|p| vec![p.clone()]).collect(),
            };
            let counts = groups
                .iter()
                .map(|g| class_counts(store, g, &sel.among, &t, id))
                .collect::<Result<Vec<_>, _>>()?;
            let (est, reps) = t.bootstrap(&counts, correction::seed(id, 0));
            let se: Vec<f64> = reps.iter().map(|r| correction::std_error(r)).collect();
            // Tested as the uncorrected count is, exactly, on the effective count.
            let eff: Vec<(u64, u64)> = est
                .iter()
                .zip(&se)
                .zip(&counts)
                .map(|((e, s), c)| correction::effective(*e, *s, c.0.iter().sum()))
                .collect();
            let per: Vec<(f64, f64)> = eff
                .iter()
                .map(|&(k, n)| tails(k as usize, n as usize, *threshold, *above))
                .collect();
            let m = per.len() as f64;
            let (ps, pc) = match combine {
                Combine::Pooled => per[0],
                Combine::Each => (
                    per.iter().map(|x| x.0).fold(0.0, f64::max),
                    (m * per.iter().map(|x| x.1).fold(1.0, f64::min)).min(1.0),
                ),
                Combine::Any => (
                    (m * per.iter().map(|x| x.0).fold(1.0, f64::min)).min(1.0),
                    per.iter().map(|x| x.1).fold(0.0, f64::max),
                ),
            };
            let idx: Vec<usize> = (0..per.len()).collect();
            let pick = match combine {
                Combine::Each => idx.iter().max_by(|a, b| per[**a].0.total_cmp(&per[**b].0)),
                _ => idx.iter().min_by(|a, b| per[**a].0.total_cmp(&per[**b].0)),
            }
            .copied()
            .unwrap_or(0);
            let detail = groups
                .iter()
                .zip(&est)
                .zip(&se)
                .zip(&eff)
                .map(|(((g, e), s), (k, n))| {
                    format!(
                        "{}#{}: {e:.3} (SE {s:.3}; {k} of {n} effective runs)",
                        g[0].table, g[0].id
                    )
                })
                .collect::<Vec<_>>()
                .join("; ");
            Ok(Some(Outcome {
                statistic: format!("corrected P({})", event[0].text()),
                estimate: est[pick],
                interval: clopper_pearson(eff[pick].0, eff[pick].1, alpha),
                n: counts[pick].0.iter().sum(),
                p_support: ps,
                p_contra: pc,
                detail: format!("{}; {detail}", labelled(&t)),
            }))
        }
        Statement::Ordering {
            a,
            b,
            measure: Measure::Event(event),
            margin,
        } => {
            let Some(t) = model.target(event) else {
                return Ok(None);
            };
            let (pa, pb) = (store.points(a, id)?, store.points(b, id)?);
            let counts = vec![
                class_counts(store, &pa, &a.among, &t, id)?,
                class_counts(store, &pb, &b.among, &t, id)?,
            ];
            let (est, reps) = t.bootstrap(&counts, correction::seed(id, 1));
            let d: Vec<f64> = reps[0].iter().zip(&reps[1]).map(|(x, y)| x - y).collect();
            let (dd, se) = (est[0] - est[1], correction::std_error(&d));
            let (ps, pc) = correction::tail_p(dd, se, *margin, true);
            Ok(Some(Outcome {
                statistic: format!("corrected P({}) of a minus b > {margin}", event[0].text()),
                estimate: dd,
                interval: correction::interval(dd, se, alpha, -1.0, 1.0),
                n: counts.iter().map(|c| c.0.iter().sum::<usize>()).sum(),
                p_support: ps,
                p_contra: pc,
                detail: format!("{}; a: {:.4}, b: {:.4}", labelled(&t), est[0], est[1]),
            }))
        }
        Statement::Monotone {
            sel,
            along,
            measure: Measure::Event(event),
            increasing,
            step_margin,
            effect,
        } => {
            let Some(t) = model.target(event) else {
                return Ok(None);
            };
            let points = store.points(sel, id)?;
            let levels = levels(store, &points, along, id)?;
            if levels.len() < 2 {
                return Ok(None);
            }
            let counts = levels
                .iter()
                .map(|(_, pts)| class_counts(store, pts, &sel.among, &t, id))
                .collect::<Result<Vec<_>, _>>()?;
            // One bootstrap for every level: the replicates share each M, so a step's
            // difference carries the labels' uncertainty once.
            let (est, reps) = t.bootstrap(&counts, correction::seed(id, 2));
            let sign = if *increasing { 1.0 } else { -1.0 };
            let diff = |i: usize, j: usize| -> (f64, f64) {
                let d: Vec<f64> = reps[j].iter().zip(&reps[i]).map(|(y, x)| y - x).collect();
                (sign * (est[j] - est[i]), correction::std_error(&d))
            };
            let mut ps = Vec::new();
            let mut detail = Vec::new();
            for i in 0..est.len() - 1 {
                let (d, se) = diff(i, i + 1);
                ps.push(correction::tail_p(d, se, -step_margin, true));
                detail.push(format!(
                    "{along} {} -> {}: {:.4} -> {:.4}",
                    levels[i].0,
                    levels[i + 1].0,
                    est[i],
                    est[i + 1]
                ));
            }
            let (total, se_total) = diff(0, est.len() - 1);
            ps.push(correction::tail_p(total, se_total, *effect, true));
            let k = ps.len() as f64;
            let dir = if *increasing { "rises" } else { "falls" };
            Ok(Some(Outcome {
                statistic: format!(
                    "corrected P({}) {dir} along {along} at every step (none the other way by more than {step_margin}) and by more than {effect} in all",
                    event[0].text()
                ),
                estimate: total,
                interval: correction::interval(total, se_total, alpha, -1.0, 1.0),
                n: counts.iter().map(|c| c.0.iter().sum::<usize>()).sum(),
                p_support: ps.iter().map(|p| p.0).fold(0.0, f64::max),
                p_contra: (k * ps.iter().map(|p| p.1).fold(1.0, f64::min)).min(1.0),
                detail: format!("{}; {}", labelled(&t), detail.join("; ")),
            }))
        }
        _ => Ok(None),
    }
}

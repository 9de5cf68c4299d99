//! `linkbots claims` and the pipeline's `claims` stage: the paper's claims (pipelines/claims.toml)
//! evaluated over the analysis tables, written as reports/claims.md and reports/claims*.csv.

use linkbots_claims::report::{self, Column};
use linkbots_pipeline::Stage;
use std::path::{Path, PathBuf};

/// Whether a stage input is a labels file (the error model `data/labels/error-model.csv` or the
/// classes' reliability `data/labels/reliability.csv`), not a table.
fn is_model(rel: &str) -> bool {
    rel.ends_with(".csv")
}

/// The stage input whose file name is `name`, if it lists one.
fn input_named<'a>(
    st: &'a Stage,
    ins: &'a [PathBuf],
    name: &str,
) -> Option<(&'a PathBuf, &'a String)> {
    ins.iter()
        .zip(&st.inputs)
        .skip(1)
        .find(|(_, rel)| is_model(rel) && Path::new(rel).file_name().is_some_and(|f| f == name))
}

/// The stage input named `name` read by `read`, with its manifest-relative path; `None` when
/// the stage does not list it.
fn read_input<T, E: std::fmt::Display>(
    st: &Stage,
    ins: &[PathBuf],
    name: &str,
    read: impl Fn(&Path) -> Result<T, E>,
) -> Result<Option<(T, String)>, String> {
    input_named(st, ins, name)
        .map(|(abs, rel)| {
            read(abs)
                .map(|t| (t, rel.clone()))
                .map_err(|e| e.to_string())
        })
        .transpose()
}

/// The tables directories of a claims stage's inputs grouped by their parent (the tables root
/// of one reading), with the manifest-relative name of that root, in order of appearance.
fn roots(st: &Stage, ins: &[PathBuf]) -> Vec<(PathBuf, String)> {
    let mut out: Vec<(PathBuf, String)> = Vec::new();
    for (abs, rel) in ins.iter().zip(&st.inputs).skip(1) {
        if is_model(rel) {
            continue;
        }
        let (Some(pa), Some(pr)) = (abs.parent(), Path::new(rel).parent()) else {
            continue;
        };
        if !out.iter().any(|(p, _)| p == pa) {
            out.push((pa.to_path_buf(), pr.display().to_string()));
        }
    }
    out
}

/// The largest `runs` of any point in the tables under `root` that the stage reads: the seeds
/// per point, for the report's header.
fn seeds(root: &Path, ins: &[PathBuf]) -> usize {
    ins.iter()
        .filter(|p| p.parent() == Some(root))
        .filter_map(|p| linkbots_tables::Table::read(&p.join("points.csv")).ok())
        .filter_map(|t| {
            let c = t.index("runs")?;
            (0..t.height())
                .filter_map(|r| t.cell(r, c).int())
                .max()
                .map(|n| n.max(0) as usize)
        })
        .max()
        .unwrap_or(0)
}

/// Labels of the readings (`columns = ["default", "literal"]`), one per tables root.
fn labels(st: &Stage, n: usize) -> Result<Vec<String>, String> {
    let given: Vec<String> = match st.params.get("columns") {
        Some(toml::Value::Array(a)) => a
            .iter()
            .map(|v| v.as_str().map(str::to_string))
            .collect::<Option<_>>()
            .ok_or_else(|| format!("stage \"{}\": columns must be a list of strings", st.name))?,
        None => vec!["default".into()],
        Some(_) => {
            return Err(format!(
                "stage \"{}\": columns must be a list of strings",
                st.name
            ));
        }
    };
    if given.len() != n {
        return Err(format!(
            "stage \"{}\": {} column label(s) for {n} tables root(s) among the inputs",
            st.name,
            given.len()
        ));
    }
    Ok(given)
}

/// One reading of the model (a tables root) and its evaluation.
pub struct Reading {
    /// The column's label (the reading's name).
    pub label: String,
    /// Where its tables came from.
    pub source: String,
    /// Every claim's verdict over those tables.
    pub evaluation: linkbots_claims::Evaluation,
}

/// Evaluates every reading; the first is the report's main column.
pub fn evaluate_all(st: &Stage, ins: &[PathBuf], only: &[String]) -> Result<Vec<Reading>, String> {
    let claims = ins.first().ok_or_else(|| {
        format!(
            "stage \"{}\" (claims) needs the claims file as input 1",
            st.name
        )
    })?;
    let spec = linkbots_claims::load(claims).map_err(|e| e.to_string())?;
    let roots = roots(st, ins);
    if roots.is_empty() {
        return Err(format!(
            "stage \"{}\" (claims) needs tables directories as inputs",
            st.name
        ));
    }
    let labels = labels(st, roots.len())?;
    // The classifiers' error rates (`linkbots labels --error-model`) and the recall and
    // precision per class on the held-out round (`linkbots labels --reliability`), when the
    // stage lists them; each named in the report by its manifest-relative path.
    let model = read_input(st, ins, "error-model.csv", |p| {
        linkbots_claims::correction::ErrorModel::read(p)
    })?
    .map(|(mut m, rel)| {
        m.source = rel;
        m
    });
    let reliability = read_input(st, ins, "reliability.csv", |p| {
        linkbots_claims::reliability::Reliability::read(p)
    })?
    .map(|(mut r, rel)| {
        r.source = rel;
        r
    });
    let mut out = Vec::new();
    for ((root, rel), label) in roots.iter().zip(labels) {
        let mut e = linkbots_claims::evaluate(&spec, root, only, model.as_ref())
            .map_err(|e| format!("{label} ({rel}): {e}"))?;
        if let Some(r) = &reliability {
            e.mark(r);
        }
        let source = format!("{rel}, up to {} seeds per point", seeds(root, ins));
        out.push(Reading {
            label,
            source,
            evaluation: e,
        });
    }
    Ok(out)
}

/// The stage: outputs are the page, then one CSV per reading.
pub fn stage(st: &Stage, ins: &[PathBuf], outs: &[PathBuf], profile: &str) -> Result<(), String> {
    let evals = evaluate_all(st, ins, &[])?;
    if outs.len() != 1 + evals.len() {
        return Err(format!(
            "stage \"{}\" (claims): outputs are the page and one CSV per reading ({} in all)",
            st.name,
            1 + evals.len()
        ));
    }
    let columns: Vec<Column> = evals
        .iter()
        .map(|r| Column {
            label: &r.label,
            source: &r.source,
            evaluation: &r.evaluation,
        })
        .collect();
    let md = report::markdown(
        &columns,
        &format!(
            "Generated by `linkbots claims` (stage `{}` of pipelines/paper.toml, profile `{profile}`)",
            st.name
        ),
    );
    report::write(&outs[0], &md).map_err(|e| e.to_string())?;
    for (rd, out) in evals.iter().zip(&outs[1..]) {
        report::write(out, &report::csv(&rd.evaluation)).map_err(|e| e.to_string())?;
        let (r, x, u) = rd.evaluation.counts();
        eprintln!(
            "claims ({}): {r} reproduced, {x} contradicted, {u} not resolved",
            rd.label
        );
    }
    Ok(())
}

/// The claims stage of `manifest` for `profile`, with its inputs and outputs under the
/// profile's work directory (what `linkbots claims` evaluates).
pub fn locate(
    manifest: &Path,
    profile: &str,
) -> Result<(Stage, Vec<PathBuf>, Vec<PathBuf>), String> {
    let m = linkbots_pipeline::load(manifest).map_err(|e| e.to_string())?;
    let st = m
        .stages
        .iter()
        .find(|s| s.kind == "claims")
        .ok_or_else(|| format!("{}: no stage of kind \"claims\"", manifest.display()))?;
    if !m.profiles.contains_key(profile) {
        return Err(format!(
            "--profile {profile}: {} has profiles {}",
            manifest.display(),
            m.profiles.keys().cloned().collect::<Vec<_>>().join(", ")
        ));
    }
    let workdir = m.workdir(profile, None);
    let (ins, outs) = m.paths(st, workdir.as_deref());
    Ok((st.clone(), ins, outs))
}

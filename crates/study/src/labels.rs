//! `linkbots labels`: the labelled set (`data/labels/labels.csv`) against the classifiers'
//! tables: one confusion matrix per classifier with recall per class of the eye, precision per
//! class of the classifier and Wilson 95 % intervals, as Markdown (`docs/analysis.md`,
//! "Labelled runs").

use linkbots_analysis::labels::{agreement, read_labels};
use std::path::PathBuf;

/// Arguments of `linkbots labels`.
#[derive(Clone, Debug)]
pub struct LabelsArgs {
    /// The labelled runs.
    pub labels: PathBuf,
    /// Directory holding `<sweep>/runs.csv` for every labelled sweep.
    pub tables: PathBuf,
    /// Also write the Markdown to this file.
    pub out: Option<PathBuf>,
    /// Also write the classifiers' error model (eye class x classifier class counts of the
    /// labels drawn in proportion to the population: `random`, `random3`, `random4`) to this
    /// file, for the claims' corrected probabilities (`data/labels/error-model.csv`).
    pub error_model: Option<PathBuf>,
    /// Only labels drawn this way (the `drawn` column, comma-separated; e.g. `random4` for the
    /// population-proportional held-out round). Default: every label.
    pub drawn: Vec<String>,
    /// Also write recall and precision counts per class of the labels kept by `--drawn` (the
    /// held-out round: `--drawn random4`) to this file, for the claims' marks on classes below
    /// the 0.90 floor (`data/labels/reliability.csv`).
    pub reliability: Option<PathBuf>,
}

/// Runs `linkbots labels`: writes the files asked for and returns the Markdown (also written to
/// `out` when given).
pub fn run(a: &LabelsArgs) -> Result<String, String> {
    let mut labels = read_labels(&a.labels).map_err(|e| e.to_string())?;
    if let Some(path) = &a.error_model {
        use linkbots_claims::correction::{ErrorModel, RANDOM_DRAWS};
        let random: Vec<_> = labels
            .iter()
            .filter(|l| RANDOM_DRAWS.contains(&l.drawn.as_str()))
            .cloned()
            .collect();
        let by = agreement(&random, &a.tables).map_err(|e| e.to_string())?;
        let m = ErrorModel::from_confusions(&by, &path.display().to_string());
        std::fs::write(path, m.csv())
            .map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
        eprintln!(
            "wrote the error model of {} randomly drawn labels to {}",
            random.len(),
            path.display()
        );
    }
    if !a.drawn.is_empty() {
        labels.retain(|l| a.drawn.contains(&l.drawn));
        if labels.is_empty() {
            return Err(format!(
                "{}: no label has drawn = {} (column `drawn`)",
                a.labels.display(),
                a.drawn.join(", ")
            ));
        }
    }
    let by = agreement(&labels, &a.tables).map_err(|e| e.to_string())?;
    if let Some(path) = &a.reliability {
        let r = linkbots_claims::reliability::Reliability::from_confusions(
            &by,
            &path.display().to_string(),
        );
        std::fs::write(path, r.csv())
            .map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
        eprintln!(
            "wrote recall and precision per class of {} labels to {}",
            labels.len(),
            path.display()
        );
    }
    let mut md = format!(
        "Labelled runs: {} (`{}`{}), classifier tables from `{}`.\n",
        labels.len(),
        a.labels.display(),
        if a.drawn.is_empty() {
            String::new()
        } else {
            format!(", drawn {}", a.drawn.join(", "))
        },
        a.tables.display()
    );
    for (k, c) in &by {
        md.push_str(&format!("\n### {}\n\n{}", k.name(), c.markdown()));
    }
    if let Some(out) = &a.out {
        std::fs::write(out, &md).map_err(|e| format!("{}: cannot write: {e}", out.display()))?;
    }
    Ok(md)
}

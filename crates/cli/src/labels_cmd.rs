//! `linkbots labels`: its arguments; the comparison is `linkbots_study::labels`.

use linkbots_study::labels as lib;
use std::path::PathBuf;

/// Arguments of `linkbots labels`.
#[derive(clap::Args)]
pub struct LabelsArgs {
    /// The labelled runs.
    #[arg(long, default_value = "data/labels/labels.csv")]
    pub labels: PathBuf,
    /// Directory holding `<sweep>/runs.csv` for every labelled sweep.
    #[arg(long, default_value = "reports/tables")]
    pub tables: PathBuf,
    /// Also write the Markdown to this file.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Also write the classifiers' error model (eye class x classifier class counts of the
    /// labels drawn in proportion to the population: `random`, `random3`, `random4`) to this
    /// file, for the claims' corrected probabilities (`data/labels/error-model.csv`).
    #[arg(long)]
    pub error_model: Option<PathBuf>,
    /// Only labels drawn this way (the `drawn` column, comma-separated; e.g. `random4` for the
    /// population-proportional held-out round). Default: every label.
    #[arg(long, value_delimiter = ',')]
    pub drawn: Vec<String>,
    /// Also write recall and precision counts per class of the labels kept by `--drawn` (the
    /// held-out round: `--drawn random4`) to this file, for the claims' marks on classes below
    /// the 0.90 floor (`data/labels/reliability.csv`).
    #[arg(long)]
    pub reliability: Option<PathBuf>,
}

impl From<LabelsArgs> for lib::LabelsArgs {
    fn from(a: LabelsArgs) -> Self {
        lib::LabelsArgs {
            labels: a.labels,
            tables: a.tables,
            out: a.out,
            error_model: a.error_model,
            drawn: a.drawn,
            reliability: a.reliability,
        }
    }
}

/// Runs the command and prints the Markdown.
pub fn run(a: LabelsArgs) -> Result<(), String> {
    print!("{}", lib::run(&a.into())?);
    Ok(())
}

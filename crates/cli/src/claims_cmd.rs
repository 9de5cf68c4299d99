//! `linkbots claims`: its arguments, and the rows `--only` prints; the evaluation and the
//! report are `linkbots_study::claims`.

use clap::Args;
use linkbots_study::claims;
use std::path::PathBuf;

/// `linkbots claims`.
#[derive(Args)]
pub struct ClaimsArgs {
    /// Pipeline manifest whose `claims` stage names the claims file, the tables and the report.
    #[arg(long, default_value = "pipelines/paper.toml")]
    manifest: PathBuf,
    /// Profile: whose tables (quick reads the quick profile's work directory).
    #[arg(long, default_value = "paper")]
    profile: String,
    /// Evaluate only this claim (repeatable): prints its row, writes nothing (Holm over the
    /// claims asked for).
    #[arg(long = "only", value_name = "ID")]
    only: Vec<String>,
}

/// `linkbots claims`: the manifest's claims stage for a profile, or (with `--only`) the rows of
/// some claims printed.
pub fn run(a: ClaimsArgs) -> Result<(), String> {
    let (st, ins, outs) = claims::locate(&a.manifest, &a.profile)?;
    if a.only.is_empty() {
        claims::stage(&st, &ins, &outs, &a.profile)?;
        println!(
            "wrote {}",
            outs.iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
        return Ok(());
    }
    for rd in claims::evaluate_all(&st, &ins, &a.only)? {
        println!("{} ({}):", rd.label, rd.source);
        for c in &rd.evaluation.claims {
            let o = &c.outcome;
            println!(
                "  {}: {}: {:.4} [{:.4}, {:.4}] n = {}; p support {:.3e} (Holm {:.3e}), p contra {:.3e} (Holm {:.3e}): {}\n    {}",
                c.claim.id,
                o.statistic,
                o.estimate,
                o.interval.0,
                o.interval.1,
                o.n,
                o.p_support,
                c.p_support_holm,
                o.p_contra,
                c.p_contra_holm,
                c.verdict.word(),
                o.detail
            );
            if let Some(k) = &c.corrected {
                println!(
                    "    {}: {:.4} [{:.4}, {:.4}]; p support {:.3e}, p contra {:.3e}; uncorrected verdict {}\n    {}",
                    k.statistic,
                    k.estimate,
                    k.interval.0,
                    k.interval.1,
                    k.p_support,
                    k.p_contra,
                    c.raw_verdict.word(),
                    k.detail
                );
            }
        }
    }
    Ok(())
}

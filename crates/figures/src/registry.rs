//! The registry of the paper's figures: the names a `figure` stage accepts, each with the paper
//! figure it corresponds to and its function in this crate, and the two things a stage
//! does with a figure: render it next to its caption, and gather captions into the index page.

use crate::{
    Figure, Inputs, Make, accuracy, broken_walls, channel, curved, gaits, gap, performance,
    relaxation, single_bot, transport, two_linkbots,
};
use std::path::{Path, PathBuf};

/// Every figure by name, in the order of the index page. The second column is the paper figure.
pub const FIGURES: &[(&str, &str, Make)] = &[
    (
        "free-bot-trajectory",
        "Fig 2A",
        single_bot::free_bot_trajectory,
    ),
    ("free-bot-speed", "Fig 2A", single_bot::free_bot_speed),
    ("free-bot-msd", "Fig 2A", single_bot::free_bot_msd),
    (
        "relaxation-snapshots",
        "Fig 2B",
        relaxation::relaxation_snapshots,
    ),
    ("relaxation-angle", "Fig 2B", relaxation::relaxation_angle),
    ("gait-snapshots", "Fig 2C i", gaits::gait_snapshots),
    ("gait-traces", "Fig 2C ii", gaits::gait_traces),
    ("gait-phase", "Fig 2C iii", gaits::gait_phase),
    (
        "gait-phase-full",
        "Fig 2C iii (Table 1 ranges)",
        gaits::gait_phase,
    ),
    ("gait-theta-s-c30", "Fig S6 (θc = 30°)", gaits::gait_theta_s),
    ("gait-theta-s-c60", "Fig S6 (θc = 60°)", gaits::gait_theta_s),
    ("gait-theta-s-c90", "Fig S6 (θc = 90°)", gaits::gait_theta_s),
    ("gait-n-l", "Fig 2C iii (N, L)", gaits::gait_n_l),
    (
        "gait-n-l-long",
        "Figs S4, S5 (N, L; 120 s runs)",
        gaits::gait_n_l,
    ),
    ("gait-n", "Figs S5, S7 (N = 3-31)", gaits::gait_n),
    ("gait-theta-s", "Fig S6", gaits::gait_theta_s),
    ("no-constraint", "Fig S2", gaits::no_constraint),
    ("gap-trajectories", "Fig 3A", gap::gap_trajectories),
    ("gap-passage", "Fig 3A", gap::gap_passage),
    (
        "channel-trajectories",
        "Fig 3B",
        channel::channel_trajectories,
    ),
    ("channel-speed", "Fig 3B", channel::channel_speed),
    (
        "broken-walls-trajectories",
        "Fig 3C",
        broken_walls::broken_walls_trajectories,
    ),
    (
        "broken-walls",
        "Fig 3C, Fig S12",
        broken_walls::broken_walls,
    ),
    (
        "broken-walls-open",
        "Fig 3C, Fig S12 (far ends open)",
        broken_walls::broken_walls_open,
    ),
    (
        "broken-walls-z",
        "Fig 3C (spacing z)",
        broken_walls::broken_walls_z,
    ),
    ("curved-trajectories", "Fig 3D", curved::curved_trajectories),
    (
        "curved-three-trajectories",
        "Fig 3D (three curvatures)",
        curved::curved_trajectories,
    ),
    ("curved-leaving", "Fig 3D", curved::curved_leaving),
    (
        "inverted-free",
        "Fig S13E (free space)",
        curved::inverted_free,
    ),
    ("transport", "Fig 4A", transport::transport),
    (
        "transport-size",
        "Fig 4A (d_obj 1.5-15 cm)",
        transport::transport_size,
    ),
    (
        "transport-mobility",
        "Fig 4A (disc mobility)",
        transport::transport_mobility,
    ),
    (
        "transport-offset",
        "Fig 4A (offset start)",
        transport::transport_offset,
    ),
    (
        "transport-snapshots",
        "Fig 4A (push)",
        transport::transport_snapshots,
    ),
    (
        "transport-snapshots-pull",
        "Fig 4A (pull)",
        transport::transport_snapshots_pull,
    ),
    (
        "transport-snapshots-pass",
        "Fig 4A (pass)",
        transport::transport_snapshots_pass,
    ),
    (
        "transport-snapshots-wrap",
        "Fig 4A (wrap)",
        transport::transport_snapshots_wrap,
    ),
    ("enclosure", "Fig 4A (enclosure)", transport::enclosure),
    (
        "enclosure-snapshots",
        "Fig 4A (enclosure)",
        transport::enclosure_snapshots,
    ),
    (
        "two-linkbots-competitive",
        "Fig 4B",
        two_linkbots::two_competitive,
    ),
    (
        "two-linkbots-cooperative",
        "Fig 4B",
        two_linkbots::two_cooperative,
    ),
    (
        "two-linkbots-outcomes",
        "Fig 4B",
        two_linkbots::two_outcomes,
    ),
    (
        "accuracy-wall-speed",
        "accuracy",
        accuracy::accuracy_wall_speed,
    ),
    ("accuracy-msd", "accuracy", accuracy::accuracy_msd),
    ("performance", "performance", performance::performance),
];

/// The names `figure = "..."` accepts.
pub fn names() -> Vec<&'static str> {
    FIGURES.iter().map(|f| f.0).collect()
}

/// Runs figure `name` for a `figure` stage. `outs` must be `DIR/STEM.png`, `DIR/STEM.svg` and
/// `DIR/STEM.md` (the caption, read by the `index` stage), in any order. Returns the figure
/// drawn, for a caller that also wants its digest.
pub fn make(
    name: &str,
    inputs: &[PathBuf],
    outs: &[PathBuf],
    profile: &str,
) -> Result<Figure, String> {
    let (_, paper, f) = lookup(name)?;
    let png = outs
        .iter()
        .find(|o| o.extension().is_some_and(|e| e == "png"))
        .ok_or_else(|| format!("figure {name}: the stage must declare a .png output"))?;
    let dir = png.parent().unwrap_or(Path::new("."));
    let stem = png
        .file_stem()
        .and_then(|s| s.to_str())
        .ok_or_else(|| format!("figure {name}: {} has no file name", png.display()))?;
    let want: Vec<PathBuf> = ["png", "svg", "md"]
        .iter()
        .map(|e| dir.join(format!("{stem}.{e}")))
        .collect();
    let mut got = outs.to_vec();
    got.sort();
    let mut w = want.clone();
    w.sort();
    if got != w {
        return Err(format!(
            "figure {name}: outputs must be exactly {} (the figure, its SVG and its caption)",
            want.iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let figure = f(&Inputs {
        paths: inputs,
        figure: stem,
    })
    .map_err(|e| e.to_string())?;
    figure.render(dir, stem).map_err(|e| e.to_string())?;
    let caption = &figure.caption;
    let failed = failed_note(inputs).map_err(|e| format!("figure {name}: {e}"))?;
    let text = format!("<!-- {paper} -->\n**{paper}.** {caption}{failed} Profile `{profile}`.\n");
    write_atomic(&want[2], &text)?;
    Ok(figure)
}

/// The caption's sentence on failed runs, empty when there are none: the runs of the figure's
/// ensembles that the engine stopped (a non-finite state, a broken link, no initial
/// condition), summed over its table inputs (`failed_runs` of each points.csv) and its
/// ensemble inputs (`runs/status` of each point file) when it has no table input (a figure
/// that reads an ensemble's tables and its point files reads the same runs twice). A figure
/// never shows fewer runs than its ensembles ran without saying so.
fn failed_note(inputs: &[PathBuf]) -> Result<String, String> {
    let (mut failed, mut runs) = (0usize, 0usize);
    let (mut e_failed, mut e_runs) = (0usize, 0usize);
    for p in inputs {
        let points = p.join("points.csv");
        if points.is_file() {
            let t = crate::inputs::Csv::read(&points).map_err(|e| e.to_string())?;
            for r in 0..t.height() {
                let n = |c: &str| t.num(r, c);
                if n("failed_runs").is_finite() {
                    failed += n("failed_runs") as usize;
                    runs += n("runs") as usize;
                }
            }
        } else if linkbots_analysis::point::is_ensemble(p) {
            for f in linkbots_analysis::point::point_files(p).map_err(|e| e.to_string())? {
                let status = linkbots_analysis::point::statuses(&f).map_err(|e| e.to_string())?;
                e_failed += status.iter().filter(|&&s| s != 0).count();
                e_runs += status.len();
            }
        }
    }
    if runs == 0 {
        (failed, runs) = (e_failed, e_runs);
    }
    Ok(match failed {
        0 => String::new(),
        k => format!(
            " **{k} of {runs} runs failed** in the ensembles this figure reads (stopped by the engine: a non-finite state, a broken link or no initial condition; `failed_runs` in points.csv, `status` in runs.csv): they are in no gait, class or sample."
        ),
    })
}

/// Builds figure `name` from its inputs without drawing it.
pub fn build(name: &str, inputs: &[PathBuf]) -> Result<Figure, String> {
    let (_, _, f) = lookup(name)?;
    f(&Inputs {
        paths: inputs,
        figure: name,
    })
    .map_err(|e| format!("figure {name}: {e}"))
}

fn lookup(name: &str) -> Result<&'static (&'static str, &'static str, Make), String> {
    FIGURES
        .iter()
        .find(|f| f.0 == name)
        .ok_or_else(|| format!("unknown figure \"{name}\"; known: {}", names().join(", ")))
}

/// Writes the index page `reports/README.md` from the caption files of the figure stages: every
/// figure as a markdown image link (relative to the page) with its caption.
pub fn index(captions: &[PathBuf], out: &Path, profile: &str) -> Result<(), String> {
    let base = out.parent().unwrap_or(Path::new("."));
    let mut text = format!(
        "# Figures\n\nGenerated by `linkbots reproduce --profile {profile}` (stage `index` of \
         `pipelines/paper.toml`); do not edit by hand. Each figure is a PNG with an SVG next to \
         it; the caption gives the paper figure and the ensemble size read from the data. The \
         `paper` profile (1000 seeds per point) writes the same layout. The simulated \
         counterparts of the paper's videos S1-S5 follow the figures (`reports/movies/`, H.264 \
         MP4).\n\nTables behind the \
         figures: `reports/tables/<ensemble>/*.csv` (columns in `docs/analysis.md`).\n"
    );
    for c in captions {
        let body = std::fs::read_to_string(c)
            .map_err(|e| format!("{}: cannot read caption: {e}", c.display()))?;
        let stem = c
            .file_stem()
            .and_then(|s| s.to_str())
            .ok_or_else(|| format!("{}: no file name", c.display()))?;
        let body: String = body
            .lines()
            .filter(|l| !l.starts_with("<!--"))
            .collect::<Vec<_>>()
            .join("\n");
        // A movie stage's caption sits next to its MP4 (`reports/movies/`).
        let mp4 = c.with_extension("mp4");
        if mp4.is_file() {
            let rel = mp4.strip_prefix(base).unwrap_or(&mp4);
            text.push_str(&format!(
                "\n## Video {stem} (simulated)\n\n<video src=\"{0}\" controls width=\"640\"></video>\n\n{1} ([MP4]({0}))\n",
                rel.display(),
                body.trim()
            ));
            continue;
        }
        let png = c.with_extension("png");
        let rel = png.strip_prefix(base).unwrap_or(&png);
        let svg = c.with_extension("svg");
        let rel_svg = svg.strip_prefix(base).unwrap_or(&svg);
        text.push_str(&format!(
            "\n## {stem}\n\n![{stem}]({})\n\n{} ([SVG]({}))\n",
            rel.display(),
            body.trim(),
            rel_svg.display()
        ));
    }
    write_atomic(out, &text)
}

/// Writes `text` under `NAME.partial`, then renames it, so a file under its final name is whole.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), String> {
    let tmp = path.with_extension("partial");
    std::fs::write(&tmp, text)
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|e| format!("{}: cannot write: {e}", path.display()))
}

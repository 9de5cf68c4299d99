//! `linkbots`: the command line. It parses arguments, calls the library crates
//! (`linkbots_study` for the study's commands, `linkbots_formats`, `linkbots_figures`, ...) and
//! prints; every user-facing error is printed as one line naming the file and field, with a
//! non-zero exit.

mod analyze_cmd;
mod audit_cmd;
mod check_cmd;
mod claims_cmd;
mod design_cmd;
mod ensemble_cmd;
mod export_cmd;
mod inspect_cmd;
mod labels_cmd;
mod movie_cmd;
mod reproduce_cmd;

use clap::{Parser, Subcommand, ValueEnum};
use linkbots_scene::{Overrides, load};
use linkbots_sim::{Plan, Scheme};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "linkbots",
    version,
    about = "Simulate link-bots: V-shaped chains of self-propelled vibrated bots"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum IsaArg {
    Baseline,
    Avx2,
    Avx512,
}

#[derive(Clone, Copy, ValueEnum)]
enum SchemeArg {
    Consistent,
    Paper,
    Substep,
}

#[derive(Subcommand)]
enum Command {
    /// Run one scene with one seed and write its trajectory to HDF5.
    Simulate {
        /// Scene file (TOML).
        scene: PathBuf,
        /// Random seed.
        #[arg(long)]
        seed: u64,
        /// Replica id within the seed (ensembles use 0, 1, 2, ...).
        #[arg(long, default_value_t = 0)]
        replica: u64,
        /// Simulated time in s (overrides the scene).
        #[arg(long)]
        duration: Option<f64>,
        /// Time step in s (overrides the scene).
        #[arg(long)]
        dt: Option<f64>,
        /// Record every k-th step (overrides the scene).
        #[arg(long)]
        record_every: Option<u64>,
        /// Dynamics (overrides the scene).
        #[arg(long, value_enum)]
        scheme: Option<SchemeArg>,
        /// Output HDF5 file.
        #[arg(long)]
        out: PathBuf,
    },
    /// Check a scene file and print the kernels it compiles to and its stability limit.
    Validate {
        /// Scene file (TOML).
        scene: PathBuf,
    },
    /// Print every model parameter with unit, default and allowed range.
    Params {
        /// Print the Markdown table embedded in docs/model.md.
        #[arg(long)]
        markdown: bool,
    },
    /// Print every column of every analysis table with type, unit and meaning.
    Columns {
        /// Print the Markdown tables embedded in docs/analysis.md.
        #[arg(long)]
        markdown: bool,
    },
    /// Run the stale stages of a pipeline manifest (ensembles, analyses, figures).
    Reproduce {
        /// Pipeline manifest.
        #[arg(default_value = "pipelines/paper.toml")]
        manifest: PathBuf,
        /// Profile: quick (CI-sized) or paper (1000 seeds per point).
        #[arg(long, default_value = "quick")]
        profile: String,
        /// Stages run at once.
        #[arg(long, default_value_t = 1)]
        jobs: usize,
        /// Print the stage graph and what would run; run nothing.
        #[arg(long)]
        dry_run: bool,
        /// Write outputs (and read what stages make, and keep the lock) under DIR instead of the
        /// profile's `workdir` or, without one, the manifest's root. Sources are still read from
        /// the root.
        #[arg(long, value_name = "DIR")]
        workdir: Option<PathBuf>,
        /// Run only this stage and the stale stages it depends on (repeatable).
        #[arg(long = "only", value_name = "STAGE")]
        only: Vec<String>,
        #[command(flatten)]
        cluster: reproduce_cmd::ClusterArgs,
    },
    /// Build one figure of the registry from input paths: write its PNG, SVG and caption, or
    /// print its value as text (`--digest`, what the figure snapshot tests compare).
    Figure {
        /// Figure name (one of the `figure = "..."` names of pipelines/paper.toml).
        name: String,
        /// Input paths, in the order the figure's stage declares them.
        #[arg(long = "input", required = true)]
        inputs: Vec<PathBuf>,
        /// Output directory of STEM.png / STEM.svg / STEM.md (the stem is the figure name).
        #[arg(long, required_unless_present = "digest")]
        out: Option<PathBuf>,
        /// Print the figure's value as text instead of drawing it.
        #[arg(long)]
        digest: bool,
    },
    /// Work-precision: every integrator and dt against a fine reference, with error bars and
    /// wall time; writes accuracy.csv and accuracy.md.
    Accuracy {
        /// Scene file (a link-bot at a wall along x).
        #[arg(long, default_value = "pipelines/scenes/wall.toml")]
        scene: PathBuf,
        /// Replicas per setting.
        #[arg(long, default_value_t = 64)]
        replicas: u64,
        /// Simulated time per run (s).
        #[arg(long, default_value_t = 12.0)]
        duration: f64,
        /// Output directory.
        #[arg(long, default_value = "reports/accuracy")]
        out: PathBuf,
    },
    /// Measure bot-steps/s on the standard scenes.
    Bench {
        /// Only this standard scene.
        #[arg(long)]
        scene: Option<String>,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Bot-steps of work per scene.
        #[arg(long, default_value_t = 50_000_000)]
        work: u64,
        /// SIMD instruction set (default: the widest this CPU has).
        #[arg(long, value_enum)]
        isa: Option<IsaArg>,
        /// Noise increments, as `[integrator] increments` (normal, the default, or uniform).
        #[arg(long)]
        increments: Option<String>,
        /// The closing wall projection, as `[integrator] closing_walls` (on, the default, or off).
        #[arg(long)]
        closing_walls: Option<String>,
    },
    /// Run a sweep of a scene over parameters and seeds into one HDF5 file per point; resumable,
    /// shardable (`ensemble run`, `ensemble slurm`, `ensemble merge`).
    Ensemble(ensemble_cmd::EnsembleArgs),
    /// Analyse an ensemble directory: MSD, gaits, escape/passage, transport, shape modes; tidy
    /// Parquet + CSV tables (one row per run and one per sweep point).
    Analyze(analyze_cmd::AnalyzeArgs),
    /// Check solid bodies from an ensemble's full-chain tracks: frames with a link through a
    /// wall, an object or another link, and the worst link stretch (exit 1 on any violation).
    Audit(audit_cmd::AuditArgs),
    /// Draw one run's contact sheet (the chain in the plane beside the signals the classifiers
    /// read, no verdict shown); a seed beyond the point's full tracks is simulated again.
    Inspect(inspect_cmd::InspectArgs),
    /// Write one run (a run file, or `DIR --point P --seed K`) as GSD (HOOMD schema), extended
    /// XYZ or CSV, for HOOMD, OVITO, ASE, MDAnalysis and the like.
    Export(export_cmd::ExportArgs),
    /// Render runs as a movie (MP4 with H.264, or GIF): bots, links, walls, objects, trails, a
    /// time stamp and a scale bar; several seeds of a point side by side.
    Movie(movie_cmd::MovieArgs),
    /// Write a self-contained HTML viewer of runs (data embedded, works from file://): play,
    /// speed, time slider, trails, colour by chain or heading, seeds side by side.
    View(movie_cmd::ViewArgs),
    /// Compare the labelled runs (data/labels/labels.csv) with the classifiers' tables:
    /// confusion matrices with per-class agreement and Wilson 95 % intervals.
    Labels(labels_cmd::LabelsArgs),
    /// Re-run the CI-sized check ensemble with seeds disjoint from the baseline's and compare
    /// every statistic with data/baseline (Holm-corrected tests); fails on a difference.
    Check(check_cmd::CheckArgs),
    /// Evaluate the paper's claims (pipelines/claims.toml) over the analysis tables: writes
    /// reports/claims.md and the CSVs, or prints some claims' rows (`--only`).
    Claims(claims_cmd::ClaimsArgs),
    /// Regenerate the stored baseline of `linkbots check` (`baseline update --reason "..."`).
    Baseline(check_cmd::BaselineArgs),
    /// Inverse design: search a goal file's design space (pipelines/designs/*.toml) for the
    /// link parameters that meet its targets, racing adaptive ensembles, and certify the best
    /// on fresh seeds; writes DIR/design.md, the tables and the figure.
    Design(design_cmd::DesignArgs),
    /// Fit D_t, D_r and v0 to a measured MSD curve (CSV: lag, msd[, se]) and print them as a
    /// `[physics]` snippet for a scene file.
    Calibrate {
        /// CSV file with columns lag (s) and msd (cm^2), optional se.
        csv: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            // One line, whatever a message quotes (the libraries' errors already are; this holds
            // for every message that reaches the user, the Slurm executor's included).
            eprintln!("linkbots: error: {}", linkbots_message::one_line(&msg));
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Simulate {
            scene,
            seed,
            replica,
            duration,
            dt,
            record_every,
            scheme,
            out,
        } => {
            let overrides = Overrides {
                dt,
                duration,
                record_every,
                scheme: scheme.map(|s| match s {
                    SchemeArg::Consistent => Scheme::Consistent,
                    SchemeArg::Paper => Scheme::Paper,
                    SchemeArg::Substep => Scheme::Substep,
                }),
            };
            let w = linkbots_formats::run_file::simulate(&scene, &overrides, seed, replica, &out)?;
            println!(
                "wrote {} ({} frames, {} bots, {} steps)",
                out.display(),
                w.frames,
                w.bots,
                w.steps
            );
            Ok(())
        }
        Command::Figure {
            name,
            inputs,
            out,
            digest,
        } => match out {
            Some(dir) if !digest => {
                let outs: Vec<PathBuf> = ["png", "svg", "md"]
                    .iter()
                    .map(|e| dir.join(format!("{name}.{e}")))
                    .collect();
                linkbots_figures::registry::make(&name, &inputs, &outs, "none").map(|_| ())
            }
            _ => {
                print!(
                    "{}",
                    linkbots_figures::registry::build(&name, &inputs)?.digest()
                );
                Ok(())
            }
        },
        Command::Validate { scene } => {
            let loaded = load(&scene).map_err(|e| e.to_string())?;
            let plan = Plan::compile(&loaded.scene);
            let lim = plan.stability_limit();
            println!("{}: ok", scene.display());
            println!(
                "  bots {}, kernels: {}",
                plan.topo.bots,
                plan.kernels
                    .iter()
                    .map(|k| k.name())
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            println!(
                "  dt {} s, stability limit {:.4e} s ({}), {} steps",
                plan.dt, lim.dt_max, lim.effect, plan.steps
            );
            Ok(())
        }
        Command::Columns { markdown } => {
            use linkbots_tables::schema::TABLES;
            if markdown {
                print!("{}", linkbots_tables::schema::markdown());
            } else {
                for t in TABLES {
                    for c in t.columns {
                        println!(
                            "{}.{} {} [{}]  {}",
                            t.name,
                            c.name,
                            c.kind.word(),
                            c.unit,
                            c.meaning
                        );
                    }
                    for f in t.families {
                        println!("{}.(family) {}", t.name, f.describe());
                    }
                }
            }
            Ok(())
        }
        Command::Params { markdown } => {
            if markdown {
                print!("{}", linkbots_sim::params::markdown_table());
            } else {
                for p in linkbots_sim::params::PARAMS {
                    println!(
                        "[{}] {} = {} {}  allowed {}  {}",
                        p.section().table(),
                        p.key,
                        p.default,
                        p.unit,
                        p.range_text(),
                        p.doc
                    );
                }
            }
            Ok(())
        }
        Command::Reproduce {
            manifest,
            profile,
            jobs,
            dry_run,
            workdir,
            only,
            cluster,
        } => linkbots_study::slurm::reproduce::run(
            &manifest,
            &linkbots_study::kinds::Run {
                profile: &profile,
                jobs,
                dry_run,
                workdir: workdir.as_deref(),
                only: &only,
            },
            &cluster.into(),
        ),
        Command::Accuracy {
            scene,
            replicas,
            duration,
            out,
        } => linkbots_study::accuracy::run(&scene, replicas, duration, &out),
        Command::Bench {
            scene,
            threads,
            work,
            isa,
            increments,
            closing_walls,
        } => linkbots_study::bench::EngineOptions::from_names(
            increments.as_deref(),
            closing_walls.as_deref(),
        )
        .and_then(|engine| {
            linkbots_study::bench::run(
                scene.as_deref(),
                threads,
                work,
                isa.map(|i| match i {
                    IsaArg::Baseline => linkbots_sim::dispatch::Isa::Baseline,
                    IsaArg::Avx2 => linkbots_sim::dispatch::Isa::Avx2,
                    IsaArg::Avx512 => linkbots_sim::dispatch::Isa::Avx512,
                }),
                engine,
                &mut |r| {
                    println!(
                        "{} {:.4e} bot-steps/s  ({} threads, {:.2} s, {} failed)",
                        r.scene, r.rate, r.threads, r.seconds, r.failed
                    )
                },
            )
        }),
        Command::Ensemble(a) => ensemble_cmd::run(a),
        Command::Analyze(a) => analyze_cmd::run(a),
        Command::Audit(a) => audit_cmd::run(a),
        Command::Inspect(a) => inspect_cmd::run(a),
        Command::Export(a) => export_cmd::run(a),
        Command::Labels(a) => labels_cmd::run(a),
        Command::Movie(a) => movie_cmd::movie(a),
        Command::View(a) => movie_cmd::view(a),
        Command::Calibrate { csv } => analyze_cmd::calibrate(&csv),
        Command::Check(a) => check_cmd::check(a),
        Command::Baseline(a) => check_cmd::baseline(a),
        Command::Claims(a) => claims_cmd::run(a),
        Command::Design(a) => design_cmd::run(a),
    }
}

//! The `accuracy` stage and `linkbots accuracy`: the accuracy-versus-time study of a scene
//! (`linkbots_accuracy`), written as accuracy.csv and accuracy.md.

use linkbots_scene::load;
use std::path::Path;

/// `linkbots accuracy`: runs the standard study and writes its tables.
pub fn run(scene: &Path, replicas: u64, duration: f64, out: &Path) -> Result<(), String> {
    let loaded = load(scene).map_err(|e| e.to_string())?;
    if replicas < 2 {
        return Err(format!(
            "--replicas {replicas}: need at least 2 for error bars"
        ));
    }
    if !(duration > 3.0 && duration <= 1e4) {
        return Err(format!(
            "--duration {duration}: allowed (3, 1e4] s (2 s are discarded as transient)"
        ));
    }
    let mut study = linkbots_accuracy::Study::standard(loaded.scene);
    study.replicas = replicas;
    study.duration = duration;
    let outcome =
        linkbots_accuracy::run(&study).map_err(|e| format!("{}: {e}", scene.display()))?;
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let md = format!(
        "Scene {}, {} replicas x {} s (first {} s discarded), seed {}; errors relative to Euler-Maruyama at dt = {} s, +- 1 SE.\n\n{}\n{}\n",
        scene.display(),
        replicas,
        duration,
        study.transient,
        study.seed,
        study.reference_dt,
        outcome.markdown(),
        outcome
            .cheapest(0.01)
            .iter()
            .map(|l| format!("- {l}"))
            .collect::<Vec<_>>()
            .join("\n")
    );
    for (name, text) in [("accuracy.csv", outcome.csv()), ("accuracy.md", md.clone())] {
        let p = out.join(name);
        linkbots_formats::write_atomic(&p, text.as_bytes())?;
    }
    print!("{md}");
    Ok(())
}

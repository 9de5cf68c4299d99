//! Code versions for `linkbots reproduce`: a hash of the sources of the crates behind every
//! stage kind but ensembles (whose version is the engine probe's, `linkbots_ensemble::probe`),
//! so such a stage reruns when the code it depends on changed.

use linkbots_fingerprint::Hasher;
use std::path::Path;

fn walk(dir: &Path, files: &mut Vec<std::path::PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() {
            walk(&p, files);
        } else if p
            .extension()
            .is_some_and(|x| x == "rs" || x == "toml" || x == "html")
        {
            files.push(p);
        }
    }
}

fn main() {
    for krate in [
        "h5", "ensemble", "accuracy", "analysis", "report", "figures", "pipeline", "stats",
        "claims", "movie", "design", "formats", "tables",
    ] {
        let dir = Path::new("..").join(krate);
        println!("cargo::rerun-if-changed={}", dir.join("src").display());
        println!(
            "cargo::rerun-if-changed={}",
            dir.join("Cargo.toml").display()
        );
        let mut files = Vec::new();
        walk(&dir.join("src"), &mut files);
        files.push(dir.join("Cargo.toml"));
        files.sort();
        let mut h = Hasher::new();
        for f in files {
            h.write(f.to_string_lossy().as_bytes());
            if let Ok(b) = std::fs::read(&f) {
                h.write(&b);
            }
        }
        println!(
            "cargo::rustc-env=LINKBOTS_CODE_{}={}",
            krate.to_uppercase(),
            h.hex()
        );
    }
}

//! Inputs of the targets that read a file, not text: written to one directory per process and
//! thread (libFuzzer runs one input at a time per process; the corpus test runs threads), on
//! tmpfs when the machine has one so an execution costs no disk write.

use std::path::{Path, PathBuf};

/// Writes `data` to `name` in this thread's input directory and returns its path.
pub fn input(name: &str, data: &[u8]) -> PathBuf {
    let dir = dir();
    let path = dir.join(name);
    if let Err(e) = std::fs::write(&path, data) {
        panic!(
            "the fuzz harness cannot write its input {}: {e}",
            path.display()
        );
    }
    path
}

fn dir() -> PathBuf {
    thread_local! {
        static DIR: PathBuf = {
            let shm = Path::new("/dev/shm");
            let base = if shm.is_dir() { shm.to_path_buf() } else { std::env::temp_dir() };
            let thread = format!("{:?}", std::thread::current().id());
            let id: String = thread.chars().filter(char::is_ascii_digit).collect();
            let d = base.join(format!("linkbots-fuzz-{}-{id}", std::process::id()));
            if let Err(e) = std::fs::create_dir_all(&d) {
                panic!("the fuzz harness cannot create {}: {e}", d.display());
            }
            d
        };
    }
    DIR.with(Clone::clone)
}

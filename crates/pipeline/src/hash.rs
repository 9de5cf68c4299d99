//! Content hashes of files and directory trees, with the workspace's one hash
//! ([`linkbots_fingerprint`], FNV-1a 64 bit): cheap and stable across platforms. Not
//! cryptographic: it detects changes, not tampering.

use crate::Error;
use linkbots_fingerprint::Hasher;
use std::path::Path;

/// Hash of a file's bytes, or of a directory's files (sorted relative paths and contents);
/// `None` if the path does not exist. Unfinished writes (`*.partial`) and `.writer.lock` (the empty file a running writer holds a lock on) are ignored.
pub fn hash_path(path: &Path) -> Result<Option<String>, Error> {
    if !path.exists() {
        return Ok(None);
    }
    let mut h = Hasher::new();
    let mut files = Vec::new();
    collect(path, path, &mut files)?;
    files.sort();
    for rel in files {
        let full = if rel.is_empty() {
            path.to_path_buf()
        } else {
            path.join(&rel)
        };
        let bytes = std::fs::read(&full).map_err(|source| Error::ReadFile {
            path: full.clone(),
            source,
        })?;
        h.write(rel.as_bytes());
        h.write(&[0]);
        h.write(&bytes);
    }
    Ok(Some(h.hex()))
}

fn collect(root: &Path, p: &Path, out: &mut Vec<String>) -> Result<(), Error> {
    if p.is_file() {
        let rel = p
            .strip_prefix(root)
            .map(|r| r.to_string_lossy().into_owned())
            .unwrap_or_default();
        if !rel.ends_with(".partial") && !rel.ends_with(".writer.lock") {
            out.push(rel);
        }
        return Ok(());
    }
    let list_error = |source| Error::ListDir {
        path: p.to_path_buf(),
        source,
    };
    for e in std::fs::read_dir(p).map_err(list_error)? {
        let e = e.map_err(list_error)?;
        collect(root, &e.path(), out)?;
    }
    Ok(())
}

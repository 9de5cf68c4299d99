//! Where an ensemble directory stands, from its files alone: which points and blocks are done,
//! which blocks are being written, which are missing, and which shards those belong to.
//!
//! Files are the record of completion (a block file exists only once it is complete, see
//! [`crate::store`]), so this needs neither the sweep's scenes nor the scheduler, reads no HDF5
//! and lists one directory per unfinished point: cheap enough to poll a 100 000-block sweep on a
//! shared filesystem. Whether a missing block's task is still queued is the caller's question
//! (the command line asks Slurm).

use crate::store::{LOCK, block_path, lock_err, point_path};
use crate::{Error, LockProblem};
use std::path::Path;

/// The state of an ensemble directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Status {
    /// Sweep points.
    pub points: usize,
    /// Blocks per point.
    pub blocks_per_point: usize,
    /// Points whose point file exists.
    pub points_done: usize,
    /// Blocks done: every block of a finished point, and the block files of the others.
    pub blocks_done: usize,
    /// Blocks not done whose `.partial` file exists (a writer is at work, or was killed).
    pub blocks_writing: Vec<(usize, usize)>,
    /// Blocks not done, as (point, block), in work-list order (`.partial` ones included).
    pub missing: Vec<(usize, usize)>,
}

impl Status {
    /// Every block of the sweep.
    pub fn blocks(&self) -> usize {
        self.points * self.blocks_per_point
    }

    /// The shards (of `shards`) that still have a block to do: work item `p * blocks + b`
    /// belongs to shard `item mod shards` ([`crate::exec`]).
    pub fn shards_missing(&self, shards: usize) -> Vec<usize> {
        let mut s: Vec<usize> = self
            .missing
            .iter()
            .map(|&(p, b)| (p * self.blocks_per_point + b) % shards.max(1))
            .collect();
        s.sort_unstable();
        s.dedup();
        s
    }
}

fn lock_int(t: &toml::Table, key: &str, dir: &Path) -> Result<usize, Error> {
    t.get(key)
        .and_then(toml::Value::as_integer)
        .and_then(|i| usize::try_from(i).ok())
        .ok_or_else(|| lock_err(dir, LockProblem::NoSweep))
}

/// Reads the state of `dir` (an ensemble directory: it must have a `sweep.lock`).
pub fn status(dir: &Path) -> Result<Status, Error> {
    let text = std::fs::read_to_string(dir.join(LOCK))
        .map_err(|e| lock_err(dir, LockProblem::NotOutputDir(e)))?;
    let t: toml::Table = text
        .parse()
        .map_err(|_| lock_err(dir, LockProblem::NotToml))?;
    let points = lock_int(&t, "points", dir)?;
    let nb = lock_int(&t, "blocks_per_point", dir)?;
    let mut st = Status {
        points,
        blocks_per_point: nb,
        points_done: 0,
        blocks_done: 0,
        blocks_writing: Vec::new(),
        missing: Vec::new(),
    };
    for p in 0..points {
        if point_path(dir, p).exists() {
            st.points_done += 1;
            st.blocks_done += nb;
            continue;
        }
        for b in 0..nb {
            let path = block_path(dir, p, b);
            if path.exists() {
                st.blocks_done += 1;
                continue;
            }
            let mut partial = path.into_os_string();
            partial.push(".partial");
            if Path::new(&partial).exists() {
                st.blocks_writing.push((p, b));
            }
            st.missing.push((p, b));
        }
    }
    Ok(st)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn done_writing_and_missing_blocks_come_from_file_names() -> Result<(), std::io::Error> {
        let dir = std::env::temp_dir().join(format!("linkbots-status-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("parts/point-0001"))?;
        std::fs::write(dir.join(LOCK), "points = 2\nblocks_per_point = 3\n")?;
        // Point 0 is merged; point 1 has block 0, block 1 half-written, block 2 not started.
        std::fs::write(point_path(&dir, 0), b"")?;
        std::fs::write(block_path(&dir, 1, 0), b"")?;
        std::fs::write(dir.join("parts/point-0001/block-0001.h5.partial"), b"")?;
        let st = status(&dir).map_err(|e| std::io::Error::other(e.to_string()))?;
        assert_eq!((st.points_done, st.blocks_done, st.blocks()), (1, 4, 6));
        assert_eq!(st.blocks_writing, [(1, 1)]);
        assert_eq!(st.missing, [(1, 1), (1, 2)]);
        // Work items 4 and 5: shards 0 and 1 of 2, shards 4 and 0 of 5.
        assert_eq!(st.shards_missing(2), [0, 1]);
        assert_eq!(st.shards_missing(5), [0, 4]);
        assert!(status(&dir.join("nope")).is_err());
        std::fs::remove_dir_all(&dir)
    }
}

//! Shared fixtures for the integration tests: unique temp paths and one
//! `FileSpec` that covers every layout the pipeline writes.

#![allow(dead_code, clippy::unwrap_used)]

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use linkbots_h5::{ALLOW_NONFINITE, Attr, Data, Dataset, FileSpec};

/// A fresh path under the system temp dir, unique per process and call, so
/// tests can run in parallel without a tempfile crate.
pub fn temp_path(name: &str) -> PathBuf {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.subsec_nanos())
        .unwrap_or(0);
    std::env::temp_dir().join(format!(
        "linkbots-h5-test-{}-{n}-{nanos}-{name}.h5",
        std::process::id()
    ))
}

/// Removes the file (and a stray `.partial`) when dropped, so a failing test
/// does not litter the temp dir.
pub struct Cleanup(pub PathBuf);

impl Drop for Cleanup {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
        let mut p = self.0.clone().into_os_string();
        p.push(".partial");
        let _ = std::fs::remove_file(p);
    }
}

pub const BIG_PATH: &str = "particles/chain0/position/value";
pub const BIG_SHAPE: [usize; 3] = [5000, 7, 2];
pub const BIG_CHUNK: [usize; 3] = [4, 7, 2];

/// Deterministic, non-trivial f64 values (so compression has real work and
/// a byte-order or chunk-placement bug cannot hide behind zeros).
pub fn f64_values(n: usize, salt: f64) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let x = i as f64;
            (x * 0.37 + salt).sin() * 1e3 + x * 1e-3
        })
        .collect()
}

pub fn i64_values(n: usize, salt: i64) -> Vec<i64> {
    (0..n as i64)
        .map(|i| i.wrapping_mul(2_654_435_761).wrapping_add(salt) % 1_000_003 - 500_000)
        .collect()
}

/// Every attribute kind, including edge values.
pub fn all_attr_kinds(prefix: &str) -> Vec<(String, Attr)> {
    vec![
        (format!("{prefix}_f64"), Attr::F64(-0.1)),
        (format!("{prefix}_f64_neg_zero"), Attr::F64(-0.0)),
        (format!("{prefix}_i64"), Attr::I64(i64::MIN)),
        (format!("{prefix}_i64_max"), Attr::I64(i64::MAX)),
        (
            format!("{prefix}_str"),
            Attr::Str(format!("{prefix} µm ✓ value")),
        ),
        (format!("{prefix}_str_empty"), Attr::Str(String::new())),
        (
            format!("{prefix}_f64s"),
            Attr::F64s(vec![1.5, f64::MIN_POSITIVE, f64::MAX, 5e-324]),
        ),
        (format!("{prefix}_f64s_one"), Attr::F64s(vec![2.5])),
        (
            format!("{prefix}_i64s"),
            Attr::I64s(vec![1, -2, 3, i64::MAX]),
        ),
        (format!("{prefix}_i64s_one"), Attr::I64s(vec![42])),
        (
            format!("{prefix}_strs"),
            Attr::Strs(vec!["none".into(), "periodic ✓".into(), String::new()]),
        ),
        (
            format!("{prefix}_strs_one"),
            Attr::Strs(vec!["none".into()]),
        ),
    ]
}

fn ds(path: &str, shape: &[usize], data: Data, chunk: Option<&[usize]>, compress: bool) -> Dataset {
    Dataset {
        path: path.to_string(),
        shape: shape.to_vec(),
        data,
        chunk: chunk.map(<[usize]>::to_vec),
        compress,
        attrs: vec![("unit".to_string(), Attr::Str("m".to_string()))],
    }
}

/// A spec covering every layout: f64 and i64, rank 1/2/3, contiguous,
/// chunked, chunked+compressed, partial edge chunks, a >1024-chunk dataset,
/// a scalar, an empty dataset, nested and empty groups, all attribute kinds.
pub fn full_spec() -> FileSpec {
    let big_n: usize = BIG_SHAPE.iter().product();
    let mut with_nan = ds(
        "diagnostics/with_nan",
        &[4],
        Data::F64(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1.0]),
        None,
        false,
    );
    with_nan
        .attrs
        .push((ALLOW_NONFINITE.to_string(), Attr::I64(1)));
    let mut big = ds(
        BIG_PATH,
        &BIG_SHAPE,
        Data::F64(f64_values(big_n, 0.5)),
        Some(&BIG_CHUNK),
        true,
    );
    big.attrs.extend(all_attr_kinds("ds"));
    FileSpec {
        root_attrs: all_attr_kinds("root"),
        groups: vec![
            ("particles".to_string(), all_attr_kinds("grp")),
            (
                "particles/chain0".to_string(),
                vec![("n_bots".to_string(), Attr::I64(7))],
            ),
            ("empty_group".to_string(), vec![]),
            ("edge".to_string(), edge_attrs()),
        ],
        datasets: vec![
            big,
            ds(
                "particles/chain0/position/time",
                &[5000],
                Data::F64(f64_values(5000, 1.0)),
                Some(&[512]),
                true,
            ),
            ds(
                "particles/chain0/position/step",
                &[5000],
                Data::I64(i64_values(5000, 3)),
                Some(&[512]),
                true,
            ),
            ds(
                "big_i64_chunked_raw",
                &BIG_SHAPE,
                Data::I64(i64_values(big_n, 9)),
                Some(&BIG_CHUNK),
                false,
            ),
            ds(
                "f64_r1_contig",
                &[10],
                Data::F64(f64_values(10, 2.0)),
                None,
                false,
            ),
            ds(
                "f64_r2_contig",
                &[6, 3],
                Data::F64(f64_values(18, 3.0)),
                None,
                false,
            ),
            ds(
                "f64_r2_chunked_z",
                &[50, 3],
                Data::F64(f64_values(150, 4.0)),
                Some(&[8, 3]),
                true,
            ),
            ds(
                "f64_r3_contig",
                &[4, 3, 2],
                Data::F64(f64_values(24, 5.0)),
                None,
                false,
            ),
            ds(
                "f64_r3_chunked",
                &[9, 5, 2],
                Data::F64(f64_values(90, 6.0)),
                Some(&[2, 2, 2]),
                false,
            ),
            ds(
                "f64_r3_chunked_z",
                &[9, 5, 2],
                Data::F64(f64_values(90, 7.0)),
                Some(&[4, 5, 1]),
                true,
            ),
            ds(
                "ints/i64_r1_contig",
                &[7],
                Data::I64(i64_values(7, 1)),
                None,
                false,
            ),
            ds(
                "ints/i64_r1_chunked_z",
                &[100],
                Data::I64(i64_values(100, 2)),
                Some(&[33]),
                true,
            ),
            ds(
                "ints/i64_r2_contig",
                &[3, 4],
                Data::I64(i64_values(12, 3)),
                None,
                false,
            ),
            ds(
                "ints/i64_r2_chunked",
                &[10, 4],
                Data::I64(i64_values(40, 4)),
                Some(&[3, 4]),
                false,
            ),
            ds(
                "ints/i64_r3_contig",
                &[2, 3, 4],
                Data::I64(i64_values(24, 5)),
                None,
                false,
            ),
            ds(
                "ints/i64_r3_chunked_z",
                &[6, 3, 4],
                Data::I64(i64_values(72, 6)),
                Some(&[5, 2, 3]),
                true,
            ),
            ds("scalar_f64", &[], Data::F64(vec![6.25]), None, false),
            ds("empty_f64", &[0, 3], Data::F64(vec![]), None, false),
            with_nan,
        ],
    }
}

/// Attribute edge cases: empty arrays, an attribute over the 64 KiB
/// object-header message limit, a long string, and many attributes on one
/// object (which forces dense attribute storage in the C library's terms).
pub fn edge_attrs() -> Vec<(String, Attr)> {
    let mut v = vec![
        ("empty_f64s".to_string(), Attr::F64s(vec![])),
        ("empty_i64s".to_string(), Attr::I64s(vec![])),
        (
            "big_f64s".to_string(),
            Attr::F64s((0..10_000).map(|i| i as f64 * 0.5).collect()),
        ),
        ("long_str".to_string(), Attr::Str("xyz".repeat(30_000))),
    ];
    v.extend((0..100).map(|i| (format!("many_{i:03}"), Attr::I64(i))));
    v
}

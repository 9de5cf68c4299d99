//! External readers: the HDF5 C library's `h5dump` and Python's `h5py` must
//! read every layout we write. This is the test that guards against the
//! backend producing files only it can read (as hdf5-pure once did past 1024
//! chunks).
//!
//! If a tool is missing: with `CI` set the test fails (CI must install it);
//! otherwise it prints a skip notice, so a bare developer machine still runs
//! `cargo test` green.

#![allow(clippy::unwrap_used)]

mod common;

use std::process::Command;

use common::{BIG_PATH, Cleanup, full_spec, temp_path};
use linkbots_h5::{Data, write_atomic};

const INSTALL_HINT: &str = "install with `apt-get install -y hdf5-tools` (h5dump) and \
                            `pip install h5py` (python3 h5py)";

/// Returns false (after printing a skip notice) when the tool is missing
/// locally; panics when it is missing under CI.
fn tool_available(name: &str, probe: &mut Command) -> bool {
    let ok = probe.output().map(|o| o.status.success()).unwrap_or(false);
    if ok {
        return true;
    }
    if std::env::var_os("CI").is_some() {
        panic!("{name} is required when CI is set but is not available; {INSTALL_HINT}");
    }
    eprintln!("SKIP: {name} not available; {INSTALL_HINT}");
    false
}

fn run(cmd: &mut Command) -> (String, String) {
    let out = cmd.output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        out.status.success(),
        "{cmd:?} failed with {}\nstdout (tail):\n{}\nstderr:\n{stderr}",
        out.status,
        &stdout[stdout.len().saturating_sub(4000)..]
    );
    (stdout, stderr)
}

fn expected(path: &str) -> Vec<f64> {
    let spec = full_spec();
    let ds = spec.datasets.into_iter().find(|d| d.path == path).unwrap();
    match ds.data {
        Data::F64(v) => v,
        Data::I64(v) => v.into_iter().map(|x| x as f64).collect(),
    }
}

fn expected_i64_sum(path: &str) -> i128 {
    let spec = full_spec();
    let ds = spec.datasets.into_iter().find(|d| d.path == path).unwrap();
    match ds.data {
        Data::I64(v) => v.into_iter().map(i128::from).sum(),
        Data::F64(_) => panic!("{path} is not i64"),
    }
}

#[test]
fn h5dump_reads_every_layout() {
    if !tool_available("h5dump", Command::new("h5dump").arg("--version")) {
        return;
    }
    let path = temp_path("h5dump");
    let _c = Cleanup(path.clone());
    write_atomic(&path, &full_spec()).unwrap();

    let (header, stderr) = run(Command::new("h5dump").arg("-H").arg(&path));
    assert!(stderr.trim().is_empty(), "h5dump -H stderr: {stderr}");
    for name in [
        "position",
        "value",
        "i64_r3_chunked_z",
        "empty_group",
        "root_str",
        "H5T_IEEE_F64LE",
        "H5T_STD_I64LE",
    ] {
        assert!(
            header.contains(name),
            "h5dump -H output lacks {name}:\n{header}"
        );
    }

    // Dumping the data forces the C library through every chunk of the
    // >1024-chunk dataset.
    let (data, stderr) = run(Command::new("h5dump")
        .arg("-d")
        .arg(format!("/{BIG_PATH}"))
        .arg(&path));
    assert!(stderr.trim().is_empty(), "h5dump -d stderr: {stderr}");
    assert!(
        data.contains("DATASPACE  SIMPLE { ( 5000, 7, 2 ) / ( 5000, 7, 2 ) }"),
        "{}",
        &data[..data.len().min(2000)]
    );
    assert!(
        data.contains("(4999,6,0)"),
        "last row missing from h5dump output"
    );

    // And every other dataset, via a full dump.
    let (_all, stderr) = run(Command::new("h5dump").arg(&path));
    assert!(stderr.trim().is_empty(), "h5dump stderr: {stderr}");
}

/// Python: walk the whole file, read every dataset and attribute, and check
/// known values computed on the Rust side.
const H5PY_SCRIPT: &str = r#"
import sys, json, math
import h5py, numpy as np
path, exp = sys.argv[1], json.loads(sys.argv[2])
n_ds = n_attr = 0
with h5py.File(path, "r") as f:
    def visit(name, obj):
        global n_ds, n_attr
        for k in obj.attrs:
            obj.attrs[k]; n_attr += 1
        if isinstance(obj, h5py.Dataset):
            obj[()]; n_ds += 1
    for k in f.attrs:
        f.attrs[k]; n_attr += 1
    f.visititems(visit)
    assert n_ds == exp["n_datasets"], (n_ds, exp["n_datasets"])
    s = f.attrs["root_str"]
    assert isinstance(s, str) and s == "root \u00b5m \u2713 value", repr(s)
    assert f.attrs["root_str_empty"] == "", repr(f.attrs["root_str_empty"])
    assert int(f.attrs["root_i64"]) == -2**63
    assert float(f.attrs["root_f64"]) == -0.1
    assert list(f.attrs["root_i64s"]) == [1, -2, 3, 2**63 - 1]
    assert list(f.attrs["root_strs"]) == ["none", "periodic \u2713", ""], f.attrs["root_strs"]
    assert list(f["particles"].attrs["grp_f64s"]) == [1.5, 2.2250738585072014e-308, 1.7976931348623157e308, 5e-324]
    assert f["particles/chain0"].attrs["n_bots"] == 7
    big = f[exp["big"]]
    assert big.shape == (5000, 7, 2) and big.chunks == (4, 7, 2), (big.shape, big.chunks)
    assert big.compression == "gzip" and big.shuffle, (big.compression, big.shuffle)
    assert big.dtype == np.float64
    b = big[()]
    assert b[-1, -1, -1] == float(exp["big_last"]), (b[-1, -1, -1], exp["big_last"])
    assert b[1234, 3, 1] == float(exp["big_mid"])
    assert math.isclose(math.fsum(b.ravel()), float(exp["big_sum"]), rel_tol=1e-12)
    assert big.attrs["unit"] == "m"
    raw = f["big_i64_chunked_raw"]
    assert raw.dtype == np.int64 and raw.compression is None and raw.chunks == (4, 7, 2)
    assert int(raw[()].sum(dtype=np.int64)) == exp["raw_sum"]
    assert int(f["ints/i64_r3_chunked_z"][()].sum()) == exp["r3z_sum"]
    assert f["f64_r2_contig"].chunks is None
    assert f["scalar_f64"].shape == () and f["scalar_f64"][()] == 6.25
    assert f["empty_f64"].shape == (0, 3)
    w = f["diagnostics/with_nan"][()]
    assert np.isnan(w[0]) and w[1] == np.inf and w[2] == -np.inf and w[3] == 1.0
    assert "empty_group" in f and len(f["empty_group"]) == 0
    e = f["edge"].attrs
    assert len(e["empty_f64s"]) == 0 and len(e["empty_i64s"]) == 0
    assert len(e["big_f64s"]) == 10000 and e["big_f64s"][-1] == 4999.5
    assert e["long_str"] == "xyz" * 30000
    assert len(e) == 104 and e["many_099"] == 99
print(f"h5py OK: {n_ds} datasets, {n_attr} attributes")
"#;

#[test]
fn h5py_reads_every_layout() {
    if !tool_available(
        "python3 with h5py",
        Command::new("python3").args(["-c", "import h5py"]),
    ) {
        return;
    }
    let path = temp_path("h5py");
    let _c = Cleanup(path.clone());
    let spec = full_spec();
    write_atomic(&path, &spec).unwrap();
    let big = expected(BIG_PATH);
    // Rust's `{:?}` for f64 is the shortest repr that round-trips, and Python
    // `float()` parses it exactly.
    let exp = format!(
        r#"{{"n_datasets": {}, "big": "{BIG_PATH}", "big_last": "{:?}", "big_mid": "{:?}", "big_sum": "{:?}", "raw_sum": {}, "r3z_sum": {}}}"#,
        spec.datasets.len(),
        big[big.len() - 1],
        big[(1234 * 7 + 3) * 2 + 1],
        big.iter().sum::<f64>(),
        expected_i64_sum("big_i64_chunked_raw"),
        expected_i64_sum("ints/i64_r3_chunked_z"),
    );
    let (stdout, _) = run(Command::new("python3")
        .arg("-c")
        .arg(H5PY_SCRIPT)
        .arg(&path)
        .arg(&exp));
    assert!(stdout.contains("h5py OK"), "{stdout}");
    println!("{}", stdout.trim());
}

//! Round-trip, validation and robustness tests against our own reader.

#![allow(clippy::unwrap_used)]

mod common;

use common::{
    BIG_CHUNK, BIG_PATH, BIG_SHAPE, Cleanup, all_attr_kinds, f64_values, full_spec, temp_path,
};
use linkbots_h5::{
    ALLOW_NONFINITE, Attr, Data, Dataset, FileSpec, H5Error, H5Reader, write_atomic,
};

fn partial_of(p: &std::path::Path) -> std::path::PathBuf {
    let mut s = p.as_os_str().to_owned();
    s.push(".partial");
    s.into()
}

/// Bit-level equality so -0.0 vs 0.0 and NaN payloads are checked too.
fn assert_attr_bits(got: &Attr, want: &Attr, what: &str) {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    match (got, want) {
        (Attr::F64(a), Attr::F64(b)) => assert_eq!(a.to_bits(), b.to_bits(), "{what}"),
        (Attr::F64s(a), Attr::F64s(b)) => assert_eq!(bits(a), bits(b), "{what}"),
        _ => assert_eq!(got, want, "{what}"),
    }
}

fn assert_spec_matches(path: &std::path::Path, spec: &FileSpec) {
    let r = H5Reader::open(path).unwrap();
    for (name, want) in &spec.root_attrs {
        assert_attr_bits(&r.attr("/", name).unwrap(), want, name);
        assert_attr_bits(&r.attr("", name).unwrap(), want, name);
    }
    for (g, attrs) in &spec.groups {
        assert!(r.has(g), "group {g}");
        for (name, want) in attrs {
            assert_attr_bits(&r.attr(g, name).unwrap(), want, &format!("{g}@{name}"));
        }
    }
    for ds in &spec.datasets {
        assert!(r.has(&ds.path), "{}", ds.path);
        assert!(r.has(&format!("/{}", ds.path)), "{}", ds.path);
        match &ds.data {
            Data::F64(want) => {
                let (shape, got) = r.f64s(&ds.path).unwrap();
                assert_eq!(shape, ds.shape, "{}", ds.path);
                let gb: Vec<u64> = got.iter().map(|x| x.to_bits()).collect();
                let wb: Vec<u64> = want.iter().map(|x| x.to_bits()).collect();
                assert!(gb == wb, "{}: values differ", ds.path);
            }
            Data::I64(want) => {
                let (shape, got) = r.i64s(&ds.path).unwrap();
                assert_eq!(shape, ds.shape, "{}", ds.path);
                assert!(&got == want, "{}: values differ", ds.path);
            }
        }
        for (name, want) in &ds.attrs {
            assert_attr_bits(
                &r.attr(&ds.path, name).unwrap(),
                want,
                &format!("{}@{name}", ds.path),
            );
        }
    }
}

#[test]
fn round_trip_every_layout_and_attr_kind() {
    let path = temp_path("roundtrip");
    let _c = Cleanup(path.clone());
    let spec = full_spec();
    write_atomic(&path, &spec).unwrap();
    assert!(!partial_of(&path).exists(), ".partial left behind");
    assert_spec_matches(&path, &spec);
    let r = H5Reader::open(&path).unwrap();
    // Implicit intermediate groups exist, nonexistent objects do not.
    assert!(r.has("particles/chain0/position"));
    assert!(r.has("ints"));
    assert!(r.has("") && r.has("/"));
    assert!(!r.has("nope"));
    assert!(!r.has("particles/nope/deeper"));
}

#[test]
fn more_than_1024_chunks_round_trip() {
    let path = temp_path("bigchunks");
    let _c = Cleanup(path.clone());
    let n: usize = BIG_SHAPE.iter().product();
    let chunks: usize = BIG_SHAPE
        .iter()
        .zip(BIG_CHUNK)
        .map(|(s, c)| s.div_ceil(c))
        .product();
    assert!(
        chunks > 1024,
        "fixture must exceed 1024 chunks, has {chunks}"
    );
    let spec = FileSpec {
        datasets: vec![
            Dataset {
                path: BIG_PATH.into(),
                shape: BIG_SHAPE.to_vec(),
                data: Data::F64(f64_values(n, 0.25)),
                chunk: Some(BIG_CHUNK.to_vec()),
                compress: true,
                attrs: vec![],
            },
            Dataset {
                path: "raw".into(),
                shape: BIG_SHAPE.to_vec(),
                data: Data::F64(f64_values(n, 0.75)),
                chunk: Some(BIG_CHUNK.to_vec()),
                compress: false,
                attrs: vec![],
            },
            // 5001 rows: a partial last chunk beyond the 1024 boundary.
            Dataset {
                path: "odd".into(),
                shape: vec![5001, 3],
                data: Data::I64((0..15003).collect()),
                chunk: Some(vec![2, 3]),
                compress: true,
                attrs: vec![],
            },
        ],
        ..FileSpec::default()
    };
    write_atomic(&path, &spec).unwrap();
    assert_spec_matches(&path, &spec);
}

fn one(path: &str, shape: Vec<usize>, data: Data) -> Dataset {
    Dataset {
        path: path.into(),
        shape,
        data,
        chunk: None,
        compress: false,
        attrs: vec![],
    }
}

#[test]
fn nonfinite_refused_naming_dataset_unless_opted_in() {
    let path = temp_path("nan");
    let _c = Cleanup(path.clone());
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let spec = FileSpec {
            datasets: vec![one("a/b/energy", vec![3], Data::F64(vec![1.0, bad, 2.0]))],
            ..FileSpec::default()
        };
        let err = write_atomic(&path, &spec).unwrap_err();
        assert!(
            matches!(err, H5Error::NonFinite { index: 1, .. }),
            "{err:?}"
        );
        let msg = err.to_string();
        assert!(msg.contains("a/b/energy"), "{msg}");
        assert!(msg.contains(&path.display().to_string()), "{msg}");
        assert!(!path.exists() && !partial_of(&path).exists());
    }
    // allow_nonfinite = 0 is not an opt-in.
    let mut ds = one("x", vec![1], Data::F64(vec![f64::NAN]));
    ds.attrs.push((ALLOW_NONFINITE.into(), Attr::I64(0)));
    let spec = FileSpec {
        datasets: vec![ds.clone()],
        ..FileSpec::default()
    };
    assert!(matches!(
        write_atomic(&path, &spec),
        Err(H5Error::NonFinite { .. })
    ));
    ds.attrs[0].1 = Attr::I64(1);
    let spec = FileSpec {
        datasets: vec![ds],
        ..FileSpec::default()
    };
    write_atomic(&path, &spec).unwrap();
    let (_, v) = H5Reader::open(&path).unwrap().f64s("x").unwrap();
    assert!(v[0].is_nan());
}

#[test]
fn invalid_specs_are_rejected_before_touching_disk() {
    let path = temp_path("invalid");
    let _c = Cleanup(path.clone());
    // A previous good file must survive a rejected write.
    let good = FileSpec {
        datasets: vec![one("keep", vec![2], Data::I64(vec![1, 2]))],
        ..FileSpec::default()
    };
    write_atomic(&path, &good).unwrap();

    let chunked = |chunk: Vec<usize>| Dataset {
        chunk: Some(chunk),
        ..one("d/c", vec![4, 3], Data::F64(vec![0.0; 12]))
    };
    let cases: Vec<(&str, FileSpec)> = vec![
        (
            "d/s",
            FileSpec {
                datasets: vec![one("d/s", vec![2, 3], Data::F64(vec![0.0; 5]))],
                ..FileSpec::default()
            },
        ),
        (
            "d/c",
            FileSpec {
                datasets: vec![chunked(vec![2])],
                ..FileSpec::default()
            },
        ),
        (
            "d/c",
            FileSpec {
                datasets: vec![chunked(vec![2, 4])],
                ..FileSpec::default()
            },
        ),
        (
            "d/c",
            FileSpec {
                datasets: vec![chunked(vec![0, 3])],
                ..FileSpec::default()
            },
        ),
        (
            "d/z",
            FileSpec {
                datasets: vec![Dataset {
                    compress: true,
                    ..one("d/z", vec![1], Data::I64(vec![1]))
                }],
                ..FileSpec::default()
            },
        ),
        (
            "d/dup",
            FileSpec {
                datasets: vec![
                    one("d/dup", vec![1], Data::I64(vec![1])),
                    one("/d/dup", vec![1], Data::I64(vec![1])),
                ],
                ..FileSpec::default()
            },
        ),
        (
            "d/x",
            FileSpec {
                datasets: vec![
                    one("d/x", vec![1], Data::I64(vec![1])),
                    one("d/x/y", vec![1], Data::I64(vec![1])),
                ],
                ..FileSpec::default()
            },
        ),
        (
            "d//bad",
            FileSpec {
                datasets: vec![one("d//bad", vec![1], Data::I64(vec![1]))],
                ..FileSpec::default()
            },
        ),
        (
            "d/../up",
            FileSpec {
                datasets: vec![one("d/../up", vec![1], Data::I64(vec![1]))],
                ..FileSpec::default()
            },
        ),
        (
            "g@a",
            FileSpec {
                groups: vec![(
                    "g".into(),
                    vec![("a".into(), Attr::I64(1)), ("a".into(), Attr::I64(2))],
                )],
                ..FileSpec::default()
            },
        ),
        (
            "/@s",
            FileSpec {
                root_attrs: vec![("s".into(), Attr::Str("a\0b".into()))],
                ..FileSpec::default()
            },
        ),
        (
            "g",
            FileSpec {
                groups: vec![("g".into(), vec![]), ("g".into(), vec![])],
                ..FileSpec::default()
            },
        ),
    ];
    for (object, spec) in cases {
        let err = write_atomic(&path, &spec).unwrap_err();
        let msg = err.to_string();
        assert!(matches!(err, H5Error::Invalid { .. }), "{object}: {err:?}");
        assert!(msg.contains(object), "{object}: {msg}");
        assert!(msg.contains(&path.display().to_string()), "{msg}");
        assert!(!partial_of(&path).exists());
    }
    let (_, v) = H5Reader::open(&path).unwrap().i64s("keep").unwrap();
    assert_eq!(
        v,
        vec![1, 2],
        "rejected writes must not touch the existing file"
    );
}

#[test]
fn overwrite_replaces_file_and_leaves_no_partial() {
    let path = temp_path("overwrite");
    let _c = Cleanup(path.clone());
    for v in [1, 2] {
        let spec = FileSpec {
            root_attrs: vec![("v".into(), Attr::I64(v))],
            ..FileSpec::default()
        };
        write_atomic(&path, &spec).unwrap();
        assert_eq!(
            H5Reader::open(&path).unwrap().attr("/", "v").unwrap(),
            Attr::I64(v)
        );
        assert!(!partial_of(&path).exists());
    }
}

#[test]
fn unwritable_location_is_an_io_error_naming_the_file() {
    let path = std::env::temp_dir()
        .join("linkbots-h5-no-such-dir-xyz")
        .join("out.h5");
    let err = write_atomic(&path, &FileSpec::default()).unwrap_err();
    assert!(matches!(err, H5Error::Io { .. }), "{err:?}");
    assert!(err.to_string().contains(&path.display().to_string()));
}

fn assert_open_fails_naming_file(path: &std::path::Path) {
    let err = H5Reader::open(path).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains(&path.display().to_string()), "{msg}");
    assert!(!msg.contains("panicked"), "backend panicked: {msg}");
    assert_eq!(err.file(), path);
    assert!(std::error::Error::source(&err).is_some() || matches!(err, H5Error::NotFound { .. }));
}

#[test]
fn truncated_file_is_an_error_naming_the_file() {
    let good = temp_path("trunc-src");
    let _c1 = Cleanup(good.clone());
    write_atomic(&good, &full_spec()).unwrap();
    let bytes = std::fs::read(&good).unwrap();
    let bad = temp_path("trunc");
    let _c2 = Cleanup(bad.clone());
    for frac in [0.5, 0.01, 0.25, 0.75, 0.99] {
        let cut = ((bytes.len() as f64) * frac) as usize;
        std::fs::write(&bad, &bytes[..cut]).unwrap();
        assert_open_fails_naming_file(&bad);
    }
    // Cutting a few bytes at a time from the front region must never panic
    // either (covers the superblock and root-group header).
    for cut in (0..2048.min(bytes.len())).step_by(7) {
        std::fs::write(&bad, &bytes[..cut]).unwrap();
        assert_open_fails_naming_file(&bad);
    }
}

#[test]
fn non_hdf5_empty_and_missing_files_are_errors_naming_the_file() {
    let p = temp_path("garbage");
    let _c = Cleanup(p.clone());
    std::fs::write(&p, b"this is definitely not an HDF5 file\n".repeat(100)).unwrap();
    assert_open_fails_naming_file(&p);
    std::fs::write(&p, b"").unwrap();
    assert_open_fails_naming_file(&p);
    // Right signature, garbage after it.
    let mut fake = b"\x89HDF\r\n\x1a\n".to_vec();
    fake.extend(std::iter::repeat_n(0xAB, 4096));
    std::fs::write(&p, &fake).unwrap();
    assert_open_fails_naming_file(&p);
    let missing = temp_path("missing");
    let err = H5Reader::open(&missing).unwrap_err();
    assert!(matches!(err, H5Error::Io { .. }));
    assert!(err.to_string().contains(&missing.display().to_string()));
}

#[test]
fn corrupted_bytes_never_panic() {
    let good = temp_path("flip-src");
    let _c1 = Cleanup(good.clone());
    write_atomic(&good, &full_spec()).unwrap();
    let bytes = std::fs::read(&good).unwrap();
    let bad = temp_path("flip");
    let _c2 = Cleanup(bad.clone());
    // Flip bytes across the start of the file (superblock, root header) and
    // then across the whole file (metadata is spread through it); every
    // outcome must be Ok or an error naming the file, never a panic.
    let mut errors = 0usize;
    let dense = (8..bytes.len().min(4096)).step_by(61);
    let sparse = (4096..bytes.len()).step_by(bytes.len() / 200);
    for at in dense.chain(sparse) {
        let mut b = bytes.clone();
        b[at] ^= 0x5A;
        std::fs::write(&bad, &b).unwrap();
        let shown = bad.display().to_string();
        match H5Reader::open(&bad) {
            Err(e) => {
                errors += 1;
                assert!(e.to_string().contains(&shown));
            }
            Ok(r) => {
                for ds in full_spec().datasets {
                    let res = match ds.data {
                        Data::F64(_) => r.f64s(&ds.path).map(|_| ()),
                        Data::I64(_) => r.i64s(&ds.path).map(|_| ()),
                    };
                    if let Err(e) = res {
                        errors += 1;
                        assert!(e.to_string().contains(&shown), "{e}");
                    }
                    let _ = r.attr(&ds.path, "unit");
                }
            }
        }
    }
    // Checksummed metadata and compressed chunks must catch at least some flips.
    assert!(errors > 0, "no corruption was detected at all");
    println!("corruption detected in {errors} reads");
}

#[test]
fn reader_errors_name_file_and_object() {
    let path = temp_path("readerr");
    let _c = Cleanup(path.clone());
    let spec = FileSpec {
        groups: vec![("g".into(), all_attr_kinds("g"))],
        datasets: vec![
            one("g/ints", vec![2], Data::I64(vec![1, 2])),
            one("g/f", vec![1], Data::F64(vec![1.0])),
        ],
        ..FileSpec::default()
    };
    write_atomic(&path, &spec).unwrap();
    let r = H5Reader::open(&path).unwrap();
    let shown = path.display().to_string();

    // Shapes come without reading values, of any element type; a missing dataset is named.
    assert_eq!(r.shape("g/ints").unwrap(), vec![2]);
    assert_eq!(r.shape("g/f").unwrap(), vec![1]);
    assert!(matches!(
        r.shape("g/missing"),
        Err(H5Error::NotFound { .. })
    ));
    let e = r.f64s("g/ints").unwrap_err();
    assert!(matches!(e, H5Error::TypeMismatch { .. }), "{e:?}");
    assert!(e.to_string().contains("/g/ints") && e.to_string().contains(&shown));
    let e = r.i64s("g/f").unwrap_err();
    assert!(matches!(e, H5Error::TypeMismatch { .. }), "{e:?}");
    let e = r.f64s("g").unwrap_err();
    assert!(matches!(e, H5Error::TypeMismatch { .. }), "{e:?}");
    let e = r.f64s("g/missing").unwrap_err();
    assert!(matches!(e, H5Error::NotFound { .. }), "{e:?}");
    assert!(e.to_string().contains("/g/missing") && e.to_string().contains(&shown));
    let e = r.attr("g", "nope").unwrap_err();
    assert!(matches!(e, H5Error::AttrNotFound { .. }), "{e:?}");
    assert!(
        e.to_string().contains("nope")
            && e.to_string().contains("/g")
            && e.to_string().contains(&shown)
    );
    let e = r.attr("g/missing", "x").unwrap_err();
    assert!(matches!(e, H5Error::NotFound { .. }), "{e:?}");
    // Dataset under a dataset path.
    assert!(!r.has("g/ints/deeper"));
}

//! Known FNV-1a vectors, and golden values computed with each of the six copies this crate
//! replaced (verbatim, before they were removed): every stored fingerprint stays valid.

use super::*;

#[test]
fn fnv1a_64_test_vectors() {
    assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
    assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
    assert_eq!(fnv1a(b"foobar"), 0x8594_4171_f739_67e8);
}

#[test]
fn streaming_equals_one_shot() {
    let mut h = Hasher::new();
    h.write(b"foo");
    h.write(b"");
    h.write(b"bar");
    assert_eq!(h.finish(), fnv1a(b"foobar"));
    assert_eq!(Hasher::default().finish(), fnv1a(b""));
    assert_eq!(h.hex(), "85944171f73967e8");
}

#[test]
fn hex_is_zero_padded_and_const_form_agrees() {
    assert_eq!(hex(0xab), "00000000000000ab");
    for h in [0, 0xab, fnv1a(b"a"), u64::MAX] {
        assert_eq!(hex_digits(h).as_slice(), hex(h).as_bytes());
    }
}

/// Old `linkbots_pipeline::fnv1a` (lock deps and outputs hashes).
#[test]
fn golden_pipeline_fnv1a() {
    assert_eq!(hex(fnv1a(b"linkbots")), "73e4a3a47186f6bb");
}

/// Old `linkbots_pipeline::hash_path`: per file (sorted), its relative path, a 0 byte, its bytes.
#[test]
fn golden_pipeline_hash_path_stream() {
    let mut h = Hasher::new();
    for (rel, bytes) in [("a.txt", "alpha\n"), ("sub/b.txt", "beta")] {
        h.write(rel.as_bytes());
        h.write(&[0]);
        h.write(bytes.as_bytes());
    }
    assert_eq!(h.hex(), "c717658b1aa5155d");
    // A single file: empty relative path.
    let mut h = Hasher::new();
    h.write(b"");
    h.write(&[0]);
    h.write(b"alpha\n");
    assert_eq!(h.hex(), "4460650357045851");
}

/// Old `Sweep::fingerprint` (ensemble's private `Fnv`): text, seeds and base seed, then every
/// resolved scene followed by a 0 byte.
#[test]
fn golden_ensemble_sweep_fingerprint_stream() {
    let mut h = Hasher::new();
    h.write(b"[sweep]\nscene = \"wall.toml\"\n");
    h.write(format!("\0seeds={}\0base_seed={}\0", 64, 1000).as_bytes());
    for scene in ["scene one", "scene two"] {
        h.write(scene.as_bytes());
        h.write(b"\0");
    }
    assert_eq!(h.hex(), "c953afe4c249ef74");
}

/// Old `linkbots_baseline::fnv_hex`: every part followed by 0xff.
#[test]
fn golden_baseline_parts() {
    assert_eq!(hex(hash_parts(&[], 0xff)), "cbf29ce484222325");
    assert_eq!(hex(hash_parts(&[b""], 0xff)), "af64724c8602eb6e");
    assert_eq!(
        hex(hash_parts(&[b"[scene]\nwidth = 100\n"], 0xff)),
        "531a56ffa62e460c"
    );
    assert_eq!(
        hex(hash_parts(
            &[
                b"alpha=0.01 base=1000 check=2000 factor=4",
                b"speed|gait.toml|0|mean(v)"
            ],
            0xff
        )),
        "a00d188b57effc81"
    );
}

/// Old `fnv1a_const` + `hex16` of the CLI (the figure code's version, at compile time).
#[test]
fn golden_cli_const_hash() {
    const HEX: [u8; 16] = hex_digits(fnv1a(b"fn figures() {}\n"));
    assert_eq!(&HEX, b"ab2705de8cd6934d");
}

/// Old CLI build script: per source file (sorted), its path then its bytes, no separator.
#[test]
fn golden_build_script_stream() {
    let mut h = Hasher::new();
    for (path, bytes) in [
        ("../sim/Cargo.toml", "[package]\n"),
        ("../sim/src/lib.rs", "//! sim\n"),
    ] {
        h.write(path.as_bytes());
        h.write(bytes.as_bytes());
    }
    assert_eq!(h.hex(), "154e0bf94bf46582");
}

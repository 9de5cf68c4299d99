#![no_main]
//! Target `point_file` (crates/fuzz).
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    linkbots_fuzz::run("point_file", data);
});

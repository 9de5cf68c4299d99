#![no_main]
//! Target `scene` (crates/fuzz).
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    linkbots_fuzz::run("scene", data);
});

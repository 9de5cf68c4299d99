#![no_main]
//! Target `manifest` (crates/fuzz).
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    linkbots_fuzz::run("manifest", data);
});

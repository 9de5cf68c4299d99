#![no_main]
//! Target `cluster` (crates/fuzz).
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    linkbots_fuzz::run("cluster", data);
});

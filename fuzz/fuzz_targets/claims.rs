#![no_main]
//! Target `claims` (crates/fuzz).
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    linkbots_fuzz::run("claims", data);
});

#![no_main]
//! Target `sweep` (crates/fuzz).
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    linkbots_fuzz::run("sweep", data);
});

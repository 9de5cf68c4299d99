#![no_main]
//! Target `run_file` (crates/fuzz).
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    linkbots_fuzz::run("run_file", data);
});

#![no_main]
//! Target `labels` (crates/fuzz).
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    linkbots_fuzz::run("labels", data);
});

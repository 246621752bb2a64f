//! cargo-fuzz target `manifest`: the same entry point as `cargo xtask fuzz --target manifest`.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = fuzz_targets::run_manifest(data);
});

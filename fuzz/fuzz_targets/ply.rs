//! cargo-fuzz target `ply`: the same entry point as `cargo xtask fuzz --target ply`.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = fuzz_targets::run_ply(data);
});

//! cargo-fuzz target `xyz`: the same entry point as `cargo xtask fuzz --target xyz`.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = fuzz_targets::run_xyz(data);
});

//! cargo-fuzz target `map`: the same entry point as `cargo xtask fuzz --target map`.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = fuzz_targets::run_map(data);
});

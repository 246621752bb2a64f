//! cargo-fuzz target `gltf`: the same entry point as `cargo xtask fuzz --target gltf`.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = fuzz_targets::run_gltf(data);
});

//! Fuzz the glTF/GLB reader (no base directory: external buffers are refused).
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(m) = mesh_io::parse_gltf(data, "fuzz.gltf", None) {
        let n = m.n_vertices();
        assert!(m.faces.iter().flatten().all(|&i| (i as usize) < n));
        let _ = mesh_io::validate(&m);
    }
});

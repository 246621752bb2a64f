//! Fuzz the OBJ reader: any input must give Ok (with in-range indices) or a typed error.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(m) = mesh_io::parse_obj(data, "fuzz.obj") {
        let n = m.n_vertices();
        assert!(m.faces.iter().flatten().all(|&i| (i as usize) < n));
        let _ = mesh_io::validate(&m);
    }
});

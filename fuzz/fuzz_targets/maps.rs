//! Fuzz the correspondence readers.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = mesh_io::parse_map_file(data, "fuzz.map");
    let _ = mesh_io::parse_vts(data, "fuzz.vts", Some(1000));
    let _ = mesh_io::parse_vertex_map(data, "fuzz.txt", None);
});

//! Times full exact geodesic rows on a mesh, one thread, and prints one
//! JSON line: `cargo run --release -p geodesic --example exact_rows --
//! MESH [N_ROWS]` (rows from N_ROWS evenly spaced source vertices).
use geodesic::ExactGeodesic;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = args.get(1).expect("usage: exact_rows MESH [N_ROWS]");
    let rows: usize = args.get(2).map_or(20, |s| s.parse().expect("N_ROWS"));
    let mesh = mesh_io::read_mesh(path).expect("readable mesh");
    let solver = ExactGeodesic::new(&mesh).expect("exact solver");
    let n = mesh.n_vertices();
    let clock = Instant::now();
    let (mut windows, mut checksum) = (0usize, 0.0f64);
    for r in 0..rows {
        let s = (r * n / rows.max(1)) as u32;
        let (d, info) = solver.distances_with_info(&[s]).expect("row");
        windows += info.windows_created;
        checksum += d.iter().sum::<f64>();
    }
    let secs = clock.elapsed().as_secs_f64();
    println!(
        "{{\"mesh\":{path:?},\"n_vertices\":{n},\"rows\":{rows},\"seconds_per_row\":{:.5},\"windows_per_row\":{},\"checksum\":{checksum:.12e}}}",
        secs / rows as f64,
        windows / rows.max(1)
    );
}

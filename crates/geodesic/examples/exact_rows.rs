//! Times full exact geodesic rows on a mesh, one thread, and prints one
//! JSON line: `cargo run --release -p geodesic --example exact_rows --
//! MESH [N_ROWS]` (rows from N_ROWS evenly spaced source vertices,
//! default 20).
use geodesic::ExactGeodesic;
use std::error::Error;
use std::time::Instant;

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args.get(1).ok_or("usage: exact_rows MESH [N_ROWS]")?;
    let rows: usize = match args.get(2) {
        Some(s) => s.parse().map_err(|e| format!("N_ROWS {s:?}: {e}"))?,
        None => 20,
    };
    let mesh = mesh_io::read_mesh(path)?;
    let solver = ExactGeodesic::new(&mesh).map_err(|e| format!("{path}: {e}"))?;
    let n = mesh.n_vertices();
    if rows == 0 || n == 0 {
        return Err(format!("{path}: need N_ROWS ≥ 1 and a non-empty mesh").into());
    }
    let clock = Instant::now();
    let (mut windows, mut checksum) = (0usize, 0.0f64);
    for r in 0..rows {
        let s = (r * n / rows) as u32;
        let (d, info) = solver.distances_with_info(&[s])?;
        windows += info.windows_created;
        checksum += d.iter().sum::<f64>();
    }
    let secs = clock.elapsed().as_secs_f64();
    println!(
        "{{\"mesh\":{path:?},\"n_vertices\":{n},\"rows\":{rows},\"seconds_per_row\":{:.5},\"windows_per_row\":{},\"checksum\":{checksum:.12e}}}",
        secs / rows as f64,
        windows / rows
    );
    Ok(())
}

//! Writes the robust Laplacian of a mesh, or the point-cloud Laplacian of a
//! faceless file, for the side-by-side check against `robust_laplacian`
//! (`xtask/scripts/robust_laplacian/compare.py`):
//!
//! ```sh
//! cargo run --release -p dec-operators --example dump_robust_laplacian -- IN.off OUT_PREFIX
//! ```
//!
//! Outputs `OUT_PREFIX.V.txt` (positions), `OUT_PREFIX.F.txt` (faces, 0-based;
//! empty for a point cloud), `OUT_PREFIX.W.txt` (`i j value` per stored
//! entry, 0-based) and `OUT_PREFIX.M.txt` (lumped mass).

use dec_operators::{
    point_cloud_laplacian, robust_laplacian, PointCloudLaplacianOptions, RobustLaplacianOptions,
};
use std::fmt::Write as _;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let [_, input, prefix] = args.as_slice() else {
        return Err("usage: dump_robust_laplacian IN OUT_PREFIX".into());
    };
    let mesh = mesh_io::read_mesh_strict(input)?;
    let (w, mass) = if mesh.faces.is_empty() {
        let (w, m, r) =
            point_cloud_laplacian(&mesh.positions, &PointCloudLaplacianOptions::default())?;
        eprintln!("{input}: point cloud, {} points, {r:?}", mesh.n_vertices());
        (w, m)
    } else {
        let (w, m, r) = robust_laplacian(&mesh, &RobustLaplacianOptions::default())?;
        eprintln!("{input}: mesh, {} vertices, {r:?}", mesh.n_vertices());
        (w, m)
    };
    let mut s = String::new();
    for p in &mesh.positions {
        writeln!(s, "{:e} {:e} {:e}", p[0], p[1], p[2])?;
    }
    std::fs::write(format!("{prefix}.V.txt"), &s)?;
    s.clear();
    for f in &mesh.faces {
        writeln!(s, "{} {} {}", f[0], f[1], f[2])?;
    }
    std::fs::write(format!("{prefix}.F.txt"), &s)?;
    s.clear();
    for j in 0..w.ncols() {
        let rows = w.as_ref().row_idx_of_col_raw(j);
        let vals = w.as_ref().val_of_col(j);
        for (&i, &v) in rows.iter().zip(vals) {
            writeln!(s, "{i} {j} {v:e}")?;
        }
    }
    std::fs::write(format!("{prefix}.W.txt"), &s)?;
    s.clear();
    for m in &mass {
        writeln!(s, "{m:e}")?;
    }
    std::fs::write(format!("{prefix}.M.txt"), &s)?;
    Ok(())
}

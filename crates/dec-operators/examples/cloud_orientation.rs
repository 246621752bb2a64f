//! How well `point_cloud_surface` orients a mesh's vertices taken as a point
//! cloud: per input mesh, the proxy's vertex normals against the mesh's own
//! (the mesh must be consistently oriented; its vertex order is the cloud's).
//!
//! ```sh
//! cargo run --release -p dec-operators --example cloud_orientation -- A.off [B.off …]
//! ```
//!
//! Prints one JSON object per mesh: the proxy report (faces, components,
//! orientation conflicts), the vertices whose proxy normal points against
//! the mesh normal (count and fraction) and the sizes of the largest
//! connected regions of such vertices in the mesh's edge graph (a whole
//! limb reversed shows as one large region; scattered noise as many small
//! ones).

use dec_operators::{point_cloud_surface, vertex_normals, PointCloudLaplacianOptions};

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let files: Vec<String> = std::env::args().skip(1).collect();
    if files.is_empty() {
        return Err("usage: cloud_orientation MESH [MESH …]".into());
    }
    for name in files {
        let mesh = mesh_io::read_mesh_strict(&name)?;
        let (proxy, report) =
            point_cloud_surface(&mesh.positions, &PointCloudLaplacianOptions::default())?;
        let (nm, np) = (vertex_normals(&mesh), vertex_normals(&proxy));
        let n = nm.len();
        let reversed: Vec<bool> = (0..n).map(|i| dot(nm[i], np[i]) < 0.0).collect();
        let mut adj = vec![Vec::new(); n];
        for f in &mesh.faces {
            for k in 0..3 {
                let (a, b) = (f[k] as usize, f[(k + 1) % 3] as usize);
                adj[a].push(b);
                adj[b].push(a);
            }
        }
        let mut seen = vec![false; n];
        let mut regions = Vec::new();
        for s in 0..n {
            if !reversed[s] || seen[s] {
                continue;
            }
            seen[s] = true;
            let (mut stack, mut size) = (vec![s], 0usize);
            while let Some(v) = stack.pop() {
                size += 1;
                for &u in &adj[v] {
                    if reversed[u] && !seen[u] {
                        seen[u] = true;
                        stack.push(u);
                    }
                }
            }
            regions.push(size);
        }
        regions.sort_unstable_by(|a, b| b.cmp(a));
        let count = reversed.iter().filter(|&&r| r).count();
        let largest: Vec<String> = regions.iter().take(5).map(|r| r.to_string()).collect();
        println!(
            "{{\"file\": {:?}, \"vertices\": {n}, \"proxy_faces\": {}, \"components\": {}, \
             \"orientation_conflicts\": {}, \"reversed_vertices\": {count}, \
             \"reversed_fraction\": {:.4}, \"reversed_regions\": {}, \"largest_regions\": [{}]}}",
            name,
            report.n_faces,
            report.n_components,
            report.n_orientation_conflicts,
            count as f64 / n.max(1) as f64,
            regions.len(),
            largest.join(", ")
        );
    }
    Ok(())
}

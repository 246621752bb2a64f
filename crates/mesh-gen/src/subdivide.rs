//! Flat regular subdivision: every triangle split into `m²` congruent ones.

use mesh_io::TriMesh;
use std::collections::HashMap;

/// Splits every triangle of `mesh` into `m × m` triangles (each edge into `m`
/// equal segments, new vertices on the original flat triangles, so the
/// surface, its area and its geodesics are unchanged).
///
/// Vertex order: the original vertices keep their indices `0..n`, then the
/// interior points of every edge (edges in order of first appearance, points
/// from the lower to the higher endpoint index), then the interior points of
/// every face (faces in order). Two meshes with the same connectivity give
/// subdivisions with the same connectivity, so an identity correspondence
/// stays the identity. Orientation of every face is kept.
///
/// Sizes for a closed mesh with `n` vertices, `e` edges, `f` faces:
/// `n + (m − 1)e + (m − 1)(m − 2)/2 · f` vertices and `m² f` faces
/// (FAUST, 6 890 vertices: `m = 5` gives 172 202). `m = 1` returns a copy.
/// Cost `O(m² f)` time and memory; one hash map over the edges.
///
/// ```
/// let s = mesh_gen::icosphere(1); // 42 vertices, 80 faces, 120 edges
/// let d = mesh_gen::subdivide(&s, 3);
/// assert_eq!(d.n_faces(), 9 * 80);
/// assert_eq!(d.n_vertices(), 42 + 2 * 120 + 80);
/// assert_eq!(&d.positions[..42], &s.positions[..]);
/// ```
pub fn subdivide(mesh: &TriMesh, m: usize) -> TriMesh {
    let m = m.max(1);
    if m == 1 {
        return TriMesh::new(mesh.positions.clone(), mesh.faces.clone());
    }
    let mut pos = mesh.positions.clone();
    let lerp = |a: [f64; 3], b: [f64; 3], t: f64| -> [f64; 3] {
        std::array::from_fn(|c| a[c] + (b[c] - a[c]) * t)
    };
    // Interior points of edge (lo, hi): base index, points lo → hi.
    let mut edge_base: HashMap<(u32, u32), u32> = HashMap::new();
    for f in &mesh.faces {
        for c in 0..3 {
            let (a, b) = (f[c], f[(c + 1) % 3]);
            let key = (a.min(b), a.max(b));
            edge_base.entry(key).or_insert_with(|| {
                let base = pos.len() as u32;
                let (pa, pb) = (
                    mesh.positions[key.0 as usize],
                    mesh.positions[key.1 as usize],
                );
                for s in 1..m {
                    pos.push(lerp(pa, pb, s as f64 / m as f64));
                }
                base
            });
        }
    }
    let mut faces = Vec::with_capacity(m * m * mesh.faces.len());
    let mut grid = vec![0u32; (m + 1) * (m + 2) / 2];
    for f in &mesh.faces {
        let [a, b, c] = *f;
        let (pa, pb, pc) = (
            mesh.positions[a as usize],
            mesh.positions[b as usize],
            mesh.positions[c as usize],
        );
        // Point (i, j), 0 ≤ j ≤ i ≤ m: a + (i/m)(b − a) + (j/m)(c − b).
        let idx = |i: usize, j: usize| i * (i + 1) / 2 + j;
        // Vertex on the edge from u to v at step s of m (0 < s < m).
        let on_edge = |u: u32, v: u32, s: usize| -> u32 {
            let key = (u.min(v), u.max(v));
            let base = edge_base[&key];
            let t = if u < v { s } else { m - s };
            base + (t - 1) as u32
        };
        for i in 0..=m {
            for j in 0..=i {
                let v = match (i, j) {
                    (0, 0) => a,
                    (i, 0) if i == m => b,
                    (i, j) if i == m && j == m => c,
                    (i, 0) => on_edge(a, b, i),
                    (i, j) if i == j => on_edge(a, c, i),
                    (i, j) if i == m => on_edge(b, c, j),
                    (i, j) => {
                        let p = lerp(
                            lerp(pa, pb, i as f64 / m as f64),
                            lerp(pa, pc, i as f64 / m as f64),
                            j as f64 / i as f64,
                        );
                        pos.push(p);
                        (pos.len() - 1) as u32
                    }
                };
                grid[idx(i, j)] = v;
            }
        }
        for i in 0..m {
            for j in 0..=i {
                faces.push([
                    grid[idx(i, j)],
                    grid[idx(i + 1, j)],
                    grid[idx(i + 1, j + 1)],
                ]);
                if j < i {
                    faces.push([
                        grid[idx(i, j)],
                        grid[idx(i + 1, j + 1)],
                        grid[idx(i, j + 1)],
                    ]);
                }
            }
        }
    }
    TriMesh::new(pos, faces)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(m: &TriMesh) -> f64 {
        m.surface_area()
    }

    #[test]
    fn subdivision_keeps_the_surface_and_is_a_closed_manifold() {
        let s = crate::icosphere(2);
        for m in 2..=5 {
            let d = subdivide(&s, m);
            assert_eq!(d.n_faces(), m * m * s.n_faces());
            let e = 3 * s.n_faces() / 2;
            assert_eq!(
                d.n_vertices(),
                s.n_vertices() + (m - 1) * e + (m - 1) * (m - 2) / 2 * s.n_faces()
            );
            assert!((area(&d) - area(&s)).abs() < 1e-12 * area(&s));
            let r = crate::topology::check_closed_manifold(&d).unwrap();
            assert_eq!(r.euler, 2);
            assert!(r.signed_volume > 0.0);
        }
    }

    #[test]
    fn equal_connectivity_gives_equal_connectivity() {
        let a = crate::icosphere(1);
        let mut b = a.clone();
        for p in &mut b.positions {
            p[0] *= 2.0;
        }
        let (da, db) = (subdivide(&a, 4), subdivide(&b, 4));
        assert_eq!(da.faces, db.faces);
        assert_ne!(da.positions, db.positions);
    }
}

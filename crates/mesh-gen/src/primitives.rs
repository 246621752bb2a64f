//! Closed-form primitive meshes used as test oracles.

use mesh_io::TriMesh;
use std::collections::HashMap;

/// Unit icosphere: an icosahedron subdivided `level` times (each triangle into
/// four), vertices projected to the unit sphere.
///
/// Vertex count `10·4^level + 2`, face count `20·4^level`; faces are oriented
/// outwards (counter-clockwise seen from outside). Deterministic.
pub fn icosphere(level: u32) -> TriMesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut pos: Vec<[f64; 3]> = vec![
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ];
    for p in &mut pos {
        normalize(p);
    }
    let mut faces: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..level {
        let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
        let mut next = Vec::with_capacity(faces.len() * 4);
        for f in &faces {
            let mut m = [0u32; 3];
            for e in 0..3 {
                let (a, b) = (f[e], f[(e + 1) % 3]);
                let key = (a.min(b), a.max(b));
                m[e] = *mid.entry(key).or_insert_with(|| {
                    let pa = pos[a as usize];
                    let pb = pos[b as usize];
                    let mut p = [
                        0.5 * (pa[0] + pb[0]),
                        0.5 * (pa[1] + pb[1]),
                        0.5 * (pa[2] + pb[2]),
                    ];
                    normalize(&mut p);
                    pos.push(p);
                    (pos.len() - 1) as u32
                });
            }
            next.push([f[0], m[0], m[2]]);
            next.push([f[1], m[1], m[0]]);
            next.push([f[2], m[2], m[1]]);
            next.push([m[0], m[1], m[2]]);
        }
        faces = next;
    }
    TriMesh::new(pos, faces)
}

/// Flat rectangle `[0, a] × [0, b]` in the z = 0 plane, triangulated as an
/// `nx × ny` grid of quads split along alternating diagonals (so the mesh has
/// no preferred direction). Vertex `(i, j)` has index `j·(nx+1) + i`.
/// `(nx+1)(ny+1)` vertices, `2·nx·ny` faces, normals along +z.
///
/// # Panics
/// If `nx == 0` or `ny == 0`.
pub fn grid(nx: usize, ny: usize, a: f64, b: f64) -> TriMesh {
    assert!(nx > 0 && ny > 0);
    let mut pos = Vec::with_capacity((nx + 1) * (ny + 1));
    for j in 0..=ny {
        for i in 0..=nx {
            pos.push([a * i as f64 / nx as f64, b * j as f64 / ny as f64, 0.0]);
        }
    }
    let id = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    let mut faces = Vec::with_capacity(2 * nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let (v00, v10, v01, v11) = (id(i, j), id(i + 1, j), id(i, j + 1), id(i + 1, j + 1));
            if (i + j) % 2 == 0 {
                faces.push([v00, v10, v11]);
                faces.push([v00, v11, v01]);
            } else {
                faces.push([v00, v10, v01]);
                faces.push([v10, v11, v01]);
            }
        }
    }
    TriMesh::new(pos, faces)
}

/// Torus of tube radius `r` around a circle of radius `big_r` in the
/// `z = 0` plane, as an `n × m` wrap-around grid (`n` around the axis, `m`
/// around the tube; vertex `(i, j)` has index `i·m + j`), each quad split
/// along the same diagonal. `n·m` vertices, `2·n·m` faces, Euler
/// characteristic 0 (genus 1), faces oriented outwards.
///
/// # Panics
/// If `n < 3` or `m < 3`.
pub fn torus(n: usize, m: usize, big_r: f64, r: f64) -> TriMesh {
    assert!(n >= 3 && m >= 3, "torus needs n, m ≥ 3");
    let mut pos = Vec::with_capacity(n * m);
    for i in 0..n {
        for j in 0..m {
            let (u, v) = (
                i as f64 / n as f64 * std::f64::consts::TAU,
                j as f64 / m as f64 * std::f64::consts::TAU,
            );
            pos.push([
                (big_r + r * v.cos()) * u.cos(),
                (big_r + r * v.cos()) * u.sin(),
                r * v.sin(),
            ]);
        }
    }
    let id = |i: usize, j: usize| ((i % n) * m + (j % m)) as u32;
    let mut faces = Vec::with_capacity(2 * n * m);
    for i in 0..n {
        for j in 0..m {
            faces.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            faces.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriMesh::new(pos, faces)
}

fn normalize(p: &mut [f64; 3]) {
    let n = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
    for x in p.iter_mut() {
        *x /= n;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn icosphere_counts_and_area() {
        for level in 0..4 {
            let m = icosphere(level);
            assert_eq!(m.n_vertices(), 10 * 4usize.pow(level) + 2);
            assert_eq!(m.n_faces(), 20 * 4usize.pow(level));
        }
        let a = icosphere(5).surface_area();
        assert!((a - 4.0 * std::f64::consts::PI).abs() < 0.01, "area {a}");
    }

    #[test]
    fn grid_area() {
        let g = grid(7, 3, 2.0, 1.5);
        assert_eq!(g.n_vertices(), 32);
        assert!((g.surface_area() - 3.0).abs() < 1e-12);
    }
}

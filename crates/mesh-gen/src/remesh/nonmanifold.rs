//! Injection of non-manifold edges: small "fin" triangles glued onto
//! existing edges, the defect real scans and remeshes carry (SCAPE_a has
//! two per shape).

use super::quality::edges;
use crate::vec3::{cross, norm, sub};
use mesh_io::TriMesh;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Glues `k` fin triangles onto `k` edges of `mesh` chosen at random
/// (ChaCha8 seeded with `seed`) among edges with two faces, no two fins
/// sharing or neighbouring a vertex. Each fin is the triangle `[a, b, n + i]`
/// over the edge `{a, b}` with a new apex vertex `n + i` (appended in fin
/// order) at half the edge's length from its midpoint along the edge's
/// mean face normal, so every fin edge `{a, b}` becomes non-manifold (three
/// faces) and `a`, `b` non-manifold vertices. The fins are the last `k`
/// faces. Fewer fins when the mesh has too few suitable edges. Normals are
/// dropped; colours and texture coordinates of the apex copy those of `a`.
/// Cost `O(F log F)`.
///
/// ```
/// let s = mesh_gen::icosphere(3);
/// let f = mesh_gen::remesh::add_fins(&s, 3, 1);
/// assert_eq!(mesh_io::validate(&f).non_manifold_edges, 3);
/// assert_eq!(f.n_vertices(), s.n_vertices() + 3);
/// ```
pub fn add_fins(mesh: &TriMesh, k: usize, seed: u64) -> TriMesh {
    let n = mesh.n_vertices();
    let mut faces_of_edge: Vec<([u32; 2], u32)> = mesh
        .faces
        .iter()
        .enumerate()
        .flat_map(|(fi, f)| {
            (0..3).map(move |c| {
                let (a, b) = (f[c], f[(c + 1) % 3]);
                ([a.min(b), a.max(b)], fi as u32)
            })
        })
        .collect();
    faces_of_edge.sort_unstable();
    // edges with exactly two faces, with those faces
    let mut candidates: Vec<([u32; 2], [u32; 2])> = Vec::new();
    let mut i = 0;
    while i < faces_of_edge.len() {
        let mut j = i;
        while j < faces_of_edge.len() && faces_of_edge[j].0 == faces_of_edge[i].0 {
            j += 1;
        }
        if j - i == 2 {
            candidates.push((
                faces_of_edge[i].0,
                [faces_of_edge[i].1, faces_of_edge[i + 1].1],
            ));
        }
        i = j;
    }
    candidates.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
    let mut neighbours: Vec<Vec<u32>> = vec![Vec::new(); n];
    for [a, b] in edges(mesh) {
        neighbours[a as usize].push(b);
        neighbours[b as usize].push(a);
    }
    let mut blocked = vec![false; n];
    let mut out = mesh.clone();
    out.normals = None;
    let mut added = 0;
    for ([a, b], [f1, f2]) in candidates {
        if added == k {
            break;
        }
        if blocked[a as usize] || blocked[b as usize] {
            continue;
        }
        for v in [a, b] {
            blocked[v as usize] = true;
            for &u in &neighbours[v as usize] {
                blocked[u as usize] = true;
            }
        }
        let (pa, pb) = (mesh.positions[a as usize], mesh.positions[b as usize]);
        let normal = |f: u32| {
            let p = mesh.faces[f as usize].map(|v| mesh.positions[v as usize]);
            let c = cross(sub(p[1], p[0]), sub(p[2], p[0]));
            let l = norm(c);
            if l > 0.0 {
                [c[0] / l, c[1] / l, c[2] / l]
            } else {
                [0.0; 3]
            }
        };
        let (n1, n2) = (normal(f1), normal(f2));
        let mut d = [n1[0] + n2[0], n1[1] + n2[1], n1[2] + n2[2]];
        let dl = norm(d);
        if dl <= 1e-9 {
            continue; // a folded edge: no well-defined outside
        }
        let h = 0.5 * norm(sub(pb, pa)) / dl;
        for x in &mut d {
            *x *= h;
        }
        let apex = [
            0.5 * (pa[0] + pb[0]) + d[0],
            0.5 * (pa[1] + pb[1]) + d[1],
            0.5 * (pa[2] + pb[2]) + d[2],
        ];
        let id = out.positions.len() as u32;
        out.positions.push(apex);
        if let Some(c) = &mut out.colors {
            c.push(c[a as usize]);
        }
        if let Some(uv) = &mut out.uvs {
            uv.push(uv[a as usize]);
        }
        out.faces.push([a, b, id]);
        added += 1;
    }
    out
}

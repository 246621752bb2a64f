//! Surface nets: polygonise the zero level set of a scalar field sampled on a
//! regular grid, then relax the vertices onto the surface.
//!
//! One vertex per grid cell the surface crosses (at the mean of the cell's
//! edge crossings), one quad per sign-changing grid edge (the four cells
//! around it), each quad split along its shorter diagonal. Quads are wound so
//! that normals point from `f < 0` (inside) to `f ≥ 0` (outside).
//!
//! Before meshing, the sampled signs are disambiguated: while a cell's inside
//! corners or its outside corners are not edge-connected (checkerboard faces,
//! two sheets in one cell), its outside corner closest to the surface is
//! moved just inside. After that every cell patch is a single disk and every
//! mesh edge has exactly two faces.
//!
//! Guarantees: if the field is positive on the grid boundary, every
//! sign-changing edge has all four cells, so the output is closed, oriented
//! and manifold. Its genus is that of the (disambiguated) sampled solid:
//! features thinner than a cell may merge or vanish, so callers check with
//! [`crate::topology::check_closed_manifold`] and retry with another grid
//! ([`crate::polygonise::polygonise`] does).

use crate::vec3::{add, norm, scale, sub, V3};
use mesh_io::TriMesh;

/// A regular sampling grid: `dims[a]` nodes along axis `a`, spacing `h`,
/// node `(i, j, k)` at `origin + h·(i, j, k)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// Position of node `(0, 0, 0)`.
    pub origin: [f64; 3],
    /// Node spacing (metres).
    pub h: f64,
    /// Node counts per axis (each ≥ 2).
    pub dims: [usize; 3],
}

impl Grid {
    /// Grid covering the box `[lo, hi]` grown by `margin` on every side,
    /// spacing `h`, with the origin shifted by `offset·h` (`offset` in
    /// `[0, 1)³`; different offsets give different connectivity).
    pub fn covering(lo: [f64; 3], hi: [f64; 3], margin: f64, h: f64, offset: [f64; 3]) -> Grid {
        let mut origin = [0.0; 3];
        let mut dims = [0usize; 3];
        for a in 0..3 {
            origin[a] = lo[a] - margin - offset[a] * h;
            let len = hi[a] + margin - origin[a];
            dims[a] = (len / h).ceil() as usize + 2;
        }
        Grid { origin, h, dims }
    }

    fn node(&self, i: usize, j: usize, k: usize) -> V3 {
        [
            self.origin[0] + self.h * i as f64,
            self.origin[1] + self.h * j as f64,
            self.origin[2] + self.h * k as f64,
        ]
    }
}

const CORNERS: [[usize; 3]; 8] = [
    [0, 0, 0],
    [1, 0, 0],
    [0, 1, 0],
    [1, 1, 0],
    [0, 0, 1],
    [1, 0, 1],
    [0, 1, 1],
    [1, 1, 1],
];
const EDGES: [(usize, usize); 12] = [
    (0, 1),
    (2, 3),
    (4, 5),
    (6, 7),
    (0, 2),
    (1, 3),
    (4, 6),
    (5, 7),
    (0, 4),
    (1, 5),
    (2, 6),
    (3, 7),
];

/// `true` if, in the cube corner sign pattern `mask` (bit `c` set = corner
/// `c` inside), the inside corners are edge-connected and so are the outside
/// corners. Exactly then the surface nets patch of the cell is one disk and
/// none of its faces is ambiguous (a face with inside corners on one
/// diagonal and outside corners on the other would disconnect one set).
fn unambiguous(mask: u8) -> bool {
    let connected = |set: u8| -> bool {
        if set == 0 {
            return true;
        }
        let start = set.trailing_zeros() as usize;
        let mut seen = 1u8 << start;
        let mut changed = true;
        while changed {
            changed = false;
            for &(a, b) in &EDGES {
                let (ba, bb) = (1u8 << a, 1u8 << b);
                if set & ba != 0 && set & bb != 0 && (seen & ba != 0) != (seen & bb != 0) {
                    seen |= ba | bb;
                    changed = true;
                }
            }
        }
        seen == set
    };
    connected(mask) && connected(!mask)
}

/// Remove topological ambiguities from the sampled signs: while some cell
/// has a sign pattern that is not [`unambiguous`], move its outside corner
/// with the smallest field value to just inside (`−1e-6·h`). Monotone (only
/// outside → inside), hence terminating; changes the solid by less than one
/// cell where the surface is locally thinner than the grid can resolve.
fn disambiguate(val: &mut [f64], grid: &Grid) {
    let [nx, ny, nz] = grid.dims;
    let idx = |i: usize, j: usize, k: usize| (k * ny + j) * nx + i;
    let mut table = [false; 256];
    for (m, t) in table.iter_mut().enumerate() {
        *t = unambiguous(m as u8);
    }
    let mut changed = true;
    while changed {
        changed = false;
        for k in 0..nz - 1 {
            for j in 0..ny - 1 {
                for i in 0..nx - 1 {
                    loop {
                        let mut mask = 0u8;
                        let mut best: Option<(f64, usize)> = None;
                        for (c, o) in CORNERS.iter().enumerate() {
                            let n = idx(i + o[0], j + o[1], k + o[2]);
                            if val[n] < 0.0 {
                                mask |= 1 << c;
                            } else if best.is_none_or(|(v, _)| val[n] < v) {
                                best = Some((val[n], n));
                            }
                        }
                        if table[mask as usize] {
                            break;
                        }
                        let (_, n) = best.expect("a bad pattern has an outside corner");
                        val[n] = -1e-6 * grid.h;
                        changed = true;
                    }
                }
            }
        }
    }
}

/// Polygonise `{f = 0}` on `grid` (raw surface nets, no relaxation).
///
/// # Performance
/// `O(N)` field evaluations for `N = Π dims` nodes, plus `O(#cells crossed)`.
pub fn surface_nets(field: &dyn Fn([f64; 3]) -> f64, grid: &Grid) -> TriMesh {
    let [nx, ny, nz] = grid.dims;
    let idx = |i: usize, j: usize, k: usize| (k * ny + j) * nx + i;
    let mut val = vec![0.0f64; nx * ny * nz];
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                val[idx(i, j, k)] = field(grid.node(i, j, k));
            }
        }
    }
    let inside = |v: f64| v < 0.0;
    disambiguate(&mut val, grid);
    // Cell (i, j, k) spans nodes i..=i+1 etc.; cells indexed like nodes.
    let (cx, cy, cz) = (nx - 1, ny - 1, nz - 1);
    let cidx = |i: usize, j: usize, k: usize| (k * cy + j) * cx + i;
    let mut cell_vertex = vec![u32::MAX; cx * cy * cz];
    let mut positions: Vec<[f64; 3]> = Vec::new();
    for k in 0..cz {
        for j in 0..cy {
            for i in 0..cx {
                let mut v = [0.0; 8];
                let mut n_in = 0;
                for (c, o) in CORNERS.iter().enumerate() {
                    v[c] = val[idx(i + o[0], j + o[1], k + o[2])];
                    n_in += inside(v[c]) as usize;
                }
                if n_in == 0 || n_in == 8 {
                    continue;
                }
                let mut acc = [0.0; 3];
                let mut cnt = 0.0;
                for &(a, b) in &EDGES {
                    if inside(v[a]) != inside(v[b]) {
                        let t = v[a] / (v[a] - v[b]);
                        let pa = grid.node(i + CORNERS[a][0], j + CORNERS[a][1], k + CORNERS[a][2]);
                        let pb = grid.node(i + CORNERS[b][0], j + CORNERS[b][1], k + CORNERS[b][2]);
                        acc = add(acc, add(pa, scale(sub(pb, pa), t)));
                        cnt += 1.0;
                    }
                }
                cell_vertex[cidx(i, j, k)] = positions.len() as u32;
                positions.push(scale(acc, 1.0 / cnt));
            }
        }
    }
    let mut faces: Vec<[u32; 3]> = Vec::new();
    let mut emit = |q: [u32; 4], flip: bool, positions: &[[f64; 3]]| {
        let q = if flip { [q[0], q[3], q[2], q[1]] } else { q };
        let d02 = norm(sub(positions[q[0] as usize], positions[q[2] as usize]));
        let d13 = norm(sub(positions[q[1] as usize], positions[q[3] as usize]));
        if d02 <= d13 {
            faces.push([q[0], q[1], q[2]]);
            faces.push([q[0], q[2], q[3]]);
        } else {
            faces.push([q[0], q[1], q[3]]);
            faces.push([q[1], q[2], q[3]]);
        }
    };
    for k in 1..nz - 1 {
        for j in 1..ny - 1 {
            for i in 1..nx - 1 {
                let a = inside(val[idx(i, j, k)]);
                // x-edge (i,j,k)-(i+1,j,k): cells around it in the (y, z) plane, CCW about +x.
                if i + 1 < nx && a != inside(val[idx(i + 1, j, k)]) && i < cx {
                    let q = [
                        cell_vertex[cidx(i, j - 1, k - 1)],
                        cell_vertex[cidx(i, j, k - 1)],
                        cell_vertex[cidx(i, j, k)],
                        cell_vertex[cidx(i, j - 1, k)],
                    ];
                    emit(q, !a, &positions);
                }
                // y-edge: (z, x) plane, CCW about +y.
                if j + 1 < ny && a != inside(val[idx(i, j + 1, k)]) && j < cy {
                    let q = [
                        cell_vertex[cidx(i - 1, j, k - 1)],
                        cell_vertex[cidx(i - 1, j, k)],
                        cell_vertex[cidx(i, j, k)],
                        cell_vertex[cidx(i, j, k - 1)],
                    ];
                    emit(q, !a, &positions);
                }
                // z-edge: (x, y) plane, CCW about +z.
                if k + 1 < nz && a != inside(val[idx(i, j, k + 1)]) && k < cz {
                    let q = [
                        cell_vertex[cidx(i - 1, j - 1, k)],
                        cell_vertex[cidx(i, j - 1, k)],
                        cell_vertex[cidx(i, j, k)],
                        cell_vertex[cidx(i - 1, j, k)],
                    ];
                    emit(q, !a, &positions);
                }
            }
        }
    }
    TriMesh::new(positions, faces)
}

/// Move every vertex onto `{f = 0}` by up to `iters` Newton steps
/// `p ← p − f(p) ∇f / |∇f|²` (central differences with step `eps`), each
/// step clamped to length `max_step`.
pub fn project_to_surface(
    mesh: &mut TriMesh,
    field: &dyn Fn([f64; 3]) -> f64,
    eps: f64,
    max_step: f64,
    iters: usize,
) {
    for p in &mut mesh.positions {
        for _ in 0..iters {
            let f = field(*p);
            let g = gradient(field, *p, eps);
            let g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
            if g2 < 1e-20 {
                break;
            }
            let mut step = scale(g, -f / g2);
            let l = norm(step);
            if l > max_step {
                step = scale(step, max_step / l);
            }
            *p = add(*p, step);
            if l < 1e-9 * max_step {
                break;
            }
        }
    }
}

/// Central-difference gradient of `field` at `p` with step `eps`.
pub fn gradient(field: &dyn Fn([f64; 3]) -> f64, p: [f64; 3], eps: f64) -> [f64; 3] {
    let mut g = [0.0; 3];
    for a in 0..3 {
        let mut p1 = p;
        let mut p0 = p;
        p1[a] += eps;
        p0[a] -= eps;
        g[a] = (field(p1) - field(p0)) / (2.0 * eps);
    }
    g
}

/// One step of uniform Laplacian smoothing with weight `lambda`
/// (`p ← p + λ (mean of neighbours − p)`).
pub fn laplacian_smooth(mesh: &mut TriMesh, lambda: f64) {
    let n = mesh.n_vertices();
    let mut sum = vec![[0.0; 3]; n];
    let mut cnt = vec![0.0f64; n];
    for f in &mesh.faces {
        for e in 0..3 {
            let (a, b) = (f[e] as usize, f[(e + 1) % 3] as usize);
            // each undirected edge is seen twice in a closed mesh (once per
            // side), so every neighbour is counted with the same weight 2.
            sum[a] = add(sum[a], mesh.positions[b]);
            sum[b] = add(sum[b], mesh.positions[a]);
            cnt[a] += 1.0;
            cnt[b] += 1.0;
        }
    }
    for v in 0..n {
        if cnt[v] > 0.0 {
            let mean = scale(sum[v], 1.0 / cnt[v]);
            let p = mesh.positions[v];
            mesh.positions[v] = add(p, scale(sub(mean, p), lambda));
        }
    }
}

//! Mesh validation: a non-failing report of counts, defects and topology.

use std::collections::HashMap;
use std::fmt;

use serde::Serialize;

use crate::mesh::{cross, norm, sub};
use crate::union_find::UnionFind;
use crate::TriMesh;

/// Relative threshold for near-collinear ("sliver") triangles:
/// `|u × v| ≤ NEAR_COLLINEAR_TOL · |u| · |v|` for two edge vectors `u, v`.
pub const NEAR_COLLINEAR_TOL: f64 = 1e-12;

/// Degenerate-face counts (disjoint categories).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct DegenerateFaces {
    /// Faces with a repeated vertex index (e.g. `[3, 3, 7]`).
    pub repeated_index: usize,
    /// Faces with distinct indices and exactly zero area (coincident or
    /// exactly collinear positions).
    pub zero_area: usize,
    /// Faces with nonzero area that are collinear up to
    /// [`NEAR_COLLINEAR_TOL`].
    pub near_collinear: usize,
}

impl DegenerateFaces {
    /// Sum of the three categories.
    pub fn total(&self) -> usize {
        self.repeated_index + self.zero_area + self.near_collinear
    }
}

/// Size of one connected component.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct ComponentSize {
    /// Vertices in the component.
    pub vertices: usize,
    /// Faces in the component.
    pub faces: usize,
}

/// Everything [`validate`] finds. All counts are exact; nothing here is an
/// error by itself (callers decide what they can live with).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ValidationReport {
    /// Number of vertices.
    pub n_vertices: usize,
    /// Number of triangles.
    pub n_faces: usize,
    /// Vertices with a NaN or infinite coordinate.
    pub non_finite_vertices: usize,
    /// Vertices used by no face.
    pub unreferenced_vertices: usize,
    /// Vertices whose position exactly equals that of an earlier vertex
    /// (`-0.0 == 0.0`; NaN never equal), i.e. `n_vertices − #distinct`.
    pub duplicate_vertices: usize,
    /// Faces with the same vertex set as an earlier face (any order or
    /// orientation); repeated-index faces excluded.
    pub duplicate_faces: usize,
    /// Degenerate faces by kind.
    pub degenerate_faces: DegenerateFaces,
    /// Distinct undirected edges (of faces without repeated indices).
    pub n_edges: usize,
    /// Edges with exactly one incident face.
    pub boundary_edges: usize,
    /// Edges with more than two incident faces.
    pub non_manifold_edges: usize,
    /// Referenced vertices whose one-ring (link) is not a single path or
    /// cycle, i.e. whose face fan is not one disk or half-disk.
    pub non_manifold_vertices: usize,
    /// Lengths (in edges) of the connected components of the boundary-edge
    /// graph, descending; these are the boundary loops when the boundary is
    /// manifold. `len()` is the number of loops.
    pub boundary_loops: Vec<usize>,
    /// Connected components (through faces; unreferenced vertices excluded),
    /// largest first by vertex count.
    pub components: Vec<ComponentSize>,
    /// Whether the faces can be oriented consistently across every edge with
    /// exactly two faces (non-manifold edges are ignored).
    pub orientable: bool,
    /// Whether they already are: every two-face edge is traversed in opposite
    /// directions by its two faces.
    pub consistently_oriented: bool,
    /// `χ = V − E + F` over referenced vertices, distinct edges and faces
    /// without repeated indices.
    pub euler_characteristic: i64,
    /// Total genus `(2·c − χ − b)/2` (`c` components, `b` boundary loops) when
    /// the mesh is an orientable manifold (no non-manifold edges or vertices);
    /// `None` otherwise.
    pub genus: Option<i64>,
    /// Axis-aligned bounding box `[min, max]` of the finite positions.
    pub bbox: Option<[[f64; 3]; 2]>,
    /// Sum of triangle areas over faces whose corners are all finite.
    pub surface_area: f64,
}

impl ValidationReport {
    /// No non-manifold edges or vertices.
    pub fn is_manifold(&self) -> bool {
        self.non_manifold_edges == 0 && self.non_manifold_vertices == 0
    }

    /// Manifold without boundary.
    pub fn is_closed(&self) -> bool {
        self.is_manifold() && self.boundary_edges == 0
    }

    /// Short descriptions of every defect found (empty for a clean mesh).
    /// Boundaries and multiple components are not defects; a mesh without
    /// faces (empty, or a point cloud) is.
    pub fn problems(&self) -> Vec<String> {
        let mut p = Vec::new();
        if self.n_faces == 0 {
            p.push(if self.n_vertices == 0 {
                "empty mesh (0 vertices, 0 faces)".to_string()
            } else {
                "no faces (a point cloud, not a surface)".to_string()
            });
        }
        let mut add = |n: usize, what: &str| {
            if n > 0 {
                p.push(format!("{n} {what}"));
            }
        };
        add(self.non_finite_vertices, "non-finite vertices");
        add(self.unreferenced_vertices, "unreferenced vertices");
        add(self.duplicate_vertices, "duplicate vertices");
        add(self.duplicate_faces, "duplicate faces");
        add(self.degenerate_faces.repeated_index, "repeated-index faces");
        add(self.degenerate_faces.zero_area, "zero-area faces");
        add(self.degenerate_faces.near_collinear, "near-collinear faces");
        add(self.non_manifold_edges, "non-manifold edges");
        add(self.non_manifold_vertices, "non-manifold vertices");
        if !self.orientable {
            p.push("not orientable".into());
        } else if !self.consistently_oriented {
            p.push("inconsistent orientation".into());
        }
        p
    }
}

impl fmt::Display for ValidationReport {
    /// One line: `V=.. F=.. E=.. area=.. components=.. boundary_loops=..
    /// chi=.. genus=.. [closed|open] [problems...]`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "V={} F={} E={} area={:.6} components={} boundary_loops={} chi={}",
            self.n_vertices,
            self.n_faces,
            self.n_edges,
            self.surface_area,
            self.components.len(),
            self.boundary_loops.len(),
            self.euler_characteristic
        )?;
        match self.genus {
            Some(g) => write!(f, " genus={g}")?,
            None => write!(f, " genus=?")?,
        }
        if self.is_closed() {
            write!(f, " closed")?;
        } else if self.is_manifold() {
            write!(f, " open")?;
        }
        let p = self.problems();
        if p.is_empty() {
            write!(f, " clean")
        } else {
            write!(f, " problems: {}", p.join(", "))
        }
    }
}

fn pos_key(p: [f64; 3]) -> Option<[u64; 3]> {
    if p.iter().any(|x| x.is_nan()) {
        return None;
    }
    Some(p.map(|x| if x == 0.0 { 0u64 } else { x.to_bits() }))
}

/// Face's vertex indices are all distinct.
pub(crate) fn has_distinct_indices(f: &[u32; 3]) -> bool {
    f[0] != f[1] && f[1] != f[2] && f[0] != f[2]
}

/// Classifies a face: 0 ok, 1 repeated index, 2 zero area, 3 near collinear,
/// 4 non-finite corner.
pub(crate) fn face_kind(mesh: &TriMesh, f: &[u32; 3]) -> u8 {
    if !has_distinct_indices(f) {
        return 1;
    }
    let [a, b, c] = f.map(|i| mesh.positions[i as usize]);
    if [a, b, c].iter().flatten().any(|x| !x.is_finite()) {
        return 4;
    }
    let u = sub(b, a);
    let v = sub(c, a);
    let w = norm(cross(u, v));
    if w == 0.0 {
        2
    } else if w <= NEAR_COLLINEAR_TOL * norm(u) * norm(v) {
        3
    } else {
        0
    }
}

/// Analyses `mesh` without modifying it.
///
/// # Panics
/// If a face index is `≥ n_vertices` (readers never produce such meshes;
/// this is a caller bug for hand-built meshes).
///
/// # Performance
/// O(F log F) time (edge sort), O(V + F) memory.
pub fn validate(mesh: &TriMesh) -> ValidationReport {
    let nv = mesh.n_vertices();
    let nf = mesh.n_faces();
    assert!(
        mesh.faces.iter().flatten().all(|&i| (i as usize) < nv),
        "validate: face index out of range"
    );
    let non_finite_vertices = mesh
        .positions
        .iter()
        .filter(|p| p.iter().any(|x| !x.is_finite()))
        .count();
    let mut referenced = vec![false; nv];
    for &i in mesh.faces.iter().flatten() {
        referenced[i as usize] = true;
    }
    let n_ref = referenced.iter().filter(|&&r| r).count();

    let mut seen: HashMap<[u64; 3], ()> = HashMap::with_capacity(nv);
    let mut duplicate_vertices = 0;
    for p in &mesh.positions {
        if let Some(k) = pos_key(*p) {
            if seen.insert(k, ()).is_some() {
                duplicate_vertices += 1;
            }
        }
    }
    drop(seen);

    let mut degenerate_faces = DegenerateFaces::default();
    let mut surface_area = 0.0;
    for f in &mesh.faces {
        match face_kind(mesh, f) {
            1 => degenerate_faces.repeated_index += 1,
            2 => degenerate_faces.zero_area += 1,
            3 => degenerate_faces.near_collinear += 1,
            _ => {}
        }
        let [a, b, c] = f.map(|i| mesh.positions[i as usize]);
        let area = 0.5 * norm(cross(sub(b, a), sub(c, a)));
        if area.is_finite() {
            surface_area += area;
        }
    }

    let good: Vec<u32> = (0..nf as u32)
        .filter(|&fi| has_distinct_indices(&mesh.faces[fi as usize]))
        .collect();
    let mut sorted: Vec<[u32; 3]> = good
        .iter()
        .map(|&fi| {
            let mut t = mesh.faces[fi as usize];
            t.sort_unstable();
            t
        })
        .collect();
    sorted.sort_unstable();
    let duplicate_faces = sorted.windows(2).filter(|w| w[0] == w[1]).count();
    drop(sorted);

    // Half-edges keyed by undirected edge: (lo, hi, face, forward).
    let mut he: Vec<(u32, u32, u32, bool)> = Vec::with_capacity(good.len() * 3);
    for &fi in &good {
        let f = mesh.faces[fi as usize];
        for k in 0..3 {
            let (a, b) = (f[k], f[(k + 1) % 3]);
            he.push((a.min(b), a.max(b), fi, a < b));
        }
    }
    he.sort_unstable_by_key(|h| (h.0, h.1));
    let mut n_edges = 0;
    let mut boundary_edges = 0;
    let mut non_manifold_edges = 0;
    let mut orient = UnionFind::new(nf);
    let mut orientable = true;
    let mut consistently_oriented = true;
    let mut boundary_uf = UnionFind::new(nv);
    let mut boundary_pairs: Vec<(u32, u32)> = Vec::new();
    let mut i = 0;
    while i < he.len() {
        let mut j = i + 1;
        while j < he.len() && he[j].0 == he[i].0 && he[j].1 == he[i].1 {
            j += 1;
        }
        n_edges += 1;
        match j - i {
            1 => {
                boundary_edges += 1;
                boundary_uf.union(he[i].0, he[i].1, false);
                boundary_pairs.push((he[i].0, he[i].1));
            }
            2 => {
                let same_dir = he[i].3 == he[i + 1].3;
                if same_dir {
                    consistently_oriented = false;
                }
                if he[i].2 != he[i + 1].2 && !orient.union(he[i].2, he[i + 1].2, same_dir) {
                    orientable = false;
                }
            }
            _ => non_manifold_edges += 1,
        }
        i = j;
    }
    let consistently_oriented = consistently_oriented && orientable;
    drop(he);

    let mut loops: HashMap<u32, usize> = HashMap::new();
    for (a, _) in &boundary_pairs {
        *loops.entry(boundary_uf.root(*a)).or_default() += 1;
    }
    let mut boundary_loops: Vec<usize> = loops.into_values().collect();
    boundary_loops.sort_unstable_by(|a, b| b.cmp(a));

    // Components through faces.
    let mut comp = UnionFind::new(nv);
    for f in &mesh.faces {
        comp.union(f[0], f[1], false);
        comp.union(f[1], f[2], false);
    }
    let mut sizes: HashMap<u32, ComponentSize> = HashMap::new();
    for v in 0..nv as u32 {
        if referenced[v as usize] {
            let r = comp.root(v);
            sizes
                .entry(r)
                .or_insert(ComponentSize {
                    vertices: 0,
                    faces: 0,
                })
                .vertices += 1;
        }
    }
    for f in &mesh.faces {
        let r = comp.root(f[0]);
        if let Some(s) = sizes.get_mut(&r) {
            s.faces += 1;
        }
    }
    let mut components: Vec<ComponentSize> = sizes.into_values().collect();
    components.sort_unstable_by_key(|c| std::cmp::Reverse((c.vertices, c.faces)));

    let non_manifold_vertices = count_non_manifold_vertices(mesh, &good);

    let euler_characteristic = n_ref as i64 - n_edges as i64 + good.len() as i64;
    let manifold = non_manifold_edges == 0 && non_manifold_vertices == 0;
    let num = 2 * components.len() as i64 - euler_characteristic - boundary_loops.len() as i64;
    let genus = (manifold && orientable && num >= 0 && num % 2 == 0).then_some(num / 2);

    let mut bbox: Option<[[f64; 3]; 2]> = None;
    for p in mesh
        .positions
        .iter()
        .filter(|p| p.iter().all(|x| x.is_finite()))
    {
        let b = bbox.get_or_insert([*p, *p]);
        for k in 0..3 {
            b[0][k] = b[0][k].min(p[k]);
            b[1][k] = b[1][k].max(p[k]);
        }
    }

    ValidationReport {
        n_vertices: nv,
        n_faces: nf,
        non_finite_vertices,
        unreferenced_vertices: nv - n_ref,
        duplicate_vertices,
        duplicate_faces,
        degenerate_faces,
        n_edges,
        boundary_edges,
        non_manifold_edges,
        non_manifold_vertices,
        boundary_loops,
        components,
        orientable,
        consistently_oriented,
        euler_characteristic,
        genus,
        bbox,
        surface_area,
    }
}

/// Counts vertices whose link (opposite edges of incident faces) is not a
/// single path or cycle.
fn count_non_manifold_vertices(mesh: &TriMesh, good: &[u32]) -> usize {
    let nv = mesh.n_vertices();
    let mut start = vec![0u32; nv + 1];
    for &fi in good {
        for &v in &mesh.faces[fi as usize] {
            start[v as usize + 1] += 1;
        }
    }
    for i in 0..nv {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut link: Vec<(u32, u32)> = vec![(0, 0); start[nv] as usize];
    for &fi in good {
        let f = mesh.faces[fi as usize];
        for k in 0..3 {
            let v = f[k] as usize;
            link[fill[v] as usize] = (f[(k + 1) % 3], f[(k + 2) % 3]);
            fill[v] += 1;
        }
    }
    let mut count = 0;
    let mut ids: Vec<u32> = Vec::new();
    let mut deg: Vec<u32> = Vec::new();
    for v in 0..nv {
        let edges = &link[start[v] as usize..start[v + 1] as usize];
        if edges.is_empty() {
            continue;
        }
        ids.clear();
        for &(a, b) in edges {
            ids.push(a);
            ids.push(b);
        }
        ids.sort_unstable();
        ids.dedup();
        deg.clear();
        deg.resize(ids.len(), 0);
        let mut uf = UnionFind::new(ids.len());
        let mut bad = false;
        let mut edge_set: Vec<(u32, u32)> =
            edges.iter().map(|&(a, b)| (a.min(b), a.max(b))).collect();
        edge_set.sort_unstable();
        if edge_set.windows(2).any(|w| w[0] == w[1]) {
            bad = true; // the same link edge twice: a doubled face
        }
        for &(a, b) in edges {
            let ia = ids.binary_search(&a).unwrap_or(0);
            let ib = ids.binary_search(&b).unwrap_or(0);
            deg[ia] += 1;
            deg[ib] += 1;
            uf.union(ia as u32, ib as u32, false);
        }
        if deg.iter().any(|&d| d > 2) {
            bad = true;
        }
        let r = uf.root(0);
        if (1..ids.len() as u32).any(|i| uf.root(i) != r) {
            bad = true;
        }
        if bad {
            count += 1;
        }
    }
    count
}

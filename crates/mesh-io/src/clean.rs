//! Opt-in mesh cleaning. Every operation returns the cleaned mesh and the
//! vertex re-indexing `old → Option<new>` so that ground-truth maps can follow
//! ([`apply_reindex`], [`apply_reindex_pairs`]).
//!
//! Operations keep the relative order of surviving vertices and faces, and
//! carry `normals`/`colors`/`uvs` along.

use std::collections::HashMap;

use crate::error::{MeshIoError, Result};
use crate::union_find::UnionFind;
use crate::validate::{face_kind, has_distinct_indices};
use crate::TriMesh;

/// Vertex re-indexing produced by a cleaning step: `new_index[old]` is the
/// vertex's index in the cleaned mesh, or `None` if it was removed.
/// Several old vertices may map to the same new one (merged duplicates).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Reindex {
    /// `old → Option<new>`, length = old vertex count.
    pub new_index: Vec<Option<u32>>,
    /// Vertex count after cleaning.
    pub n_new: usize,
}

impl Reindex {
    /// The identity on `n` vertices.
    pub fn identity(n: usize) -> Self {
        Reindex {
            new_index: (0..n as u32).map(Some).collect(),
            n_new: n,
        }
    }

    /// Vertex count before cleaning.
    pub fn n_old(&self) -> usize {
        self.new_index.len()
    }

    /// New index of old vertex `old` (`None` if removed or out of range).
    pub fn get(&self, old: u32) -> Option<u32> {
        self.new_index.get(old as usize).copied().flatten()
    }

    /// `self` followed by `then` (old → new of `then`).
    ///
    /// # Panics
    /// If `then.n_old() != self.n_new` (caller bug).
    pub fn then(&self, then: &Reindex) -> Reindex {
        assert_eq!(then.n_old(), self.n_new, "Reindex::then: size mismatch");
        Reindex {
            new_index: self
                .new_index
                .iter()
                .map(|o| o.and_then(|i| then.get(i)))
                .collect(),
            n_new: then.n_new,
        }
    }
}

fn rebuild(mesh: &TriMesh, keep: &[bool], faces: Vec<[u32; 3]>) -> (TriMesh, Reindex) {
    let mut new_index = vec![None; mesh.n_vertices()];
    let mut n = 0u32;
    for (i, &k) in keep.iter().enumerate() {
        if k {
            new_index[i] = Some(n);
            n += 1;
        }
    }
    fn pick<T: Copy>(v: &[T], keep: &[bool]) -> Vec<T> {
        v.iter()
            .zip(keep)
            .filter(|(_, &k)| k)
            .map(|(x, _)| *x)
            .collect()
    }
    let faces = faces
        .into_iter()
        .map(|f| f.map(|i| new_index[i as usize].unwrap_or(0)))
        .collect();
    let out = TriMesh {
        positions: pick(&mesh.positions, keep),
        faces,
        normals: mesh.normals.as_deref().map(|v| pick(v, keep)),
        colors: mesh.colors.as_deref().map(|v| pick(v, keep)),
        uvs: mesh.uvs.as_deref().map(|v| pick(v, keep)),
    };
    (
        out,
        Reindex {
            new_index,
            n_new: n as usize,
        },
    )
}

/// Removes vertices used by no face. Cost O(V + F).
///
/// # Panics
/// If a face index is out of range (caller bug).
pub fn drop_unreferenced_vertices(mesh: &TriMesh) -> (TriMesh, Reindex) {
    let mut keep = vec![false; mesh.n_vertices()];
    for &i in mesh.faces.iter().flatten() {
        keep[i as usize] = true;
    }
    rebuild(mesh, &keep, mesh.faces.clone())
}

/// Removes degenerate faces (repeated index, zero area, near-collinear as in
/// [`crate::ValidationReport::degenerate_faces`]; faces with non-finite
/// corners are kept). Vertices are untouched (identity re-indexing); follow
/// with [`drop_unreferenced_vertices`] if needed.
///
/// # Panics
/// If a face index is out of range (caller bug).
pub fn drop_degenerate_faces(mesh: &TriMesh) -> (TriMesh, Reindex) {
    let faces = mesh
        .faces
        .iter()
        .filter(|f| matches!(face_kind(mesh, f), 0 | 4))
        .copied()
        .collect();
    let mut out = mesh.clone();
    out.faces = faces;
    (out, Reindex::identity(mesh.n_vertices()))
}

/// Merges vertices with exactly equal positions (`-0.0 == 0.0`; NaN never
/// merged) into the first occurrence; faces are re-indexed (they may become
/// repeated-index degenerates: use [`drop_degenerate_faces`] afterwards).
/// Attributes of the first occurrence are kept.
///
/// # Panics
/// If a face index is out of range (caller bug).
pub fn merge_duplicate_vertices(mesh: &TriMesh) -> (TriMesh, Reindex) {
    let n = mesh.n_vertices();
    let mut first: HashMap<[u64; 3], u32> = HashMap::with_capacity(n);
    let mut rep: Vec<u32> = (0..n as u32).collect();
    let mut keep = vec![true; n];
    for (i, p) in mesh.positions.iter().enumerate() {
        if p.iter().any(|x| x.is_nan()) {
            continue;
        }
        let k = p.map(|x| if x == 0.0 { 0 } else { x.to_bits() });
        let f = *first.entry(k).or_insert(i as u32);
        if f != i as u32 {
            rep[i] = f;
            keep[i] = false;
        }
    }
    let faces = mesh
        .faces
        .iter()
        .map(|f| f.map(|i| rep[i as usize]))
        .collect();
    let (out, mut r) = rebuild(mesh, &keep, faces);
    for (i, &rp) in rep.iter().enumerate() {
        r.new_index[i] = r.new_index[rp as usize];
    }
    (out, r)
}

/// Removes faces with the same vertex set as an earlier face (any order or
/// orientation). Vertices untouched (identity re-indexing).
pub fn remove_duplicate_faces(mesh: &TriMesh) -> (TriMesh, Reindex) {
    let mut seen: HashMap<[u32; 3], ()> = HashMap::with_capacity(mesh.n_faces());
    let faces = mesh
        .faces
        .iter()
        .filter(|f| {
            let mut s = **f;
            s.sort_unstable();
            !has_distinct_indices(f) || seen.insert(s, ()).is_none()
        })
        .copied()
        .collect();
    let mut out = mesh.clone();
    out.faces = faces;
    (out, Reindex::identity(mesh.n_vertices()))
}

/// Keeps only the largest connected component (by face count; ties: the one
/// containing the lowest vertex index). All other vertices, including
/// unreferenced ones, are removed. An empty mesh stays empty.
///
/// # Panics
/// If a face index is out of range (caller bug).
pub fn keep_largest_component(mesh: &TriMesh) -> (TriMesh, Reindex) {
    let n = mesh.n_vertices();
    let mut uf = UnionFind::new(n);
    for f in &mesh.faces {
        uf.union(f[0], f[1], false);
        uf.union(f[1], f[2], false);
    }
    let mut count: HashMap<u32, (usize, u32)> = HashMap::new();
    for f in &mesh.faces {
        let r = uf.root(f[0]);
        let e = count.entry(r).or_insert((0, u32::MAX));
        e.0 += 1;
        e.1 = e.1.min(*f.iter().min().unwrap_or(&0));
    }
    let best = count
        .iter()
        .max_by(|a, b| {
            (a.1 .0, std::cmp::Reverse(a.1 .1)).cmp(&(b.1 .0, std::cmp::Reverse(b.1 .1)))
        })
        .map(|(r, _)| *r);
    let Some(best) = best else {
        return rebuild(mesh, &vec![false; n], Vec::new());
    };
    let mut keep = vec![false; n];
    let faces: Vec<[u32; 3]> = mesh
        .faces
        .iter()
        .filter(|f| uf.root(f[0]) == best)
        .copied()
        .collect();
    for &i in faces.iter().flatten() {
        keep[i as usize] = true;
    }
    rebuild(mesh, &keep, faces)
}

/// Re-indexes a dense pointwise map `T: Y → X` (`target[y] = x`, as
/// `fmap_core::PointMap`) after cleaning `Y` with `source` and `X` with
/// `target_reindex`. Returns `new_target[y'] = x'` (length
/// `source.n_new`), `None` where the image was removed. Where several old `y`
/// merged into one `y'`, the smallest old `y` wins.
///
/// # Errors
/// [`MeshIoError::InvalidInput`] if `target.len() != source.n_old()` or an
/// entry is `≥ target_reindex.n_old()`.
pub fn apply_reindex(
    target: &[u32],
    source: &Reindex,
    target_reindex: &Reindex,
) -> Result<Vec<Option<u32>>> {
    if target.len() != source.n_old() {
        return Err(MeshIoError::invalid(
            "<map>",
            format!(
                "map has {} entries but the source re-indexing {}",
                target.len(),
                source.n_old()
            ),
        ));
    }
    let mut out: Vec<Option<u32>> = vec![None; source.n_new];
    let mut filled = vec![false; source.n_new];
    for (y, &x) in target.iter().enumerate() {
        if x as usize >= target_reindex.n_old() {
            return Err(MeshIoError::invalid(
                "<map>",
                format!("entry {y} = {x} is not < {}", target_reindex.n_old()),
            ));
        }
        if let Some(y2) = source.get(y as u32) {
            if !filled[y2 as usize] {
                filled[y2 as usize] = true;
                out[y2 as usize] = target_reindex.get(x);
            }
        }
    }
    Ok(out)
}

/// Re-indexes sparse correspondence pairs `(y, x)` (e.g. from
/// [`crate::gt_pairs_from_vts`], `y ∈ B`, `x ∈ A`) after cleaning: each pair
/// becomes `(source(y), target(x))`; pairs with a removed endpoint are dropped.
/// Pairs with out-of-range indices are dropped too.
pub fn apply_reindex_pairs(
    pairs: &[(u32, u32)],
    source: &Reindex,
    target: &Reindex,
) -> Vec<(u32, u32)> {
    pairs
        .iter()
        .filter_map(|&(y, x)| Some((source.get(y)?, target.get(x)?)))
        .collect()
}

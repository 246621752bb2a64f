//! A collection of shapes with functional maps between every ordered pair.

use crate::ConsistencyError;
use faer::Mat;
use spectral_basis::LbBasis;

/// One shape of a collection: a name, its eigenbasis and (optionally) its
/// mesh for pictures.
#[derive(Clone, Debug)]
pub struct CollectionShape {
    /// Display name (file stem).
    pub name: String,
    /// Laplace–Beltrami basis with at least `m` eigenpairs.
    pub basis: LbBasis,
    /// The mesh, when pictures are wanted.
    pub mesh: Option<mesh_io::TriMesh>,
}

/// `n` shapes and the functional maps `C_ij : L²(S_i) → L²(S_j)` between
/// every ordered pair `i ≠ j`, each an `m × m` matrix in the first `m`
/// Laplace–Beltrami eigenfunctions (paper Section 6.2 notation: `C_ij` reads
/// functions on `S_i`, writes functions on `S_j`; it is induced by a pointwise
/// map `T_ji : S_j → S_i`).
#[derive(Clone, Debug)]
pub struct ShapeCollection {
    /// The shapes.
    pub shapes: Vec<CollectionShape>,
    /// Reduced basis size `m`.
    pub m: usize,
    /// `maps[i][j] = C_ij` (`m × m`); `maps[i][i]` is the identity.
    pub maps: Vec<Vec<Mat<f64>>>,
}

impl ShapeCollection {
    /// Builds a collection from explicit maps: `map(i, j)` must return
    /// `C_ij : L²(S_i) → L²(S_j)` as an `m × m` matrix for every `i ≠ j`.
    ///
    /// # Errors
    /// [`ConsistencyError::TooFewShapes`] for fewer than two shapes,
    /// [`ConsistencyError::BasisTooSmall`] when a basis has fewer than `m`
    /// functions, [`ConsistencyError::MapShape`] for a wrongly sized map,
    /// [`ConsistencyError::NonFinite`] for NaN entries.
    pub fn from_maps(
        shapes: Vec<CollectionShape>,
        m: usize,
        mut map: impl FnMut(usize, usize) -> Mat<f64>,
    ) -> Result<Self, ConsistencyError> {
        let n = shapes.len();
        if n < 2 {
            return Err(ConsistencyError::TooFewShapes(n));
        }
        for (i, s) in shapes.iter().enumerate() {
            if s.basis.k() < m {
                return Err(ConsistencyError::BasisTooSmall {
                    shape: i,
                    have: s.basis.k(),
                    need: m,
                });
            }
        }
        let mut maps = Vec::with_capacity(n);
        for i in 0..n {
            let mut row = Vec::with_capacity(n);
            for j in 0..n {
                let c = if i == j {
                    Mat::identity(m, m)
                } else {
                    map(i, j)
                };
                if c.nrows() != m || c.ncols() != m {
                    return Err(ConsistencyError::MapShape {
                        from: i,
                        to: j,
                        rows: c.nrows(),
                        cols: c.ncols(),
                        m,
                    });
                }
                if (0..m).any(|r| (0..m).any(|q| !c[(r, q)].is_finite())) {
                    return Err(ConsistencyError::NonFinite { from: i, to: j });
                }
                row.push(c);
            }
            maps.push(row);
        }
        Ok(Self { shapes, m, maps })
    }

    /// Builds the maps from pointwise correspondences: `pointwise(i, j)`
    /// returns `T_ji : S_j → S_i` as `target[y] = x` (one entry per vertex of
    /// `S_j`), and `C_ij = Φ_jᵀ A_j Π Φ_i` (pull-back, area-weighted
    /// projection, the same formula as `fmap-core`'s pointwise → functional
    /// conversion) is formed for every ordered pair.
    ///
    /// # Errors
    /// As [`Self::from_maps`], plus [`ConsistencyError::PointMapSize`] when a
    /// pointwise map does not fit the shapes.
    pub fn from_pointwise(
        shapes: Vec<CollectionShape>,
        m: usize,
        mut pointwise: impl FnMut(usize, usize) -> Vec<u32>,
    ) -> Result<Self, ConsistencyError> {
        let n = shapes.len();
        let mut cache: Vec<Vec<Option<Mat<f64>>>> = vec![vec![None; n]; n];
        for i in 0..n {
            for j in 0..n {
                if i == j {
                    continue;
                }
                let t = pointwise(i, j);
                let (bi, bj) = (&shapes[i].basis, &shapes[j].basis);
                if t.len() != bj.n_vertices() || t.iter().any(|&x| x as usize >= bi.n_vertices()) {
                    return Err(ConsistencyError::PointMapSize { from: i, to: j });
                }
                if bi.k() < m || bj.k() < m {
                    return Err(ConsistencyError::BasisTooSmall {
                        shape: if bi.k() < m { i } else { j },
                        have: bi.k().min(bj.k()),
                        need: m,
                    });
                }
                cache[i][j] = Some(pull_back(bi, bj, &t, m));
            }
        }
        Self::from_maps(shapes, m, |i, j| cache[i][j].take().expect("filled above"))
    }

    /// Number of shapes `n`.
    pub fn len(&self) -> usize {
        self.shapes.len()
    }

    /// True when the collection has no shapes (never, once constructed).
    pub fn is_empty(&self) -> bool {
        self.shapes.is_empty()
    }

    /// The first `m` eigenvalues of shape `i` (the diagonal of `Δ_i`).
    pub fn eigenvalues(&self, i: usize) -> &[f64] {
        &self.shapes[i].basis.eigenvalues[..self.m]
    }
}

/// `C_ij = Φ_jᵀ A_j Π Φ_i` for `T: S_j → S_i` given as `target[y] = x`
/// (`m × m`). Cost O(n_j · m²).
fn pull_back(bi: &LbBasis, bj: &LbBasis, target: &[u32], m: usize) -> Mat<f64> {
    let phi_i = bi.truncated(m);
    // (Π Φ_i)[y, :] = Φ_i[T(y), :]
    let pulled = Mat::<f64>::from_fn(target.len(), m, |y, c| phi_i[(target[y] as usize, c)]);
    bj.project(pulled.as_ref(), m)
}

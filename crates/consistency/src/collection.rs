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
        let n = check_shapes(&shapes, m)?;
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

    /// Builds the maps from **sparse** correspondences by area-weighted least
    /// squares in the bases, without inventing a dense pointwise map.
    ///
    /// `pairs(i, j)` returns corresponded vertex pairs `(x, y)` with `x` a
    /// vertex of `S_i` and `y` a vertex of `S_j` (0-based; repeats allowed).
    /// `C_ij` (`m × m`) minimises
    ///
    /// ```text
    /// Σ_k w_k ‖ Φ_j[y_k, :] C_ij − Φ_i[x_k, :] ‖²,   w_k = A_j[y_k] / #{l : y_l = y_k}
    /// ```
    ///
    /// i.e. the pull-back `f ∘ T_ji` is fitted on the corresponded points
    /// only, each vertex of `S_j` counting with its lumped area (shared by
    /// the pairs that list it). With every vertex of `S_j` listed exactly once
    /// this is exactly [`Self::from_pointwise`] (`Φ_jᵀ A_j Π Φ_i`), because
    /// the bases are `A`-orthonormal.
    ///
    /// The normal equations `G C = R` (`G = Φ_j[Y]ᵀ W Φ_j[Y]`) are solved by
    /// a symmetric eigen-decomposition of `G`; the solve is rejected when
    /// `cond(G) > max_condition` (the listed vertices do not determine the
    /// first `m` eigenfunctions), and the normal-equation residual
    /// `‖G C − R‖_F ≤ 1e-8 ‖R‖_F` is checked.
    ///
    /// # Errors
    /// As [`Self::from_maps`], plus [`ConsistencyError::PointMapSize`] for
    /// out-of-range indices or an empty list, and
    /// [`ConsistencyError::IllPosedFit`] when `G` is too ill-conditioned or
    /// the residual check fails.
    ///
    /// # Performance
    /// O(K · m²) per ordered pair for `K` pairs, plus an `m × m` symmetric
    /// eigen-decomposition; O(K + m²) memory.
    pub fn from_correspondences(
        shapes: Vec<CollectionShape>,
        m: usize,
        max_condition: f64,
        mut pairs: impl FnMut(usize, usize) -> Vec<(u32, u32)>,
    ) -> Result<(Self, FitReport), ConsistencyError> {
        let n = check_shapes(&shapes, m)?;
        let mut cache: Vec<Vec<Option<Mat<f64>>>> = vec![vec![None; n]; n];
        let mut report = FitReport {
            condition: vec![vec![1.0; n]; n],
            relative_residual: vec![vec![0.0; n]; n],
            covered_area: vec![vec![1.0; n]; n],
        };
        for i in 0..n {
            for j in 0..n {
                if i == j {
                    continue;
                }
                let p = pairs(i, j);
                let (bi, bj) = (&shapes[i].basis, &shapes[j].basis);
                if p.is_empty()
                    || p.iter().any(|&(x, y)| {
                        x as usize >= bi.n_vertices() || y as usize >= bj.n_vertices()
                    })
                {
                    return Err(ConsistencyError::PointMapSize { from: i, to: j });
                }
                let fit =
                    least_squares_map(bi, bj, &p, m, max_condition).map_err(|e| e.at(i, j))?;
                report.condition[i][j] = fit.condition;
                report.relative_residual[i][j] = fit.relative_residual;
                report.covered_area[i][j] = fit.covered_area;
                cache[i][j] = Some(fit.c);
            }
        }
        let col = Self::from_maps(shapes, m, |i, j| cache[i][j].take().expect("filled above"))?;
        Ok((col, report))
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

    /// Every shape's name and mesh, in order (what pictures need).
    ///
    /// # Errors
    /// [`ConsistencyError::MissingMesh`] for the first shape without a mesh.
    pub fn named_meshes(&self) -> Result<Vec<(&str, &mesh_io::TriMesh)>, ConsistencyError> {
        self.shapes
            .iter()
            .enumerate()
            .map(|(i, s)| {
                s.mesh
                    .as_ref()
                    .map(|m| (s.name.as_str(), m))
                    .ok_or(ConsistencyError::MissingMesh(i))
            })
            .collect()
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

/// Diagnostics of [`ShapeCollection::from_correspondences`], indexed
/// `[i][j]` like the maps (the diagonal holds neutral values).
#[derive(Clone, Debug, serde::Serialize)]
pub struct FitReport {
    /// Condition number of the Gram matrix `G = Φ_j[Y]ᵀ W Φ_j[Y]` (1 for a
    /// full, once-listed vertex set).
    pub condition: Vec<Vec<f64>>,
    /// `‖Φ_j[Y] C − Φ_i[X]‖_W / ‖Φ_i[X]‖_W`: how far the pull-back of the
    /// first `m` functions of `S_i` lies outside the first `m` of `S_j`
    /// (truncation and correspondence noise; not a solver error).
    pub relative_residual: Vec<Vec<f64>>,
    /// Fraction of the area of `S_j` carried by listed vertices.
    pub covered_area: Vec<Vec<f64>>,
}

/// One least-squares fit (see [`ShapeCollection::from_correspondences`]).
pub(crate) struct Fit {
    pub(crate) c: Mat<f64>,
    pub(crate) condition: f64,
    pub(crate) relative_residual: f64,
    pub(crate) covered_area: f64,
}

/// Why a fit failed, before the pair indices are known.
pub(crate) enum FitFailure {
    IllConditioned(f64),
    Residual(f64),
    Eigen,
}

impl FitFailure {
    fn at(self, from: usize, to: usize) -> ConsistencyError {
        match self {
            FitFailure::IllConditioned(c) => ConsistencyError::IllPosedFit {
                from,
                to,
                reason: format!("Gram matrix condition number {c:.3e}"),
            },
            FitFailure::Residual(r) => ConsistencyError::IllPosedFit {
                from,
                to,
                reason: format!("normal-equation residual {r:.3e}"),
            },
            FitFailure::Eigen => ConsistencyError::EigenFailed,
        }
    }
}

/// Area-weighted least-squares `C_ij` from pairs `(x ∈ S_i, y ∈ S_j)`
/// (`m × m`). Cost O(K m² + m³).
pub(crate) fn least_squares_map(
    bi: &LbBasis,
    bj: &LbBasis,
    pairs: &[(u32, u32)],
    m: usize,
    max_condition: f64,
) -> Result<Fit, FitFailure> {
    let nj = bj.n_vertices();
    let mut mult = vec![0u32; nj];
    for &(_, y) in pairs {
        mult[y as usize] += 1;
    }
    let total_area: f64 = bj.mass.iter().sum();
    let covered: f64 = (0..nj).filter(|&y| mult[y] > 0).map(|y| bj.mass[y]).sum();
    let w: Vec<f64> = pairs
        .iter()
        .map(|&(_, y)| (bj.mass[y as usize] / f64::from(mult[y as usize])).sqrt())
        .collect();
    if m == 0 {
        return Ok(Fit {
            c: Mat::zeros(0, 0),
            condition: 1.0,
            relative_residual: 0.0,
            covered_area: covered / total_area,
        });
    }
    let (phi_i, phi_j) = (bi.truncated(m), bj.truncated(m));
    let k = pairs.len();
    // Weighted design matrix and right-hand side (K × m each).
    let a = Mat::<f64>::from_fn(k, m, |r, c| w[r] * phi_j[(pairs[r].1 as usize, c)]);
    let b = Mat::<f64>::from_fn(k, m, |r, c| w[r] * phi_i[(pairs[r].0 as usize, c)]);
    let g = a.transpose() * &a;
    let g = Mat::from_fn(m, m, |p, q| 0.5 * (g[(p, q)] + g[(q, p)]));
    let rhs = a.transpose() * &b;
    let (vals, vecs) =
        dec_operators::sym_eig(g.as_ref(), faer::Par::Seq).ok_or(FitFailure::Eigen)?;
    let (lo, hi) = (vals[0], vals[m - 1]);
    let condition = if lo > 0.0 { hi / lo } else { f64::INFINITY };
    if condition.is_nan() || condition > max_condition {
        return Err(FitFailure::IllConditioned(condition));
    }
    // C = U diag(1/s) Uᵀ R
    let utr = vecs.transpose() * &rhs;
    let scaled = Mat::<f64>::from_fn(m, m, |p, q| utr[(p, q)] / vals[p]);
    let c = &vecs * scaled;
    let fro = |x: &Mat<f64>| x.norm_l2();
    let normal_res = fro(&(&g * &c - &rhs)) / fro(&rhs).max(f64::MIN_POSITIVE);
    if normal_res.is_nan() || normal_res > 1e-8 {
        return Err(FitFailure::Residual(normal_res));
    }
    let fit_res = fro(&(&a * &c - &b)) / fro(&b).max(f64::MIN_POSITIVE);
    Ok(Fit {
        c,
        condition,
        relative_residual: fit_res,
        covered_area: covered / total_area,
    })
}

/// At least two shapes, each with at least `m` basis functions; returns
/// the number of shapes.
fn check_shapes(shapes: &[CollectionShape], m: usize) -> Result<usize, ConsistencyError> {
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
    Ok(n)
}

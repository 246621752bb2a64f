//! Per-vertex spectral descriptors of a shape pair for functional-map
//! estimation: WKS or HKS on the first `k_descr` eigenpairs, subsampled,
//! optional landmark wave-kernel maps, column normalisation
//! ([`compute_descriptors`]). Used by the matching pipeline
//! ([`crate::pipeline`]) and by `coupled-solve`'s raw estimators.

use crate::error::FmapError;
use faer::{Mat, MatRef, Par};
use spectral_basis::descriptors::{
    hks, hks_default_times, wave_kernel_map, wks, wks_energies, WksOptions,
};
use spectral_basis::LbBasis;

/// Which spectral descriptor.
#[derive(Clone, Debug, PartialEq)]
pub enum DescriptorKind {
    /// Wave kernel signature with `n` automatic energies.
    Wks {
        /// Number of energies.
        n: usize,
    },
    /// Heat kernel signature with `n` default (Sun et al.) times.
    Hks {
        /// Number of times.
        n: usize,
    },
}

/// How descriptor columns are normalised before projection.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DescriptorNormalization {
    /// Each shape's column divided by its own `L²(A)` norm (pyFM).
    #[default]
    OwnNorm,
    /// Both shapes' columns divided by the source (X) norms (the paper's
    /// MATLAB `build_funmap`).
    SourceNorm,
    /// No normalisation.
    None,
}

/// Options of [`compute_descriptors`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct DescriptorOptions {
    /// Descriptor family. Default WKS with 100 energies.
    pub kind: DescriptorKind,
    /// Eigenpairs used to compute descriptors (`≤ basis.k()`). Default 50.
    pub k_descr: usize,
    /// Keep every `subsample`-th column. Default 5.
    pub subsample: usize,
    /// Column normalisation. Default [`DescriptorNormalization::OwnNorm`].
    pub normalization: DescriptorNormalization,
    /// Landmark pairs `(x, y)`: appends the wave kernel maps at each pair
    /// (same subsampling). Default none.
    pub landmarks: Vec<(u32, u32)>,
    /// With more than one thread the two shapes' descriptors are computed
    /// at once (each sequentially: the same values). Default `Par::Seq`.
    pub par: Par,
}

impl Default for DescriptorOptions {
    fn default() -> Self {
        Self {
            kind: DescriptorKind::Wks { n: 100 },
            k_descr: 50,
            subsample: 5,
            normalization: DescriptorNormalization::OwnNorm,
            landmarks: Vec::new(),
            par: Par::Seq,
        }
    }
}

pub(crate) fn truncated_basis(b: &LbBasis, k: usize) -> LbBasis {
    LbBasis {
        eigenvalues: b.eigenvalues[..k].to_vec(),
        vectors: b.truncated(k).to_owned(),
        mass: b.mass.clone(),
    }
}

fn every(m: Mat<f64>, s: usize) -> Mat<f64> {
    let cols: Vec<usize> = (0..m.ncols()).step_by(s.max(1)).collect();
    Mat::from_fn(m.nrows(), cols.len(), |i, j| m[(i, cols[j])])
}

fn l2_norms(m: MatRef<'_, f64>, mass: &[f64]) -> Vec<f64> {
    (0..m.ncols())
        .map(|j| {
            (0..m.nrows())
                .map(|i| mass[i] * m[(i, j)].powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .collect()
}

/// Divides every column of `m` (`n × c`, per-vertex values) by its
/// `L²(A)` norm `(Σ_i a_i m_ij²)^½` (`mass` = the `n` lumped areas `a_i`),
/// in place: pyFM's descriptor normalisation
/// ([`DescriptorNormalization::OwnNorm`] for one shape). Columns of zero
/// norm are left as they are. Cost O(n·c), no allocation beyond `c` norms.
///
/// # Errors
/// [`FmapError::SizeMismatch`] if `mass.len() != m.nrows()` (`m` unchanged).
pub fn normalize_columns_l2(m: &mut Mat<f64>, mass: &[f64]) -> Result<(), FmapError> {
    if mass.len() != m.nrows() {
        return Err(FmapError::SizeMismatch {
            what: "mass entries vs descriptor rows",
            expected: m.nrows(),
            got: mass.len(),
        });
    }
    let norms = l2_norms(m.as_ref(), mass);
    scale_cols(m, &norms);
    Ok(())
}

fn scale_cols(m: &mut Mat<f64>, norms: &[f64]) {
    for (j, &n) in norms.iter().enumerate() {
        if n > 0.0 {
            for i in 0..m.nrows() {
                m[(i, j)] /= n;
            }
        }
    }
}

/// Most descriptor columns the landmarks of [`compute_descriptors`] add in
/// total (each landmark's wave kernel map is subsampled more coarsely when
/// `#landmarks · n_energies / subsample` would exceed it; up to 10 landmarks
/// with the default 100 energies and subsample 5 are unaffected). Bounds the
/// descriptor memory to `n · (base + 200)` values and the number of
/// commutativity operators of the fit, whatever the landmark count.
pub const MAX_LANDMARK_DESCRIPTOR_COLUMNS: usize = 200;

/// Column step for `n_landmarks` wave kernel maps of `n_energies` columns
/// each: `subsample`, or coarser so that the total stays within
/// [`MAX_LANDMARK_DESCRIPTOR_COLUMNS`] (at least one column per landmark).
fn landmark_step(n_landmarks: usize, n_energies: usize, subsample: usize) -> usize {
    let s = subsample.max(1);
    if n_landmarks == 0 {
        return s;
    }
    let per = (MAX_LANDMARK_DESCRIPTOR_COLUMNS / n_landmarks).max(1);
    // `every(m, step)` keeps ceil(n_energies / step) columns.
    s.max(n_energies.div_ceil(per)).max(1)
}

/// Per-vertex descriptors on both shapes (`n_X × m`, `n_Y × m`).
///
/// # Errors
/// [`FmapError::IndexOutOfRange`] for a bad landmark,
/// [`FmapError::SizeMismatch`] if `k_descr` exceeds a basis.
///
/// # Performance
/// `O(n·k_descr·n_descr)` per shape.
pub fn compute_descriptors(
    basis_x: &LbBasis,
    basis_y: &LbBasis,
    opts: &DescriptorOptions,
) -> Result<(Mat<f64>, Mat<f64>), FmapError> {
    for b in [basis_x, basis_y] {
        if opts.k_descr > b.k() || opts.k_descr < 3 {
            return Err(FmapError::SizeMismatch {
                what: "descriptor eigenpairs k_descr (3 ≤ k_descr ≤ basis k)",
                expected: b.k(),
                got: opts.k_descr,
            });
        }
    }
    for &(lx, ly) in &opts.landmarks {
        for (l, b, what) in [
            (lx, basis_x, "landmark on X"),
            (ly, basis_y, "landmark on Y"),
        ] {
            if l as usize >= b.n_vertices() {
                return Err(FmapError::IndexOutOfRange {
                    what,
                    index: l as usize,
                    bound: b.n_vertices(),
                });
            }
        }
    }
    let per_shape = |b: &LbBasis, lms: Vec<u32>| -> Mat<f64> {
        let tb = truncated_basis(b, opts.k_descr);
        let wopts = WksOptions::default();
        let base = match opts.kind {
            DescriptorKind::Wks { n } => wks(&tb, n, &wopts),
            DescriptorKind::Hks { n } => hks(&tb, &hks_default_times(&tb, n)),
        };
        let mut blocks = vec![every(base, opts.subsample)];
        if !lms.is_empty() {
            let n = match opts.kind {
                DescriptorKind::Wks { n } | DescriptorKind::Hks { n } => n,
            };
            let (energies, sigma) = wks_energies(&tb, n, &wopts);
            // At most MAX_LANDMARK_DESCRIPTOR_COLUMNS columns over all
            // landmarks: memory O(n · budget), not O(n · #landmarks · n_energies).
            let step = landmark_step(lms.len(), energies.len(), opts.subsample);
            for l in lms {
                blocks.push(every(
                    wave_kernel_map(&tb, l as usize, &energies, sigma),
                    step,
                ));
            }
        }
        let total: usize = blocks.iter().map(|b| b.ncols()).sum();
        let mut out = Mat::<f64>::zeros(b.n_vertices(), total);
        let mut c = 0;
        for blk in blocks {
            out.as_mut().subcols_mut(c, blk.ncols()).copy_from(&blk);
            c += blk.ncols();
        }
        out
    };
    let lx: Vec<u32> = opts.landmarks.iter().map(|p| p.0).collect();
    let ly: Vec<u32> = opts.landmarks.iter().map(|p| p.1).collect();
    let (mut dx, mut dy) = if opts.par.degree() > 1 {
        rayon::join(|| per_shape(basis_x, lx), || per_shape(basis_y, ly))
    } else {
        (per_shape(basis_x, lx), per_shape(basis_y, ly))
    };
    match opts.normalization {
        DescriptorNormalization::OwnNorm => {
            normalize_columns_l2(&mut dx, &basis_x.mass)?;
            normalize_columns_l2(&mut dy, &basis_y.mass)?;
        }
        DescriptorNormalization::SourceNorm => {
            let nx = l2_norms(dx.as_ref(), &basis_x.mass);
            scale_cols(&mut dx, &nx);
            scale_cols(&mut dy, &nx);
        }
        DescriptorNormalization::None => {}
    }
    Ok((dx, dy))
}

#[cfg(test)]
mod tests {
    use super::normalize_columns_l2;
    use super::{landmark_step, MAX_LANDMARK_DESCRIPTOR_COLUMNS};
    use crate::FmapError;
    use faer::Mat;

    #[test]
    fn landmark_columns_stay_within_the_budget() {
        // Few landmarks: the configured subsampling, unchanged.
        assert_eq!(landmark_step(1, 100, 5), 5);
        assert_eq!(landmark_step(10, 100, 5), 5);
        for n in [11, 50, 100, 300, 1380, 100_000] {
            let step = landmark_step(n, 100, 5);
            let per = 100usize.div_ceil(step);
            assert!(per >= 1);
            assert!(
                n * per <= MAX_LANDMARK_DESCRIPTOR_COLUMNS.max(n),
                "{n} landmarks: {per} columns each"
            );
        }
    }

    #[test]
    fn columns_get_unit_l2a_norm_and_sizes_are_checked() {
        let mass = [1.0, 2.0, 3.0];
        let mut m = Mat::<f64>::from_fn(3, 2, |i, j| if j == 0 { 1.0 + i as f64 } else { 0.0 });
        normalize_columns_l2(&mut m, &mass).unwrap();
        let n0: f64 = (0..3).map(|i| mass[i] * m[(i, 0)].powi(2)).sum();
        assert!((n0 - 1.0).abs() < 1e-14);
        // A zero column stays zero.
        assert!((0..3).all(|i| m[(i, 1)] == 0.0));
        let before = m.clone();
        let e = normalize_columns_l2(&mut m, &mass[..2]).unwrap_err();
        assert!(matches!(
            e,
            FmapError::SizeMismatch {
                expected: 3,
                got: 2,
                ..
            }
        ));
        assert_eq!(m, before);
    }
}

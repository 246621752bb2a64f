//! The normalised energy, its matrix-free normal operator, the dense
//! normal-equation assembly and the CG solver.

use super::{EstimateOptions, FmapProblem, WeightPreset};
use crate::error::FmapError;
use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, Side};

/// The normalised quadratic energy of [`super::FmapSolver`] as an operator.
///
/// `E(C) = ½⟨C, H(C)⟩ − ⟨B, C⟩ + const`, with
/// `H(C) = w_d' C F Fᵀ + w_l' d∘C + Σ_p w_p [(C D_p − E_p C) D_pᵀ − E_pᵀ (C D_p − E_p C)] + ρ C`
/// and `B = w_d' G Fᵀ` (all `k_Y × k_X`). `ρ` is the absolute ridge.
#[derive(Debug, Clone)]
pub struct NormalOperator {
    f: Mat<f64>,
    g: Mat<f64>,
    w_d: f64,
    fft: Mat<f64>,
    b: Mat<f64>,
    /// `w_l' d_ij`.
    lap: Mat<f64>,
    /// `(a, b, w_l')` with `d_ij = (a_i − b_j)²`: the scaled spectra of Y
    /// (`k_Y`) and X (`k_X`) behind `lap`.
    lap_spectra: (Vec<f64>, Vec<f64>, f64),
    ops: Vec<(Mat<f64>, Mat<f64>, f64)>,
}

fn normalise_cols(m: &Mat<f64>) -> Mat<f64> {
    let mut out = m.clone();
    for j in 0..m.ncols() {
        let n = m.col(j).norm_l2();
        if n > 0.0 {
            for i in 0..m.nrows() {
                out[(i, j)] /= n;
            }
        }
    }
    out
}

fn frob_normalised(m: &Mat<f64>) -> Mat<f64> {
    let n = m.norm_l2();
    if n > 0.0 {
        m * faer::Scale(1.0 / n)
    } else {
        m.clone()
    }
}

impl NormalOperator {
    pub(super) fn new(p: &FmapProblem, o: &EstimateOptions) -> Self {
        let (kx, ky) = (p.k_x(), p.k_y());
        let m = p.descr_x.ncols();
        let scale_free = o.preset == WeightPreset::ScaleFree;
        let (f, g, w_d) = if scale_free {
            let w = if m > 0 { o.w_descr / m as f64 } else { 0.0 };
            (normalise_cols(&p.descr_x), normalise_cols(&p.descr_y), w)
        } else {
            (p.descr_x.clone(), p.descr_y.clone(), o.w_descr)
        };
        let (sx, sy) = if scale_free {
            (p.area_x, p.area_y)
        } else {
            (1.0, 1.0)
        };
        let raw = o.preset == WeightPreset::Raw;
        let d = Mat::<f64>::from_fn(ky, kx, |i, j| {
            (p.evals_y[i] * sy - p.evals_x[j] * sx).powi(2)
        });
        let dsum: f64 = (0..kx)
            .flat_map(|j| (0..ky).map(move |i| (i, j)))
            .map(|(i, j)| d[(i, j)])
            .sum();
        let w_l = if raw {
            o.w_lap
        } else if scale_free {
            if dsum > 0.0 {
                o.w_lap * (kx * ky) as f64 / dsum
            } else {
                0.0
            }
        } else {
            let fro2 = d.squared_norm_l2();
            if fro2 > 0.0 {
                o.w_lap / fro2
            } else {
                0.0
            }
        };
        let lap = &d * faer::Scale(w_l);
        let mut ops = Vec::new();
        for (list, w) in [(&p.comm_ops, o.w_dcomm), (&p.orient_ops, o.w_orient)] {
            if w == 0.0 || list.is_empty() {
                continue;
            }
            let wp = if scale_free { w / list.len() as f64 } else { w };
            for (dm, em) in list {
                if scale_free {
                    ops.push((frob_normalised(dm), frob_normalised(em), wp));
                } else {
                    ops.push((dm.clone(), em.clone(), wp));
                }
            }
        }
        let fft = (&f * f.transpose()) * faer::Scale(w_d);
        let b = (&g * f.transpose()) * faer::Scale(w_d);
        let lap_spectra = (
            p.evals_y.iter().map(|l| l * sy).collect(),
            p.evals_x.iter().map(|l| l * sx).collect(),
            w_l,
        );
        Self {
            f,
            g,
            w_d,
            fft,
            b,
            lap,
            lap_spectra,
            ops,
        }
    }

    /// `k_X`.
    pub fn k_x(&self) -> usize {
        self.lap.ncols()
    }
    /// `k_Y`.
    pub fn k_y(&self) -> usize {
        self.lap.nrows()
    }
    /// Whether commutativity/orientation terms are present (then the energy
    /// is not row-separable).
    pub fn has_operator_terms(&self) -> bool {
        !self.ops.is_empty()
    }
    /// `w_d' F Fᵀ` (`k_X × k_X`).
    pub fn weighted_fft(&self) -> MatRef<'_, f64> {
        self.fft.as_ref()
    }
    /// `B = w_d' G Fᵀ` (`k_Y × k_X`), the linear term.
    pub fn rhs(&self) -> MatRef<'_, f64> {
        self.b.as_ref()
    }
    /// `w_l' d_ij` (`k_Y × k_X`).
    pub fn weighted_lap(&self) -> MatRef<'_, f64> {
        self.lap.as_ref()
    }

    /// The Laplacian term's factors `(a, b, w)`: `weighted_lap()[(i, j)] =
    /// w·(a_i − b_j)²` with `a` the scaled eigenvalues of Y (`k_Y`) and `b`
    /// those of X (`k_X`) (times the area for `ScaleFree`, literal
    /// otherwise). Structured solvers (Kronecker-form preconditioners) use
    /// them instead of the `k_Y × k_X` matrix.
    pub fn laplacian_spectra(&self) -> (&[f64], &[f64], f64) {
        (&self.lap_spectra.0, &self.lap_spectra.1, self.lap_spectra.2)
    }

    /// Diagonal of `H` without ridge (`k_Y × k_X`), the Jacobi preconditioner.
    pub fn diagonal(&self) -> Mat<f64> {
        let (kx, ky) = (self.k_x(), self.k_y());
        let mut diag = Mat::<f64>::from_fn(ky, kx, |i, j| self.fft[(j, j)] + self.lap[(i, j)]);
        for (d, e, w) in &self.ops {
            let ddt = d * d.transpose();
            let ete = e.transpose() * e;
            for j in 0..kx {
                for i in 0..ky {
                    diag[(i, j)] += w * (ddt[(j, j)] - 2.0 * d[(j, j)] * e[(i, i)] + ete[(i, i)]);
                }
            }
        }
        diag
    }

    /// Absolute ridge `ρ = ridge_rel · mean(diag H)`.
    pub fn absolute_ridge(&self, ridge_rel: f64) -> f64 {
        let diag = self.diagonal();
        let n = (diag.nrows() * diag.ncols()) as f64;
        let s: f64 = (0..diag.ncols())
            .map(|j| diag.col(j).iter().sum::<f64>())
            .sum();
        ridge_rel * s / n
    }

    /// `H(C)` without ridge (`k_Y × k_X` in and out). Cost `O(k³·(1 + #ops))`.
    ///
    /// # Panics
    /// If `c` is not `k_Y × k_X`.
    pub fn apply(&self, c: MatRef<'_, f64>) -> Mat<f64> {
        assert_eq!((c.nrows(), c.ncols()), (self.k_y(), self.k_x()));
        let mut out = c * &self.fft;
        for j in 0..c.ncols() {
            for i in 0..c.nrows() {
                out[(i, j)] += self.lap[(i, j)] * c[(i, j)];
            }
        }
        for (d, e, w) in &self.ops {
            let r = c * d - e * c;
            out += (&r * d.transpose() - e.transpose() * &r) * faer::Scale(*w);
        }
        out
    }

    /// Energy `E(C)` (normalised weights, without ridge).
    pub fn energy(&self, c: MatRef<'_, f64>) -> f64 {
        let mut e = 0.5 * self.w_d * (c * &self.f - &self.g).squared_norm_l2();
        for j in 0..c.ncols() {
            for i in 0..c.nrows() {
                e += 0.5 * self.lap[(i, j)] * c[(i, j)].powi(2);
            }
        }
        for (d, em, w) in &self.ops {
            e += 0.5 * w * (c * d - em * c).squared_norm_l2();
        }
        e
    }

    /// `‖∇E(C)‖ / ‖∇E(C_fixed)‖` over the free entries, `∇E = H(C) + ρC − B`,
    /// `C_fixed` = `C` with all free entries zeroed.
    pub fn relative_residual(&self, c: MatRef<'_, f64>, fixed: bool, ridge_rel: f64) -> f64 {
        let rho = self.absolute_ridge(ridge_rel);
        let grad = |c: MatRef<'_, f64>| {
            let mut g = self.apply(c) + c * faer::Scale(rho) - &self.b;
            if fixed {
                g.col_mut(0).fill(0.0);
            }
            g
        };
        let mut c0 = Mat::<f64>::zeros(c.nrows(), c.ncols());
        if fixed {
            c0.col_mut(0).copy_from(c.col(0));
        }
        let den = grad(c0.as_ref()).norm_l2();
        let num = grad(c).norm_l2();
        if den > 0.0 {
            num / den
        } else {
            num
        }
    }

    /// Dense `H + ρI` (`N × N`, `N = k_Y k_X`, index `i + k_Y j` for `C[i,j]`,
    /// i.e. column-major `vec(C)`). Cost `O(N²·(1 + #ops))`, memory `8N²` bytes.
    pub fn assemble_dense(&self, rho: f64) -> Mat<f64> {
        let (kx, ky) = (self.k_x(), self.k_y());
        let n = kx * ky;
        let mut h = Mat::<f64>::zeros(n, n);
        for jp in 0..kx {
            for j in 0..kx {
                let v = self.fft[(j, jp)];
                for i in 0..ky {
                    h[(i + ky * j, i + ky * jp)] += v;
                }
            }
        }
        for j in 0..kx {
            for i in 0..ky {
                h[(i + ky * j, i + ky * j)] += self.lap[(i, j)] + rho;
            }
        }
        // Per operator: D Dᵀ, EᵀE and Eᵀ (the rows of E as contiguous
        // columns). Each column of H then takes every operator's terms while
        // it is in cache (one pass over H instead of one per operator; each
        // element still adds the operators in their order), and the inner
        // loops over `i` run on slices so they vectorise. The element with
        // `i == ip` takes the Kronecker diagonal term, in the same operation
        // order as the others.
        let pre: Vec<_> = self
            .ops
            .iter()
            .map(|(d, e, w)| {
                (
                    d,
                    e,
                    *w,
                    d * d.transpose(),
                    e.transpose() * e,
                    e.transpose().to_owned(),
                )
            })
            .collect();
        for jp in 0..kx {
            for ip in 0..ky {
                let col = ip + ky * jp;
                let hc = h.col_mut(col).try_as_col_major_mut().expect("contiguous");
                let hc = hc.as_slice_mut();
                for (d, e, w, ddt, ete, et) in &pre {
                    let w = *w;
                    let e_col = col_slice(e.as_ref(), ip);
                    let et_col = col_slice(et.as_ref(), ip);
                    let ete_col = col_slice(ete.as_ref(), ip);
                    for j in 0..kx {
                        let (djjp, djpj, ddtv) = (d[(j, jp)], d[(jp, j)], ddt[(j, jp)]);
                        let hj = &mut hc[ky * j..ky * j + ky];
                        let term = |a: f64, b: f64| -djjp * a - djpj * b;
                        let (lo, hi) = (0..ip, ip + 1..ky);
                        if j == jp {
                            for r in [lo, hi] {
                                let it = hj[r.clone()].iter_mut().zip(&e_col[r.clone()]);
                                for ((x, &a), (&b, &c)) in
                                    it.zip(et_col[r.clone()].iter().zip(&ete_col[r]))
                                {
                                    *x += w * (term(a, b) + c);
                                }
                            }
                            hj[ip] += w * (term(e_col[ip], et_col[ip]) + ddtv + ete_col[ip]);
                        } else {
                            for r in [lo, hi] {
                                let it = hj[r.clone()].iter_mut().zip(&e_col[r.clone()]);
                                for ((x, &a), &b) in it.zip(&et_col[r]) {
                                    *x += w * term(a, b);
                                }
                            }
                            hj[ip] += w * (term(e_col[ip], et_col[ip]) + ddtv);
                        }
                    }
                }
            }
        }
        h
    }

    /// Direct solve of the normal equations by dense Cholesky.
    pub(super) fn solve_direct(
        &self,
        fixed: Option<f64>,
        ridge_rel: f64,
    ) -> Result<Mat<f64>, FmapError> {
        let (kx, ky) = (self.k_x(), self.k_y());
        let rho = self.absolute_ridge(ridge_rel);
        let h = self.assemble_dense(rho);
        let n = kx * ky;
        let off = if fixed.is_some() { ky } else { 0 };
        let nf = n - off;
        let mut rhs = Mat::<f64>::from_fn(nf, 1, |p, _| {
            let q = p + off;
            self.b[(q % ky, q / ky)]
        });
        if let Some(c0) = fixed {
            for p in 0..nf {
                rhs[(p, 0)] -= h[(p + off, 0)] * c0;
            }
        }
        let hff = h.as_ref().submatrix(off, off, nf, nf);
        let llt = hff
            .llt(Side::Lower)
            .map_err(|_| FmapError::NotPositiveDefinite {
                what: "dense normal equations",
            })?;
        let x = llt.solve(rhs.as_ref());
        let mut c = Mat::<f64>::zeros(ky, kx);
        if let Some(c0) = fixed {
            c[(0, 0)] = c0;
        }
        for p in 0..nf {
            let q = p + off;
            c[(q % ky, q / ky)] = x[(p, 0)];
        }
        Ok(c)
    }

    /// Jacobi-preconditioned CG on the free entries. Returns `(C, iterations)`.
    pub(super) fn solve_cg(
        &self,
        fixed: Option<f64>,
        ridge_rel: f64,
        tol: f64,
        max_iter: usize,
    ) -> Result<(Mat<f64>, usize), FmapError> {
        let (kx, ky) = (self.k_x(), self.k_y());
        let rho = self.absolute_ridge(ridge_rel);
        let mask = |m: &mut Mat<f64>| {
            if fixed.is_some() {
                m.col_mut(0).fill(0.0);
            }
        };
        let hop = |x: MatRef<'_, f64>| {
            let mut y = self.apply(x) + x * faer::Scale(rho);
            mask(&mut y);
            y
        };
        let mut c_fix = Mat::<f64>::zeros(ky, kx);
        if let Some(c0) = fixed {
            c_fix[(0, 0)] = c0;
        }
        // b_free = B − H(C_fix), restricted to free entries.
        let mut r = &self.b - self.apply(c_fix.as_ref()) - c_fix.as_ref() * faer::Scale(rho);
        mask(&mut r);
        let bn = r.norm_l2();
        let mut x = Mat::<f64>::zeros(ky, kx);
        if bn == 0.0 {
            return Ok((c_fix, 0));
        }
        let diag = self.diagonal();
        let minv = Mat::<f64>::from_fn(ky, kx, |i, j| {
            let v = diag[(i, j)] + rho;
            if v > 0.0 {
                1.0 / v
            } else {
                0.0
            }
        });
        let precond = |r: &Mat<f64>| {
            let mut z = Mat::<f64>::from_fn(ky, kx, |i, j| minv[(i, j)] * r[(i, j)]);
            mask(&mut z);
            z
        };
        let dotm = |a: &Mat<f64>, b: &Mat<f64>| -> f64 {
            (0..kx)
                .map(|j| (0..ky).map(|i| a[(i, j)] * b[(i, j)]).sum::<f64>())
                .sum()
        };
        let mut z = precond(&r);
        let mut p = z.clone();
        let mut rz = dotm(&r, &z);
        for it in 0..max_iter {
            let hp = hop(p.as_ref());
            let php = dotm(&p, &hp);
            if php.is_nan() || php <= 0.0 {
                return Err(FmapError::NotPositiveDefinite {
                    what: "CG normal operator",
                });
            }
            let alpha = rz / php;
            x += &p * faer::Scale(alpha);
            r -= &hp * faer::Scale(alpha);
            if r.norm_l2() <= tol * bn {
                return Ok((x + c_fix, it + 1));
            }
            z = precond(&r);
            let rz_new = dotm(&r, &z);
            let beta = rz_new / rz;
            rz = rz_new;
            p = &z + &p * faer::Scale(beta);
        }
        let res = r.norm_l2() / bn;
        Err(FmapError::NotConverged {
            what: "CG on functional map normal equations",
            residual: res,
            tol,
        })
    }
}

/// Column `j` of a column-major matrix as a slice.
fn col_slice(m: MatRef<'_, f64>, j: usize) -> &[f64] {
    m.col(j)
        .try_as_col_major()
        .expect("contiguous column")
        .as_slice()
}

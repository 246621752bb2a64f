//! Functional-map estimation from descriptors (least squares, exact solves).
//!
//! # Energy
//! For `C = C_{X,Y}` (`k_Y × k_X`), descriptor coefficients `F` (`k_X × m`,
//! on X) and `G` (`k_Y × m`, on Y), eigenvalues `λ` (X) and `μ` (Y):
//!
//! ```text
//! E(C) = ½ w_d' ‖C F − G‖²                      descriptor preservation
//!      + ½ w_l' Σ_ij d_ij C_ij²,  d_ij ∝ (μ_i − λ_j)²   = ‖Δ_Y C − C Δ_X‖² (scaled)
//!      + ½ w_c' Σ_p ‖C D_p − E_p C‖²            descriptor commutativity \[NO17\]
//!      + ½ w_o' Σ_q ‖C O_q − P_q C‖²            orientation (Ren et al. 2018)
//! ```
//! The primed weights are the user weights after the [`WeightPreset`]'s
//! normalisation (see there).
//!
//! # Constant function
//! With `Φᵀ A Φ = I` the first basis function is `φ_0 = s/√area` (`s = ±1`,
//! the basis' sign). A pull-back maps constants to constants, so
//! `C φ_0^X = s_X s_Y √(area_Y / area_X) φ_0^Y`: the first column of `C` is
//! `c_0 e_0` with `c_0 = s_X s_Y √(area_Y/area_X)`. With `fix_constant` that
//! column is fixed (as the MATLAB code's projection does) and removed from
//! the unknowns.
//!
//! # Solvers (all exact, no quasi-Newton loop)
//! - [`LinearSolver::RowWise`] when `w_c = w_o = 0`: the energy separates
//!   by rows; row `c_i` solves
//!   `(w_d' F Fᵀ + w_l' diag(d_i·)) c_i = w_d' F G_iᵀ` (`k_X × k_X` Cholesky).
//! - [`LinearSolver::Direct`]: dense Cholesky of the full normal equations
//!   (`N = k_X k_Y` unknowns, `O(N³/3)`; fine up to `k ≈ 60`).
//! - [`LinearSolver::Cg`]: Jacobi-preconditioned CG with the matrix-free
//!   normal operator (`O(#ops · k³)` per iteration).
//!
//! Every solve reports the relative optimality residual
//! `‖∇E(C)‖ / ‖∇E(0)‖` (over the free entries), evaluated with the
//! matrix-free operator independently of the solve path, and fails with
//! [`FmapError::NotConverged`] if it exceeds `residual_tol`.

mod normal_equations;
mod rowwise;

use crate::error::{check_finite, check_finite_mat, FmapError};
use crate::operators::multiplication_operator;
use crate::types::FunctionalMap;
use faer::{Mat, MatRef};
pub use normal_equations::NormalOperator;
use spectral_basis::LbBasis;

/// Named normalisations of the energy terms, with their default weights.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum WeightPreset {
    /// Scale- and count-free (this crate's default):
    /// - descriptor columns of `F` and `G` each divided by their own norm
    ///   (= the descriptor's `L²` norm for functions in the span), term
    ///   divided by `m` (so `w_d'` = `w_d/‖F‖²`);
    /// - eigenvalues multiplied by their shape's area (dimensionless), `d_ij`
    ///   divided by its mean entry;
    /// - each operator divided by its own Frobenius norm, each operator term
    ///   divided by its number of operators.
    ///
    /// The problem is solved for the area-normalised shapes (fixed
    /// `C[0,0] = s_X s_Y`) and the result multiplied by `√(area_Y/area_X)`,
    /// the factor every pull-back carries in `Φᵀ A Φ = I` bases. So scaling
    /// either mesh by `σ` changes the returned `C` exactly by that factor
    /// (`σ` for Y, `1/σ` for X) and the area-normalised map not at all,
    /// whatever `m` is. Defaults `w_d = 1, w_l = 1e-2, w_c = 1e-1,
    /// w_o = 1e-1`.
    #[default]
    ScaleFree,
    /// pyFM's `FunctionalMapping.fit`: raw `F`, `G` and operators (pyFM
    /// normalises descriptors per shape beforehand), `d_ij / ‖d‖_F²`.
    /// Defaults `w_d = 1e-1, w_l = 1e-3, w_c = 1, w_o = 0`, constant column
    /// not fixed.
    Pyfm,
    /// The paper's MATLAB code (`compute_fMap_regular` / `_adjoint`): as pyFM
    /// (`Dlb / ‖Dlb‖_F²`) with `a = 1e-1, b = 0.5, c = 1e-3` and the first
    /// column fixed to the area ratio.
    AdjointFmapsMatlab,
    /// The weights used literally on raw `F`, `G`, eigenvalues and
    /// operators, no normalisation at all:
    /// `E = ½w_d‖CF − G‖² + ½w_l Σ (λ^Y_i − λ^X_j)² C_ij² + ½Σ w‖CD − EC‖²`.
    /// The problem type of `coupled-solve`'s paper-parity estimators
    /// (`‖CF − G‖² + α‖Δ_Y C − CΔ_X‖²` is `2E` with `w_d = 1, w_l = α`).
    /// Defaults `w_d = 1, w_l = 1e-3, w_c = w_o = 0`, constant column not
    /// fixed.
    Raw,
}

/// Which linear solver [`FmapSolver`] uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LinearSolver {
    /// Row-wise if there are no operator terms, else direct if
    /// `k_X·k_Y ≤ 3600`, else CG.
    #[default]
    Auto,
    /// Per-row closed form (only valid with no operator terms; falls back
    /// to `Direct` otherwise).
    RowWise,
    /// Dense Cholesky of the full `(k_X k_Y)²` normal equations.
    Direct,
    /// Matrix-free preconditioned conjugate gradients.
    Cg,
}

/// Options of [`estimate_fmap`] / [`FmapSolver`]. Build with
/// [`EstimateOptions::preset`] (or `Default` = `ScaleFree`), then adjust.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct EstimateOptions {
    /// Normalisation of the terms (see [`WeightPreset`]).
    pub preset: WeightPreset,
    /// Descriptor preservation weight `w_d`.
    pub w_descr: f64,
    /// Laplacian commutativity weight `w_l`.
    pub w_lap: f64,
    /// Descriptor commutativity weight `w_c` (uses `FmapProblem::comm_ops`).
    pub w_dcomm: f64,
    /// Orientation weight `w_o` (uses `FmapProblem::orient_ops`).
    pub w_orient: f64,
    /// Fix the first column to `c_0 e_0` (see module docs).
    pub fix_constant: bool,
    /// Linear solver choice.
    pub solver: LinearSolver,
    /// Relative optimality residual required of every solve. Default `1e-8`.
    pub residual_tol: f64,
    /// Maximum CG iterations. Default 2 000.
    pub cg_max_iter: usize,
    /// Relative Tikhonov term added to the diagonal (times the mean diagonal
    /// entry) so that rank-deficient descriptor sets stay solvable.
    /// Default `1e-12`.
    pub ridge: f64,
}

impl EstimateOptions {
    /// The preset's normalisation and default weights.
    pub fn preset(preset: WeightPreset) -> Self {
        let (w_descr, w_lap, w_dcomm, w_orient, fix_constant) = match preset {
            WeightPreset::ScaleFree => (1.0, 1e-2, 1e-1, 1e-1, true),
            WeightPreset::Pyfm => (1e-1, 1e-3, 1.0, 0.0, false),
            WeightPreset::AdjointFmapsMatlab => (1e-1, 1e-3, 0.5, 0.0, true),
            WeightPreset::Raw => (1.0, 1e-3, 0.0, 0.0, false),
        };
        Self {
            preset,
            w_descr,
            w_lap,
            w_dcomm,
            w_orient,
            fix_constant,
            solver: LinearSolver::Auto,
            residual_tol: 1e-8,
            cg_max_iter: 2000,
            ridge: 1e-12,
        }
    }
}

impl Default for EstimateOptions {
    fn default() -> Self {
        Self::preset(WeightPreset::ScaleFree)
    }
}

/// The data of one estimation, mesh-free (everything in spectral
/// coefficients). See the module docs for the energy.
#[derive(Clone, Debug)]
pub struct FmapProblem {
    /// `λ_0..λ_{k_X-1}` of X (`k_X` entries).
    pub evals_x: Vec<f64>,
    /// `μ_0..μ_{k_Y-1}` of Y (`k_Y` entries).
    pub evals_y: Vec<f64>,
    /// Surface area of X.
    pub area_x: f64,
    /// Surface area of Y.
    pub area_y: f64,
    /// `s_X s_Y`: product of the signs of the first basis functions.
    pub const_sign: f64,
    /// Descriptor coefficients on X, `F` (`k_X × m`).
    pub descr_x: Mat<f64>,
    /// Descriptor coefficients on Y, `G` (`k_Y × m`).
    pub descr_y: Mat<f64>,
    /// Commutativity pairs `(D_p, E_p)`, `k_X × k_X` and `k_Y × k_Y`.
    pub comm_ops: Vec<(Mat<f64>, Mat<f64>)>,
    /// Orientation pairs `(O_q, P_q)`, `k_X × k_X` and `k_Y × k_Y`.
    pub orient_ops: Vec<(Mat<f64>, Mat<f64>)>,
}

impl FmapProblem {
    /// Projects per-vertex descriptors (`n_X × m`, `n_Y × m`) onto the first
    /// `k_x` / `k_y` basis functions (`F = Φ_Xᵀ A_X descr_x`, …) and reads
    /// areas (`Σ A`) and the sign of `φ_0` from the bases. No operator terms.
    ///
    /// # Panics
    /// If `k_x > basis_x.k()`, `k_y > basis_y.k()`, or a descriptor matrix
    /// has the wrong number of rows.
    pub fn from_descriptors(
        basis_x: &LbBasis,
        k_x: usize,
        descr_x: MatRef<'_, f64>,
        basis_y: &LbBasis,
        k_y: usize,
        descr_y: MatRef<'_, f64>,
    ) -> Self {
        let sign0 = |b: &LbBasis| {
            let s: f64 = b.vectors.col(0).iter().sum();
            if s < 0.0 {
                -1.0
            } else {
                1.0
            }
        };
        Self {
            evals_x: basis_x.eigenvalues[..k_x].to_vec(),
            evals_y: basis_y.eigenvalues[..k_y].to_vec(),
            area_x: basis_x.mass.iter().sum(),
            area_y: basis_y.mass.iter().sum(),
            const_sign: sign0(basis_x) * sign0(basis_y),
            descr_x: basis_x.project(descr_x, k_x),
            descr_y: basis_y.project(descr_y, k_y),
            comm_ops: Vec::new(),
            orient_ops: Vec::new(),
        }
    }

    /// Adds the multiplication operators `(D_f, D_g)` of each descriptor
    /// column pair as commutativity terms ([`crate::operators::multiplication_operator`]).
    ///
    /// # Errors
    /// [`FmapError::SizeMismatch`] when the descriptor counts differ or a
    /// descriptor does not fit its basis; [`FmapError::NonFinite`].
    pub fn add_multiplication_ops(
        &mut self,
        basis_x: &LbBasis,
        descr_x: MatRef<'_, f64>,
        basis_y: &LbBasis,
        descr_y: MatRef<'_, f64>,
    ) -> Result<(), FmapError> {
        if descr_x.ncols() != descr_y.ncols() {
            return Err(FmapError::SizeMismatch {
                what: "descriptor columns of Y (vs X)",
                expected: descr_x.ncols(),
                got: descr_y.ncols(),
            });
        }
        let col = |m: MatRef<'_, f64>, j: usize| -> Vec<f64> { m.col(j).iter().copied().collect() };
        for j in 0..descr_x.ncols() {
            self.comm_ops.push((
                multiplication_operator(basis_x, &col(descr_x, j), self.k_x())?,
                multiplication_operator(basis_y, &col(descr_y, j), self.k_y())?,
            ));
        }
        Ok(())
    }

    /// `k_X`.
    pub fn k_x(&self) -> usize {
        self.evals_x.len()
    }
    /// `k_Y`.
    pub fn k_y(&self) -> usize {
        self.evals_y.len()
    }
    /// `c_0 = s_X s_Y √(area_Y/area_X)`, the fixed `C[0,0]`.
    pub fn constant_coefficient(&self) -> f64 {
        self.const_sign * (self.area_y / self.area_x).sqrt()
    }

    fn validate(&self) -> Result<(), FmapError> {
        let (kx, ky) = (self.k_x(), self.k_y());
        if kx == 0 || ky == 0 {
            return Err(FmapError::Empty {
                what: "eigenvalues",
            });
        }
        check_finite("evals_x", &self.evals_x)?;
        check_finite("evals_y", &self.evals_y)?;
        if !(self.area_x > 0.0
            && self.area_y > 0.0
            && self.area_x.is_finite()
            && self.area_y.is_finite())
        {
            return Err(FmapError::DegenerateMesh {
                reason: "non-positive or non-finite area",
            });
        }
        let dims = [
            ("descr_x rows (k_X)", kx, self.descr_x.nrows()),
            ("descr_y rows (k_Y)", ky, self.descr_y.nrows()),
            (
                "descr_y cols (m)",
                self.descr_x.ncols(),
                self.descr_y.ncols(),
            ),
        ];
        for (what, expected, got) in dims {
            if expected != got {
                return Err(FmapError::SizeMismatch {
                    what,
                    expected,
                    got,
                });
            }
        }
        check_finite_mat("descr_x", self.descr_x.as_ref())?;
        check_finite_mat("descr_y", self.descr_y.as_ref())?;
        for (d, e) in self.comm_ops.iter().chain(&self.orient_ops) {
            for (what, expected, got) in [
                ("source operator size (k_X)", kx, d.nrows()),
                ("source operator size (k_X)", kx, d.ncols()),
                ("target operator size (k_Y)", ky, e.nrows()),
                ("target operator size (k_Y)", ky, e.ncols()),
            ] {
                if expected != got {
                    return Err(FmapError::SizeMismatch {
                        what,
                        expected,
                        got,
                    });
                }
            }
            check_finite_mat("operator", d.as_ref())?;
            check_finite_mat("operator", e.as_ref())?;
        }
        Ok(())
    }
}

/// Which solver produced an estimate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolveMethod {
    /// Per-row closed form.
    RowWise,
    /// Dense Cholesky of the normal equations.
    Direct,
    /// Conjugate gradients.
    Cg,
}

/// Diagnostics of one solve.
#[derive(Clone, Debug, PartialEq)]
pub struct EstimateInfo {
    /// Solver used.
    pub method: SolveMethod,
    /// Relative optimality residual `‖∇E(C)‖/‖∇E(0)‖` on the free entries.
    pub residual: f64,
    /// CG iterations (0 for direct solves).
    pub iterations: usize,
    /// Energy `E(C)` at the solution (normalised weights).
    pub energy: f64,
}

/// Result of an estimation.
#[derive(Clone, Debug)]
pub struct FmapEstimate {
    /// `C_{X,Y}` (`k_Y × k_X`).
    pub map: FunctionalMap,
    /// Diagnostics.
    pub info: EstimateInfo,
}

/// Stateful estimator: normalises the problem once and keeps the products
/// (`F Fᵀ`, `G Fᵀ`, `d`, scaled operators) and, for the direct solver, the
/// factorisation, for repeated solves.
#[derive(Clone, Debug)]
pub struct FmapSolver {
    op: NormalOperator,
    opts: EstimateOptions,
    /// Fixed `C[0,0]` in the solver's units.
    c0: f64,
    /// Factor from the solver's units to the returned `C` (`√(area_Y/area_X)`
    /// for `ScaleFree`, 1 otherwise).
    out_scale: f64,
}

impl FmapSolver {
    /// Normalises `problem` according to `opts.preset` and precomputes.
    ///
    /// # Errors
    /// Size mismatches, non-finite values, non-positive areas.
    ///
    /// # Performance
    /// `O(k²·m + #ops·k²)`.
    pub fn new(problem: &FmapProblem, opts: &EstimateOptions) -> Result<Self, FmapError> {
        problem.validate()?;
        let op = NormalOperator::new(problem, opts);
        let (c0, out_scale) = if opts.preset == WeightPreset::ScaleFree {
            (problem.const_sign, (problem.area_y / problem.area_x).sqrt())
        } else {
            (problem.constant_coefficient(), 1.0)
        };
        Ok(Self {
            op,
            opts: opts.clone(),
            c0,
            out_scale,
        })
    }

    /// The normalised normal operator (gradient of `E`), for callers that add
    /// terms of their own (adjoint / coupled solves).
    pub fn normal_operator(&self) -> &NormalOperator {
        &self.op
    }

    /// Energy `E(C)` with the normalised weights.
    ///
    /// # Panics
    /// If `c` is not `k_Y × k_X`.
    pub fn energy(&self, c: &Mat<f64>) -> f64 {
        self.op
            .energy((c * faer::Scale(1.0 / self.out_scale)).as_ref())
    }

    /// The fixed first column `C[:,0] = c₀e₀` in the solver's units, if
    /// [`EstimateOptions::fix_constant`] is set (`None` otherwise).
    pub fn fixed_constant(&self) -> Option<f64> {
        self.opts.fix_constant.then_some(self.c0)
    }

    /// The options this solver was built with.
    pub fn options(&self) -> &EstimateOptions {
        &self.opts
    }

    /// Factor between the solver's internal units and the returned `C`
    /// (`√(area_Y/area_X)` for `ScaleFree`, else 1).
    pub fn output_scale(&self) -> f64 {
        self.out_scale
    }

    /// Minimises `E`, returning `C` and diagnostics.
    ///
    /// # Errors
    /// [`FmapError::NotPositiveDefinite`] if the system is singular (e.g. all
    /// weights zero), [`FmapError::NotConverged`] if the residual check fails.
    pub fn solve(&self) -> Result<FmapEstimate, FmapError> {
        let (kx, ky) = (self.op.k_x(), self.op.k_y());
        let has_ops = self.op.has_operator_terms();
        let method = match self.opts.solver {
            LinearSolver::Auto if !has_ops => SolveMethod::RowWise,
            LinearSolver::Auto if kx * ky <= 3600 => SolveMethod::Direct,
            LinearSolver::Auto => SolveMethod::Cg,
            LinearSolver::RowWise if !has_ops => SolveMethod::RowWise,
            LinearSolver::RowWise | LinearSolver::Direct => SolveMethod::Direct,
            LinearSolver::Cg => SolveMethod::Cg,
        };
        let fixed = self.opts.fix_constant.then_some(self.c0);
        let (c, iterations) = match method {
            SolveMethod::RowWise => (rowwise::solve(&self.op, fixed, self.opts.ridge)?, 0),
            SolveMethod::Direct => (self.op.solve_direct(fixed, self.opts.ridge)?, 0),
            SolveMethod::Cg => self.op.solve_cg(
                fixed,
                self.opts.ridge,
                self.opts.residual_tol * 0.5,
                self.opts.cg_max_iter,
            )?,
        };
        let residual = self
            .op
            .relative_residual(c.as_ref(), fixed.is_some(), self.opts.ridge);
        if residual.is_nan() || residual > self.opts.residual_tol {
            return Err(FmapError::NotConverged {
                what: "functional map normal equations",
                residual,
                tol: self.opts.residual_tol,
            });
        }
        let energy = self.op.energy(c.as_ref());
        Ok(FmapEstimate {
            map: FunctionalMap::new(c * faer::Scale(self.out_scale)),
            info: EstimateInfo {
                method,
                residual,
                iterations,
                energy,
            },
        })
    }
}

/// One-off estimation: `FmapSolver::new(problem, opts)?.solve()`.
///
/// # Errors
/// See [`FmapSolver::new`] and [`FmapSolver::solve`].
pub fn estimate_fmap(
    problem: &FmapProblem,
    opts: &EstimateOptions,
) -> Result<FmapEstimate, FmapError> {
    FmapSolver::new(problem, opts)?.solve()
}

//! Iteration counts and wall time of the adjoint-coupled solve on real FAUST
//! WKS descriptors (20 energies, A-normalised, as in the `faust_fig1`
//! example) with the scale-free defaults, for 60 × 60 and 100 × 100 maps.
//! Needs `/work/shared/data/FAUST` (skips otherwise) and takes ~10 s of
//! basis computation:
//!
//! ```text
//! cargo test --release -p coupled-solve --test faust_adjoint_iterations -- --ignored --nocapture
//! ```

use coupled_solve::{estimate_pair, Params};
use faer::Mat;
use spectral_basis::descriptors::{wks, WksOptions};
use spectral_basis::{compute_basis, BasisOptions, LbBasis};

const DIR: &str = "/work/shared/data/FAUST";

fn shape(name: &str) -> Option<LbBasis> {
    let mesh = mesh_io::read_mesh(format!("{DIR}/tr_reg_{name}.off")).ok()?;
    Some(compute_basis(&mesh, 100, &BasisOptions::default()).ok()?.0)
}

fn descriptors(basis: &LbBasis, k: usize) -> Mat<f64> {
    let mut d = wks(basis, 20, &WksOptions::default());
    fmap_core::pipeline::normalize_columns_l2(&mut d, &basis.mass).expect("n x m descriptors");
    basis.project(d.as_ref(), k)
}

#[test]
#[ignore = "needs the FAUST data and ~10 s; prints iteration counts"]
fn faust_wks_pairs_converge_with_default_weights() {
    let names = ["000", "001", "007", "012"];
    let bases: Vec<LbBasis> = names.iter().filter_map(|n| shape(n)).collect();
    if bases.len() < names.len() {
        eprintln!("FAUST data not found under {DIR}: skipped");
        return;
    }
    let params = Params::default();
    for k in [60usize, 100] {
        let f: Vec<Mat<f64>> = bases.iter().map(|b| descriptors(b, k)).collect();
        for (a, b) in [(0usize, 1usize), (0, 2), (1, 3)] {
            let (l1, l2) = (&bases[a].eigenvalues[..k], &bases[b].eigenvalues[..k]);
            let (_, _, rep) = estimate_pair(f[a].as_ref(), f[b].as_ref(), l1, l2, &params).unwrap();
            // warm solves: the minimum of 5 is robust to other load on the machine
            let warm = (0..5)
                .map(|_| {
                    let (_, _, r) =
                        estimate_pair(f[a].as_ref(), f[b].as_ref(), l1, l2, &params).unwrap();
                    r.seconds
                })
                .fold(f64::INFINITY, f64::min);
            eprintln!(
                "FAUST {}-{} k = {k}: {} PCG iterations, residual {:.1e}, {:.1} ms (min of 5 warm {:.1} ms)",
                names[a],
                names[b],
                rep.iterations,
                rep.relative_residual,
                rep.seconds * 1e3,
                warm * 1e3
            );
            // setup vs iterations, directly on the system
            let data = coupled_solve::PairData::new(f[a].as_ref(), f[b].as_ref(), l1, l2).unwrap();
            let eff = params.effective(&data).unwrap();
            let t0 = std::time::Instant::now();
            let problem = coupled_solve::CoupledProblem::from_pair(&data, &eff).unwrap();
            let coupling = coupled_solve::Coupling::new(eff.weights.beta, eff.weights.gamma);
            let sys = coupled_solve::PcgSystem::new(&problem, &coupling).unwrap();
            let t1 = t0.elapsed().as_secs_f64();
            let (_, _, its, _) = sys.solve(params.tol, params.tol, params.max_iter).unwrap();
            let t2 = t0.elapsed().as_secs_f64() - t1;
            eprintln!(
                "    setup {:.1} ms, {its} iterations {:.1} ms",
                t1 * 1e3,
                t2 * 1e3
            );
            assert!(rep.relative_residual <= params.tol);
            // measured 252–340; the previous preconditioner needed 1.9k–8.6k
            assert!(rep.iterations <= 600, "{} iterations", rep.iterations);
        }
    }
}

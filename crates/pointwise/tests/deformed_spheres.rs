//! Paper Section 8.2 on the deformed-sphere set: ground-truth-induced
//! `60 × 60` maps, 20 columns of `C̃` in the search. The change of basis
//! recovers (almost) every pair exactly and beats NN and RMC15 on mean error.

mod common;

use common::{exact_fraction, gt_fmap, mean_euclidean_error};
use fmap_core::PointMap;
use mesh_gen::deformed_spheres::DeformedSphereParams;
use pointwise::{
    nn_recovery, recover_from_fmap, rmc15, ChangeOfBasisParams, Embedding, Rmc15Params,
};
use rand::{Rng, SeedableRng};
use spectral_basis::LbBasis;

struct PairScores {
    exact: [bool; 3],
    mean: [f64; 3],
}

fn pairs(n_pairs: usize, grid: usize, seed: u64) -> Vec<(usize, usize)> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::new();
    while out.len() < n_pairs {
        let a = rng.random_range(0..grid * grid);
        let b = rng.random_range(0..grid * grid);
        if a != b && !out.contains(&(a, b)) {
            out.push((a, b));
        }
    }
    out
}

fn run(
    params: &DeformedSphereParams,
    n_pairs: usize,
    k: usize,
    k_search: usize,
) -> Vec<PairScores> {
    let set = params.generate();
    let pr = pairs(n_pairs, params.grid, 2017);
    let mut cache: Vec<Option<LbBasis>> = vec![None; set.len()];
    let mut basis = |i: usize| -> LbBasis {
        if cache[i].is_none() {
            cache[i] = Some(common::basis(&set[i], k));
        }
        cache[i].clone().unwrap()
    };
    let mut out = Vec::new();
    for &(ix, iy) in &pr {
        let (bx, by) = (basis(ix), basis(iy));
        let truth = PointMap::identity(set[iy].n_vertices());
        let c = gt_fmap(&truth, &bx, &by, k, k);
        let nn = nn_recovery(&c, &bx, &by, Embedding::Spectral, faer::Par::Seq).unwrap();
        let rm = rmc15(&c, &bx, &by, &Rmc15Params::default()).unwrap().map;
        let params_cob = ChangeOfBasisParams {
            search_columns: Some(k_search),
            ..Default::default()
        };
        let cob = recover_from_fmap(&c, &bx, &by, &params_cob).unwrap().map;
        let maps = [&nn, &rm, &cob];
        let s = PairScores {
            exact: maps.map(|m| exact_fraction(m, &truth) == 1.0),
            mean: maps.map(|m| mean_euclidean_error(&set[ix], m, &truth)),
        };
        eprintln!(
            "pair ({ix:2},{iy:2}): mean err NN {:.4} RMC15 {:.4} CoB {:.2e}  exact-frac CoB {:.4}",
            s.mean[0],
            s.mean[1],
            s.mean[2],
            exact_fraction(&cob, &truth)
        );
        out.push(s);
    }
    out
}

fn summarise(scores: &[PairScores]) -> ([usize; 3], [f64; 3]) {
    let mut exact = [0usize; 3];
    let mut mean = [0.0f64; 3];
    for s in scores {
        for m in 0..3 {
            exact[m] += s.exact[m] as usize;
            mean[m] += s.mean[m] / scores.len() as f64;
        }
    }
    eprintln!("exact pairs [NN, RMC15, CoB] = {exact:?}, mean error = {mean:?}");
    (exact, mean)
}

/// Always-on: 5 random pairs of the paper's 1922-vertex set.
#[test]
fn five_pairs_exact_and_better_than_baselines() {
    let scores = run(&DeformedSphereParams::default(), 5, 60, 20);
    let (exact, mean) = summarise(&scores);
    assert!(
        exact[2] >= 4,
        "change of basis exact in {} / 5 pairs",
        exact[2]
    );
    assert!(mean[2] < mean[0] && mean[2] < mean[1]);
}

/// The paper's experiment: 25 random pairs, exact in ≥ 24.
#[test]
#[ignore = "slow: 25 pairs of 1922-vertex spheres (run with --ignored)"]
fn twenty_five_pairs_paper_section_8_2() {
    let scores = run(&DeformedSphereParams::default(), 25, 60, 20);
    let (exact, mean) = summarise(&scores);
    assert!(
        exact[2] >= 24,
        "change of basis exact in {} / 25 pairs",
        exact[2]
    );
    assert!(mean[2] < mean[0] && mean[2] < mean[1]);
}

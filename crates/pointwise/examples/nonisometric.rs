//! Non-isometric pairs of the paper's Figure 9 style: NN \[OBCS*12\], RMC15 and
//! the change of basis (Section 7) side by side, from ground-truth-induced
//! `60 × 60` maps with 40 columns of `C̃` in the search.
//!
//! Needs the shared benchmark data (not shipped):
//! `cargo run --release -p pointwise --example nonisometric [-- DATA_DIR]`
//! (default `../shared/data`). Pairs: pyFM cat-00 ↔ lion-00 (dense
//! `lion2cat`), TOSCA gorilla_01 ↔ man_01 (900 `.vts` pairs), SCAPE mesh052 ↔
//! mesh053 (`.vts` through the template). Prints mean geodesic error
//! (units of √area of the target), AUC of the accuracy curve on [0, 0.25],
//! coverage and wall time per method.
//!
//! Direction: X is the shape the map lands on, Y the one it starts on;
//! `C_{X,Y}` (`k_Y × k_X`) is induced by the ground truth `T : Y → X`.

use faer::Par;
use fmap_core::convert::{pointwise_to_fmap, pointwise_to_fmap_lstsq};
use fmap_core::eval::GroundTruth;
use fmap_core::{FunctionalMap, PointMap};
use mesh_io::TriMesh;
use pointwise::quality::map_quality;
use pointwise::{
    nn_recovery, recover_from_fmap, rmc15, ChangeOfBasisParams, Embedding, Rmc15Params,
};
use spectral_basis::{compute_basis, BasisOptions, LbBasis};
use std::path::{Path, PathBuf};
use std::time::Instant;

const K: usize = 60;
const K_SEARCH: usize = 40;

struct Pair {
    name: &'static str,
    mesh_x: TriMesh,
    mesh_y: TriMesh,
    /// Ground truth `(y ∈ Y, x ∈ X)`.
    gt: Vec<(u32, u32)>,
    dense: bool,
}

fn load(data: &Path) -> anyhow::Result<Vec<Pair>> {
    let mut pairs = Vec::new();
    // cat (X, 7207) ← lion (Y, 5000): lion2cat line j = cat vertex of lion vertex j.
    let d = data.join("pyFM_cat_lion");
    let cat = mesh_io::read_mesh(d.join("cat-00.off"))?;
    let lion = mesh_io::read_mesh(d.join("lion-00.off"))?;
    let l2c = mesh_io::read_vertex_map(d.join("lion2cat"), Some(cat.n_vertices()))?;
    pairs.push(Pair {
        name: "cat-00 <- lion-00",
        gt: l2c
            .iter()
            .enumerate()
            .map(|(y, &x)| (y as u32, x))
            .collect(),
        mesh_x: cat,
        mesh_y: lion,
        dense: true,
    });
    // TOSCA gorilla_01 (X) ← man_01 (Y): A.vts[k] ↔ B.vts[k].
    let d = data.join("TOSCA_nonIso_r/vtx_5k");
    let mesh_x = mesh_io::read_mesh(d.join("8_gorilla_01.off"))?;
    let mesh_y = mesh_io::read_mesh(d.join("8_man_01.off"))?;
    let a = mesh_io::read_vts(d.join("corres/8_gorilla_01.vts"), Some(mesh_x.n_vertices()))?;
    let b = mesh_io::read_vts(d.join("corres/8_man_01.vts"), Some(mesh_y.n_vertices()))?;
    pairs.push(Pair {
        name: "gorilla_01 <- man_01",
        gt: mesh_io::gt_pairs_from_vts(&a, &b)?,
        mesh_x,
        mesh_y,
        dense: false,
    });
    // SCAPE mesh052 (X) ← mesh053 (Y), both .vts index the 12500-vertex template.
    let d = data.join("SCAPE_a");
    let mesh_x = mesh_io::read_mesh(d.join("shapes_test/mesh052.off"))?;
    let mesh_y = mesh_io::read_mesh(d.join("shapes_test/mesh053.off"))?;
    let a = mesh_io::read_vts(d.join("corres/mesh052.vts"), Some(mesh_x.n_vertices()))?;
    let b = mesh_io::read_vts(d.join("corres/mesh053.vts"), Some(mesh_y.n_vertices()))?;
    let mut gt = mesh_io::gt_pairs_from_vts(&a, &b)?;
    gt.sort();
    gt.dedup_by_key(|p| p.0);
    pairs.push(Pair {
        name: "SCAPE mesh052 <- mesh053",
        gt,
        mesh_x,
        mesh_y,
        dense: false,
    });
    Ok(pairs)
}

fn gt_fmap(p: &Pair, bx: &LbBasis, by: &LbBasis) -> anyhow::Result<FunctionalMap> {
    if p.dense {
        let t = PointMap::new(
            p.gt.iter().map(|&(_, x)| x).collect(),
            p.mesh_x.n_vertices(),
        );
        Ok(pointwise_to_fmap(&t, bx, K, by, K, Par::Seq)?)
    } else {
        let ys: Vec<u32> = p.gt.iter().map(|q| q.0).collect();
        let xs: Vec<u32> = p.gt.iter().map(|q| q.1).collect();
        Ok(pointwise_to_fmap_lstsq(&ys, &xs, bx, K, by, K)?)
    }
}

/// `compute_basis` at its default tolerance (1e-10), retried at 1e-8 when
/// it reports non-convergence (seen on cat-00: 58/60 pairs at 1.5e-10).
fn basis(mesh: &TriMesh) -> anyhow::Result<LbBasis> {
    match compute_basis(mesh, K, &BasisOptions::default()) {
        Ok((b, _)) => Ok(b),
        Err(e) => {
            eprintln!("  compute_basis: {e}; retrying with tol = 1e-8");
            let mut opts = BasisOptions::default();
            opts.tol = 1e-8;
            Ok(compute_basis(mesh, K, &opts)?.0)
        }
    }
}

fn main() -> anyhow::Result<()> {
    let data: PathBuf = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("../shared/data"));
    if !data.exists() {
        eprintln!("data directory {} not found; nothing to do", data.display());
        return Ok(());
    }
    println!("| pair | method | mean geo err | AUC | coverage | time [s] |");
    println!("|---|---|---|---|---|---|");
    for p in load(&data)? {
        let t0 = Instant::now();
        let bx = basis(&p.mesh_x)?;
        let by = basis(&p.mesh_y)?;
        eprintln!(
            "{}: bases in {:.2} s ({} / {} vertices)",
            p.name,
            t0.elapsed().as_secs_f64(),
            p.mesh_x.n_vertices(),
            p.mesh_y.n_vertices()
        );
        let c = gt_fmap(&p, &bx, &by)?;
        let gt = GroundTruth::Pairs(p.gt.clone());
        let mut rows: Vec<(&str, PointMap, f64)> = Vec::new();
        let t = Instant::now();
        let nn = nn_recovery(&c, &bx, &by, Embedding::Spectral, Par::Seq)?;
        rows.push(("NN [OBCS*12]", nn, t.elapsed().as_secs_f64()));
        let t = Instant::now();
        let rm = rmc15(&c, &bx, &by, &Rmc15Params::default())?;
        rows.push(("RMC15 (10 it.)", rm.map, t.elapsed().as_secs_f64()));
        let t = Instant::now();
        let params = ChangeOfBasisParams {
            search_columns: Some(K_SEARCH),
            ..Default::default()
        };
        let cob = recover_from_fmap(&c, &bx, &by, &params)?;
        let fit = cob.fit.clone();
        rows.push(("change of basis", cob.map, t.elapsed().as_secs_f64()));
        if let Some(f) = fit {
            eprintln!(
                "  PSD fit: {} iterations, KKT residual {:.1e}, unconstrained min eig {:.2e}",
                f.iterations, f.kkt_residual, f.unconstrained_min_eig
            );
        }
        for (name, map, secs) in rows {
            let q = map_quality(&p.mesh_x, &bx.mass, &map, &gt, Par::Seq)?;
            println!(
                "| {} | {} | {:.4} | {:.3} | {:.3} | {:.2} |",
                p.name,
                name,
                q.mean_error,
                q.curve.auc(),
                q.coverage,
                secs
            );
        }
    }
    Ok(())
}

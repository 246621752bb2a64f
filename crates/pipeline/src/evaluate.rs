//! [`evaluate`]: the geodesic evaluation of a map `T : SRC → TGT` against a
//! ground truth, on a TGT mesh or a TGT point cloud.

use crate::PipelineError;
use fmap_core::eval::{self, EvalInput, EvalParams, EvalReport, EvalSampling};
use fmap_core::geodesic::{KnnGraph, Metric, KNN_GRAPH_NEIGHBORS};
use std::time::Instant;

/// What TGT is for the evaluation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShapeKind {
    /// A triangle mesh: exact polyhedral geodesics.
    Mesh,
    /// Points without faces (the mesh passed is its proxy triangulation):
    /// graph geodesics on the k-NN graph of the points.
    PointCloud,
}

/// Evaluates `input.map : SRC → TGT` (`input.mesh_x` = TGT): exact
/// polyhedral geodesics on a TGT mesh; on a TGT point cloud the graph
/// geodesics of its k-NN graph (`KNN_GRAPH_NEIGHBORS` neighbours;
/// approximate, an overestimate of the surface distance:
/// `fmap_core::geodesic::KnnGraph`) in units of `√area` with the area of
/// the point-cloud Laplacian's mass (the proxy triangulation's overlapping
/// triangles overstate it): `cloud_area` if the caller has it (the sum of
/// TGT's basis masses), else computed here.
///
/// # Errors
/// The evaluation's (sizes, ground truth out of range), the k-NN graph's.
///
/// # Cost
/// Exact: one geodesic row per SRC sample on TGT (bounded, see
/// `fmap_core::eval`); cloud: one Dijkstra per sample on the k-NN graph.
pub fn evaluate(
    input: &EvalInput<'_>,
    tgt_kind: ShapeKind,
    params: EvalParams,
    cloud_area: Option<f64>,
) -> Result<EvalReport, PipelineError> {
    Ok(match tgt_kind {
        ShapeKind::Mesh => eval::evaluate(input, &params)?,
        ShapeKind::PointCloud => {
            let t0 = Instant::now();
            let points = &input.mesh_x.positions;
            let graph = KnnGraph::new(points, KNN_GRAPH_NEIGHBORS)?;
            let area = match cloud_area {
                Some(a) => a,
                None => cloud_area_of(points)?,
            };
            let params = params.with_area_x(Some(area));
            let mut r = eval::evaluate_with(input, &graph, &params)?;
            r.seconds = t0.elapsed().as_secs_f64();
            r
        }
    })
}

/// The area of a point cloud: the total mass of its point-cloud Laplacian.
fn cloud_area_of(points: &[[f64; 3]]) -> Result<f64, PipelineError> {
    let ops = dec_operators::point_cloud_laplacian(
        points,
        &dec_operators::PointCloudLaplacianOptions::default(),
    )?;
    Ok(ops.1.iter().sum())
}

/// Evaluation parameters: `samples` farthest-point samples of SRC (0 or
/// ≥ `n_src`: every vertex), Euclidean farthest-point sampling.
pub fn eval_params(samples: usize, n_src: usize, par: faer::Par) -> EvalParams {
    let p = EvalParams::default().with_par(par);
    if samples == 0 || samples >= n_src {
        p
    } else {
        p.with_sampling(EvalSampling::Fps {
            n_samples: samples,
            metric: Metric::Euclidean,
        })
    }
}

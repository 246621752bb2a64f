//! `adjmap._core`: the compiled core of the Python package `adjmap`.
//!
//! Thin over the library crates (never over the CLI): `adjmap_pipeline`
//! for matching and evaluation, `spectral-basis` for bases and
//! descriptors, `adjoint`, `pointwise` and `consistency` for the paper's
//! three contributions. The Python layer (`python/adjmap/__init__.py`)
//! checks dtypes, converts to scipy.sparse and decodes the JSON reports;
//! this module checks shapes, finiteness and index ranges, releases the GIL
//! around every heavy call and runs it on `threads` worker threads.
//!
//! Directions follow the library: `match(src, tgt)` computes
//! `T : SRC → TGT` (`p2p[i]` = TGT vertex of SRC vertex `i`) and
//! `C_xy = C_{X,Y} : L²(TGT) → L²(SRC)` with `X = TGT`, `Y = SRC`.

use adjmap_pipeline::{
    check_input, CloudSmoothing, InputProblem, MatchOptions, Notice, OptionValue, ShapeKind,
};
use faer::{Mat, Par};
use fmap_core::eval::{EvalInput, GroundTruth};
use fmap_core::{FunctionalMap, PointMap};
use mesh_io::TriMesh;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::{PyIndexError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use spectral_basis::{BasisCache, BasisOptions, Laplacian, LbBasis};
use std::path::PathBuf;

pyo3::create_exception!(
    _core,
    AdjmapError,
    PyValueError,
    "An error of the adjmap library (bad input file, bad argument, a stage that failed); the message names the file or the argument."
);

/// The library error's whole chain, `outer: inner: …`, as one message.
fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut cur = e.source();
    while let Some(c) = cur {
        let m = c.to_string();
        if !s.contains(&m) {
            s.push_str(": ");
            s.push_str(&m);
        }
        cur = c.source();
    }
    s
}

fn err(e: impl std::error::Error) -> PyErr {
    AdjmapError::new_err(chain(&e))
}

fn bad(msg: String) -> PyErr {
    AdjmapError::new_err(msg)
}

/// Runs `f` without the GIL on `threads` worker threads (`None`: all
/// available cores), passing the matching `faer::Par`.
fn run<T: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    f: impl FnOnce(Par) -> Result<T, PyErr> + Send,
) -> PyResult<T> {
    let n = match threads {
        Some(0) => {
            return Err(bad(
                "threads = 0: must be at least 1 (or None for all cores)".into(),
            ))
        }
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    py.detach(|| {
        if n == 1 {
            return f(Par::Seq);
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| bad(format!("threads = {n}: cannot start the thread pool: {e}")))?;
        pool.install(|| f(Par::rayon(n)))
    })
}

/// A triangle mesh (or, with no faces, a point cloud), validated on
/// construction: `vertices` `(n, 3)` float64, all finite; `faces` `(m, 3)`
/// int64, each index in `0..n`.
#[pyclass(module = "adjmap._core", frozen)]
struct Mesh {
    inner: TriMesh,
    name: String,
}

fn mesh_from_arrays(
    vertices: PyReadonlyArray2<'_, f64>,
    faces: PyReadonlyArray2<'_, i64>,
) -> PyResult<TriMesh> {
    let v = vertices.as_array();
    let f = faces.as_array();
    if v.ncols() != 3 {
        return Err(bad(format!(
            "vertices: expected shape (n, 3), got ({}, {})",
            v.nrows(),
            v.ncols()
        )));
    }
    if f.ncols() != 3 && f.nrows() != 0 {
        return Err(bad(format!(
            "faces: expected shape (m, 3), got ({}, {})",
            f.nrows(),
            f.ncols()
        )));
    }
    let n = v.nrows();
    if n > u32::MAX as usize {
        return Err(bad(format!(
            "vertices: {n} rows, at most {} supported",
            u32::MAX
        )));
    }
    let mut positions = Vec::with_capacity(n);
    for (i, r) in v.rows().into_iter().enumerate() {
        let p = [r[0], r[1], r[2]];
        if !p.iter().all(|x| x.is_finite()) {
            return Err(bad(format!(
                "vertices: row {i} is not finite ({}, {}, {})",
                p[0], p[1], p[2]
            )));
        }
        positions.push(p);
    }
    let mut tris = Vec::with_capacity(f.nrows());
    for (j, r) in f.rows().into_iter().enumerate() {
        let mut t = [0u32; 3];
        for c in 0..3 {
            let x = r[c];
            if x < 0 || x as u64 >= n as u64 {
                return Err(bad(format!(
                    "faces: row {j} has vertex index {x}, outside 0..{n} (the mesh has {n} vertices)"
                )));
            }
            t[c] = x as u32;
        }
        tris.push(t);
    }
    Ok(TriMesh::new(positions, tris))
}

#[pymethods]
impl Mesh {
    #[new]
    #[pyo3(signature = (vertices, faces, name = None))]
    fn new(
        vertices: PyReadonlyArray2<'_, f64>,
        faces: PyReadonlyArray2<'_, i64>,
        name: Option<String>,
    ) -> PyResult<Self> {
        Ok(Self {
            inner: mesh_from_arrays(vertices, faces)?,
            name: name.unwrap_or_else(|| "<array>".into()),
        })
    }

    /// The point cloud denoised as `adjmap match --cloud-smoothing`
    /// (`adjmap_pipeline::CloudSmoothing`), the points in the same order.
    #[pyo3(signature = (method = "mls"))]
    fn smooth_cloud(&self, py: Python<'_>, method: &str) -> PyResult<Self> {
        if self.inner.n_faces() > 0 {
            return Err(bad(format!(
                "{}: has {} faces; cloud smoothing is for point clouds (meshes without faces)",
                self.name,
                self.inner.n_faces()
            )));
        }
        let how: CloudSmoothing = name(method)?;
        let pts = &self.inner.positions;
        let smooth = py.detach(|| how.apply(pts)).map_err(|e| {
            bad(format!(
                "{}: point cloud smoothing: {}",
                self.name,
                chain(&e)
            ))
        })?;
        Ok(Self {
            inner: TriMesh::new(smooth, Vec::new()),
            name: self.name.clone(),
        })
    }

    /// `(n, 3)` float64 (a copy).
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let n = self.inner.n_vertices();
        let flat: Vec<f64> = self.inner.positions.iter().flatten().copied().collect();
        flat.into_pyarray(py).reshape([n, 3]).expect("n × 3")
    }

    /// `(m, 3)` int64 (a copy).
    #[getter]
    fn faces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        let m = self.inner.n_faces();
        let flat: Vec<i64> = self
            .inner
            .faces
            .iter()
            .flatten()
            .map(|&x| x as i64)
            .collect();
        flat.into_pyarray(py).reshape([m, 3]).expect("m × 3")
    }

    #[getter]
    fn n_vertices(&self) -> usize {
        self.inner.n_vertices()
    }

    #[getter]
    fn n_faces(&self) -> usize {
        self.inner.n_faces()
    }

    /// The file it was read from, or `<array>`.
    #[getter]
    fn name(&self) -> &str {
        &self.name
    }

    fn __repr__(&self) -> String {
        format!(
            "Mesh({} vertices, {} faces, {})",
            self.inner.n_vertices(),
            self.inner.n_faces(),
            self.name
        )
    }

    /// `mesh_io::validate` as JSON (the report `adjmap validate --json` prints).
    fn _validate_json(&self) -> PyResult<String> {
        serde_json::to_string(&mesh_io::validate(&self.inner)).map_err(err)
    }

    /// `(rows, cols, values, mass)` of the stiffness `W` (positive
    /// semi-definite, `n × n`, both triangles) and the diagonal mass `A`.
    #[pyo3(signature = (laplacian = "auto"))]
    #[allow(clippy::type_complexity)]
    fn _laplacian<'py>(
        &self,
        py: Python<'py>,
        laplacian: &str,
    ) -> PyResult<(
        Bound<'py, PyArray1<i64>>,
        Bound<'py, PyArray1<i64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
    )> {
        let mesh = &self.inner;
        let (kind, _, _) = laplacian_kind(mesh, &self.name, laplacian)?;
        let (w, a) = py.detach(|| -> PyResult<_> {
            if mesh.n_faces() == 0 {
                let ops = dec_operators::point_cloud_laplacian(
                    &mesh.positions,
                    &dec_operators::PointCloudLaplacianOptions::default(),
                )
                .map_err(err)?;
                return Ok((ops.0, ops.1));
            }
            Ok(match kind {
                Laplacian::Cotan => (
                    dec_operators::cotan_laplacian(mesh),
                    dec_operators::lumped_mass(mesh),
                ),
                _ => {
                    let r = dec_operators::robust_laplacian(
                        mesh,
                        &dec_operators::RobustLaplacianOptions::default(),
                    )
                    .map_err(err)?;
                    (r.0, r.1)
                }
            })
        })?;
        let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
        let (cp, ri, vv) = (w.col_ptr(), w.row_idx(), w.val());
        for j in 0..w.ncols() {
            for p in cp[j]..cp[j + 1] {
                rows.push(ri[p] as i64);
                cols.push(j as i64);
                vals.push(vv[p]);
            }
        }
        Ok((
            rows.into_pyarray(py),
            cols.into_pyarray(py),
            vals.into_pyarray(py),
            a.into_pyarray(py),
        ))
    }

    /// The first `k` Laplace–Beltrami eigenpairs (`ΦᵀAΦ = I`), from the
    /// basis cache `cache` when given (the same files `adjmap` uses).
    #[pyo3(signature = (k, mass = "lumped", laplacian = "auto", cache = None, threads = None))]
    fn basis(
        &self,
        py: Python<'_>,
        k: usize,
        mass: &str,
        laplacian: &str,
        cache: Option<PathBuf>,
        threads: Option<usize>,
    ) -> PyResult<Basis> {
        let mesh = &self.inner;
        let (kind, kind_name, defects) = laplacian_kind(mesh, &self.name, laplacian)?;
        let opts = basis_options(mass, kind)?;
        let name = self.name.clone();
        if k == 0 || k > mesh.n_vertices() {
            return Err(bad(format!(
                "k = {k}: must be in 1..={} (the number of vertices of {name})",
                mesh.n_vertices()
            )));
        }
        let (b, rep) = run(py, threads, move |_| {
            let r = match &cache {
                Some(dir) => BasisCache::new(dir).get_or_compute(mesh, k, &opts),
                None => spectral_basis::compute_basis(mesh, k, &opts),
            };
            r.map_err(|e| bad(format!("{name}: eigenbasis (k = {k}): {}", chain(&e))))
        })?;
        Ok(Basis {
            inner: b,
            // Like `adjmap`: the solver's notes are warnings only when the
            // requested tolerance was missed (they stay in the report).
            warnings: defects
                .into_iter()
                .chain(if rep.tolerance_met {
                    Vec::new()
                } else {
                    rep.warnings.clone()
                })
                .collect(),
            laplacian: kind_name,
            report: serde_json::to_string(&rep).unwrap_or_default(),
        })
    }
}

/// The Laplacian of `mesh` (named `name` in messages) for the option `s`
/// (`"auto"`, `"cotan"`, `"robust"`), its report name, and a warning (a
/// few non-manifold edges kept with the cotangent Laplacian): the input
/// checks and decision of `adjmap match --laplacian`
/// (`adjmap_pipeline::check_input`), with this package's spelling of the
/// fix.
fn laplacian_kind(
    mesh: &TriMesh,
    name: &str,
    s: &str,
) -> PyResult<(Laplacian, &'static str, Option<String>)> {
    let d = check_input(mesh, self::name(s)?).map_err(|e| {
        let fix = match e {
            InputProblem::NonFinite { .. } => "fix the coordinates",
            InputProblem::TooNonManifoldForCotan { .. } => {
                "use laplacian=\"robust\" (or \"auto\"), or repair the mesh (mesh.validate() reports the defects)"
            }
            InputProblem::CloudWithCotan { .. } => "use laplacian=\"auto\" or \"robust\"",
            InputProblem::DegenerateFaces { .. } | InputProblem::UnreferencedVertices { .. } => {
                "repair the mesh (mesh.validate() reports the defects; `adjmap validate --fix` writes a cleaned copy)"
            }
        };
        bad(format!("{name}: {e}; {fix}"))
    })?;
    let warning = match d.notice() {
        Some(Notice::Warning(w)) => Some(w),
        _ => None,
    };
    Ok((d.laplacian, d.laplacian_name, warning))
}

fn basis_options(mass: &str, laplacian: Laplacian) -> PyResult<BasisOptions> {
    let mut o = BasisOptions::default();
    o.laplacian = laplacian;
    o.mass = match mass {
        "lumped" => dec_operators::MassKind::Lumped,
        "voronoi" => dec_operators::MassKind::Voronoi,
        _ => {
            return Err(bad(format!(
                "mass = {mass:?}: expected \"lumped\" or \"voronoi\""
            )))
        }
    };
    Ok(o)
}

/// A Laplace–Beltrami basis: `evals` `(k,)`, `evecs` `(n, k)` with
/// `evecsᵀ diag(mass) evecs = I`, `mass` `(n,)`. Unpacks as
/// `evals, evecs = basis`.
#[pyclass(module = "adjmap._core", frozen)]
struct Basis {
    inner: LbBasis,
    warnings: Vec<String>,
    report: String,
    laplacian: &'static str,
}

#[pymethods]
impl Basis {
    /// A basis from arrays (e.g. scipy's `eigsh(W, k, M=A, sigma=-0.01)`):
    /// `evals` `(k,)`, `evecs` `(n, k)`, `mass` `(n,)` (the diagonal of `A`).
    /// Checked: sizes, finiteness, positive mass; not re-orthonormalised.
    #[staticmethod]
    fn from_arrays(
        evals: PyReadonlyArray1<'_, f64>,
        evecs: PyReadonlyArray2<'_, f64>,
        mass: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<Self> {
        let (l, v, a) = (evals.as_array(), evecs.as_array(), mass.as_array());
        let (n, k) = (v.nrows(), v.ncols());
        if l.len() != k {
            return Err(bad(format!(
                "evals: {} values but evecs has {k} columns",
                l.len()
            )));
        }
        if a.len() != n {
            return Err(bad(format!(
                "mass: {} values but evecs has {n} rows",
                a.len()
            )));
        }
        if !l.iter().chain(v.iter()).all(|x| x.is_finite()) {
            return Err(bad("evals / evecs: not all finite".into()));
        }
        if !a.iter().all(|x| x.is_finite() && *x > 0.0) {
            return Err(bad("mass: every entry must be finite and positive".into()));
        }
        Ok(Self {
            inner: LbBasis {
                eigenvalues: l.to_vec(),
                vectors: Mat::from_fn(n, k, |i, j| v[(i, j)]),
                mass: a.to_vec(),
            },
            warnings: Vec::new(),
            report: String::new(),
            laplacian: "given",
        })
    }

    /// `(k,)` eigenvalues, ascending.
    #[getter]
    fn evals<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.eigenvalues.clone().into_pyarray(py)
    }

    /// `(n, k)` eigenvectors (a copy).
    #[getter]
    fn evecs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        mat_to_numpy(py, self.inner.vectors.as_ref())
    }

    /// `(n,)` diagonal mass.
    #[getter]
    fn mass<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.mass.clone().into_pyarray(py)
    }

    #[getter]
    fn k(&self) -> usize {
        self.inner.k()
    }

    #[getter]
    fn n_vertices(&self) -> usize {
        self.inner.n_vertices()
    }

    /// The Laplacian it is a basis of: `"cotan"`, `"robust"`,
    /// `"point-cloud"`, or `"given"` (`from_arrays`).
    #[getter]
    fn laplacian(&self) -> &'static str {
        self.laplacian
    }

    /// The eigensolver's warnings when it missed the requested tolerance by
    /// a harmless margin (the basis is usable; empty otherwise).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// The eigensolver's report as JSON (`ConvergenceReport`: method,
    /// tolerance, achieved residuals, notes; empty for `from_arrays`).
    fn _report_json(&self) -> String {
        self.report.clone()
    }

    fn __len__(&self) -> usize {
        2
    }

    fn __getitem__<'py>(&self, py: Python<'py>, i: isize) -> PyResult<Bound<'py, PyAny>> {
        match i {
            0 | -2 => Ok(self.evals(py).into_any()),
            1 | -1 => Ok(self.evecs(py).into_any()),
            _ => Err(PyIndexError::new_err("a Basis unpacks as (evals, evecs)")),
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "Basis(k = {}, n = {})",
            self.inner.k(),
            self.inner.n_vertices()
        )
    }
}

fn mat_to_numpy<'py>(py: Python<'py>, m: faer::MatRef<'_, f64>) -> Bound<'py, PyArray2<f64>> {
    let (r, c) = (m.nrows(), m.ncols());
    let mut flat = Vec::with_capacity(r * c);
    for i in 0..r {
        for j in 0..c {
            flat.push(m[(i, j)]);
        }
    }
    flat.into_pyarray(py).reshape([r, c]).expect("r × c")
}

fn numpy_to_mat(a: &PyReadonlyArray2<'_, f64>, what: &str) -> PyResult<Mat<f64>> {
    let v = a.as_array();
    if !v.iter().all(|x| x.is_finite()) {
        return Err(bad(format!("{what}: not all finite")));
    }
    Ok(Mat::from_fn(v.nrows(), v.ncols(), |i, j| v[(i, j)]))
}

fn point_map(p2p: &PyReadonlyArray1<'_, i64>, n_to: usize, what: &str) -> PyResult<PointMap> {
    let v = p2p.as_array();
    let mut t = Vec::with_capacity(v.len());
    for (i, &x) in v.iter().enumerate() {
        if x < 0 || x as u64 >= n_to as u64 {
            return Err(bad(format!(
                "{what}: entry {i} is {x}, outside 0..{n_to} (the target has {n_to} vertices)"
            )));
        }
        t.push(x as u32);
    }
    Ok(PointMap::new(t, n_to))
}

/// Reads a mesh (OFF, OBJ, PLY, STL, glTF; XYZ and face-less files as point
/// clouds with no faces), rejecting non-finite coordinates.
#[pyfunction]
fn read_mesh(py: Python<'_>, path: PathBuf) -> PyResult<Mesh> {
    let name = path.display().to_string();
    let mesh = py.detach(|| -> PyResult<TriMesh> {
        let m = match mesh_io::read_shape(&path).map_err(err)? {
            mesh_io::Shape::Mesh(m) => m,
            mesh_io::Shape::Cloud(c) => TriMesh::new(c.positions, Vec::new()),
        };
        mesh_io::check_finite(&m, &path).map_err(err)?;
        Ok(m)
    })?;
    Ok(Mesh { inner: mesh, name })
}

/// The surface the pipeline's orientation stages use: the mesh, or for a
/// point cloud its oriented proxy triangulation, with the proxy's
/// orientation warning if due (`adjmap_pipeline::cloud_orientation_warning`).
fn surface(m: &TriMesh) -> PyResult<(TriMesh, ShapeKind, Option<String>)> {
    if m.n_faces() > 0 {
        return Ok((m.clone(), ShapeKind::Mesh, None));
    }
    let (s, rep) =
        dec_operators::point_cloud_surface(&m.positions, &Default::default()).map_err(err)?;
    let w = adjmap_pipeline::cloud_orientation_warning(&rep);
    Ok((s, ShapeKind::PointCloud, w))
}

/// The value of a `MatchOptions` option named `s`, spelled as the CLI
/// spells it (`adjmap_pipeline::OptionValue`).
fn name<T: OptionValue>(s: &str) -> PyResult<T> {
    T::from_name(s).map_err(|e| bad(e.to_string()))
}

/// The library options for `match`'s strings (`adjmap match`'s option
/// values) and sizes.
fn match_options(
    method: &str,
    refine: &str,
    recovery: &str,
    k_init: usize,
    k_final: usize,
) -> PyResult<MatchOptions> {
    let mut o = MatchOptions::default();
    o.method = name(method)?;
    o.refine = name(refine)?;
    o.recovery = name(recovery)?;
    o.k_init = k_init;
    o.k_final = k_final;
    Ok(o)
}

/// Eigenpairs `match` needs per shape for these options
/// (`adjmap_pipeline::MatchOptions::basis_size`).
#[pyfunction]
fn _basis_size(method: &str, refine: &str, k_init: usize, k_final: usize) -> PyResult<usize> {
    Ok(match_options(method, refine, "nn", k_init, k_final)?.basis_size())
}

/// `adjmap_pipeline::match_shapes`. Returns a dict of arrays and JSON
/// strings; `adjmap.match` wraps it.
#[pyfunction]
#[pyo3(signature = (src, tgt, basis_src, basis_tgt, method, refine, recovery, k_init, k_final, zoomout_samples, landmarks, threads, landmark_restart))]
#[allow(clippy::too_many_arguments)]
fn _match<'py>(
    py: Python<'py>,
    src: &Mesh,
    tgt: &Mesh,
    basis_src: &Basis,
    basis_tgt: &Basis,
    method: &str,
    refine: &str,
    recovery: &str,
    k_init: usize,
    k_final: usize,
    zoomout_samples: Option<usize>,
    landmarks: Option<PyReadonlyArray2<'py, i64>>,
    threads: Option<usize>,
    landmark_restart: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let mut o = match_options(method, refine, recovery, k_init, k_final)?;
    o.zoomout_samples = zoomout_samples;
    o.landmark_restart = name(landmark_restart)?;
    if let Some(l) = landmarks {
        let l = l.as_array();
        if l.ncols() != 2 {
            return Err(bad(format!(
                "landmarks: expected shape (m, 2), got ({}, {})",
                l.nrows(),
                l.ncols()
            )));
        }
        for r in l.rows() {
            if r[0] < 0 || r[1] < 0 || r[0] > u32::MAX as i64 || r[1] > u32::MAX as i64 {
                return Err(bad(format!(
                    "landmarks: pair ({}, {}) has a negative or too large index",
                    r[0], r[1]
                )));
            }
            o.landmarks.push((r[0] as u32, r[1] as u32));
        }
    }
    let (ms, mt) = (&src.inner, &tgt.inner);
    let (bs, bt) = (&basis_src.inner, &basis_tgt.inner);
    let r = run(py, threads, move |par| {
        o.par = par;
        let (s, _, ws) = surface(ms)?;
        let (t, _, wt) = surface(mt)?;
        let mut r = adjmap_pipeline::match_shapes(&s, bs, &t, bt, &o).map_err(err)?;
        let cloud = [("src", ws), ("tgt", wt)];
        let cloud = cloud
            .into_iter()
            .filter_map(|(n, w)| w.map(|w| format!("{n}: {w}")));
        r.warnings.splice(0..0, cloud);
        Ok(r)
    })?;
    let d = PyDict::new(py);
    let to_i64 = |m: &PointMap| m.target.iter().map(|&x| x as i64).collect::<Vec<_>>();
    d.set_item("p2p", to_i64(&r.src_to_tgt).into_pyarray(py))?;
    d.set_item("p2p_reverse", to_i64(&r.tgt_to_src).into_pyarray(py))?;
    d.set_item("C_xy", mat_to_numpy(py, r.c_xy.c.as_ref()))?;
    d.set_item("C_yx", mat_to_numpy(py, r.c_yx.c.as_ref()))?;
    d.set_item(
        "diagnostics",
        serde_json::to_string(&r.diagnostics).map_err(err)?,
    )?;
    d.set_item("init", serde_json::to_string(&r.init).map_err(err)?)?;
    let stages = PyDict::new(py);
    for (name, s) in &r.stage_seconds {
        stages.set_item(*name, *s)?;
    }
    d.set_item("stage_seconds", stages)?;
    d.set_item("warnings", r.warnings.clone())?;
    d.set_item("k_init", r.k_init)?;
    d.set_item("k_final", r.k_final)?;
    d.set_item(
        "landmark_restart",
        serde_json::to_string(&r.landmark_restart).map_err(err)?,
    )?;
    Ok(d)
}

/// `adjmap_pipeline::evaluate`: the report `adjmap eval --json` prints, as
/// JSON. `gt`: `(m, 2)` pairs `(src vertex, tgt vertex)`.
#[pyfunction]
#[pyo3(signature = (p2p, src, tgt, gt, samples, sym_gt = None, p2p_reverse = None, threads = None))]
#[allow(clippy::too_many_arguments)]
fn _evaluate(
    py: Python<'_>,
    p2p: PyReadonlyArray1<'_, i64>,
    src: &Mesh,
    tgt: &Mesh,
    gt: PyReadonlyArray2<'_, i64>,
    samples: usize,
    sym_gt: Option<PyReadonlyArray2<'_, i64>>,
    p2p_reverse: Option<PyReadonlyArray1<'_, i64>>,
    threads: Option<usize>,
) -> PyResult<String> {
    let (ns, nt) = (src.inner.n_vertices(), tgt.inner.n_vertices());
    let map = point_map(&p2p, nt, "p2p")?;
    if map.target.len() != ns {
        return Err(bad(format!(
            "p2p: {} entries but src has {ns} vertices",
            map.target.len()
        )));
    }
    let back = match &p2p_reverse {
        Some(b) => {
            let b = point_map(b, ns, "p2p_reverse")?;
            if b.target.len() != nt {
                return Err(bad(format!(
                    "p2p_reverse: {} entries but tgt has {nt} vertices",
                    b.target.len()
                )));
            }
            Some(b)
        }
        None => None,
    };
    let pairs = |a: &PyReadonlyArray2<'_, i64>, what: &str| -> PyResult<GroundTruth> {
        let a = a.as_array();
        if a.ncols() != 2 {
            return Err(bad(format!(
                "{what}: expected shape (m, 2), got ({}, {})",
                a.nrows(),
                a.ncols()
            )));
        }
        let mut v = Vec::with_capacity(a.nrows());
        for (i, r) in a.rows().into_iter().enumerate() {
            if r[0] < 0 || r[0] as u64 >= ns as u64 || r[1] < 0 || r[1] as u64 >= nt as u64 {
                return Err(bad(format!(
                    "{what}: row {i} = ({}, {}) is outside src 0..{ns} / tgt 0..{nt}",
                    r[0], r[1]
                )));
            }
            v.push((r[0] as u32, r[1] as u32));
        }
        Ok(GroundTruth::Pairs(v))
    };
    let g = pairs(&gt, "gt")?;
    let sym = match &sym_gt {
        Some(s) => Some(pairs(s, "sym_gt")?),
        None => None,
    };
    let (ms, mt) = (&src.inner, &tgt.inner);
    run(py, threads, move |par| {
        let (s, _, _) = surface(ms)?;
        let (t, kind, _) = surface(mt)?;
        let input = EvalInput {
            mesh_x: &t,
            mesh_y: &s,
            map: &map,
            gt: &g,
            sym_gt: sym.as_ref(),
            back_map: back.as_ref(),
        };
        let cloud_area = None;
        let r = adjmap_pipeline::evaluate(
            &input,
            kind,
            adjmap_pipeline::eval_params(samples, ns, par),
            cloud_area,
        )
        .map_err(err)?;
        serde_json::to_string(&r).map_err(err)
    })
}

/// WKS descriptors `(n, n_energies)` of `spectral_basis::wks` (pyFM's
/// defaults: σ factor 7, margin 2σ, per-energy normalisation).
#[pyfunction]
#[pyo3(signature = (basis, n_energies = 100))]
fn wks<'py>(
    py: Python<'py>,
    basis: &Basis,
    n_energies: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    if n_energies == 0 {
        return Err(bad("n_energies must be at least 1".into()));
    }
    let b = &basis.inner;
    let m = py.detach(|| {
        spectral_basis::descriptors::wks(
            b,
            n_energies,
            &spectral_basis::descriptors::WksOptions::default(),
        )
    });
    Ok(mat_to_numpy(py, m.as_ref()))
}

/// HKS descriptors `(n, len(times))`; `times = None`: Sun et al.'s
/// `n_times` log-spaced times.
#[pyfunction]
#[pyo3(signature = (basis, times = None, n_times = 100))]
fn hks<'py>(
    py: Python<'py>,
    basis: &Basis,
    times: Option<Vec<f64>>,
    n_times: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let b = &basis.inner;
    let t = match times {
        Some(t) => t,
        None => spectral_basis::descriptors::hks_default_times(b, n_times),
    };
    if t.is_empty() || !t.iter().all(|x| x.is_finite() && *x > 0.0) {
        return Err(bad("times: need at least one finite positive time".into()));
    }
    let m = py.detach(|| spectral_basis::descriptors::hks(b, &t));
    Ok(mat_to_numpy(py, m.as_ref()))
}

/// The adjoint of `C = C_{X,Y}` (`k_Y × k_X`): `"area"` (eq. 10, `Cᵀ` in
/// LB bases) or `"conformal"` (`Δ_X⁺ Cᵀ Δ_Y`); `k_X × k_Y`.
#[pyfunction]
#[pyo3(name = "adjoint", signature = (c, basis_x, basis_y, kind = "area"))]
fn adjoint_of<'py>(
    py: Python<'py>,
    c: PyReadonlyArray2<'py, f64>,
    basis_x: &Basis,
    basis_y: &Basis,
    kind: &str,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let c = FunctionalMap::new(numpy_to_mat(&c, "C")?);
    let (ky, kx) = (c.c.nrows(), c.c.ncols());
    if kx > basis_x.inner.k() || ky > basis_y.inner.k() {
        return Err(bad(format!(
            "C is {ky} × {kx} (k_Y × k_X) but the bases have k_X = {}, k_Y = {}",
            basis_x.inner.k(),
            basis_y.inner.k()
        )));
    }
    let a = match kind {
        "area" => ::adjoint::area_adjoint_lb(&c).map_err(err)?,
        "conformal" => ::adjoint::conformal_adjoint_lb(
            &c,
            &basis_x.inner.eigenvalues[..kx],
            &basis_y.inner.eigenvalues[..ky],
            ::adjoint::PINV_REL_TOL,
        )
        .map_err(err)?,
        _ => {
            return Err(bad(format!(
                "kind = {kind:?}: expected \"area\" or \"conformal\""
            )))
        }
    };
    Ok(mat_to_numpy(py, a.matrix.as_ref()))
}

/// The paper's §7: the pointwise map `T : Y → X` (`(n_Y,)`, indices of X)
/// from `C = C_{X,Y}` alone, by the adjoint-driven change of basis
/// (`pointwise::recover_from_fmap`).
#[pyfunction]
#[pyo3(signature = (c, basis_x, basis_y, threads = None))]
fn recover_pointwise<'py>(
    py: Python<'py>,
    c: PyReadonlyArray2<'py, f64>,
    basis_x: &Basis,
    basis_y: &Basis,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyArray1<i64>>> {
    let c = FunctionalMap::new(numpy_to_mat(&c, "C")?);
    let (bx, by) = (&basis_x.inner, &basis_y.inner);
    let t = run(py, threads, move |par| {
        let p = pointwise::ChangeOfBasisParams {
            par,
            ..Default::default()
        };
        pointwise::recover_from_fmap(&c, bx, by, &p)
            .map(|r| r.map)
            .map_err(err)
    })?;
    Ok(t.target
        .iter()
        .map(|&x| x as i64)
        .collect::<Vec<_>>()
        .into_pyarray(py))
}

/// Algorithm 1 on a collection: `bases[i]` of shape `i`, `maps[(i, j)]`
/// the pointwise map `S_i → S_j` (`(n_i,)`, indices of `S_j`) for every
/// ordered pair `i ≠ j`. Returns `(report JSON, functions)` with
/// `functions[i]` the `(n_i, n_functions)` vertex values on shape `i`.
#[pyfunction]
#[pyo3(signature = (bases, maps, m, n_functions, inner_product))]
#[allow(clippy::type_complexity)]
fn _highlight<'py>(
    py: Python<'py>,
    bases: Vec<PyRef<'py, Basis>>,
    maps: std::collections::HashMap<(usize, usize), PyReadonlyArray1<'py, i64>>,
    m: usize,
    n_functions: usize,
    inner_product: &str,
) -> PyResult<(String, Vec<Bound<'py, PyArray2<f64>>>)> {
    let n = bases.len();
    let mut p2p = vec![vec![Vec::new(); n]; n];
    for i in 0..n {
        for j in 0..n {
            if i == j {
                continue;
            }
            let a = maps.get(&(i, j)).ok_or_else(|| {
                bad(format!(
                    "maps: missing the map ({i}, {j}) (every ordered pair i != j is needed)"
                ))
            })?;
            let pm = point_map(a, bases[j].inner.n_vertices(), &format!("maps[({i}, {j})]"))?;
            if pm.target.len() != bases[i].inner.n_vertices() {
                return Err(bad(format!(
                    "maps[({i}, {j})]: {} entries but shape {i} has {} vertices",
                    pm.target.len(),
                    bases[i].inner.n_vertices()
                )));
            }
            p2p[i][j] = pm.target;
        }
    }
    let mut opts = consistency::HighlightOptions::default();
    opts.n_functions = n_functions;
    opts.inner_product = match inner_product {
        "area" => consistency::InnerProduct::Area,
        "conformal" => consistency::InnerProduct::Conformal,
        _ => {
            return Err(bad(format!(
                "inner_product = {inner_product:?}: expected \"area\" or \"conformal\""
            )))
        }
    };
    let shapes: Vec<consistency::CollectionShape> = bases
        .iter()
        .enumerate()
        .map(|(i, b)| consistency::CollectionShape {
            name: format!("shape {i}"),
            basis: b.inner.clone(),
            mesh: None,
        })
        .collect();
    let (h, values) = py.detach(move || -> PyResult<_> {
        // from_pointwise(i, j) wants T_ji : S_j → S_i = maps[(j, i)].
        let col = consistency::ShapeCollection::from_pointwise(shapes, m, |i, j| p2p[j][i].clone())
            .map_err(err)?;
        let h = consistency::highlight_deformations(&col, &opts).map_err(err)?;
        let values: Vec<Vec<Vec<f64>>> = (0..n)
            .map(|i| {
                (0..h.coefficients.len())
                    .map(|t| h.vertex_values(&col, t, i))
                    .collect()
            })
            .collect();
        Ok((h, values))
    })?;
    let report = serde_json::json!({
        "scores": h.scores,
        "map_inconsistency": h.map_inconsistency,
        "epsilon": h.epsilon,
        "k": h.k,
        "wc_spectrum": h.wc_spectrum,
    });
    let funcs = values
        .into_iter()
        .map(|per_t| {
            let nf = per_t.len();
            let nv = per_t.first().map_or(0, |v| v.len());
            mat_to_numpy(py, Mat::from_fn(nv, nf, |x, t| per_t[t][x]).as_ref())
        })
        .collect();
    Ok((report.to_string(), funcs))
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // As the CLI: faer's high-level decompositions sequential, so results
    // do not depend on `threads=` (the heavy kernels get an explicit Par).
    faer::set_global_parallelism(Par::Seq);
    m.add("AdjmapError", m.py().get_type::<AdjmapError>())?;
    m.add_class::<Mesh>()?;
    m.add_class::<Basis>()?;
    m.add_function(wrap_pyfunction!(read_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(_match, m)?)?;
    m.add_function(wrap_pyfunction!(_basis_size, m)?)?;
    m.add_function(wrap_pyfunction!(_evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(wks, m)?)?;
    m.add_function(wrap_pyfunction!(hks, m)?)?;
    m.add_function(wrap_pyfunction!(adjoint_of, m)?)?;
    m.add_function(wrap_pyfunction!(recover_pointwise, m)?)?;
    m.add_function(wrap_pyfunction!(_highlight, m)?)?;
    Ok(())
}

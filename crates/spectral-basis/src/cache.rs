//! On-disk basis cache: serde + postcard files keyed by a stable FNV-1a 64
//! hash of the mesh (position bits, faces) and the settings that change the
//! result (k, mass kind, tol, usable tol, shift rule, block size, ncv, seed, dense
//! threshold, crate version).
//!
//! postcard is used because bincode 3 is a tombstone release
//! (`compile_error!` only) and bincode 2 is frozen. Writes are atomic
//! (temporary file + rename); unreadable, corrupt or mismatching files are
//! ignored and recomputed (and overwritten), never a panic.

use crate::basis::LbBasis;
use crate::compute::compute_basis;
use crate::error::SpectralError;
use crate::options::{BasisOptions, MassKind, ShiftRule};
use crate::report::ConvergenceReport;
use faer::Mat;
use mesh_io::TriMesh;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// File-format version; bump when [`CachedBasis`] changes.
const FORMAT: u32 = 2;
/// Solver revision, part of the key; bump when the same mesh and options
/// give different bits (2: mid-cycle convergence checks and the Krylov
/// tolerance `KRYLOV_TOL_FACTOR · tol`; 3: dense eigensolves with the
/// options' parallelism, supernodal factor; 4: gather-form `W·X` in the
/// polish and residual check, row-chunked candidate product; 5: the
/// solve on the area-normalised pencil, conditioning-aware acceptance).
const SOLVER_REVISION: u64 = 5;

/// 64-bit FNV-1a (stable across Rust versions and platforms).
#[derive(Clone, Copy, Debug)]
pub struct Fnv1a64(u64);

impl Default for Fnv1a64 {
    fn default() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv1a64 {
    /// Feeds bytes.
    pub fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= b as u64;
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    /// Feeds a `u64` (little endian).
    pub fn write_u64(&mut self, v: u64) {
        self.write(&v.to_le_bytes());
    }
    /// Feeds a mesh's content: vertex count, every coordinate's bits, face
    /// count, every corner index (little endian). Cost O(n + f).
    pub fn write_mesh(&mut self, mesh: &TriMesh) {
        self.write_u64(mesh.positions.len() as u64);
        for p in &mesh.positions {
            for c in p {
                self.write_u64(c.to_bits());
            }
        }
        self.write_u64(mesh.faces.len() as u64);
        for f in &mesh.faces {
            for v in f {
                self.write(&v.to_le_bytes());
            }
        }
    }
    /// The hash value.
    pub fn finish(&self) -> u64 {
        self.0
    }
}

/// Cache key of `(mesh, k, opts)`. Cost O(n + f).
pub fn cache_key(mesh: &TriMesh, k: usize, opts: &BasisOptions) -> u64 {
    let mut h = Fnv1a64::default();
    h.write(b"spectral-basis/");
    h.write(env!("CARGO_PKG_VERSION").as_bytes());
    h.write_u64(FORMAT as u64);
    h.write_u64(SOLVER_REVISION);
    h.write_mesh(mesh);
    h.write_u64(k as u64);
    h.write_u64(match opts.mass {
        MassKind::Lumped => 1,
        MassKind::Voronoi => 2,
        MassKind::Fem => 3,
    });
    // (written only for the robust Laplacian, so the keys of cotangent
    // bases cached before the option existed stay valid)
    if opts.laplacian == crate::Laplacian::Robust {
        h.write_u64(0x0052_6f62_7573_7400);
    }
    h.write_u64(opts.tol.to_bits());
    h.write_u64(opts.usable_tol.to_bits());
    match opts.shift {
        ShiftRule::AreaNormalized(c) => {
            h.write_u64(1);
            h.write_u64(c.to_bits());
        }
        ShiftRule::Absolute(s) => {
            h.write_u64(2);
            h.write_u64(s.to_bits());
        }
        ShiftRule::WeylScaled(c) => {
            h.write_u64(3);
            h.write_u64(c.to_bits());
        }
    }
    h.write_u64(opts.block_size.map_or(0, |b| b as u64 + 1));
    h.write_u64(opts.ncv.map_or(u64::MAX, |v| v as u64));
    h.write_u64(opts.seed);
    h.write_u64(opts.dense_threshold as u64);
    h.write_u64(opts.max_restarts as u64);
    h.write_u64(opts.polish as u64);
    h.finish()
}

#[derive(Serialize, Deserialize)]
struct CachedBasis {
    format: u32,
    key: u64,
    n: usize,
    k: usize,
    eigenvalues: Vec<f64>,
    /// Column-major `n × k`.
    vectors: Vec<f64>,
    mass: Vec<f64>,
    report: ConvergenceReport,
}

/// A directory of cached bases.
#[derive(Clone, Debug)]
pub struct BasisCache {
    dir: PathBuf,
}

impl BasisCache {
    /// A cache rooted at `dir` (created on first write).
    pub fn new(dir: impl Into<PathBuf>) -> Self {
        Self { dir: dir.into() }
    }

    /// The cache directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// File used for a key.
    pub fn path_for(&self, key: u64) -> PathBuf {
        self.dir.join(format!("{key:016x}.basis"))
    }

    fn load(&self, key: u64, n: usize, k: usize) -> Option<(LbBasis, ConvergenceReport)> {
        let bytes = std::fs::read(self.path_for(key)).ok()?;
        let c: CachedBasis = postcard::from_bytes(&bytes).ok()?;
        let ok = c.format == FORMAT
            && c.key == key
            && c.n == n
            && c.k == k
            && c.eigenvalues.len() == k
            && c.mass.len() == n
            && c.vectors.len() == n * k
            && c.vectors
                .iter()
                .chain(&c.eigenvalues)
                .all(|v| v.is_finite());
        if !ok {
            return None;
        }
        let vectors = Mat::<f64>::from_fn(n, k, |i, j| c.vectors[j * n + i]);
        let mut report = c.report;
        report.from_cache = true;
        Some((
            LbBasis {
                eigenvalues: c.eigenvalues,
                vectors,
                mass: c.mass,
            },
            report,
        ))
    }

    fn store(&self, key: u64, basis: &LbBasis, report: &ConvergenceReport) -> std::io::Result<()> {
        let (n, k) = (basis.n_vertices(), basis.k());
        let mut vectors = Vec::with_capacity(n * k);
        for j in 0..k {
            vectors.extend_from_slice(basis.vectors.col_as_slice(j));
        }
        let c = CachedBasis {
            format: FORMAT,
            key,
            n,
            k,
            eigenvalues: basis.eigenvalues.clone(),
            vectors,
            mass: basis.mass.clone(),
            report: report.clone(),
        };
        let bytes = postcard::to_stdvec(&c).map_err(std::io::Error::other)?;
        std::fs::create_dir_all(&self.dir)?;
        mesh_io::write_bytes_atomic(self.path_for(key), &bytes)
    }

    /// Loads the basis of `(mesh, k, opts)` if a valid cache file exists,
    /// otherwise computes it with [`compute_basis`] and stores it. The
    /// report's `from_cache` tells which happened.
    ///
    /// # Errors
    /// Everything [`compute_basis`] returns, and [`SpectralError::Io`] when
    /// the computed basis cannot be written.
    pub fn get_or_compute(
        &self,
        mesh: &TriMesh,
        k: usize,
        opts: &BasisOptions,
    ) -> Result<(LbBasis, ConvergenceReport), SpectralError> {
        let key = cache_key(mesh, k, opts);
        if let Some(hit) = self.load(key, mesh.n_vertices(), k) {
            return Ok(hit);
        }
        let (basis, report) = compute_basis(mesh, k, opts)?;
        self.store(key, &basis, &report)?;
        Ok((basis, report))
    }
}

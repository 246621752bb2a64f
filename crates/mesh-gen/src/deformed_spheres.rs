//! The deformed-sphere benchmark set of Huang & Ovsjanikov (SGP 2017), §8.2.
//!
//! 64 unit spheres with **identical connectivity** (so the ground-truth map
//! between any two of them is the identity on vertex indices), each deformed
//! by two smooth radial protrusions whose heights run over an evenly spaced
//! `8 × 8` grid.
//!
//! # Construction (our choice; the paper does not give one)
//! - Base mesh: a UV sphere with `rings = 30` latitude rings of
//!   `segments = 64` vertices plus two poles, i.e. `2 + 30·64 = 1922`
//!   vertices, the paper's count (icospheres have `10·4^l + 2` vertices, which
//!   never equals 1922). Rings are at polar angles `θ_r = π (r+1)/(rings+1)`;
//!   ring `r` is rotated by half a segment when `r` is odd, which avoids the
//!   long thin quads of a plain latitude/longitude grid. Faces are oriented
//!   outwards.
//! - Protrusions: vertex `p` (on the unit sphere) moves radially to
//!   `p · (1 + h₁ b(∠(p, d₁)) + h₂ b(∠(p, d₂)))` with the Gaussian bump
//!   `b(θ) = exp(−θ² / (2 w²))`, width `w = 0.35` rad, and fixed generic
//!   directions `d₁ ∝ (1, 0.3, 0.2)`, `d₂ ∝ (−0.25, 0.4, 1)` (not aligned with
//!   the mesh's symmetry axes, so no exact symmetries survive).
//! - Heights: `h₁ = heights[i]`, `h₂ = heights[j]` with
//!   `heights = linspace(0.1, 0.5, 8)`; sphere index `8 i + j`. (The paper
//!   gives no sizes. With this range the Section 8.2 experiment recovers
//!   24 of 25 random pairs exactly, as the paper reports; with heights up to
//!   0.8 — local area ratios down to ≈ 0.35 — we measured 22 of 25.)
//!
//! Everything is deterministic (no randomness at all).
//!
//! ```
//! use mesh_gen::deformed_spheres::{generate, DeformedSphereParams};
//! let set = generate();
//! assert_eq!(set.len(), 64);
//! assert!(set.iter().all(|m| m.n_vertices() == 1922 && m.faces == set[0].faces));
//! // A smaller set with the same recipe, for fast tests.
//! let p = DeformedSphereParams { rings: 8, segments: 16, grid: 2, ..Default::default() };
//! assert_eq!(p.generate()[3].n_vertices(), 2 + 8 * 16);
//! ```

use crate::vec3::{dot, norm};
use mesh_io::TriMesh;
use std::io::Write;
use std::path::Path;

/// Parameters of the deformed-sphere family. `Default` gives the paper's set.
#[derive(Clone, Debug, PartialEq)]
pub struct DeformedSphereParams {
    /// Number of latitude rings (excluding the poles). Default 30.
    pub rings: usize,
    /// Vertices per ring. Default 64 (so `2 + 30·64 = 1922` vertices).
    pub segments: usize,
    /// Grid side: `grid × grid` spheres. Default 8 (64 spheres).
    pub grid: usize,
    /// Smallest protrusion height (radial, unit-sphere units). Default 0.1.
    pub min_height: f64,
    /// Largest protrusion height. Default 0.5.
    pub max_height: f64,
    /// Gaussian bump width `w` in radians. Default 0.35.
    pub width: f64,
    /// Protrusion directions `d₁, d₂` (normalised internally).
    pub directions: [[f64; 3]; 2],
}

impl Default for DeformedSphereParams {
    fn default() -> Self {
        Self {
            rings: 30,
            segments: 64,
            grid: 8,
            min_height: 0.1,
            max_height: 0.5,
            width: 0.35,
            directions: [[1.0, 0.3, 0.2], [-0.25, 0.4, 1.0]],
        }
    }
}

impl DeformedSphereParams {
    /// The `grid` evenly spaced protrusion heights (`linspace(min, max, grid)`).
    pub fn heights(&self) -> Vec<f64> {
        let g = self.grid;
        (0..g)
            .map(|i| {
                if g == 1 {
                    self.min_height
                } else {
                    self.min_height
                        + (self.max_height - self.min_height) * i as f64 / (g - 1) as f64
                }
            })
            .collect()
    }

    /// The undeformed UV unit sphere: `2 + rings·segments` vertices,
    /// `2·rings·segments` faces (vertex 0 = north pole, last = south pole).
    ///
    /// # Panics
    /// If `rings == 0` or `segments < 3`.
    pub fn base_sphere(&self) -> TriMesh {
        uv_sphere(self.rings, self.segments)
    }

    /// Sphere `(i, j)` of the grid: heights `(heights[i], heights[j])`.
    ///
    /// # Panics
    /// If `i` or `j` is `≥ grid`.
    pub fn sphere(&self, i: usize, j: usize) -> TriMesh {
        let h = self.heights();
        deform(&self.base_sphere(), self, h[i], h[j])
    }

    /// All `grid²` spheres, index `grid·i + j`. Cost O(grid²·n).
    pub fn generate(&self) -> Vec<TriMesh> {
        let base = self.base_sphere();
        let h = self.heights();
        let mut out = Vec::with_capacity(self.grid * self.grid);
        for &hi in &h {
            for &hj in &h {
                out.push(deform(&base, self, hi, hj));
            }
        }
        out
    }
}

/// The paper's 64 deformed spheres (1922 vertices each, shared faces), index
/// `8 i + j` for heights `(h_i, h_j)`; see the module docs.
pub fn generate() -> Vec<TriMesh> {
    DeformedSphereParams::default().generate()
}

/// Writes the paper's set as `dir/deformed_sphere_XX.obj` (`XX = 00..63`,
/// positions and 1-based faces only) and returns the written paths.
///
/// # Errors
/// Any IO error from creating `dir` or writing the files.
pub fn write_fixtures(dir: &Path) -> std::io::Result<Vec<std::path::PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let mut paths = Vec::new();
    for (idx, mesh) in generate().iter().enumerate() {
        let path = dir.join(format!("deformed_sphere_{idx:02}.obj"));
        let mut w = std::io::BufWriter::new(std::fs::File::create(&path)?);
        writeln!(w, "# mesh_gen::deformed_spheres sphere {idx}")?;
        for p in &mesh.positions {
            writeln!(w, "v {:.17e} {:.17e} {:.17e}", p[0], p[1], p[2])?;
        }
        for f in &mesh.faces {
            writeln!(w, "f {} {} {}", f[0] + 1, f[1] + 1, f[2] + 1)?;
        }
        w.flush()?;
        paths.push(path);
    }
    Ok(paths)
}

/// `d / |d|` by division (not `vec3::normalized`'s multiplication by
/// `1/|d|`, which rounds differently; the deformed-sphere set is fixed).
fn normalized(d: [f64; 3]) -> [f64; 3] {
    let n = norm(d);
    [d[0] / n, d[1] / n, d[2] / n]
}

fn deform(base: &TriMesh, p: &DeformedSphereParams, h1: f64, h2: f64) -> TriMesh {
    let d1 = normalized(p.directions[0]);
    let d2 = normalized(p.directions[1]);
    let bump = |x: [f64; 3], d: [f64; 3]| {
        let c = dot(x, d).clamp(-1.0, 1.0);
        let theta = c.acos();
        (-theta * theta / (2.0 * p.width * p.width)).exp()
    };
    let positions = base
        .positions
        .iter()
        .map(|&x| {
            let r = 1.0 + h1 * bump(x, d1) + h2 * bump(x, d2);
            [r * x[0], r * x[1], r * x[2]]
        })
        .collect();
    TriMesh::new(positions, base.faces.clone())
}

fn uv_sphere(rings: usize, segments: usize) -> TriMesh {
    assert!(
        rings >= 1 && segments >= 3,
        "uv_sphere needs rings ≥ 1, segments ≥ 3"
    );
    let mut pos = Vec::with_capacity(2 + rings * segments);
    pos.push([0.0, 0.0, 1.0]);
    for r in 0..rings {
        let theta = std::f64::consts::PI * (r + 1) as f64 / (rings + 1) as f64;
        let offset = if r % 2 == 1 { 0.5 } else { 0.0 };
        for s in 0..segments {
            let phi = 2.0 * std::f64::consts::PI * (s as f64 + offset) / segments as f64;
            pos.push([
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            ]);
        }
    }
    pos.push([0.0, 0.0, -1.0]);
    let south = (pos.len() - 1) as u32;
    let v = |r: usize, s: usize| (1 + r * segments + (s % segments)) as u32;
    let mut faces = Vec::with_capacity(2 * rings * segments);
    for s in 0..segments {
        faces.push([0, v(0, s), v(0, s + 1)]);
    }
    for r in 0..rings - 1 {
        // Ring r+1 is shifted by +offset relative to ring r: for odd r+1 the
        // lower vertex s sits between upper s and s+1; for even r+1 the upper
        // vertex s+1 sits between lower s and s+1.
        for s in 0..segments {
            if (r + 1) % 2 == 1 {
                faces.push([v(r, s), v(r + 1, s), v(r, s + 1)]);
                faces.push([v(r, s + 1), v(r + 1, s), v(r + 1, s + 1)]);
            } else {
                faces.push([v(r, s), v(r + 1, s), v(r + 1, s + 1)]);
                faces.push([v(r, s), v(r + 1, s + 1), v(r, s + 1)]);
            }
        }
    }
    for s in 0..segments {
        faces.push([south, v(rings - 1, s + 1), v(rings - 1, s)]);
    }
    TriMesh::new(pos, faces)
}

#[cfg(test)]
mod tests {
    use super::*;
    use mesh_io::mesh::{cross, dot, sub};

    fn signed_volume(m: &TriMesh) -> f64 {
        m.faces
            .iter()
            .map(|f| {
                let [a, b, c] = f.map(|i| m.positions[i as usize]);
                dot(a, cross(b, c)) / 6.0
            })
            .sum()
    }

    #[test]
    fn uv_sphere_is_closed_outward_and_converges_to_sphere() {
        let p = DeformedSphereParams::default();
        let m = p.base_sphere();
        assert_eq!(m.n_vertices(), 1922);
        assert_eq!(m.n_faces(), 2 * 30 * 64);
        // Euler characteristic 2 (V − E + F with E = 3F/2 for a closed mesh).
        assert_eq!(
            m.n_vertices() as i64 - (3 * m.n_faces() / 2) as i64 + m.n_faces() as i64,
            2
        );
        // Every edge shared by exactly two faces with opposite orientation.
        let mut edges = std::collections::HashMap::new();
        for f in &m.faces {
            for e in 0..3 {
                *edges.entry((f[e], f[(e + 1) % 3])).or_insert(0) += 1;
            }
        }
        for (&(a, b), &c) in &edges {
            assert_eq!(c, 1);
            assert_eq!(edges.get(&(b, a)), Some(&1));
        }
        // Outward orientation and volume/area close to the unit sphere's.
        let vol = signed_volume(&m);
        assert!(
            (vol - 4.0 / 3.0 * std::f64::consts::PI).abs() < 0.02,
            "{vol}"
        );
        assert!((m.surface_area() - 4.0 * std::f64::consts::PI).abs() < 0.03);
        for f in &m.faces {
            let [a, b, c] = f.map(|i| m.positions[i as usize]);
            let n = cross(sub(b, a), sub(c, a));
            assert!(dot(n, a) > 0.0);
        }
    }

    #[test]
    fn grid_of_heights_and_shared_connectivity() {
        let p = DeformedSphereParams {
            rings: 6,
            segments: 12,
            ..Default::default()
        };
        let h = p.heights();
        assert_eq!(h.len(), 8);
        assert!((h[0] - 0.1).abs() < 1e-15 && (h[7] - 0.5).abs() < 1e-15);
        let set = p.generate();
        assert_eq!(set.len(), 64);
        // Protrusion tips: larger height -> larger max radius, volume grows
        // monotonically in both grid directions.
        for i in 0..8 {
            for j in 0..7 {
                assert!(signed_volume(&set[8 * i + j + 1]) > signed_volume(&set[8 * i + j]));
                assert!(signed_volume(&set[8 * (j + 1) + i]) > signed_volume(&set[8 * j + i]));
            }
        }
        assert_eq!(set[10].positions, p.sphere(1, 2).positions);
    }

    #[test]
    fn write_fixtures_round_trips_counts() {
        let dir = std::env::temp_dir().join(format!("deformed_spheres_{}", std::process::id()));
        let paths = write_fixtures(&dir).unwrap();
        assert_eq!(paths.len(), 64);
        let text = std::fs::read_to_string(&paths[5]).unwrap();
        assert_eq!(text.lines().filter(|l| l.starts_with("v ")).count(), 1922);
        assert_eq!(text.lines().filter(|l| l.starts_with("f ")).count(), 3840);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

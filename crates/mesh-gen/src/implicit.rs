//! Implicit (signed-distance-like) solids built from bone-attached primitives
//! and blended by a smooth minimum.
//!
//! Sign convention: `f(p) < 0` inside, `f(p) > 0` outside, `|∇f| ≈ 1` near the
//! surface (the primitives are exact or bounded distance functions; the
//! smooth union keeps `|∇f| ≤ 1`).

use crate::vec3::{dot, mat_t_vec, norm, scale, sub, Affine, M3, V3};

/// One solid primitive in the rest pose.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Convex hull of two spheres (centres `a`, `b`, radii `ra`, `rb`): a
    /// capsule whose radius varies linearly (iq's exact "round cone").
    RoundCone {
        /// First sphere centre.
        a: [f64; 3],
        /// Second sphere centre.
        b: [f64; 3],
        /// Radius at `a`.
        ra: f64,
        /// Radius at `b`.
        rb: f64,
    },
    /// Ellipsoid with centre `c`, semi-axes `radii` along the columns of
    /// `axes` (an orthonormal frame, row-major storage). Bounded distance
    /// (iq's `k0 (k0 − 1) / k1` approximation).
    Ellipsoid {
        /// Centre.
        c: [f64; 3],
        /// Semi-axis lengths.
        radii: [f64; 3],
        /// Orthonormal frame; column `j` is the direction of `radii[j]`.
        axes: [[f64; 3]; 3],
    },
}

impl Shape {
    /// Signed distance (exact for round cones, a bound for ellipsoids) of `p`.
    pub fn sdf(&self, p: [f64; 3]) -> f64 {
        match self {
            Shape::RoundCone { a, b, ra, rb } => round_cone(p, *a, *b, *ra, *rb),
            Shape::Ellipsoid { c, radii, axes } => ellipsoid(p, *c, *radii, axes),
        }
    }
}

fn round_cone(p: V3, a: V3, b: V3, r1: f64, r2: f64) -> f64 {
    let ba = sub(b, a);
    let l2 = dot(ba, ba);
    if l2 < 1e-18 {
        return norm(sub(p, a)) - r1.max(r2);
    }
    let rr = r1 - r2;
    let a2 = l2 - rr * rr;
    let il2 = 1.0 / l2;
    let pa = sub(p, a);
    let y = dot(pa, ba);
    let z = y - l2;
    let w = sub(scale(pa, l2), scale(ba, y));
    let x2 = dot(w, w);
    let y2 = y * y * l2;
    let z2 = z * z * l2;
    let k = rr.signum() * rr * rr * x2;
    if z.signum() * a2 * z2 > k {
        return (x2 + z2).sqrt() * il2 - r2;
    }
    if y.signum() * a2 * y2 < k {
        return (x2 + y2).sqrt() * il2 - r1;
    }
    ((x2 * a2 * il2).sqrt() + y * rr) * il2 - r1
}

fn ellipsoid(p: V3, c: V3, r: V3, axes: &M3) -> f64 {
    let q = mat_t_vec(axes, sub(p, c));
    let k0 = ((q[0] / r[0]).powi(2) + (q[1] / r[1]).powi(2) + (q[2] / r[2]).powi(2)).sqrt();
    let k1 = ((q[0] / (r[0] * r[0])).powi(2)
        + (q[1] / (r[1] * r[1])).powi(2)
        + (q[2] / (r[2] * r[2])).powi(2))
    .sqrt();
    if k1 < 1e-300 {
        return -r[0].min(r[1]).min(r[2]);
    }
    k0 * (k0 - 1.0) / k1
}

/// Polynomial smooth minimum with blend radius `k` (iq): equals `min(a, b)`
/// when `|a − b| ≥ k`, and lies at most `k/4` below it.
#[inline]
pub fn smooth_min(a: f64, b: f64, k: f64) -> f64 {
    if k <= 0.0 {
        return a.min(b);
    }
    let h = (k - (a - b).abs()).max(0.0) / k;
    a.min(b) - h * h * k * 0.25
}

/// A primitive rigidly attached to bone `bone` of a skeleton.
#[derive(Clone, Debug, PartialEq)]
pub struct Primitive {
    /// Rest-pose geometry.
    pub shape: Shape,
    /// Index of the bone that carries it.
    pub bone: usize,
    /// Blend radius used when this primitive is smooth-unioned into the
    /// solid (metres; larger = rounder joints).
    pub blend: f64,
}

/// A solid: the smooth union of bone-attached primitives, in order.
#[derive(Clone, Debug, PartialEq)]
pub struct Solid {
    /// Primitives, smooth-unioned left to right.
    pub primitives: Vec<Primitive>,
}

impl Solid {
    /// Field value at `p` in the rest pose.
    pub fn eval(&self, p: [f64; 3]) -> f64 {
        let mut f = f64::INFINITY;
        for pr in &self.primitives {
            let d = pr.shape.sdf(p);
            f = if f.is_finite() {
                smooth_min(f, d, pr.blend)
            } else {
                d
            };
        }
        f
    }

    /// Field value at `p` with each bone `b` moved by the rigid map
    /// `bone_inv[b]⁻¹` (i.e. `bone_inv[b]` maps posed space back to rest).
    pub(crate) fn eval_posed(&self, p: V3, bone_inv: &[Affine]) -> f64 {
        let mut f = f64::INFINITY;
        for pr in &self.primitives {
            let d = pr.shape.sdf(bone_inv[pr.bone].apply(p));
            f = if f.is_finite() {
                smooth_min(f, d, pr.blend)
            } else {
                d
            };
        }
        f
    }

    /// Per-primitive distances at `p` (rest pose), written into `out`.
    pub(crate) fn primitive_distances(&self, p: V3, out: &mut Vec<f64>) {
        out.clear();
        out.extend(self.primitives.iter().map(|pr| pr.shape.sdf(p)));
    }

    /// Index of the primitive nearest to `p` in the posed space given by
    /// `bone_inv` (ties: lowest index).
    pub(crate) fn nearest_primitive_posed(&self, p: V3, bone_inv: &[Affine]) -> usize {
        let mut best = (f64::INFINITY, 0);
        for (i, pr) in self.primitives.iter().enumerate() {
            let d = pr.shape.sdf(bone_inv[pr.bone].apply(p));
            if d < best.0 {
                best = (d, i);
            }
        }
        best.1
    }
}

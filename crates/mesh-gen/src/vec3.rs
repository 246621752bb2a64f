//! Small 3-vector and rotation helpers (crate-private); `sub`, `dot`,
//! `cross`, `norm` are mesh-io's.

pub(crate) use mesh_io::mesh::{cross, dot, norm, sub};

pub(crate) type V3 = [f64; 3];
/// Row-major 3 × 3 matrix.
pub(crate) type M3 = [[f64; 3]; 3];

#[inline]
pub(crate) fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
#[inline]
pub(crate) fn scale(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}
#[inline]
pub(crate) fn normalized(a: V3) -> V3 {
    let n = norm(a);
    if n > 0.0 {
        scale(a, 1.0 / n)
    } else {
        a
    }
}

pub(crate) const IDENTITY: M3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

#[inline]
pub(crate) fn mat_vec(m: &M3, v: V3) -> V3 {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}
/// `mᵀ v`.
#[inline]
pub(crate) fn mat_t_vec(m: &M3, v: V3) -> V3 {
    [
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    ]
}
pub(crate) fn mat_mul(a: &M3, b: &M3) -> M3 {
    let mut c = [[0.0; 3]; 3];
    for (i, row) in c.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    c
}
pub(crate) fn transpose(a: &M3) -> M3 {
    let mut t = [[0.0; 3]; 3];
    for (i, row) in a.iter().enumerate() {
        for (j, x) in row.iter().enumerate() {
            t[j][i] = *x;
        }
    }
    t
}

/// Rotation by `angle` radians about the unit `axis` (Rodrigues).
pub(crate) fn axis_angle(axis: V3, angle: f64) -> M3 {
    let [x, y, z] = normalized(axis);
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    [
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
    ]
}

/// A rigid or affine map `x ↦ m·x + t`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Affine {
    pub m: M3,
    pub t: V3,
}

impl Affine {
    #[inline]
    pub(crate) fn apply(&self, x: V3) -> V3 {
        add(mat_vec(&self.m, x), self.t)
    }
    /// `self ∘ other`.
    pub(crate) fn compose(&self, other: &Affine) -> Affine {
        Affine {
            m: mat_mul(&self.m, &other.m),
            t: self.apply(other.t),
        }
    }
    /// Rotation `r` about the point `c`: `x ↦ r (x − c) + c`.
    pub(crate) fn rotation_about(r: M3, c: V3) -> Affine {
        Affine {
            m: r,
            t: sub(c, mat_vec(&r, c)),
        }
    }
    /// Inverse of a rigid map (assumes `m` orthogonal).
    pub(crate) fn rigid_inverse(&self) -> Affine {
        let mt = transpose(&self.m);
        Affine {
            m: mt,
            t: scale(mat_vec(&mt, self.t), -1.0),
        }
    }
}

//! A procedural four-legged animal (dog-like): smooth union of ellipsoids
//! and round cones for body, neck, head, snout, ears, tail and four legs on
//! an 18-bone skeleton (y up, head towards +z, animal's left = +x, metres,
//! paws on `y ≈ 0`), plus a library of poses.

use crate::error::MeshGenError;
use crate::humanoid::{frame, solid_bbox};
use crate::implicit::{Primitive, Shape, Solid};
use crate::polygonise::{polygonise, PolygoniseParams};
use crate::rig::Rig;
use crate::size::Size;
use crate::skeleton::{Bone, Pose, Skeleton};
use crate::skinning::skinning_weights;
use crate::vec3::{add, cross, normalized, scale, sub, V3};

/// Parameters of [`rest`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct QuadrupedParams {
    /// Body length scale (1 = about 1.2 m nose to tail tip, 0.8 m tall).
    pub scale: f64,
    /// Multiplier of every radius (default 1; tiny uses a chunkier animal).
    pub girth: f64,
    /// Grid spacing in metres at `scale = 1` (default from [`Size`]).
    pub h: f64,
    /// Grid offset in cells (default ½).
    pub grid_offset: [f64; 3],
}

impl QuadrupedParams {
    /// Defaults for a resolution preset: `Full` ≈ 5–6k vertices,
    /// `Tiny` ≈ 1.2k vertices.
    pub fn new(size: Size) -> Self {
        match size {
            Size::Full => QuadrupedParams {
                scale: 1.0,
                girth: 1.0,
                h: 0.018,
                grid_offset: [0.5; 3],
            },
            Size::Tiny => QuadrupedParams {
                scale: 1.0,
                girth: 1.25,
                h: 0.042,
                grid_offset: [0.5; 3],
            },
        }
    }
}

impl Default for QuadrupedParams {
    fn default() -> Self {
        Self::new(Size::Full)
    }
}

/// Skeleton and solid of the quadruped (no meshing).
pub fn body(scale_: f64, girth: f64) -> (Skeleton, Solid) {
    let s = scale_;
    let p = |x: f64, y: f64, z: f64| [x * s, y * s, z * s];
    let r = |x: f64| x * s * girth;
    let mut bones: Vec<Bone> = Vec::new();
    let mut add_bone = |name: &str, parent: Option<usize>, head: V3, tail: V3| {
        bones.push(Bone {
            name: name.into(),
            parent,
            head,
            tail,
        });
        bones.len() - 1
    };
    let hind = add_bone("hind", None, p(0.0, 0.55, -0.30), p(0.0, 0.56, 0.0));
    let front = add_bone("front", Some(hind), p(0.0, 0.56, 0.0), p(0.0, 0.58, 0.30));
    let neck = add_bone("neck", Some(front), p(0.0, 0.60, 0.28), p(0.0, 0.78, 0.42));
    let head = add_bone("head", Some(neck), p(0.0, 0.78, 0.42), p(0.0, 0.76, 0.66));
    let tail1 = add_bone(
        "tail1",
        Some(hind),
        p(0.0, 0.60, -0.40),
        p(0.0, 0.64, -0.58),
    );
    let tail2 = add_bone(
        "tail2",
        Some(tail1),
        p(0.0, 0.64, -0.58),
        p(0.0, 0.62, -0.76),
    );
    let y = [0.0, 1.0, 0.0];
    let mut prims = vec![
        Primitive {
            shape: ell(p(0.0, 0.55, -0.17), [r(0.125), r(0.135), 0.23 * s]),
            bone: hind,
            blend: 0.08 * s,
        },
        Primitive {
            shape: ell(p(0.0, 0.575, 0.14), [r(0.135), r(0.155), 0.23 * s]),
            bone: front,
            blend: 0.08 * s,
        },
        Primitive {
            shape: Shape::RoundCone {
                a: p(0.0, 0.60, 0.28),
                b: p(0.0, 0.77, 0.43),
                ra: r(0.085),
                rb: r(0.062),
            },
            bone: neck,
            blend: 0.05 * s,
        },
        Primitive {
            shape: ell(p(0.0, 0.80, 0.49), [r(0.075), r(0.075), 0.10 * s]),
            bone: head,
            blend: 0.04 * s,
        },
        Primitive {
            shape: Shape::RoundCone {
                a: p(0.0, 0.78, 0.54),
                b: p(0.0, 0.75, 0.65),
                ra: r(0.05),
                rb: r(0.034),
            },
            bone: head,
            blend: 0.03 * s,
        },
        Primitive {
            shape: Shape::RoundCone {
                a: p(0.0, 0.60, -0.38),
                b: p(0.0, 0.64, -0.58),
                ra: r(0.04),
                rb: r(0.032),
            },
            bone: tail1,
            blend: 0.04 * s,
        },
        Primitive {
            shape: Shape::RoundCone {
                a: p(0.0, 0.64, -0.58),
                b: p(0.0, 0.62, -0.76),
                ra: r(0.032),
                rb: r(0.026),
            },
            bone: tail2,
            blend: 0.015 * s,
        },
    ];
    // Ears: flattened ellipsoids on the head.
    for sx in [1.0, -1.0] {
        let c = p(sx * 0.05, 0.865, 0.46);
        let up = normalized([sx * 0.5, 1.0, -0.1]);
        let side = normalized(cross(up, [0.0, 0.0, 1.0]));
        let fwd = cross(side, up);
        prims.push(Primitive {
            shape: Shape::Ellipsoid {
                c,
                radii: [r(0.028), r(0.05), r(0.04)],
                axes: frame(side, up, fwd),
            },
            bone: head,
            blend: 0.02 * s,
        });
    }
    for (end, parent, zc) in [("front", front, 0.25), ("hind", hind, -0.30)] {
        for (side, sx) in [("l", 1.0), ("r", -1.0)] {
            let top = p(sx * 0.095, 0.50, zc);
            let knee = p(sx * 0.11, 0.28, zc + 0.015);
            let wrist = p(sx * 0.115, 0.055, zc - 0.005);
            let toe = p(sx * 0.115, 0.03, zc + 0.085);
            let up_ = add_bone(&format!("{end}_upper_{side}"), Some(parent), top, knee);
            let lo_ = add_bone(&format!("{end}_lower_{side}"), Some(up_), knee, wrist);
            let paw = add_bone(&format!("{end}_paw_{side}"), Some(lo_), wrist, toe);
            prims.push(Primitive {
                shape: Shape::RoundCone {
                    a: top,
                    b: knee,
                    ra: r(0.062),
                    rb: r(0.04),
                },
                bone: up_,
                blend: 0.04 * s,
            });
            prims.push(Primitive {
                shape: Shape::RoundCone {
                    a: knee,
                    b: wrist,
                    ra: r(0.038),
                    rb: r(0.031),
                },
                bone: lo_,
                blend: 0.02 * s,
            });
            let dir = normalized(sub(toe, wrist));
            prims.push(Primitive {
                shape: Shape::Ellipsoid {
                    c: add(wrist, scale(dir, 0.035 * s)),
                    radii: [r(0.04), r(0.03), 0.06 * s],
                    axes: frame([1.0, 0.0, 0.0], y, [0.0, 0.0, 1.0]),
                },
                bone: paw,
                blend: 0.025 * s,
            });
        }
    }
    (Skeleton { bones }, Solid { primitives: prims })
}

/// Axis-aligned ellipsoid.
fn ell(c: V3, radii: V3) -> Shape {
    Shape::Ellipsoid {
        c,
        radii,
        axes: frame([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]),
    }
}

/// Build the rest-pose rig (standing on four legs).
///
/// # Errors
/// As [`crate::humanoid::rest`].
pub fn rest(params: QuadrupedParams) -> Result<Rig, MeshGenError> {
    if !(params.scale > 0.0 && params.girth > 0.0 && params.h > 0.0) {
        return Err(MeshGenError::InvalidParameter(format!("{params:?}")));
    }
    let (skeleton, solid) = body(params.scale, params.girth);
    let (lo, hi) = solid_bbox(&skeleton, 0.2 * params.scale);
    let mut pp = PolygoniseParams::new(params.h * params.scale);
    pp.offset = params.grid_offset;
    let mesh = polygonise(&|x| solid.eval(x), lo, hi, &pp)?;
    let weights = skinning_weights(&mesh, &solid, skeleton.len(), 0.025 * params.scale, 4);
    Ok(Rig {
        mesh,
        skeleton,
        weights,
        solid: Some(solid),
    })
}

/// The 8 named poses of the quadruped library (index 0 is the rest pose).
pub fn poses(sk: &Skeleton) -> Vec<Pose> {
    let b = |n: &str| sk.bone(n);
    let x = [1.0, 0.0, 0.0];
    let y = [0.0, 1.0, 0.0];
    let z = [0.0, 0.0, 1.0];
    vec![
        Pose::rest(),
        Pose {
            name: "walk".into(),
            ..Pose::default()
        }
        .rot(b("front_upper_l"), x, -25.0)
        .rot(b("front_lower_l"), x, 20.0)
        .rot(b("front_upper_r"), x, 15.0)
        .rot(b("hind_upper_l"), x, 20.0)
        .rot(b("hind_upper_r"), x, -25.0)
        .rot(b("hind_lower_r"), x, 25.0)
        .rot(b("tail1"), y, 15.0),
        Pose {
            name: "head_down".into(),
            ..Pose::default()
        }
        .rot(b("neck"), x, 45.0)
        .rot(b("head"), x, 20.0)
        .rot(b("tail1"), x, -20.0),
        Pose {
            name: "look_left".into(),
            ..Pose::default()
        }
        .rot(b("neck"), y, 35.0)
        .rot(b("head"), y, 20.0)
        .rot(b("tail1"), y, -25.0)
        .rot(b("tail2"), y, -20.0),
        Pose {
            name: "tail_up".into(),
            ..Pose::default()
        }
        .rot(b("tail1"), x, -40.0)
        .rot(b("tail2"), x, -30.0)
        .rot(b("neck"), x, -15.0),
        Pose {
            name: "paw_raise".into(),
            ..Pose::default()
        }
        .rot(b("front_upper_r"), x, -50.0)
        .rot(b("front_lower_r"), x, 70.0)
        .rot(b("neck"), y, -15.0),
        Pose {
            name: "crouch".into(),
            ..Pose::default()
        }
        .rot(b("hind_upper_l"), x, -30.0)
        .rot(b("hind_upper_r"), x, -30.0)
        .rot(b("hind_lower_l"), x, 45.0)
        .rot(b("hind_lower_r"), x, 45.0)
        .rot(b("front_upper_l"), x, 20.0)
        .rot(b("front_upper_r"), x, 20.0)
        .rot(b("tail1"), z, 20.0),
        Pose {
            name: "stretch".into(),
            ..Pose::default()
        }
        .rot(b("front_upper_l"), x, -35.0)
        .rot(b("front_upper_r"), x, -35.0)
        .rot(b("hind_upper_l"), x, 30.0)
        .rot(b("hind_upper_r"), x, 30.0)
        .rot(b("neck"), x, -20.0)
        .rot(b("front"), z, 8.0),
    ]
}

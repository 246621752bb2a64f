//! A procedural humanoid: smooth union of ellipsoids and round cones on a
//! 17-bone skeleton (y up, z forward, character's left = +x, metres, feet
//! on `y ≈ 0`), its rest pose in a relaxed A-pose, and a library of poses.

use crate::error::MeshGenError;
use crate::implicit::{Primitive, Shape, Solid};
use crate::polygonise::{polygonise, PolygoniseParams};
use crate::rig::{Proportions, Rig};
use crate::size::Size;
use crate::skeleton::{Bone, Pose, Skeleton};
use crate::skinning::skinning_weights;
use crate::topology::bbox;
use crate::vec3::{add, cross, normalized, scale, V3};

/// Parameters of [`rest`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct HumanoidParams {
    /// Body height in metres (default 1.75).
    pub height: f64,
    /// Multiplier of every limb/torso radius (default 1; the tiny preset
    /// uses a chunkier body so that its coarse grid resolves the hands).
    pub girth: f64,
    /// Grid spacing as a fraction of `height` (default from [`Size`]).
    pub h_rel: f64,
    /// Grid offset in cells (default ½), changes connectivity only.
    pub grid_offset: [f64; 3],
}

impl HumanoidParams {
    /// Defaults for a resolution preset: `Full` ≈ 6k vertices,
    /// `Tiny` ≈ 1.2k vertices.
    pub fn new(size: Size) -> Self {
        match size {
            Size::Full => HumanoidParams {
                height: 1.75,
                girth: 1.0,
                h_rel: 0.0115,
                grid_offset: [0.5; 3],
            },
            Size::Tiny => HumanoidParams {
                height: 1.75,
                girth: 1.3,
                h_rel: 0.026,
                grid_offset: [0.5; 3],
            },
        }
    }
}

impl Default for HumanoidParams {
    fn default() -> Self {
        Self::new(Size::Full)
    }
}

/// Bone names, in index order.
pub const BONES: [&str; 17] = [
    "pelvis",
    "spine",
    "chest",
    "neck",
    "head",
    "upper_arm_l",
    "forearm_l",
    "hand_l",
    "upper_arm_r",
    "forearm_r",
    "hand_r",
    "thigh_l",
    "shin_l",
    "foot_l",
    "thigh_r",
    "shin_r",
    "foot_r",
];

/// Skeleton and solid of the humanoid of height `height` and radius
/// multiplier `girth` (no meshing).
pub fn body(height: f64, girth: f64) -> (Skeleton, Solid) {
    let s = height / 1.75;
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
    let pelvis = add_bone("pelvis", None, p(0.0, 0.95, 0.0), p(0.0, 1.05, 0.0));
    let spine = add_bone("spine", Some(pelvis), p(0.0, 1.05, 0.0), p(0.0, 1.25, 0.0));
    let chest = add_bone("chest", Some(spine), p(0.0, 1.25, 0.0), p(0.0, 1.45, 0.0));
    let neck = add_bone("neck", Some(chest), p(0.0, 1.45, 0.0), p(0.0, 1.55, 0.0));
    let head = add_bone("head", Some(neck), p(0.0, 1.55, 0.0), p(0.0, 1.75, 0.0));
    let mut prims = vec![
        Primitive {
            shape: ellipsoid(
                p(0.0, 0.94, -0.005),
                [r(0.165), 0.11 * s, r(0.11)],
                [0.0, 1.0, 0.0],
            ),
            bone: pelvis,
            blend: 0.06 * s,
        },
        Primitive {
            shape: ellipsoid(
                p(0.0, 1.11, 0.0),
                [r(0.14), 0.15 * s, r(0.10)],
                [0.0, 1.0, 0.0],
            ),
            bone: spine,
            blend: 0.08 * s,
        },
        Primitive {
            shape: ellipsoid(
                p(0.0, 1.30, 0.005),
                [r(0.165), 0.16 * s, r(0.11)],
                [0.0, 1.0, 0.0],
            ),
            bone: chest,
            blend: 0.08 * s,
        },
        Primitive {
            shape: ellipsoid(
                p(0.0, 1.405, -0.005),
                [r(0.20), r(0.06), r(0.075)],
                [0.0, 1.0, 0.0],
            ),
            bone: chest,
            blend: 0.06 * s,
        },
        Primitive {
            shape: Shape::RoundCone {
                a: p(0.0, 1.42, 0.0),
                b: p(0.0, 1.56, 0.01),
                ra: r(0.055),
                rb: r(0.048),
            },
            bone: neck,
            blend: 0.04 * s,
        },
        Primitive {
            shape: ellipsoid(
                p(0.0, 1.645, 0.015),
                [r(0.08), 0.11 * s, r(0.095)],
                [0.0, 1.0, 0.0],
            ),
            bone: head,
            blend: 0.04 * s,
        },
    ];
    // Arms: A-pose, 45° below horizontal.
    for (side, sx) in [("l", 1.0), ("r", -1.0)] {
        let shoulder = p(sx * 0.19, 1.41, -0.005);
        let dir = normalized([sx, -1.0, 0.0]);
        let elbow = add(shoulder, scale(dir, 0.29 * s));
        let wrist = add(elbow, scale(dir, 0.25 * s));
        let tip = add(wrist, scale(dir, 0.18 * s));
        let ua = add_bone(&format!("upper_arm_{side}"), Some(chest), shoulder, elbow);
        let fa = add_bone(&format!("forearm_{side}"), Some(ua), elbow, wrist);
        let hd = add_bone(&format!("hand_{side}"), Some(fa), wrist, tip);
        prims.push(Primitive {
            shape: Shape::RoundCone {
                a: shoulder,
                b: elbow,
                ra: r(0.055),
                rb: r(0.04),
            },
            bone: ua,
            blend: 0.03 * s,
        });
        prims.push(Primitive {
            shape: Shape::RoundCone {
                a: elbow,
                b: wrist,
                ra: r(0.04),
                rb: r(0.03),
            },
            bone: fa,
            blend: 0.02 * s,
        });
        // Mitten hand: long along dir, wide along z, thin across.
        let thin = normalized(cross(dir, [0.0, 0.0, 1.0]));
        let axes = frame(dir, [0.0, 0.0, 1.0], thin);
        prims.push(Primitive {
            shape: Shape::Ellipsoid {
                c: add(wrist, scale(dir, 0.085 * s)),
                radii: [0.09 * s, r(0.045), r(0.027)],
                axes,
            },
            bone: hd,
            blend: 0.025 * s,
        });
    }
    // Legs.
    for (side, sx) in [("l", 1.0), ("r", -1.0)] {
        let hip = p(sx * 0.095, 0.90, 0.0);
        let knee = p(sx * 0.115, 0.50, 0.01);
        let ankle = p(sx * 0.13, 0.085, -0.015);
        let toe = p(sx * 0.14, 0.03, 0.15);
        let th = add_bone(&format!("thigh_{side}"), Some(pelvis), hip, knee);
        let sh = add_bone(&format!("shin_{side}"), Some(th), knee, ankle);
        let ft = add_bone(&format!("foot_{side}"), Some(sh), ankle, toe);
        prims.push(Primitive {
            shape: Shape::RoundCone {
                a: hip,
                b: knee,
                ra: r(0.08),
                rb: r(0.052),
            },
            bone: th,
            blend: 0.04 * s,
        });
        prims.push(Primitive {
            shape: Shape::RoundCone {
                a: knee,
                b: ankle,
                ra: r(0.05),
                rb: r(0.034),
            },
            bone: sh,
            blend: 0.02 * s,
        });
        prims.push(Primitive {
            shape: ellipsoid(
                p(sx * 0.135, 0.045, 0.055),
                [r(0.045), 0.04 * s, 0.115 * s],
                [0.0, 1.0, 0.0],
            ),
            bone: ft,
            blend: 0.03 * s,
        });
    }
    debug_assert_eq!(bones.len(), BONES.len());
    (Skeleton { bones }, Solid { primitives: prims })
}

/// Axis-aligned-ish ellipsoid whose second semi-axis points along `up`.
fn ellipsoid(c: V3, radii: V3, up: V3) -> Shape {
    let up = normalized(up);
    let x = if up[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    let z = normalized(cross(x, up));
    let x = cross(up, z);
    Shape::Ellipsoid {
        c,
        radii,
        axes: frame(x, up, z),
    }
}

/// Row-major matrix with columns `a`, `b`, `c`.
pub(crate) fn frame(a: V3, b: V3, c: V3) -> [[f64; 3]; 3] {
    [[a[0], b[0], c[0]], [a[1], b[1], c[1]], [a[2], b[2], c[2]]]
}

/// Build the rest-pose rig: polygonise the solid (surface nets at spacing
/// `h_rel · height`), compute skinning weights (σ = 2.5 cm·scale, 4
/// smoothing rounds).
///
/// # Errors
/// [`MeshGenError::Polygonise`] if the grid is too coarse for the body
/// (non-manifold output on every retry), [`MeshGenError::InvalidParameter`]
/// for non-positive sizes.
///
/// # Performance
/// About `(1.2 / h_rel)² · 0.25 / h_rel` field evaluations (≈ 0.3 s for
/// `Full` in release).
pub fn rest(params: HumanoidParams) -> Result<Rig, MeshGenError> {
    if !(params.height > 0.0 && params.girth > 0.0 && params.h_rel > 0.0) {
        return Err(MeshGenError::InvalidParameter(format!("{params:?}")));
    }
    let (skeleton, solid) = body(params.height, params.girth);
    let s = params.height / 1.75;
    let (lo, hi) = solid_bbox(&skeleton, 0.25 * s);
    let mut pp = PolygoniseParams::new(params.h_rel * params.height);
    pp.offset = params.grid_offset;
    let mesh = polygonise(&|x| solid.eval(x), lo, hi, &pp)?;
    let weights = skinning_weights(&mesh, &solid, skeleton.len(), 0.025 * s, 4);
    Ok(Rig {
        mesh,
        skeleton,
        weights,
        solid: Some(solid),
    })
}

/// Bounding box of the bone segments grown by `pad`.
pub(crate) fn solid_bbox(sk: &Skeleton, pad: f64) -> (V3, V3) {
    let pts: Vec<V3> = sk.bones.iter().flat_map(|b| [b.head, b.tail]).collect();
    let (mut lo, mut hi) = bbox(&pts);
    for a in 0..3 {
        lo[a] -= pad;
        hi[a] += pad;
    }
    (lo, hi)
}

/// The 12 named poses of the humanoid library (index 0 is the rest pose).
/// Every pose keeps limbs clear of the torso, so the posed implicit solid is
/// still a topological sphere.
pub fn poses(sk: &Skeleton) -> Vec<Pose> {
    let b = |n: &str| sk.bone(n);
    let x = [1.0, 0.0, 0.0];
    let y = [0.0, 1.0, 0.0];
    let z = [0.0, 0.0, 1.0];
    // elbow flexion axes (forearm moves towards +z)
    let el = normalized(cross(normalized([1.0, -1.0, 0.0]), z));
    let er = normalized(cross(normalized([-1.0, -1.0, 0.0]), z));
    vec![
        Pose::rest(),
        Pose {
            name: "arms_up".into(),
            ..Pose::default()
        }
        .rot(b("upper_arm_l"), z, 75.0)
        .rot(b("upper_arm_r"), z, -75.0)
        .rot(b("forearm_l"), el, 20.0)
        .rot(b("forearm_r"), er, 20.0),
        Pose {
            name: "wave".into(),
            ..Pose::default()
        }
        .rot(b("upper_arm_l"), z, 50.0)
        .rot(b("forearm_l"), el, 90.0)
        .rot(b("upper_arm_r"), z, -12.0)
        .rot(b("neck"), y, 15.0),
        Pose {
            name: "walk".into(),
            ..Pose::default()
        }
        .rot(b("thigh_l"), x, -30.0)
        .rot(b("shin_l"), x, 25.0)
        .rot(b("thigh_r"), x, 20.0)
        .rot(b("shin_r"), x, 40.0)
        .rot(b("upper_arm_l"), x, 25.0)
        .rot(b("upper_arm_r"), x, -25.0)
        .rot(b("forearm_r"), er, 30.0),
        Pose {
            name: "crouch".into(),
            ..Pose::default()
        }
        .rot(b("thigh_l"), x, -60.0)
        .rot(b("thigh_r"), x, -60.0)
        .rot(b("shin_l"), x, 80.0)
        .rot(b("shin_r"), x, 80.0)
        .rot(b("foot_l"), x, -20.0)
        .rot(b("foot_r"), x, -20.0)
        .rot(b("spine"), x, 15.0)
        .rot(b("upper_arm_l"), x, -50.0)
        .rot(b("upper_arm_r"), x, -50.0),
        Pose {
            name: "twist".into(),
            ..Pose::default()
        }
        .rot(b("spine"), y, 20.0)
        .rot(b("chest"), y, 20.0)
        .rot(b("neck"), y, 15.0)
        .rot(b("head"), y, 10.0),
        Pose {
            name: "side_bend".into(),
            ..Pose::default()
        }
        .rot(b("spine"), z, 12.0)
        .rot(b("chest"), z, 12.0)
        .rot(b("upper_arm_r"), z, -60.0)
        .rot(b("upper_arm_l"), z, 20.0),
        Pose {
            name: "kick".into(),
            ..Pose::default()
        }
        .rot(b("thigh_r"), x, -65.0)
        .rot(b("shin_r"), x, 30.0)
        .rot(b("foot_r"), x, 20.0)
        .rot(b("upper_arm_l"), z, 30.0)
        .rot(b("upper_arm_r"), z, -30.0),
        Pose {
            name: "reach".into(),
            ..Pose::default()
        }
        .rot(b("upper_arm_l"), x, -75.0)
        .rot(b("upper_arm_r"), x, -75.0)
        .rot(b("head"), x, 15.0)
        .rot(b("spine"), x, 8.0),
        Pose {
            name: "lunge".into(),
            ..Pose::default()
        }
        .rot(b("thigh_l"), x, -45.0)
        .rot(b("shin_l"), x, 55.0)
        .rot(b("thigh_r"), x, 25.0)
        .rot(b("shin_r"), x, 15.0)
        .rot(b("spine"), x, 10.0)
        .rot(b("upper_arm_l"), z, 25.0)
        .rot(b("upper_arm_r"), z, -25.0),
        Pose {
            name: "guard".into(),
            ..Pose::default()
        }
        .rot(b("upper_arm_l"), x, -30.0)
        .rot(b("upper_arm_r"), x, -30.0)
        .rot(b("forearm_l"), el, 100.0)
        .rot(b("forearm_r"), er, 100.0)
        .rot(b("chest"), y, -10.0),
        Pose {
            name: "look_up".into(),
            ..Pose::default()
        }
        .rot(b("neck"), x, -20.0)
        .rot(b("head"), x, -20.0)
        .rot(b("upper_arm_l"), x, 30.0)
        .rot(b("upper_arm_r"), x, 30.0)
        .rot(b("upper_arm_l"), z, 20.0)
        .rot(b("upper_arm_r"), z, -20.0)
        .rot(b("thigh_l"), z, 10.0)
        .rot(b("thigh_r"), z, -10.0),
    ]
}

/// Proportion presets for FAUST-style subjects: `0` = the base body,
/// `1` = tall and thin (longer limbs and torso, slimmer), `2` = short and
/// stocky (shorter limbs, thicker), `3` = long arms and a short torso;
/// higher indices cycle through these with small deterministic changes.
pub fn subject_proportions(sk: &Skeleton, subject: usize) -> Proportions {
    let mut p = Proportions::identity(sk.len());
    let limb = |n: &str| n.contains("arm") || n.contains("thigh") || n.contains("shin");
    let torso = |n: &str| matches!(n, "pelvis" | "spine" | "chest" | "neck");
    let base = subject % 4;
    let extra = (subject / 4) as f64 * 0.03;
    for (i, bone) in sk.bones.iter().enumerate() {
        let n = bone.name.as_str();
        let (l, g) = match base {
            0 => (1.0, 1.0),
            1 => {
                if limb(n) {
                    (1.12, 0.85)
                } else if torso(n) {
                    (1.08, 0.88)
                } else {
                    (1.0, 0.9)
                }
            }
            2 => {
                if limb(n) {
                    (0.88, 1.22)
                } else if torso(n) {
                    (0.93, 1.25)
                } else {
                    (0.95, 1.1)
                }
            }
            _ => {
                if n.contains("arm") {
                    (1.15, 0.95)
                } else if torso(n) {
                    (0.92, 1.05)
                } else {
                    (1.0, 1.0)
                }
            }
        };
        p.length[i] = l * (1.0 + extra);
        p.girth[i] = g * (1.0 - 0.5 * extra);
    }
    p
}

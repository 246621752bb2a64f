//! Bone hierarchies and poses (forward kinematics).

use crate::vec3::{axis_angle, mat_mul, Affine, IDENTITY};

/// One bone: a segment `head → tail` in the rest pose; it rotates about its
/// `head` (the joint with its parent).
#[derive(Clone, Debug, PartialEq)]
pub struct Bone {
    /// Human-readable name (`"thigh_l"`, …).
    pub name: String,
    /// Parent bone index (always smaller than this bone's index); `None` for
    /// the root.
    pub parent: Option<usize>,
    /// Joint position in the rest pose.
    pub head: [f64; 3],
    /// End position in the rest pose.
    pub tail: [f64; 3],
}

/// A bone hierarchy with parents listed before children.
#[derive(Clone, Debug, PartialEq)]
pub struct Skeleton {
    /// Bones, topologically ordered.
    pub bones: Vec<Bone>,
}

impl Skeleton {
    /// Index of the bone called `name`.
    ///
    /// # Panics
    /// If there is no such bone (a caller bug: names are fixed per rig).
    #[track_caller]
    pub fn bone(&self, name: &str) -> usize {
        self.bones
            .iter()
            .position(|b| b.name == name)
            .unwrap_or_else(|| panic!("no bone named {name}"))
    }

    /// Number of bones.
    pub fn len(&self) -> usize {
        self.bones.len()
    }

    /// `true` if there are no bones.
    pub fn is_empty(&self) -> bool {
        self.bones.is_empty()
    }

    /// Rigid world transform of every bone for `pose` (rest → posed):
    /// `T_b = T_parent(b) ∘ Rot(R_b about head_b)`, where `R_b` is the
    /// product of `pose`'s rotations of bone `b` in the order listed.
    ///
    /// # Panics
    /// If `pose` names a bone index `≥ self.len()`.
    pub(crate) fn transforms(&self, pose: &Pose) -> Vec<Affine> {
        let mut local = vec![IDENTITY; self.len()];
        for r in &pose.rotations {
            assert!(
                r.bone < self.len(),
                "pose rotates bone {} of {}",
                r.bone,
                self.len()
            );
            local[r.bone] = mat_mul(&axis_angle(r.axis, r.angle), &local[r.bone]);
        }
        let mut out: Vec<Affine> = Vec::with_capacity(self.len());
        for (b, bone) in self.bones.iter().enumerate() {
            let own = Affine::rotation_about(local[b], bone.head);
            let t = match bone.parent {
                Some(p) => out[p].compose(&own),
                None => own,
            };
            out.push(t);
        }
        out
    }
}

/// One joint rotation of a [`Pose`]: rotate bone `bone` (and its subtree) by
/// `angle` radians about the world-space rest-pose `axis` through the bone's
/// head (right-hand rule).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointRotation {
    /// Bone index.
    pub bone: usize,
    /// Rotation axis in rest-pose world coordinates (need not be unit).
    pub axis: [f64; 3],
    /// Angle in radians.
    pub angle: f64,
}

/// A pose: a named list of joint rotations (bones not listed stay in rest).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Pose {
    /// Name used in file names and reports.
    pub name: String,
    /// Joint rotations, applied per bone in order.
    pub rotations: Vec<JointRotation>,
}

impl Pose {
    /// The rest pose (no rotation).
    pub fn rest() -> Pose {
        Pose {
            name: "rest".into(),
            rotations: Vec::new(),
        }
    }

    /// Builder: add a rotation of `bone` by `degrees` about `axis`.
    pub fn rot(mut self, bone: usize, axis: [f64; 3], degrees: f64) -> Pose {
        self.rotations.push(JointRotation {
            bone,
            axis,
            angle: degrees.to_radians(),
        });
        self
    }
}

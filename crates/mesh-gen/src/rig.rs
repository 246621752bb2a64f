//! A skinned character: rest mesh + skeleton + weights, posed by linear
//! blend skinning, re-proportioned by a per-bone scale field.

use crate::implicit::Solid;
use crate::skeleton::{Pose, Skeleton};
use crate::skinning::{blend, Weights};
use crate::vec3::{add, mat_vec, normalized, sub, Affine};
use mesh_io::TriMesh;

/// A rigged character.
#[derive(Clone, Debug, PartialEq)]
pub struct Rig {
    /// Rest-pose mesh (closed 2-manifold, outward oriented).
    pub mesh: TriMesh,
    /// Bones in the rest pose.
    pub skeleton: Skeleton,
    /// Skinning weights, `nV × n_bones`.
    pub weights: Weights,
    /// The implicit solid the rest mesh was polygonised from (bones of its
    /// primitives index `skeleton`). `None` after [`Rig::with_proportions`]
    /// (the re-proportioned body is defined by its mesh only).
    pub solid: Option<Solid>,
}

/// Per-bone proportion factors: bone `b` is stretched by `length[b]` along
/// its axis and by `girth[b]` across it (1 = unchanged).
#[derive(Clone, Debug, PartialEq)]
pub struct Proportions {
    /// Along-bone scale per bone.
    pub length: Vec<f64>,
    /// Across-bone scale per bone.
    pub girth: Vec<f64>,
}

impl Proportions {
    /// All factors 1 for `n_bones` bones.
    pub fn identity(n_bones: usize) -> Proportions {
        Proportions {
            length: vec![1.0; n_bones],
            girth: vec![1.0; n_bones],
        }
    }
}

impl Rig {
    /// Posed copy of the rest mesh (same faces, same vertex order: vertex `i`
    /// of the result corresponds to rest vertex `i`), by linear blend
    /// skinning with the forward-kinematics transforms of `pose`.
    ///
    /// # Panics
    /// If `pose` refers to a bone index outside the skeleton.
    ///
    /// # Performance
    /// `O(nV · n_bones)`.
    pub fn pose(&self, pose: &Pose) -> TriMesh {
        let t = self.skeleton.transforms(pose);
        TriMesh::new(
            blend(&self.mesh.positions, &self.weights, &t),
            self.mesh.faces.clone(),
        )
    }

    /// The same body with proportions changed by `p` BEFORE posing: each bone
    /// `b` gets the affine map `S_b(x) = head'_b + A_b (x − head_b)` with
    /// `A_b = girth_b I + (length_b − girth_b) u_b u_bᵀ` (`u_b` the bone
    /// direction); child heads follow their parent (`head'_c = S_parent(head_c)`);
    /// vertices move by the weight-blended maps `Σ_b w_vb S_b(x_v)`.
    /// Connectivity, vertex order and weights are unchanged, so every subject
    /// built this way is in identity correspondence with this rig.
    ///
    /// # Panics
    /// If `p` does not have one entry per bone.
    pub fn with_proportions(&self, p: &Proportions) -> Rig {
        let nb = self.skeleton.len();
        assert!(
            p.length.len() == nb && p.girth.len() == nb,
            "one proportion per bone"
        );
        let mut maps: Vec<Affine> = Vec::with_capacity(nb);
        let mut skeleton = self.skeleton.clone();
        for (b, bone) in self.skeleton.bones.iter().enumerate() {
            let u = normalized(sub(bone.tail, bone.head));
            let (l, g) = (p.length[b], p.girth[b]);
            let mut m = [[0.0; 3]; 3];
            for (i, row) in m.iter_mut().enumerate() {
                for (j, x) in row.iter_mut().enumerate() {
                    *x = (l - g) * u[i] * u[j] + if i == j { g } else { 0.0 };
                }
            }
            let new_head = match bone.parent {
                Some(par) => maps[par].apply(bone.head),
                None => bone.head,
            };
            let map = Affine {
                m,
                t: sub(new_head, mat_vec(&m, bone.head)),
            };
            skeleton.bones[b].head = new_head;
            skeleton.bones[b].tail = map.apply(bone.tail);
            maps.push(map);
        }
        let mut positions = blend(&self.mesh.positions, &self.weights, &maps);
        // Keep the feet on the ground: shift so the lowest point stays put.
        let min_y0 = self
            .mesh
            .positions
            .iter()
            .map(|p| p[1])
            .fold(f64::INFINITY, f64::min);
        let min_y1 = positions.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
        let dy = [0.0, min_y0 - min_y1, 0.0];
        for q in &mut positions {
            *q = add(*q, dy);
        }
        for bone in &mut skeleton.bones {
            bone.head = add(bone.head, dy);
            bone.tail = add(bone.tail, dy);
        }
        Rig {
            mesh: TriMesh::new(positions, self.mesh.faces.clone()),
            skeleton,
            weights: self.weights.clone(),
            solid: None,
        }
    }

    /// Number of bones.
    pub fn n_bones(&self) -> usize {
        self.skeleton.len()
    }

    /// Field of the posed implicit solid (primitives moved rigidly with their
    /// bones), or `None` if the rig has no solid.
    pub fn posed_field(&self, pose: &Pose) -> Option<impl Fn([f64; 3]) -> f64 + '_> {
        let solid = self.solid.as_ref()?;
        let inv: Vec<Affine> = self
            .skeleton
            .transforms(pose)
            .iter()
            .map(Affine::rigid_inverse)
            .collect();
        Some(move |p: [f64; 3]| solid.eval_posed(p, &inv))
    }

    /// Map posed points back to the rest pose through the skeleton: each point
    /// is assigned the bone of the posed primitive nearest to it and moved by
    /// that bone's inverse transform. `None` if the rig has no solid.
    pub fn unpose_points(&self, pose: &Pose, points: &[[f64; 3]]) -> Option<Vec<[f64; 3]>> {
        let solid = self.solid.as_ref()?;
        let t = self.skeleton.transforms(pose);
        let inv: Vec<Affine> = t.iter().map(Affine::rigid_inverse).collect();
        Some(
            points
                .iter()
                .map(|&p| {
                    let i = solid.nearest_primitive_posed(p, &inv);
                    inv[solid.primitives[i].bone].apply(p)
                })
                .collect(),
        )
    }
}

//! Ground-truth correspondences `T* : Y → X`.

use crate::error::FmapError;

/// Ground truth `T* : Y → X`, dense or on a subset of Y.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GroundTruth {
    /// `gt[y] = x*` for every vertex `y` of Y (`n_Y` entries).
    Dense(Vec<u32>),
    /// Pairs `(y, x*)` on a subset of Y (e.g. SCAPE/TOSCA `.vts`:
    /// `(B.vts[k], A.vts[k])` for a map `B → A`, both 0-based).
    Pairs(Vec<(u32, u32)>),
}

impl GroundTruth {
    /// Pairs from two index lists with `y_idx[k] ↔ x_idx[k]` (the FAUST_r /
    /// TOSCA `.vts` convention, already converted to 0-based).
    ///
    /// # Errors
    /// [`FmapError::SizeMismatch`] when the lengths differ.
    pub fn from_index_lists(y_idx: &[u32], x_idx: &[u32]) -> Result<Self, FmapError> {
        if y_idx.len() != x_idx.len() {
            return Err(FmapError::SizeMismatch {
                what: "ground-truth index lists",
                expected: y_idx.len(),
                got: x_idx.len(),
            });
        }
        Ok(Self::Pairs(
            y_idx.iter().copied().zip(x_idx.iter().copied()).collect(),
        ))
    }

    /// The `(y, x*)` pairs, in order (dense: `y = 0..n_Y`).
    pub fn pairs(&self) -> Vec<(u32, u32)> {
        match self {
            Self::Dense(g) => g.iter().enumerate().map(|(y, &x)| (y as u32, x)).collect(),
            Self::Pairs(p) => p.clone(),
        }
    }

    /// Number of evaluated vertices.
    pub fn len(&self) -> usize {
        match self {
            Self::Dense(g) => g.len(),
            Self::Pairs(p) => p.len(),
        }
    }

    /// `true` when there is nothing to evaluate.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Composes with a symmetry `S : X → X` (`sym[x] = S(x)`): the pairs
    /// `(y, S(T*(y)))`, i.e. the symmetric ground truth `S ∘ T*`.
    ///
    /// # Errors
    /// [`FmapError::IndexOutOfRange`] if some `x*` is `≥ sym.len()`.
    pub fn composed_with_symmetry(&self, sym: &[u32]) -> Result<Self, FmapError> {
        let mut out = Vec::with_capacity(self.len());
        for (y, x) in self.pairs() {
            let s = *sym.get(x as usize).ok_or(FmapError::IndexOutOfRange {
                what: "symmetry map",
                index: x as usize,
                bound: sym.len(),
            })?;
            out.push((y, s));
        }
        Ok(Self::Pairs(out))
    }

    /// Checks every `y < n_y` and `x* < n_x`.
    pub(crate) fn check(&self, n_y: usize, n_x: usize) -> Result<(), FmapError> {
        if let Self::Dense(g) = self {
            if g.len() != n_y {
                return Err(FmapError::SizeMismatch {
                    what: "dense ground truth (n_Y)",
                    expected: n_y,
                    got: g.len(),
                });
            }
        }
        for (y, x) in self.pairs() {
            if y as usize >= n_y {
                return Err(FmapError::IndexOutOfRange {
                    what: "ground truth source vertex (Y)",
                    index: y as usize,
                    bound: n_y,
                });
            }
            if x as usize >= n_x {
                return Err(FmapError::IndexOutOfRange {
                    what: "ground truth target vertex (X)",
                    index: x as usize,
                    bound: n_x,
                });
            }
        }
        Ok(())
    }
}

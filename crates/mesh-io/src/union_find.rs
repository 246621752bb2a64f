//! Disjoint-set forest with path halving and union by size, optionally
//! tracking a parity bit per element (for orientation propagation).

pub(crate) struct UnionFind {
    parent: Vec<u32>,
    size: Vec<u32>,
    /// Parity of each element relative to its parent.
    parity: Vec<bool>,
}

impl UnionFind {
    pub(crate) fn new(n: usize) -> Self {
        UnionFind {
            parent: (0..n as u32).collect(),
            size: vec![1; n],
            parity: vec![false; n],
        }
    }

    /// Root of `x` and the parity of `x` relative to the root.
    pub(crate) fn find(&mut self, mut x: u32) -> (u32, bool) {
        // Two passes: find root and accumulated parity, then compress.
        let mut p = false;
        let mut r = x;
        while self.parent[r as usize] != r {
            p ^= self.parity[r as usize];
            r = self.parent[r as usize];
        }
        let root = r;
        let mut acc = p;
        while self.parent[x as usize] != root && self.parent[x as usize] != x {
            let next = self.parent[x as usize];
            let px = self.parity[x as usize];
            self.parent[x as usize] = root;
            self.parity[x as usize] = acc;
            acc ^= px;
            x = next;
        }
        (root, p)
    }

    /// Joins the sets of `a` and `b` requiring `parity(a) ^ parity(b) == rel`.
    /// Returns `false` if they were already joined with the opposite relation.
    pub(crate) fn union(&mut self, a: u32, b: u32, rel: bool) -> bool {
        let (ra, pa) = self.find(a);
        let (rb, pb) = self.find(b);
        if ra == rb {
            return pa ^ pb == rel;
        }
        let (big, small) = if self.size[ra as usize] >= self.size[rb as usize] {
            (ra, rb)
        } else {
            (rb, ra)
        };
        self.parent[small as usize] = big;
        self.parity[small as usize] = pa ^ pb ^ rel;
        self.size[big as usize] += self.size[small as usize];
        true
    }

    pub(crate) fn root(&mut self, x: u32) -> u32 {
        self.find(x).0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parity_chain_and_conflict() {
        let mut uf = UnionFind::new(5);
        assert!(uf.union(0, 1, true));
        assert!(uf.union(1, 2, true));
        assert!(uf.union(3, 4, false));
        let (r0, p0) = uf.find(0);
        let (r2, p2) = uf.find(2);
        assert_eq!(r0, r2);
        assert!(!(p0 ^ p2));
        assert!(!uf.union(0, 2, true), "0 and 2 have equal parity");
        assert!(uf.union(0, 2, false));
        assert_ne!(uf.root(0), uf.root(3));
    }
}

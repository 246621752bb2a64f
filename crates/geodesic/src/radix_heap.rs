//! A monotone radix heap on non-negative `f64` keys (Ahuja et al. 1990).
//!
//! Valid for Dijkstra-like processing where every pushed key is `≥` the
//! last popped key; keys below it (rounding noise) are clamped up to it.
//! Push O(1), pop amortised O(log range); ties pop in unspecified but
//! deterministic order.

pub(crate) struct RadixHeap<T> {
    last: u64,
    len: usize,
    buckets: Vec<Vec<(u64, T)>>,
    /// Reused buffer for redistributing a bucket (keeps its capacity).
    scratch: Vec<(u64, T)>,
}

#[inline]
fn bucket(key: u64, last: u64) -> usize {
    if key == last {
        0
    } else {
        64 - (key ^ last).leading_zeros() as usize
    }
}

impl<T> RadixHeap<T> {
    pub fn new() -> Self {
        Self {
            last: 0,
            len: 0,
            buckets: (0..65).map(|_| Vec::new()).collect(),
            scratch: Vec::new(),
        }
    }

    /// Pushes `key` (clamped to `≥` the last popped key; NaN maps to +∞).
    #[inline]
    pub fn push(&mut self, key: f64, item: T) {
        let k = if key.is_nan() {
            f64::INFINITY
        } else {
            key.max(0.0)
        };
        let bits = k.to_bits().max(self.last);
        self.buckets[bucket(bits, self.last)].push((bits, item));
        self.len += 1;
    }

    /// Pops an item with the smallest key.
    #[inline]
    pub fn pop(&mut self) -> Option<(f64, T)> {
        if self.len == 0 {
            return None;
        }
        if self.buckets[0].is_empty() {
            let i = (1..65).find(|&i| !self.buckets[i].is_empty())?;
            std::mem::swap(&mut self.buckets[i], &mut self.scratch);
            let new_last = self.scratch.iter().map(|e| e.0).min().unwrap_or(self.last);
            self.last = new_last;
            for (k, t) in self.scratch.drain(..) {
                self.buckets[bucket(k, new_last)].push((k, t));
            }
        }
        let (k, t) = self.buckets[0].pop()?;
        self.len -= 1;
        Some((f64::from_bits(k), t))
    }
}

#[cfg(test)]
mod tests {
    use super::RadixHeap;

    #[test]
    fn pops_in_non_decreasing_order() {
        let mut h = RadixHeap::new();
        let mut state = 12345u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for i in 0..1000 {
            h.push(next() * 10.0, i);
        }
        let mut last = 0.0;
        let mut count = 0;
        while let Some((k, _)) = h.pop() {
            assert!(k >= last);
            last = k;
            count += 1;
            // monotone pushes interleaved with pops
            if count % 3 == 0 && count < 2000 {
                h.push(last + next(), count);
            }
        }
        assert!(count >= 1000);
    }
}

//! The propagation's priority queue: a 4-ary min-heap of `(distance, code)` pairs keyed
//! by the distance's bit pattern (non-negative `f64`s order like their bits), so a
//! comparison is one integer compare. Ties pop the smaller code first (deterministic).

/// One queued event: a window (arena index) or a pseudo-source vertex.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct Entry {
    /// Bits of the (non-negative) distance key.
    bits: u64,
    /// Window index, or a flagged vertex.
    pub code: u32,
}

impl Entry {
    /// The distance key.
    pub fn key(&self) -> f64 {
        f64::from_bits(self.bits)
    }
}

/// 4-ary min-heap (shallower than a binary heap: fewer cache misses per pop).
#[derive(Debug, Default)]
pub(crate) struct Queue {
    items: Vec<Entry>,
}

impl Queue {
    pub fn clear(&mut self) {
        self.items.clear();
    }

    /// Queues `code` at distance `key` (negative zero and negatives count as 0; the
    /// caller never passes NaN).
    pub fn push(&mut self, key: f64, code: u32) {
        let bits = if key > 0.0 { key.to_bits() } else { 0 };
        let e = Entry { bits, code };
        let mut i = self.items.len();
        self.items.push(e);
        while i > 0 {
            let parent = (i - 1) / 4;
            let p = self.items[parent];
            if p <= e {
                break;
            }
            self.items[i] = p;
            i = parent;
        }
        self.items[i] = e;
    }

    /// Removes and returns the smallest entry.
    pub fn pop(&mut self) -> Option<Entry> {
        let last = self.items.pop()?;
        let n = self.items.len();
        if n == 0 {
            return Some(last);
        }
        let top = self.items[0];
        let mut i = 0;
        loop {
            let first = 4 * i + 1;
            if first >= n {
                break;
            }
            let end = (first + 4).min(n);
            let mut best = first;
            let mut best_e = self.items[first];
            for c in first + 1..end {
                let ce = self.items[c];
                if ce < best_e {
                    best = c;
                    best_e = ce;
                }
            }
            if best_e >= last {
                break;
            }
            self.items[i] = best_e;
            i = best;
        }
        self.items[i] = last;
        Some(top)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pops_in_order_of_key_then_code() {
        let mut q = Queue::default();
        let mut x: u64 = 12345;
        let mut all = Vec::new();
        for code in 0..2000u32 {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let key = ((x >> 33) % 97) as f64 * 0.37;
            q.push(key, code);
            all.push((key, code));
        }
        q.push(-0.0, 5000);
        all.push((0.0, 5000));
        all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let popped: Vec<(f64, u32)> = std::iter::from_fn(|| q.pop())
            .map(|e| (e.key(), e.code))
            .collect();
        assert_eq!(popped, all);
    }
}

//! Fixed-capacity traversal stack on the call stack, left uninitialised so that a query does not
//! zero a 3 KB array (incoherent rays cost only ~0.5 µs each). Capacity is `STACK_SIZE` (bounded by the
//! tree depth, see wide.rs); exceeding it panics through the slice bounds check.

use super::wide::STACK_SIZE;
use std::mem::MaybeUninit;

pub struct Stack<T: Copy> {
    items: [MaybeUninit<T>; STACK_SIZE],
    len: usize,
}

impl<T: Copy> Stack<T> {
    #[inline(always)]
    pub fn new() -> Self {
        Stack {
            items: [const { MaybeUninit::uninit() }; STACK_SIZE],
            len: 0,
        }
    }

    #[inline(always)]
    pub fn len(&self) -> usize {
        self.len
    }

    #[inline(always)]
    pub fn push(&mut self, v: T) {
        self.items[self.len].write(v);
        self.len += 1;
    }

    #[inline(always)]
    pub fn pop(&mut self) -> Option<T> {
        if self.len == 0 {
            return None;
        }
        self.len -= 1;
        // SAFETY: every index below `len` was written by `push` or `push_ordered`.
        Some(unsafe { self.items[self.len].assume_init() })
    }

    /// Pushes `v`, then moves it down past the entries above index `base` for which
    /// `before(entry, v)` holds, so that those entries stay on top (popped first).
    #[inline(always)]
    pub fn push_ordered(&mut self, base: usize, v: T, before: impl Fn(&T, &T) -> bool) {
        let mut j = self.len;
        self.items[j].write(v);
        while j > base {
            // SAFETY: j − 1 < len, written earlier.
            let prev = unsafe { self.items[j - 1].assume_init() };
            if !before(&prev, &v) {
                break;
            }
            self.items[j].write(prev);
            j -= 1;
        }
        self.items[j].write(v);
        self.len += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::Stack;

    #[test]
    fn ordered_push_keeps_nearest_on_top() {
        let mut s = Stack::new();
        s.push(100.0f32);
        let base = s.len();
        for t in [3.0, 1.0, 2.0] {
            s.push_ordered(base, t, |e, v| e < v);
        }
        let popped: Vec<f32> = std::iter::from_fn(|| s.pop()).collect();
        assert_eq!(popped, vec![1.0, 2.0, 3.0, 100.0]);
    }
}

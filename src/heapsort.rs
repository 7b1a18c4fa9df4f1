//! One small sort for the whole core: an in-place heapsort.
//!
//! Written by hand, not taken from `std`, for the size of the page's WASM: each call of
//! `slice::sort_unstable_by` (or `sort_by`, `select_nth_unstable_by`) instantiates the standard
//! library's pattern-defeating quicksort for its element and comparator, 1.4–6 KB of code each,
//! and the walking path's module had nine of them (24 KB of its 240 KB). A heapsort is a few
//! hundred bytes an instantiation, sorts in place with no allocation, and is O(n log n) at
//! worst. The core sorts at most a few thousand items at a time (a tracker's candidate pairs,
//! `MAX_TRACKS` × `MAX_DETECTIONS`), usually a few dozen. It is not stable: where order among
//! equals matters, the comparison must say so.

/// Sorts `v` in place so that no element is `is_less` than the one before it (ascending for a
/// "less than" comparison). Not stable. `is_less` must be a strict weak order, as
/// `f64::total_cmp` gives; with an inconsistent one the order is unspecified, never a panic.
pub fn sort_by<T>(v: &mut [T], mut is_less: impl FnMut(&T, &T) -> bool) {
    let len = v.len();
    for start in (0..len / 2).rev() {
        sift_down(v, start, len, &mut is_less);
    }
    for end in (1..len).rev() {
        v.swap(0, end);
        sift_down(v, 0, end, &mut is_less);
    }
}

/// Sorts `v` ascending by `key` (any `f64`s; NaN sorts as `f64::total_cmp` puts it).
pub fn sort_by_key_f64<T>(v: &mut [T], mut key: impl FnMut(&T) -> f64) {
    sort_by(v, |a, b| key(a).total_cmp(&key(b)).is_lt());
}

/// Restores the max-heap below `root` in `v[..end]`, the parent of `i` being `(i - 1) / 2`.
fn sift_down<T>(
    v: &mut [T],
    mut root: usize,
    end: usize,
    is_less: &mut impl FnMut(&T, &T) -> bool,
) {
    loop {
        let mut child = 2 * root + 1;
        if child >= end {
            return;
        }
        if child + 1 < end && is_less(&v[child], &v[child + 1]) {
            child += 1;
        }
        if !is_less(&v[root], &v[child]) {
            return;
        }
        v.swap(root, child);
        root = child;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (no `rand` in the core's tests).
    fn values(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
                ((s >> 33) % 1000) as f64 / 10.0 - 50.0
            })
            .collect()
    }

    #[test]
    fn sorts_as_the_standard_library_does() {
        for n in [0, 1, 2, 3, 7, 64, 2048] {
            let mut ours = values(n, n as u64 + 1);
            let mut std = ours.clone();
            sort_by_key_f64(&mut ours, |&x| x);
            std.sort_by(f64::total_cmp);
            assert_eq!(ours, std, "n = {n}");
        }
    }

    #[test]
    fn sorts_by_a_comparison_descending_and_with_ties() {
        let mut v = [(1, 'a'), (3, 'b'), (1, 'c'), (2, 'd'), (3, 'e')];
        sort_by(&mut v, |a, b| b.0 < a.0);
        let keys: Vec<i32> = v.iter().map(|p| p.0).collect();
        assert_eq!(keys, [3, 3, 2, 1, 1]);
    }

    #[test]
    fn nan_and_infinities_sort_where_total_cmp_puts_them() {
        let mut v = [f64::NAN, 1.0, f64::NEG_INFINITY, f64::INFINITY, -0.0, 0.0];
        sort_by_key_f64(&mut v, |&x| x);
        assert_eq!(v[0], f64::NEG_INFINITY);
        assert!(v[1].is_sign_negative() && v[1] == 0.0);
        assert_eq!(&v[2..4], &[0.0, 1.0]);
        assert_eq!(v[4], f64::INFINITY);
        assert!(v[5].is_nan());
    }
}

//! Polygon measures and simplification of integer contours, as OpenCV computes them:
//! `arcLength` (single-precision segment lengths), `contourArea` (shoelace) and `approxPolyDP`
//! (Douglas–Peucker from the two farthest points, with OpenCV's final clean-up of nearly
//! collinear vertices), so that a contour gives the same simplified polygon as in OpenCV.

use super::contours::Point;

/// The perimeter of the closed polygon `pts` (pixels), each side measured in `f32` as OpenCV
/// does.
#[must_use]
pub fn arc_length(pts: &[Point]) -> f64 {
    let Some(&last) = pts.last() else {
        return 0.0;
    };
    if pts.len() == 1 {
        return 0.0;
    }
    let mut prev = last;
    let mut perimeter = 0.0;
    for &p in pts {
        let dx = p[0] as f32 - prev[0] as f32;
        let dy = p[1] as f32 - prev[1] as f32;
        perimeter += f64::from((dx * dx + dy * dy).sqrt());
        prev = p;
    }
    perimeter
}

/// The area enclosed by the closed polygon `pts` (pixels², unsigned, by the shoelace formula).
#[must_use]
pub fn area(pts: &[Point]) -> f64 {
    let Some(&last) = pts.last() else {
        return 0.0;
    };
    let mut prev = last;
    let mut twice = 0.0;
    for &p in pts {
        twice += f64::from(prev[0]) * f64::from(p[1]) - f64::from(prev[1]) * f64::from(p[0]);
        prev = p;
    }
    (twice * 0.5).abs()
}

/// Scratch of the simplification: the slice stack and the output polygon.
#[derive(Debug, Clone, Default)]
pub struct Simplifier {
    stack: Vec<(usize, usize)>,
    out: Vec<Point>,
}

impl Simplifier {
    /// Scratch for contours of up to `capacity` points (allocates once; longer ones grow it).
    #[must_use]
    pub fn with_capacity(capacity: usize) -> Self {
        Self {
            stack: Vec::with_capacity(capacity),
            out: Vec::with_capacity(capacity),
        }
    }

    /// The closed contour `pts` simplified so that no dropped point lies farther than `eps`
    /// pixels from the polygon (OpenCV's `approxPolyDP(pts, eps, true)`); the vertices are a
    /// subsequence of `pts` in OpenCV's order. A negative or non-finite `eps` keeps `pts`.
    pub fn approx_closed(&mut self, pts: &[Point], eps: f64) -> &[Point] {
        self.out.clear();
        if pts.is_empty() {
            return &self.out;
        }
        if !(eps.is_finite() && eps >= 0.0) {
            self.out.extend_from_slice(pts);
            return &self.out;
        }
        let eps2 = eps * eps;
        self.split(pts, eps2);
        self.clean_up(eps2);
        &self.out
    }

    /// Steps 1–3: the farthest points from the start, then Douglas–Peucker on the two halves.
    fn split(&mut self, pts: &[Point], eps2: f64) {
        let n = pts.len();
        // 1. Three rounds of "the point farthest from the last start" (`far` is an offset from
        //    `pos`, kept when every point coincides with the start).
        let (mut pos, mut far, mut small) = (0usize, 0usize, false);
        for _ in 0..3 {
            pos = (pos + far) % n;
            let start = pts[pos];
            let mut max = 0.0;
            for j in 1..n {
                let d = sq_dist(pts[(pos + j) % n], start);
                if d > max {
                    max = d;
                    far = j;
                }
            }
            small = max <= eps2;
        }
        if small {
            self.out.push(pts[pos]);
            return;
        }
        // 2. The two halves, the second pushed first.
        let split_at = (far + pos) % n;
        self.stack.clear();
        self.stack.push((split_at, pos));
        self.stack.push((pos, split_at));
        // 3. Split each slice at its farthest point until every point is within eps.
        while let Some((from, to)) = self.stack.pop() {
            let start = pts[from];
            let next = (from + 1) % n;
            if next == to {
                self.out.push(start);
                continue;
            }
            let end = pts[to];
            let (dx, dy) = (f64::from(end[0] - start[0]), f64::from(end[1] - start[1]));
            let seg2 = dx * dx + dy * dy;
            let (mut max, mut at) = (0.0, from);
            let mut i = next;
            while i != to {
                let d = segment_dist2_scaled(pts[i], start, end, seg2);
                if d > max {
                    max = d;
                    at = i;
                }
                i = (i + 1) % n;
            }
            if max <= eps2 * seg2 {
                self.out.push(start);
            } else {
                self.stack.push((at, to));
                self.stack.push((from, at));
            }
        }
    }

    /// Step 4: drops vertices that lie almost on the line through their neighbours.
    fn clean_up(&mut self, eps2: f64) {
        let out = &mut self.out;
        let count = out.len();
        let mut kept = count;
        let wrap = |i: usize| if i + 1 >= count { 0 } else { i + 1 };
        let mut pos = count - 1;
        let mut start = out[pos];
        pos = wrap(pos);
        let mut write = pos;
        let mut pt = out[pos];
        pos = wrap(pos);
        let mut i = 0;
        while i < count && kept > 2 {
            let end = out[pos];
            pos = wrap(pos);
            let (dx, dy) = (f64::from(end[0] - start[0]), f64::from(end[1] - start[1]));
            let dist = (f64::from(pt[0] - start[0]) * dy - f64::from(pt[1] - start[1]) * dx).abs();
            let inner = f64::from(pt[0] - start[0]) * f64::from(end[0] - pt[0])
                + f64::from(pt[1] - start[1]) * f64::from(end[1] - pt[1]);
            if dist * dist <= 0.5 * eps2 * (dx * dx + dy * dy)
                && dx != 0.0
                && dy != 0.0
                && inner >= 0.0
            {
                kept -= 1;
                start = end;
                out[write] = end;
                write = wrap(write);
                pt = out[pos];
                pos = wrap(pos);
                i += 2;
                continue;
            }
            start = pt;
            out[write] = pt;
            write = wrap(write);
            pt = end;
            i += 1;
        }
        out.truncate(kept);
    }
}

/// Squared distance between two points (pixels²).
fn sq_dist(a: Point, b: Point) -> f64 {
    let (dx, dy) = (f64::from(a[0] - b[0]), f64::from(a[1] - b[1]));
    dx * dx + dy * dy
}

/// Squared distance from `p` to the segment `a`–`b`, times the squared segment length `seg2`.
fn segment_dist2_scaled(p: Point, a: Point, b: Point, seg2: f64) -> f64 {
    let (dx, dy) = (f64::from(b[0] - a[0]), f64::from(b[1] - a[1]));
    let (px, py) = (f64::from(p[0] - a[0]), f64::from(p[1] - a[1]));
    let projection = px * dx + py * dy;
    if projection < 0.0 {
        sq_dist(p, a) * seg2
    } else if projection > seg2 {
        sq_dist(p, b) * seg2
    } else {
        let cross = py * dx - px * dy;
        cross * cross
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The border of an axis-aligned rectangle, every pixel, starting at `start`.
    fn rectangle(w: i32, h: i32, start: usize) -> Vec<Point> {
        let mut pts = Vec::new();
        pts.extend((0..h).map(|y| [0, y]));
        pts.extend((0..w).map(|x| [x, h]));
        pts.extend((0..h).map(|y| [w, h - y]));
        pts.extend((0..w).map(|x| [w - x, 0]));
        let n = pts.len();
        pts.rotate_left(start % n);
        pts
    }

    #[test]
    fn measures_of_a_rectangle() {
        let pts = [[0, 0], [0, 3], [4, 3], [4, 0]];
        assert_eq!(arc_length(&pts), 14.0);
        assert_eq!(area(&pts), 12.0);
        assert_eq!(area(&[[1, 1]]), 0.0);
        assert_eq!(arc_length(&[]), 0.0);
    }

    #[test]
    fn a_sampled_rectangle_simplifies_to_its_corners() {
        let mut s = Simplifier::default();
        for start in [0, 5, 17, 33] {
            let pts = rectangle(20, 12, start);
            let eps = 0.02 * arc_length(&pts);
            let mut got = s.approx_closed(&pts, eps).to_vec();
            got.sort_unstable();
            assert_eq!(
                got,
                vec![[0, 0], [0, 12], [20, 0], [20, 12]],
                "start {start}"
            );
        }
        assert_eq!(s.approx_closed(&[[3, 4]], 1.0), &[[3, 4]]);
        assert_eq!(s.approx_closed(&[], 1.0), &[] as &[Point]);
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 256, rng_seed: proptest::test_runner::RngSeed::Fixed(9), ..ProptestConfig::default() })]
        #[test]
        fn vertices_are_an_ordered_subsequence(raw in prop::collection::vec((-50i32..50, -50i32..50), 1..60), eps in 0.0f64..20.0) {
            let pts: Vec<Point> = raw.iter().map(|&(x, y)| [x, y]).collect();
            let mut s = Simplifier::default();
            let out = s.approx_closed(&pts, eps).to_vec();
            prop_assert!(!out.is_empty() && out.len() <= pts.len());
            // Every vertex is an input point, and they come in the input's cyclic order.
            let doubled: Vec<Point> = pts.iter().chain(pts.iter()).copied().collect();
            let first = doubled.iter().position(|p| *p == out[0]).unwrap();
            let mut at = first;
            for v in &out[1..] {
                let found = doubled[at + 1..].iter().position(|p| p == v);
                prop_assert!(found.is_some(), "{:?} not after {}", v, at);
                at += 1 + found.unwrap();
            }
        }
    }
}

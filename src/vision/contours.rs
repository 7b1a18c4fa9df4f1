//! Outer borders of the 8-connected foreground regions that no other region encloses, traced by
//! Suzuki and Abe's border following, as OpenCV's `findContours(…, RETR_EXTERNAL,
//! CHAIN_APPROX_SIMPLE)` does: the same starting pixels, the same scan order, the same
//! directions, and only the points where the direction changes, so that the points come out in
//! OpenCV's order.

use super::Plane;
use crate::error::SightlineError;

/// A contour point `[x, y]` (pixels: column, row).
pub type Point = [i32; 2];

/// Marks in the padded working image (OpenCV's 8-bit marks): background, foreground not yet
/// traced, traced, traced where the border leaves to the right.
const BLACK: u8 = 1;
const NEW: u8 = 2;
const RIGHT: u8 = 0x82;

/// Chain-code steps `(dx, dy)`: 0 east, then counter-clockwise on screen (rows grow down).
const STEPS: [(i32, i32); 8] = [
    (1, 0),
    (1, -1),
    (0, -1),
    (-1, -1),
    (-1, 0),
    (-1, 1),
    (0, 1),
    (1, 1),
];

/// Scratch of the border follower for one frame size: the binarised plane with a one-pixel
/// background frame, and the points of the contour being traced (room for `width × height`).
#[derive(Debug, Clone)]
pub struct ContourTracer {
    width: usize,
    height: usize,
    image: Vec<u8>,
    points: Vec<Point>,
}

impl ContourTracer {
    /// Scratch for `width × height` planes (allocates once).
    #[must_use]
    pub fn new(width: usize, height: usize) -> Self {
        Self {
            width,
            height,
            image: vec![0; (width + 2) * (height + 2)],
            points: Vec::with_capacity(width * height),
        }
    }

    /// Calls `each` with the points of every outer contour of the non-zero pixels of `mask`
    /// that lies in no other region, in OpenCV's raster order; returns how many there were.
    /// A contour's points are its corners where the chain turns (a lone pixel is one point).
    ///
    /// # Errors
    /// [`SightlineError::FrameSizeMismatch`] when `mask` is not the scratch's size.
    pub fn for_each_external(
        &mut self,
        mask: &Plane,
        mut each: impl FnMut(&[Point]),
    ) -> Result<usize, SightlineError> {
        if mask.width() != self.width || mask.height() != self.height {
            return Err(SightlineError::FrameSizeMismatch {
                expected: self.width * self.height,
                got: mask.data().len(),
            });
        }
        self.binarise(mask);
        let (stride, rows) = (self.width + 2, self.height + 2);
        let mut count = 0;
        for y in 1..rows.saturating_sub(1) {
            // 1. Scan the row for value changes; `last` is the column of the last traced mark.
            let (mut x, mut prev, mut last) = (1, 0u8, 0);
            loop {
                x = next_change(&self.image[y * stride..(y + 1) * stride], x, prev);
                if x >= stride - 1 {
                    break;
                }
                let p = self.image[y * stride + x];
                // 2. An outer border starts at 0 → 1; a hole border (never traced here) at 1 → 0.
                let outer = prev == 0 && p == BLACK;
                if !outer && p == 0 && (prev as i8) >= 1 && prev & 0xfe != 0 {
                    last = x - 1;
                }
                // 3. Trace it unless the last mark says this region lies inside another.
                if outer && (self.image[y * stride + last] as i8) <= 0 {
                    self.trace(x, y);
                    each(&self.points);
                    count += 1;
                    last = x;
                    prev = self.image[y * stride + x];
                } else {
                    prev = p;
                    if prev & 0xfe != 0 {
                        last = x;
                    }
                }
                x += 1;
            }
        }
        Ok(count)
    }

    /// Copies `mask` into the working image: 1 where non-zero, a frame of zeros around it.
    fn binarise(&mut self, mask: &Plane) {
        let stride = self.width + 2;
        self.image[..stride].fill(0);
        for (y, row) in mask.data().chunks_exact(self.width.max(1)).enumerate() {
            let out = &mut self.image[(y + 1) * stride..(y + 2) * stride];
            out[0] = 0;
            out[stride - 1] = 0;
            for (o, &v) in out[1..stride - 1].iter_mut().zip(row) {
                *o = u8::from(v != 0);
            }
        }
        let n = self.image.len();
        self.image[n - stride..].fill(0);
    }

    /// Follows the outer border that starts at padded pixel `(x, y)`, marking it and keeping its
    /// turning points (unpadded coordinates) in `self.points`.
    fn trace(&mut self, x: usize, y: usize) {
        let stride = (self.width + 2) as isize;
        let delta = |s: u8| {
            let (dx, dy) = STEPS[usize::from(s & 7)];
            dx as isize + dy as isize * stride
        };
        let start = y as isize * stride + x as isize;
        let mut pt = [x as i32 - 1, y as i32 - 1];
        self.points.clear();
        // 1. Look clockwise from the west for the previous border pixel.
        let mut s = 4u8;
        let before = loop {
            s = (s + 7) & 7;
            let before = start + delta(s);
            if self.image[before as usize] != 0 || s == 4 {
                break before;
            }
        };
        if s == 4 {
            self.image[start as usize] = RIGHT;
            self.points.push(pt);
            return;
        }
        // 2. Follow the border counter-clockwise until back at the start.
        let (mut here, mut prev_s) = (start, s ^ 4);
        loop {
            let s_end = s;
            let mut next = here;
            while s < 15 {
                s += 1;
                next = here + delta(s);
                if self.image[next as usize] != 0 {
                    break;
                }
            }
            s &= 7;
            let cell = &mut self.image[here as usize];
            if s.wrapping_sub(1) < s_end {
                *cell = RIGHT;
            } else if *cell == BLACK {
                *cell = NEW;
            }
            if s != prev_s {
                self.points.push(pt);
            }
            prev_s = s;
            let (dx, dy) = STEPS[usize::from(s)];
            pt = [pt[0] + dx, pt[1] + dy];
            if next == start && here == before {
                break;
            }
            here = next;
            s = (s + 4) & 7;
        }
    }
}

/// The first column from `x` (before `row.len() − 1`) whose value differs from `prev`, eight
/// bytes at a time; `row.len() − 1` when there is none.
fn next_change(row: &[u8], mut x: usize, prev: u8) -> usize {
    let end = row.len().saturating_sub(1);
    let pattern = u64::from_ne_bytes([prev; 8]);
    while x + 8 <= end {
        let mut word = [0u8; 8];
        word.copy_from_slice(&row[x..x + 8]);
        let diff = u64::from_le_bytes(word) ^ pattern;
        if diff != 0 {
            return x + (diff.trailing_zeros() / 8) as usize;
        }
        x += 8;
    }
    while x < end && row[x] == prev {
        x += 1;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use imageproc::contours::{find_contours, BorderType};
    use proptest::prelude::*;

    fn plane(rows: &[&str]) -> Plane {
        let data = rows
            .iter()
            .flat_map(|r| r.bytes().map(|b| if b == b'#' { 255 } else { 0 }))
            .collect();
        Plane::from_vec(rows[0].len(), rows.len(), data).unwrap()
    }

    fn external(mask: &Plane) -> Vec<Vec<Point>> {
        let mut tracer = ContourTracer::new(mask.width(), mask.height());
        let mut all = Vec::new();
        let n = tracer
            .for_each_external(mask, |pts| all.push(pts.to_vec()))
            .unwrap();
        assert_eq!(n, all.len());
        all
    }

    /// imageproc's Suzuki–Abe outer borders without a parent, every pixel kept, reduced to the
    /// points where the direction changes (imageproc never starts a border in column 0, so the
    /// test images keep that column empty).
    fn imageproc_external(mask: &Plane) -> Vec<Vec<Point>> {
        let img = image::GrayImage::from_raw(
            mask.width() as u32,
            mask.height() as u32,
            mask.data().to_vec(),
        )
        .unwrap();
        find_contours::<i32>(&img)
            .into_iter()
            .filter(|c| c.border_type == BorderType::Outer && c.parent.is_none())
            .map(|c| {
                let p: Vec<Point> = c.points.iter().map(|q| [q.x, q.y]).collect();
                let n = p.len();
                if n == 1 {
                    return p;
                }
                let step = |a: Point, b: Point| [b[0] - a[0], b[1] - a[1]];
                (0..n)
                    .filter(|&i| step(p[(i + n - 1) % n], p[i]) != step(p[i], p[(i + 1) % n]))
                    .map(|i| p[i])
                    .collect()
            })
            .collect()
    }

    #[test]
    fn a_square_gives_its_four_corners_in_opencv_order() {
        let mask = plane(&["......", ".####.", ".####.", ".####.", "......"]);
        assert_eq!(external(&mask), vec![vec![[1, 1], [1, 3], [4, 3], [4, 1]]]);
    }

    #[test]
    fn regions_inside_holes_are_not_external() {
        let mask = plane(&[
            ".........#",
            ".#######..",
            ".#.....#..",
            ".#.##..#..",
            ".#.....#..",
            ".#######..",
            "..........",
            "#.........",
        ]);
        let found = external(&mask);
        assert_eq!(found.len(), 3, "{found:?}");
        assert_eq!(found[0], vec![[9, 0]]);
        assert_eq!(found[1], vec![[1, 1], [1, 5], [7, 5], [7, 1]]);
        assert_eq!(found[2], vec![[0, 7]]);
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 128, rng_seed: proptest::test_runner::RngSeed::Fixed(3), ..ProptestConfig::default() })]
        #[test]
        fn matches_imageproc_outer_borders(w in 2usize..30, h in 1usize..30, seed in any::<u64>(), density in 1u64..8) {
            let mut state = seed | 1;
            let data: Vec<u8> = (0..w * h).map(|i| {
                state ^= state << 13; state ^= state >> 7; state ^= state << 17;
                if i % w != 0 && state % 8 < density { 255 } else { 0 }
            }).collect();
            let mask = Plane::from_vec(w, h, data).unwrap();
            prop_assert_eq!(external(&mask), imageproc_external(&mask));
        }
    }

    #[test]
    fn wrong_size_is_an_error_and_scans_find_runs() {
        let mut tracer = ContourTracer::new(3, 3);
        assert!(tracer.for_each_external(&Plane::new(3, 2), |_| {}).is_err());
        let row = [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0];
        assert_eq!(next_change(&row, 1, 0), 11);
        assert_eq!(next_change(&row, 12, 0), 13);
        assert_eq!(next_change(&row, 11, 1), 12);
    }
}

//! A box in an image, in that image's pixels: what every detector finds, every method measures
//! and the tracker follows.

use serde::Serialize;

/// An axis-aligned box in an image (pixels of that image; rows grow downwards, so `top` is above
/// `bottom`, and `bottom` is the object's foot). Serialised as `[left, top, right, bottom]`, the
/// `box` of the CLI's JSON.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
#[serde(into = "[f64; 4]")]
pub struct BoxPx {
    /// Left edge (pixels).
    pub left: f64,
    /// Top edge (pixels).
    pub top: f64,
    /// Right edge (pixels).
    pub right: f64,
    /// Bottom edge, the foot (pixels).
    pub bottom: f64,
}

impl BoxPx {
    /// The box from its `left`, `top`, `right` and `bottom` edges (pixels).
    #[must_use]
    pub const fn new(left: f64, top: f64, right: f64, bottom: f64) -> Self {
        Self {
            left,
            top,
            right,
            bottom,
        }
    }

    /// The box from `[left, top, right, bottom]` (pixels).
    #[must_use]
    pub const fn from_array([left, top, right, bottom]: [f64; 4]) -> Self {
        Self::new(left, top, right, bottom)
    }

    /// `[left, top, right, bottom]` (pixels).
    #[must_use]
    pub const fn to_array(self) -> [f64; 4] {
        [self.left, self.top, self.right, self.bottom]
    }

    /// Width (pixels; negative for an inverted box).
    #[must_use]
    pub fn width(&self) -> f64 {
        self.right - self.left
    }

    /// Height (pixels; negative for an inverted box).
    #[must_use]
    pub fn height(&self) -> f64 {
        self.bottom - self.top
    }

    /// The column of its centre (pixels).
    #[must_use]
    pub fn centre_x(&self) -> f64 {
        (self.left + self.right) / 2.0
    }

    /// Area (square pixels; 0 for an empty or inverted box).
    #[must_use]
    pub fn area(&self) -> f64 {
        self.width().max(0.0) * self.height().max(0.0)
    }

    /// The area it shares with `other` (square pixels).
    #[must_use]
    pub fn intersection(&self, other: &Self) -> f64 {
        let across = (self.right.min(other.right) - self.left.max(other.left)).max(0.0);
        let down = (self.bottom.min(other.bottom) - self.top.max(other.top)).max(0.0);
        across * down
    }

    /// Intersection over union with `other`, in 0–1 (0 when both are empty).
    #[must_use]
    pub fn iou(&self, other: &Self) -> f64 {
        let shared = self.intersection(other);
        ratio(shared, self.area() + other.area() - shared)
    }

    /// The share of its own area that lies inside `whole`, in 0–1 (0 for an empty box).
    #[must_use]
    pub fn coverage_by(&self, whole: &Self) -> f64 {
        ratio(self.intersection(whole), self.area())
    }

    /// The share of its own area that lies inside at least one of `covers` (their union), in
    /// 0–1 (0 for an empty box). At most [`MAX_COVERS`] are counted; more are ignored.
    #[must_use]
    pub fn coverage_by_union(&self, covers: &[Self]) -> f64 {
        let covers = &covers[..covers.len().min(MAX_COVERS)];
        // The union's area inside the box, slab by slab between the covers' vertical edges,
        // each next edge found by a scan: a few dozen edges at most, and no sort, whose code
        // would weigh on the walk's WASM module (a sort of each element type is kilobytes).
        let edges = || covers.iter().flat_map(|c| [c.left, c.right]);
        let mut covered = 0.0;
        let mut x = self.left;
        while x < self.right {
            let next = edges().filter(|&e| e > x).fold(self.right, f64::min);
            covered += (next - x) * self.rows_covered_at((x + next) / 2.0, covers);
            x = next;
        }
        ratio(covered, self.area())
    }

    /// How many of its rows (pixels) the `covers` spanning column `x` hold, together: from its
    /// top down, each covered run is taken to the farthest bottom of the covers holding its
    /// start, and a gap is skipped to the nearest top below it.
    fn rows_covered_at(&self, x: f64, covers: &[Self]) -> f64 {
        let spanning = || {
            covers
                .iter()
                .filter(move |c| c.left <= x && x <= c.right)
                .map(|c| (c.top.max(self.top), c.bottom.min(self.bottom)))
                .filter(|(top, bottom)| bottom > top)
        };
        let (mut rows, mut y) = (0.0, self.top);
        while y < self.bottom {
            let reach = spanning()
                .filter(|&(top, bottom)| top <= y && bottom > y)
                .fold(y, |r, (_, bottom)| r.max(bottom));
            if reach > y {
                rows += reach - y;
                y = reach;
            } else {
                y = spanning()
                    .map(|(top, _)| top)
                    .filter(|&top| top > y)
                    .fold(f64::INFINITY, f64::min);
            }
        }
        rows
    }

    /// The columns it shares with `other`, as a share of the narrower one's width, in 0–1.
    #[must_use]
    pub fn column_overlap(&self, other: &Self) -> f64 {
        let shared = (self.right.min(other.right) - self.left.max(other.left)).max(0.0);
        ratio(shared, self.width().min(other.width()))
    }

    /// The smallest box holding both (pixels).
    #[must_use]
    pub fn union_span(&self, other: &Self) -> Self {
        Self::new(
            self.left.min(other.left),
            self.top.min(other.top),
            self.right.max(other.right),
            self.bottom.max(other.bottom),
        )
    }

    /// Each edge multiplied by `scale` (e.g. from one frame's pixels to a smaller frame's).
    #[must_use]
    pub fn scaled(&self, scale: f64) -> Self {
        Self::from_array(self.to_array().map(|v| v * scale))
    }

    /// Whether the point (`x`, `y`) (pixels) lies inside or on its edges.
    #[must_use]
    pub fn contains(&self, x: f64, y: f64) -> bool {
        self.left <= x && x <= self.right && self.top <= y && y <= self.bottom
    }
}

/// Most boxes [`BoxPx::coverage_by_union`] counts.
pub const MAX_COVERS: usize = 16;

/// `part / whole`, or 0 when `whole` is not positive (an empty box shares nothing).
fn ratio(part: f64, whole: f64) -> f64 {
    if whole > 0.0 {
        part / whole
    } else {
        0.0
    }
}

impl From<[f64; 4]> for BoxPx {
    fn from(edges: [f64; 4]) -> Self {
        Self::from_array(edges)
    }
}

impl From<BoxPx> for [f64; 4] {
    fn from(b: BoxPx) -> Self {
        b.to_array()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlaps_of_two_boxes() {
        let a = BoxPx::new(0.0, 0.0, 10.0, 10.0);
        let b = BoxPx::new(5.0, 0.0, 15.0, 20.0);
        assert_eq!(a.intersection(&b), 50.0);
        assert!((a.iou(&b) - 50.0 / 250.0).abs() < 1e-12);
        assert_eq!(a.coverage_by(&b), 0.5);
        assert_eq!(a.column_overlap(&b), 0.5);
        assert_eq!(a.union_span(&b), BoxPx::new(0.0, 0.0, 15.0, 20.0));
        let empty = BoxPx::new(3.0, 3.0, 3.0, 8.0);
        assert_eq!(
            (empty.area(), empty.iou(&empty), empty.coverage_by(&a)),
            (0.0, 0.0, 0.0)
        );
        assert_eq!(BoxPx::new(2.0, 2.0, 1.0, 1.0).area(), 0.0, "inverted");
    }

    #[test]
    fn coverage_by_a_union_counts_overlaps_once() {
        let b = BoxPx::new(0.0, 0.0, 10.0, 10.0);
        let left = BoxPx::new(-5.0, -5.0, 6.0, 20.0);
        let right = BoxPx::new(4.0, 0.0, 20.0, 5.0);
        // Left holds 60 of its 100 px²; right adds the 4 × 5 it alone covers.
        assert!((b.coverage_by_union(&[left, right]) - 0.8).abs() < 1e-12);
        assert_eq!(b.coverage_by_union(&[left]), b.coverage_by(&left));
        assert_eq!(b.coverage_by_union(&[left, left, b]), 1.0);
        assert_eq!(b.coverage_by_union(&[]), 0.0);
        let apart = BoxPx::new(0.0, 6.0, 10.0, 8.0);
        assert!((b.coverage_by_union(&[right, apart]) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn serialised_as_its_four_edges() {
        let b = BoxPx::new(1.0, 2.0, 3.5, 4.0);
        assert_eq!(serde_json::to_string(&b).unwrap(), "[1.0,2.0,3.5,4.0]");
        assert_eq!(b.scaled(2.0).to_array(), [2.0, 4.0, 7.0, 8.0]);
        assert!(b.contains(1.0, 4.0) && !b.contains(0.9, 3.0));
        assert_eq!((b.width(), b.height(), b.centre_x()), (2.5, 2.0, 2.25));
    }
}

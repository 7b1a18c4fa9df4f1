//! Image moments of a binary mask (seed 003, eq. 2–3): `m00`, `m10`, `m01` and the centroid
//! `x̄ = m10/m00`, `ȳ = m01/m00`, in continuous image coordinates (pixel `i` covers `[i, i+1)`,
//! so a single pixel at index `(i, j)` has its centroid at `(i + 0.5, j + 0.5)`).

use super::Plane;

/// The raw moments of the non-zero pixels of a mask, each pixel weighing 1.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Moments {
    /// Number of set pixels.
    pub m00: f64,
    /// Sum of their column coordinates (pixels).
    pub m10: f64,
    /// Sum of their row coordinates (pixels).
    pub m01: f64,
}

impl Moments {
    /// The moments of the non-zero pixels of `mask`: per row, the count and the sum of column
    /// indices in integers (exact), then the half-pixel offsets.
    #[must_use]
    pub fn of_mask(mask: &Plane) -> Self {
        let mut m = Self::default();
        for (y, row) in mask.data().chunks_exact(mask.width().max(1)).enumerate() {
            let (count, columns) = row_sums(row);
            let count = count as f64;
            m.m00 += count;
            m.m10 += columns as f64 + 0.5 * count;
            m.m01 += (y as f64 + 0.5) * count;
        }
        m
    }

    /// The centroid `(m10/m00, m01/m00)` (pixels), or `None` for an empty mask.
    #[must_use]
    pub fn centroid(&self) -> Option<(f64, f64)> {
        (self.m00 > 0.0).then(|| (self.m10 / self.m00, self.m01 / self.m00))
    }

    /// The centroid in pixel-index coordinates (pixel `(i, j)` at `(i, j)`, OpenCV's
    /// `m10/m00` of `moments`), or `None` for an empty mask.
    #[must_use]
    pub fn index_centroid(&self) -> Option<(f64, f64)> {
        self.centroid().map(|(x, y)| (x - 0.5, y - 0.5))
    }
}

/// Columns per block of [`row_sums`]: its u32 sums cannot overflow.
const BLOCK: usize = 4096;

/// The number of non-zero pixels of `row` and the sum of their column indices, in u32 blocks
/// that LLVM vectorises.
fn row_sums(row: &[u8]) -> (u64, u64) {
    let (mut count, mut columns) = (0u64, 0u64);
    for (b, block) in row.chunks(BLOCK).enumerate() {
        let (mut n, mut sum) = (0u32, 0u32);
        for (i, &v) in block.iter().enumerate() {
            let set = u32::from(v != 0);
            n += set;
            sum += i as u32 * set;
        }
        count += u64::from(n);
        columns += u64::from(sum) + (b * BLOCK) as u64 * u64::from(n);
    }
    (count, columns)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centroid_of_a_rectangle_and_of_nothing() {
        let mut mask = Plane::new(10, 6);
        for y in 1..4 {
            for x in 2..8 {
                mask.data_mut()[y * 10 + x] = 255;
            }
        }
        let m = Moments::of_mask(&mask);
        assert_eq!(m.m00, 18.0);
        assert_eq!(m.centroid(), Some((5.0, 2.5)));
        assert_eq!(Moments::of_mask(&Plane::new(3, 3)).centroid(), None);
        assert_eq!(m.index_centroid(), Some((4.5, 2.0)));
    }

    #[test]
    fn matches_the_pixel_by_pixel_sums() {
        let (w, h) = (9000, 3);
        let data: Vec<u8> = (0..w * h)
            .map(|i| u8::from(i % 7 == 0 || i % 11 == 3) * 255)
            .collect();
        let mask = Plane::from_vec(w, h, data).unwrap();
        let mut want = Moments::default();
        for y in 0..h {
            for x in 0..w {
                if mask.get(x, y) != 0 {
                    want.m00 += 1.0;
                    want.m10 += x as f64 + 0.5;
                    want.m01 += y as f64 + 0.5;
                }
            }
        }
        assert_eq!(Moments::of_mask(&mask), want);
    }
}

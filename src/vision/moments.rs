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
    /// The moments of the non-zero pixels of `mask`.
    #[must_use]
    pub fn of_mask(mask: &Plane) -> Self {
        let mut m = Self::default();
        for (y, row) in mask.data().chunks_exact(mask.width().max(1)).enumerate() {
            for (x, _) in row.iter().enumerate().filter(|(_, v)| **v != 0) {
                m.m00 += 1.0;
                m.m10 += x as f64 + 0.5;
                m.m01 += y as f64 + 0.5;
            }
        }
        m
    }

    /// The centroid `(m10/m00, m01/m00)` (pixels), or `None` for an empty mask.
    #[must_use]
    pub fn centroid(&self) -> Option<(f64, f64)> {
        (self.m00 > 0.0).then(|| (self.m10 / self.m00, self.m01 / self.m00))
    }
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
    }
}

//! Seed 003's classical detector: an HSV colour threshold → erosion then dilation (3×3) →
//! image moments → the centroid of a user-chosen coloured target (a marker, a door handle, the
//! target of the stereo method). Each stage is the same as OpenCV's `cvtColor(RGB2HSV)`,
//! `inRange`, `erode`, `dilate` and `moments`.

use crate::error::SightlineError;
use crate::vision::hsv::{mask_from_rgba, HsvRange};
use crate::vision::moments::Moments;
use crate::vision::morph::open_in_place;
use crate::vision::Plane;

/// The target found in a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Blob {
    /// Its centroid `(x, y)` (pixels, continuous coordinates: pixel `(i, j)` covers
    /// `[i, i + 1) × [j, j + 1)`).
    pub centroid_px: (f64, f64),
    /// How many pixels of the target's colour are left after the clean-up (pixels²).
    pub area_px2: f64,
}

/// Seed 003's detector for one frame size and one colour range; every buffer is allocated by
/// [`ColourDetector::new`]. The stages can also be run one by one (for benchmarks and
/// inspection): each reads what the one before wrote.
#[derive(Debug, Clone)]
pub struct ColourDetector {
    range: HsvRange,
    mask: Plane,
    scratch: Plane,
}

impl ColourDetector {
    /// A detector of `range`-coloured targets in `width × height` RGBA frames.
    #[must_use]
    pub fn new(width: usize, height: usize, range: HsvRange) -> Self {
        Self {
            range,
            mask: Plane::new(width, height),
            scratch: Plane::new(width, height),
        }
    }

    /// The target in an RGBA frame, or `None` when no pixel of its colour survives the clean-up.
    ///
    /// # Errors
    /// [`SightlineError::FrameSizeMismatch`] when `rgba` is not the detector's frame size.
    pub fn detect(&mut self, rgba: &[u8]) -> Result<Option<Blob>, SightlineError> {
        self.mask_stage(rgba)?;
        self.open_stage()?;
        Ok(self.blob_stage())
    }

    /// Stage 1: 255 where the pixel's HSV lies in the range, 0 elsewhere.
    ///
    /// # Errors
    /// [`SightlineError::FrameSizeMismatch`] when `rgba` is not the detector's frame size.
    pub fn mask_stage(&mut self, rgba: &[u8]) -> Result<(), SightlineError> {
        mask_from_rgba(rgba, &self.range, &mut self.mask)
    }

    /// Stage 2: one 3×3 erosion then one dilation of the mask (idempotent).
    ///
    /// # Errors
    /// None in practice: the planes are made the same size.
    pub fn open_stage(&mut self) -> Result<(), SightlineError> {
        open_in_place(&mut self.mask, &mut self.scratch, 1)
    }

    /// Stage 3: the moments of the mask.
    #[must_use]
    pub fn moments_stage(&self) -> Moments {
        Moments::of_mask(&self.mask)
    }

    /// Stage 3 as a [`Blob`]: `None` for an empty mask.
    #[must_use]
    pub fn blob_stage(&self) -> Option<Blob> {
        let m = self.moments_stage();
        m.centroid().map(|centroid_px| Blob {
            centroid_px,
            area_px2: m.m00,
        })
    }

    /// The colour range looked for.
    #[must_use]
    pub fn range(&self) -> &HsvRange {
        &self.range
    }

    /// The mask of the last frame (255 on the target's colour).
    #[must_use]
    pub fn mask(&self) -> &Plane {
        &self.mask
    }

    /// The mask, writable: for a caller that thresholds an HSV image itself.
    pub fn mask_mut(&mut self) -> &mut Plane {
        &mut self.mask
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A green RGBA frame with a red disc of radius `r` at `(cx, cy)` and red specks.
    fn frame(w: usize, h: usize, (cx, cy, r): (f64, f64, f64)) -> Vec<u8> {
        let mut rgba = Vec::with_capacity(w * h * 4);
        for y in 0..h {
            for x in 0..w {
                let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
                let disc = (px - cx).hypot(py - cy) <= r;
                let speck = (x * 7 + y * 13) % 97 == 0;
                let rgb = if disc || speck {
                    [210, 30, 40]
                } else {
                    [40, 160, 60]
                };
                rgba.extend_from_slice(&[rgb[0], rgb[1], rgb[2], 255]);
            }
        }
        rgba
    }

    #[test]
    fn finds_the_centre_of_a_red_disc_among_specks() {
        let (w, h) = (120, 90);
        let mut detector = ColourDetector::new(w, h, HsvRange::RED);
        let blob = detector
            .detect(&frame(w, h, (70.0, 40.0, 12.0)))
            .unwrap()
            .unwrap();
        let (x, y) = blob.centroid_px;
        assert!((x - 70.0).abs() < 0.3 && (y - 40.0).abs() < 0.3, "{x},{y}");
        let disc = std::f64::consts::PI * 144.0;
        assert!(
            (blob.area_px2 / disc - 1.0).abs() < 0.1,
            "{}",
            blob.area_px2
        );
        // The opening is idempotent: running it again changes nothing.
        let before = detector.mask().clone();
        detector.open_stage().unwrap();
        assert_eq!(detector.mask(), &before);
    }

    #[test]
    fn no_colour_no_blob_and_sizes_are_checked() {
        let mut detector = ColourDetector::new(8, 8, HsvRange::RED);
        assert_eq!(detector.detect(&[128; 8 * 8 * 4]).unwrap(), None);
        assert!(detector.detect(&[0; 12]).is_err());
        assert_eq!(detector.range(), &HsvRange::RED);
    }
}

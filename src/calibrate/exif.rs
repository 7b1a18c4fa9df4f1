//! Focal length from a photo's EXIF `FocalLengthIn35mmFilm` (tag 0xA405, millimetres).
//!
//! CIPA DC-008 (Exif 2.3) defines the 35 mm-equivalent focal length by the **diagonal**: the lens
//! that gives the same diagonal angle of view on a 36 × 24 mm frame (diagonal 43.27 mm). So
//! `f_px = f35 / 43.27 × √(W² + H²)`. For the iPhone 8 Plus original in shared/data (28 mm,
//! 4032 × 3024) that is 3261.3 px, 0.5 % from OpenCV's chessboard 3278.7 px; reading it across the
//! width instead (`f35 / 36 × W`) would give 3136 px, 4.4 % off.
//!
//! The result is the photo's field of view. A video stream is often a crop of the sensor (16:9
//! from 4:3, or electronic stabilisation's margin), and then the photo's focal length does not
//! carry over: [`stream_fit`] says when the stream's shape shows a crop.

use serde::Serialize;

use super::{check, CalibrationError};
use crate::camera::{CameraIntrinsics, FULL_FRAME_DIAGONAL_MM, GIVEN_FOCAL_REL_SIGMA};

/// Intrinsics from a 35 mm-equivalent focal length `focal_35mm_mm` (millimetres) of a photo
/// `width_px × height_px` (its full stored size, after any EXIF rotation: the diagonal is the same).
///
/// The relative SD is [`GIVEN_FOCAL_REL_SIGMA`], or more when the integer rounding of the tag
/// (±0.5 mm) is larger.
///
/// # Errors
/// [`CalibrationError::InvalidInput`] unless `8 ≤ focal_35mm_mm ≤ 1000` (0 means "unknown" in
/// EXIF) and the size is valid.
pub fn intrinsics_from_35mm_equivalent(
    focal_35mm_mm: f64,
    width_px: u32,
    height_px: u32,
) -> Result<CameraIntrinsics, CalibrationError> {
    let f35 = check(
        "focal_35mm_mm",
        focal_35mm_mm,
        8.0,
        1000.0,
        "an equivalent focal length of 8–1000 mm",
    )?;
    let diagonal_px = f64::from(width_px).hypot(f64::from(height_px));
    let focal_px = f35 / FULL_FRAME_DIAGONAL_MM * diagonal_px;
    let mut intrinsics = CameraIntrinsics::from_focal_px(focal_px, width_px, height_px, true)?;
    // Rounding to whole millimetres: uniform ±0.5 mm, SD 0.29 mm.
    intrinsics.focal_rel_sigma = GIVEN_FOCAL_REL_SIGMA.max(0.29 / f35);
    Ok(intrinsics)
}

/// Whether a photo's focal length carries over to a video stream of another size.
#[must_use]
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "fit", rename_all = "snake_case")]
pub enum StreamFit {
    /// The stream has the photo's shape: taken as the same field of view, scaled (`f' = f·W'/W`).
    /// Stabilisation or zoom crops cannot be seen from the size: validate with a known-width shot.
    SameShape,
    /// The stream has another shape (e.g. 16:9 from a 4:3 photo): it is a crop of the sensor
    /// whose field of view the photo does not tell. The EXIF shortcut does not apply; calibrate
    /// with a known-width shot or a chessboard in the stream itself.
    Cropped {
        /// Long over short side of the photo (dimensionless).
        photo_aspect: f64,
        /// Long over short side of the stream (dimensionless).
        stream_aspect: f64,
    },
}

/// Aspect ratios closer than this (relative) are the same shape: 1008 × 756 and 4032 × 3024 are,
/// 1920 × 1080 and 1440 × 1080 are not.
const SAME_ASPECT_TOLERANCE: f64 = 0.01;

/// Compares the photo's shape with the stream's (all pixels; orientation does not matter).
pub fn stream_fit(
    photo_w_px: u32,
    photo_h_px: u32,
    stream_w_px: u32,
    stream_h_px: u32,
) -> StreamFit {
    let aspect = |w: u32, h: u32| {
        let (w, h) = (f64::from(w), f64::from(h));
        w.max(h) / w.min(h).max(1.0)
    };
    let (photo_aspect, stream_aspect) = (
        aspect(photo_w_px, photo_h_px),
        aspect(stream_w_px, stream_h_px),
    );
    if (stream_aspect / photo_aspect - 1.0).abs() <= SAME_ASPECT_TOLERANCE {
        StreamFit::SameShape
    } else {
        StreamFit::Cropped {
            photo_aspect,
            stream_aspect,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::CameraModel;

    #[test]
    fn iphone_8_plus_28mm_equivalent_is_the_diagonal_convention() {
        let i = intrinsics_from_35mm_equivalent(28.0, 4032, 3024).unwrap();
        let full = CameraModel::new(&i, 4032, 3024).unwrap();
        assert!((full.focal_px - 3261.3).abs() < 0.1, "{}", full.focal_px);
        assert!((full.focal_px / 3278.7 - 1.0).abs() < 0.01);
        // Across the width it would be 4.4 % off.
        assert!((28.0 / 36.0 * 4032.0 / 3278.7 - 1.0_f64).abs() > 0.04);
        // Scaled to the calibration images' 1008×756: a quarter.
        let quarter = CameraModel::new(&i, 1008, 756).unwrap();
        assert!((quarter.focal_px - full.focal_px / 4.0).abs() < 1e-9);
        assert!(i.calibrated);
        assert!(intrinsics_from_35mm_equivalent(0.0, 4032, 3024).is_err());
        assert!(intrinsics_from_35mm_equivalent(28.0, 0, 3024).is_err());
    }

    #[test]
    fn a_wider_stream_is_a_crop() {
        assert_eq!(stream_fit(4032, 3024, 1008, 756), StreamFit::SameShape);
        assert_eq!(stream_fit(4032, 3024, 480, 640), StreamFit::SameShape);
        assert!(matches!(
            stream_fit(4032, 3024, 1920, 1080),
            StreamFit::Cropped { .. }
        ));
    }
}

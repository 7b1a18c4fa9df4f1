//! Seed 000's one-shot "pixel constant" calibration, with the arithmetic done right.
//!
//! Amin et al. write `D = B·f/(d·p)` (their eq. 3) with the focal length `f` in centimetres and a
//! "pixel constant" `p` (cm/pixel) fitted once from a shot at a known distance. Since `f/p` has
//! the unit of pixels, it is simply the focal length in pixels, and eq. 3 is the plain
//! `D = B·f_px/d` (eq. 2); `p` differs between resolutions only because `f_px` does (REFERENCE.md,
//! "Focal length scales with resolution"). Their worked example is inconsistent: the first
//! iteration's `p` is right, but the second (`B = 10 cm`, the same `d = 1863.50 px`) gives
//! 16.93 cm, not the printed 30.12 cm, which needs `d ≈ 1047.65 px` (see the tests).

use crate::methods::{positive, NotApplicable};

/// The pixel constant (cm/pixel; any length unit per pixel, the same as `focal`) that makes a
/// disparity `disparity_px` read the known distance: `p = B·f/(D·d)`.
///
/// # Errors
/// [`NotApplicable::InvalidInput`] unless every input is finite and positive.
pub fn pixel_constant(
    known_distance: f64,
    baseline: f64,
    focal: f64,
    disparity_px: f64,
) -> Result<f64, NotApplicable> {
    Ok(positive(baseline)? * positive(focal)?
        / (positive(known_distance)? * positive(disparity_px)?))
}

/// Seed 000's eq. 3, `D = B·f/(d·p)`: the distance in the unit of `baseline`.
///
/// # Errors
/// [`NotApplicable::InvalidInput`] unless every input is finite and positive.
pub fn distance_with_pixel_constant(
    baseline: f64,
    focal: f64,
    disparity_px: f64,
    pixel_constant: f64,
) -> Result<f64, NotApplicable> {
    Ok(positive(baseline)? * positive(focal)?
        / (positive(disparity_px)? * positive(pixel_constant)?))
}

/// The focal length in pixels that a pixel constant stands for: `f_px = f / p`.
///
/// # Errors
/// [`NotApplicable::InvalidInput`] unless both are finite and positive.
pub fn focal_px_from_pixel_constant(focal: f64, pixel_constant: f64) -> Result<f64, NotApplicable> {
    Ok(positive(focal)? / positive(pixel_constant)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::methods::stereo::StereoRig;

    /// Seed 000's Samsung Galaxy A50: f = 3.93 mm = 0.393 cm at 3024×4032.
    const FOCAL_CM: f64 = 0.393;

    #[test]
    fn first_iteration_is_right() {
        // 50.80 cm, B = 30 cm, d = 1863.50 px → p = 1.24543393707e-4 cm/px.
        let p = pixel_constant(50.80, 30.0, FOCAL_CM, 1863.50).unwrap();
        assert!((p - 1.245_433_937_07e-4).abs() < 1e-14, "{p}");
        let back = distance_with_pixel_constant(30.0, FOCAL_CM, 1863.50, p).unwrap();
        assert!((back - 50.80).abs() < 1e-9);
    }

    #[test]
    fn second_iteration_as_printed_is_inconsistent() {
        let p = pixel_constant(50.80, 30.0, FOCAL_CM, 1863.50).unwrap();
        // The printed iteration 2: B = 10 cm with the same disparity.
        let d = distance_with_pixel_constant(10.0, FOCAL_CM, 1863.50, p).unwrap();
        assert!((d - 16.93).abs() < 0.005, "{d}");
        assert!((d - 30.12).abs() > 13.0, "not the printed 30.12 cm");
        // 30.12 cm needs a disparity of about 1047.65 px.
        let needed = 10.0 * FOCAL_CM / (30.12 * p);
        assert!((needed - 1047.65).abs() < 0.05, "{needed}");
        assert!(
            (distance_with_pixel_constant(10.0, FOCAL_CM, needed, p).unwrap() - 30.12).abs() < 1e-9
        );
    }

    #[test]
    fn focal_over_pixel_constant_is_the_focal_length_in_pixels() {
        let p = pixel_constant(50.80, 30.0, FOCAL_CM, 1863.50).unwrap();
        let f_px = focal_px_from_pixel_constant(FOCAL_CM, p).unwrap();
        // 0.393 / 1.24543e-4 ≈ 3155.6 px, a 26–27 mm-equivalent lens on a 4032 px long side.
        assert!((f_px - 3155.56).abs() < 0.05, "{f_px}");
        // Eq. 3 with p is eq. 2 with f_px, for any baseline and disparity.
        let rig = StereoRig::new(f_px, 0.30, 0.0).unwrap();
        for (b_cm, d_px) in [(30.0, 1863.5), (10.0, 1047.65), (5.0, 400.0)] {
            let with_p = distance_with_pixel_constant(b_cm, FOCAL_CM, d_px, p).unwrap();
            let rig = StereoRig {
                baseline_m: b_cm / 100.0,
                ..rig
            };
            let plain = rig.estimate(d_px).unwrap().distance_m * 100.0;
            assert!((with_p - plain).abs() < 1e-9, "{with_p} vs {plain}");
        }
        assert!(pixel_constant(0.0, 30.0, FOCAL_CM, 1863.5).is_err());
        assert!(focal_px_from_pixel_constant(FOCAL_CM, f64::NAN).is_err());
    }

    #[test]
    fn constants_at_two_resolutions_are_one_camera() {
        // Table 1's two constants, 1.24543e-4 at 3024 px wide and 8.14338e-4 at 453 px wide,
        // give focal lengths in the ratio of the widths (to 2 %).
        let full = focal_px_from_pixel_constant(FOCAL_CM, 1.24543e-4).unwrap();
        let small = focal_px_from_pixel_constant(FOCAL_CM, 8.14338e-4).unwrap();
        assert!(((full / small) / (3024.0 / 453.0) - 1.0).abs() < 0.025);
    }
}

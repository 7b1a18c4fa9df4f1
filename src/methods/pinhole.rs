//! Pinhole known width or height (seed 001, REFERENCE.md §3): `D = W · f / w` for an object of
//! real size `W` (metres) spanning `w` pixels, focal length `f` in pixels; calibration inverts it,
//! `f = w · D / W`.

use crate::camera::CameraModel;
use crate::methods::{self, positive, Method, MethodResult, NotApplicable};

/// `D = W · f / w` (metres) with `σ_D = D · √((σ_W/W)² + (σ_w/w)² + (σ_f/f)²)`, the focal length's
/// relative SD taken from the camera model.
pub fn estimate_known_size(
    camera: &CameraModel,
    size_m: f64,
    size_sigma_m: f64,
    extent_px: f64,
    extent_sigma_px: f64,
) -> MethodResult {
    let size = positive(size_m)?;
    let extent = positive(extent_px)?;
    if !size_sigma_m.is_finite() || !extent_sigma_px.is_finite() {
        return Err(NotApplicable::InvalidInput);
    }
    let distance = size * camera.focal_px / extent;
    let relative = (size_sigma_m / size)
        .hypot(extent_sigma_px / extent)
        .hypot(camera.focal_rel_sigma);
    methods::estimate(distance, distance * relative, Method::Pinhole)
        .map(|e| e.sharing_size_prior(size_sigma_m / size))
}

/// The focal length (pixels) that makes an object of real size `size_m` at `distance_m` span
/// `extent_px` pixels: `f = w · D / W` (one calibration shot).
///
/// # Errors
/// [`NotApplicable::InvalidInput`] unless all three are finite and positive.
pub fn focal_px_from_shot(
    extent_px: f64,
    distance_m: f64,
    size_m: f64,
) -> Result<f64, NotApplicable> {
    Ok(positive(extent_px)? * positive(distance_m)? / positive(size_m)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::CameraIntrinsics;

    #[test]
    fn calibrate_then_measure_round_trip() {
        // Seed 001's final focal length, 1112.58 px: a 3 in (0.0762 m) object at 6 ft (1.8288 m).
        let w = 0.0762 * 1112.58 / 1.8288;
        let f = focal_px_from_shot(w, 1.8288, 0.0762).unwrap();
        assert!((f - 1112.58).abs() < 1e-9);
        let cam = CameraModel::new(
            &CameraIntrinsics::from_focal_px(f, 1920, 1080, true).unwrap(),
            1920,
            1080,
        )
        .unwrap();
        let e = estimate_known_size(&cam, 0.0762, 0.0, w, 0.0).unwrap();
        assert!((e.distance_m - 1.8288).abs() < 1e-9);
        // The same camera at half the resolution: half the pixels, the same distance.
        let half = cam.scaled_to(960, 540).unwrap();
        assert!(
            (estimate_known_size(&half, 0.0762, 0.0, w / 2.0, 0.0)
                .unwrap()
                .distance_m
                - 1.8288)
                .abs()
                < 1e-9
        );
    }

    #[test]
    fn error_model_and_bad_input() {
        let cam = CameraModel::new(
            &CameraIntrinsics::from_focal_px(1000.0, 1000, 1000, true).unwrap(),
            1000,
            1000,
        )
        .unwrap();
        // An ID-1 card (85.60 mm) 100 px wide at f = 1000 px: 0.856 m; 2 px error and 2 % focal SD.
        let e = estimate_known_size(&cam, 0.0856, 0.0, 100.0, 2.0).unwrap();
        assert!((e.distance_m - 0.856).abs() < 1e-12);
        assert!((e.sigma_m / e.distance_m - 0.02f64.hypot(0.02)).abs() < 1e-12);
        for (s, w) in [
            (0.0, 10.0),
            (0.1, 0.0),
            (f64::NAN, 10.0),
            (0.1, f64::INFINITY),
            (-1.0, 10.0),
        ] {
            assert_eq!(
                estimate_known_size(&cam, s, 0.0, w, 0.0),
                Err(NotApplicable::InvalidInput)
            );
        }
        assert_eq!(
            estimate_known_size(&cam, 10.0, 0.0, 0.1, 0.0),
            Err(NotApplicable::BeyondRange)
        );
    }
}

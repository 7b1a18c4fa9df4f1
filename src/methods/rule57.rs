//! Rule of 57 (seed 002 §3.4, REFERENCE.md §2): an object of real size `S` subtending `θ` is at
//! `D = S · 57 / θ_deg` (the published form; 57.3 ≈ 180/π) or exactly `D = S / (2 · tan(θ/2))`.
//!
//! The angle comes from an image extent through the camera model, or from the pitch change of a
//! sweep of the phone from the object's bottom to its top.

use crate::camera::CameraModel;
use crate::methods::{estimate, positive, Method, MethodResult, NotApplicable};

/// The seed's form: `D = S · 57 / θ_deg` (metres, for `size_m` in metres and `angle_deg` in degrees).
///
/// # Errors
/// [`NotApplicable::InvalidInput`] for a size or angle that is not finite and positive.
pub fn distance_published(size_m: f64, angle_deg: f64) -> Result<f64, NotApplicable> {
    Ok(positive(size_m)? * 57.0 / positive(angle_deg)?)
}

/// The exact form: `D = S / (2 · tan(θ/2))` (metres, for `angle_rad` in radians, below π).
///
/// # Errors
/// [`NotApplicable::InvalidInput`] for a size or angle that is not finite and positive, or `θ ≥ π`.
pub fn distance_exact(size_m: f64, angle_rad: f64) -> Result<f64, NotApplicable> {
    let angle = positive(angle_rad)?;
    if angle >= std::f64::consts::PI {
        return Err(NotApplicable::InvalidInput);
    }
    Ok(positive(size_m)? / (2.0 * (angle / 2.0).tan()))
}

/// The angle subtended by the image rows `top_px..bottom_px` (radians):
/// `atan((bottom − cy)/f) − atan((top − cy)/f)`.
#[must_use]
pub fn angle_from_rows(camera: &CameraModel, top_px: f64, bottom_px: f64) -> f64 {
    camera.row_angle_rad(bottom_px) - camera.row_angle_rad(top_px)
}

/// The angle subtended by the image columns `left_px..right_px` (radians).
#[must_use]
pub fn angle_from_columns(camera: &CameraModel, left_px: f64, right_px: f64) -> f64 {
    camera.column_angle_rad(right_px) - camera.column_angle_rad(left_px)
}

/// The angle swept by the optical axis from the object's bottom to its top (radians), from the
/// pitch (radians below the horizontal) measured at each end of the sweep.
#[must_use]
pub fn angle_from_pitch_sweep(pitch_at_bottom_rad: f64, pitch_at_top_rad: f64) -> f64 {
    (pitch_at_bottom_rad - pitch_at_top_rad).abs()
}

/// An exact-form estimate with its uncertainty:
/// `σ_D² = (D·σ_S/S)² + (S·σ_θ / (4·sin²(θ/2)))²`.
pub fn estimate_exact(
    size_m: f64,
    size_sigma_m: f64,
    angle_rad: f64,
    angle_sigma_rad: f64,
) -> MethodResult {
    let distance = distance_exact(size_m, angle_rad)?;
    if !size_sigma_m.is_finite() || !angle_sigma_rad.is_finite() {
        return Err(NotApplicable::InvalidInput);
    }
    let half_sin = (angle_rad / 2.0).sin();
    let from_size = distance * size_sigma_m / size_m;
    let from_angle = size_m * angle_sigma_rad / (4.0 * half_sin * half_sin);
    estimate(distance, from_size.hypot(from_angle), Method::Rule57)
        .map(|e| e.sharing_size_prior(size_sigma_m / size_m))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::CameraIntrinsics;

    #[test]
    fn published_and_exact_forms_agree_for_small_angles() {
        // A 0.5 m object at 5 m subtends 5.725°.
        let theta = 2.0 * (0.25f64 / 5.0).atan();
        assert!((distance_exact(0.5, theta).unwrap() - 5.0).abs() < 1e-12);
        let published = distance_published(0.5, theta.to_degrees()).unwrap();
        // 57 instead of 57.2958: 0.5 % short, plus the small-angle approximation.
        assert!((published / 5.0 - 0.9948).abs() < 1e-3, "{published}");
        // Large angles: the published form drifts (1 m at 1 m subtends 53.1°).
        let big = 2.0 * 0.5f64.atan();
        assert!((distance_exact(1.0, big).unwrap() - 1.0).abs() < 1e-12);
        assert!((distance_published(1.0, big.to_degrees()).unwrap() - 1.073).abs() < 1e-3);
    }

    #[test]
    fn round_trip_through_an_image_extent() {
        let cam = CameraModel::new(
            &CameraIntrinsics::from_focal_px(800.0, 1280, 720, true).unwrap(),
            1280,
            720,
        )
        .unwrap();
        // A 1.75 m person centred on the optical axis at 4 m.
        let half = 0.875 / 4.0;
        let (top, bottom) = (cam.cy_px - 800.0 * half, cam.cy_px + 800.0 * half);
        let angle = angle_from_rows(&cam, top, bottom);
        assert!((distance_exact(1.75, angle).unwrap() - 4.0).abs() < 1e-9);
        let across = angle_from_columns(&cam, cam.cx_px - 800.0 * half, cam.cx_px + 800.0 * half);
        assert!((across - angle).abs() < 1e-12);
    }

    #[test]
    fn round_trip_through_a_pitch_sweep() {
        // Camera at 1.4 m, a 1 m tall box at 3 m: pitch to its foot and to its top.
        let to_foot = (1.4f64 / 3.0).atan();
        let to_top = (0.4f64 / 3.0).atan();
        let angle = angle_from_pitch_sweep(to_foot, to_top);
        // The object is not centred on the sweep's bisector, so the exact form is an approximation.
        let d = distance_exact(1.0, angle).unwrap();
        assert!((d - 3.0).abs() / 3.0 < 0.15, "{d}");
        assert_eq!(angle_from_pitch_sweep(to_top, to_foot), angle);
    }

    #[test]
    fn uncertainty_and_bad_input() {
        let e = estimate_exact(0.5, 0.05, 0.1, 0.0).unwrap();
        assert!((e.sigma_m / e.distance_m - 0.1).abs() < 1e-9);
        let e = estimate_exact(0.5, 0.0, 0.1, 0.001).unwrap();
        assert!(e.sigma_m > 0.0);
        for (s, a) in [
            (0.0, 0.1),
            (0.5, 0.0),
            (f64::NAN, 0.1),
            (0.5, f64::INFINITY),
            (0.5, 4.0),
        ] {
            assert_eq!(
                estimate_exact(s, 0.01, a, 0.001),
                Err(NotApplicable::InvalidInput),
                "{s} {a}"
            );
        }
        assert_eq!(
            distance_published(1.0, -3.0),
            Err(NotApplicable::InvalidInput)
        );
    }
}

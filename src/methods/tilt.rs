//! Tilt angle / ground plane (seed 002 §3.2, REFERENCE.md §1).
//!
//! A camera at height `h` above a flat floor sees an object's foot point along a ray at angle `a`
//! from the vertical: `d = h · tan a`. For an image point, the ray comes from the camera model and
//! the pose, so pitch, the row's offset from the optical axis and roll all enter; the angle below
//! the horizontal is `α = π/2 − a` and `d = h / tan α`. Error model: `∂d/∂a = h · sec² a`.

use crate::camera::CameraModel;
use crate::methods::{estimate, positive, Method, MethodResult, NotApplicable};
use crate::pose::{angle_below_horizontal, Pose};

/// The uncertainties of the tilt method's inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TiltNoise {
    /// SD of the orientation sensor's pitch (radians).
    pub pitch_sigma_rad: f64,
    /// SD of the camera height (metres).
    pub height_sigma_m: f64,
    /// SD of the foot point's image row (pixels).
    pub row_sigma_px: f64,
}

/// `d = h · tan a` for a ray at `a_rad` from the vertical, with `σ_d = h · sec² a · σ_a`.
///
/// Returns [`NotApplicable::AtOrAboveHorizon`] when `a ≥ 90°` (the ray never meets the floor).
pub fn estimate_from_vertical_angle(height_m: f64, a_rad: f64, a_sigma_rad: f64) -> MethodResult {
    let h = positive(height_m)?;
    if !a_rad.is_finite() || a_rad < 0.0 || !a_sigma_rad.is_finite() {
        return Err(NotApplicable::InvalidInput);
    }
    if a_rad >= std::f64::consts::FRAC_PI_2 {
        return Err(NotApplicable::AtOrAboveHorizon);
    }
    let sec = 1.0 / a_rad.cos();
    estimate(
        h * a_rad.tan(),
        h * sec * sec * a_sigma_rad.abs(),
        Method::Tilt,
    )
}

/// The floor distance of the foot point seen at image point `(u_px, v_px)`: horizontal distance
/// from the camera to where that pixel's ray meets the floor `height_m` below the camera.
///
/// The uncertainty combines the pitch sensor's noise, the row's uncertainty (`σ_row · cos²φ / f`
/// radians) and the camera height's (`d · σ_h / h`).
pub fn estimate_at_pixel(
    camera: &CameraModel,
    pose: &Pose,
    height_m: f64,
    noise: &TiltNoise,
    u_px: f64,
    v_px: f64,
) -> MethodResult {
    if !u_px.is_finite() || !v_px.is_finite() {
        return Err(NotApplicable::InvalidInput);
    }
    let ray = camera.ray(u_px, v_px);
    let alpha = angle_below_horizontal(pose.to_world(ray));
    if alpha <= 0.0 {
        return Err(NotApplicable::AtOrAboveHorizon);
    }
    let row_angle = camera.row_angle_rad(v_px);
    let row_sigma_rad = noise.row_sigma_px * row_angle.cos().powi(2) / camera.focal_px;
    let angle_sigma = noise.pitch_sigma_rad.hypot(row_sigma_rad);
    let from_angle =
        estimate_from_vertical_angle(height_m, std::f64::consts::FRAC_PI_2 - alpha, angle_sigma)?;
    let height_part = from_angle.distance_m * noise.height_sigma_m / height_m;
    estimate(
        from_angle.distance_m,
        from_angle.sigma_m.hypot(height_part),
        Method::Tilt,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::CameraIntrinsics;

    const ONE_DEGREE: f64 = std::f64::consts::PI / 180.0;

    #[test]
    fn reference_figures_at_1_4_m() {
        let two = estimate_from_vertical_angle(1.4, 55.008f64.to_radians(), ONE_DEGREE).unwrap();
        assert!((two.distance_m - 2.0).abs() < 1e-3, "{}", two.distance_m);
        assert!((two.sigma_m - 0.074).abs() < 5e-4, "{}", two.sigma_m);
        let five = estimate_from_vertical_angle(1.4, 74.358f64.to_radians(), ONE_DEGREE).unwrap();
        assert!((five.distance_m - 5.0).abs() < 1e-3, "{}", five.distance_m);
        assert!((five.sigma_m - 0.336).abs() < 5e-4, "{}", five.sigma_m);
    }

    #[test]
    fn at_or_above_the_horizon_is_out_of_range() {
        let r = estimate_from_vertical_angle(1.4, std::f64::consts::FRAC_PI_2, ONE_DEGREE);
        assert_eq!(r, Err(NotApplicable::AtOrAboveHorizon));
        assert_eq!(
            estimate_from_vertical_angle(1.4, 2.0, ONE_DEGREE),
            Err(NotApplicable::AtOrAboveHorizon)
        );
        // Grazing the horizon: finite but beyond any useful range.
        let r = estimate_from_vertical_angle(1.4, std::f64::consts::FRAC_PI_2 - 1e-9, ONE_DEGREE);
        assert_eq!(r, Err(NotApplicable::BeyondRange));
        for bad in [f64::NAN, f64::INFINITY, -0.1] {
            assert_eq!(
                estimate_from_vertical_angle(1.4, bad, ONE_DEGREE),
                Err(NotApplicable::InvalidInput)
            );
        }
        assert_eq!(
            estimate_from_vertical_angle(0.0, 1.0, ONE_DEGREE),
            Err(NotApplicable::InvalidInput)
        );
    }

    fn camera() -> CameraModel {
        CameraModel::new(
            &CameraIntrinsics::from_focal_px(500.0, 640, 480, true).unwrap(),
            640,
            480,
        )
        .unwrap()
    }

    const EXACT: TiltNoise = TiltNoise {
        pitch_sigma_rad: ONE_DEGREE,
        height_sigma_m: 0.0,
        row_sigma_px: 0.0,
    };

    #[test]
    fn any_row_through_the_camera_model() {
        let cam = camera();
        // Pitch 20°, a foot point 15.008° further down: 55.008° from the vertical... i.e. α = 34.992°.
        let pose = Pose::from_pitch_roll(20f64.to_radians(), 0.0);
        let v = cam.cy_px + cam.focal_px * (34.992f64 - 20.0).to_radians().tan();
        let e = estimate_at_pixel(&cam, &pose, 1.4, &EXACT, cam.cx_px, v).unwrap();
        assert!((e.distance_m - 2.0).abs() < 1e-3, "{}", e.distance_m);
        assert!((e.sigma_m - 0.074).abs() < 5e-4);
        // The horizon row and above: out of range.
        let horizon = pose.horizon_row(&cam, cam.cx_px).unwrap();
        let above = estimate_at_pixel(&cam, &pose, 1.4, &EXACT, cam.cx_px, horizon - 1.0);
        assert_eq!(above, Err(NotApplicable::AtOrAboveHorizon));
    }

    #[test]
    fn roll_is_taken_into_account_off_centre() {
        // A floor point 2 m ahead and 0.8 m left, seen by a camera rolled by 15°: project it and
        // recover its horizontal distance √(2² + 0.8²).
        let cam = camera();
        let pose = Pose::from_pitch_roll(30f64.to_radians(), 15f64.to_radians());
        let world = glam::DVec3::new(-0.8, 2.0, -1.4);
        let (u, v) = cam.project(pose.camera_to_world.inverse() * world).unwrap();
        let e = estimate_at_pixel(&cam, &pose, 1.4, &EXACT, u, v).unwrap();
        assert!(
            (e.distance_m - 2.0f64.hypot(0.8)).abs() < 1e-9,
            "{}",
            e.distance_m
        );
        // Ignoring the roll (same pitch, no roll) gets it wrong.
        let flat = Pose::from_pitch_roll(30f64.to_radians(), 0.0);
        let wrong = estimate_at_pixel(&cam, &flat, 1.4, &EXACT, u, v).unwrap();
        assert!((wrong.distance_m - e.distance_m).abs() > 0.1);
    }

    #[test]
    fn height_and_row_noise_add_up() {
        let cam = camera();
        let pose = Pose::from_pitch_roll(35f64.to_radians(), 0.0);
        let noisy = TiltNoise {
            pitch_sigma_rad: ONE_DEGREE,
            height_sigma_m: 0.05,
            row_sigma_px: 2.0,
        };
        let a = estimate_at_pixel(&cam, &pose, 1.4, &EXACT, 320.0, 240.0).unwrap();
        let b = estimate_at_pixel(&cam, &pose, 1.4, &noisy, 320.0, 240.0).unwrap();
        assert_eq!(a.distance_m, b.distance_m);
        let height_part = 0.05 * a.distance_m / 1.4;
        assert!(b.sigma_m.powi(2) > a.sigma_m.powi(2) + height_part.powi(2));
    }
}

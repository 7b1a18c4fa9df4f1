//! The camera model every method goes through (REFERENCE.md, "Camera model").
//!
//! A pinhole camera with square pixels. Image coordinates are continuous pixels: the pixel with
//! index `(i, j)` covers `[i, i+1) × [j, j+1)`, so the centre of a `W×H` image is `(W/2, H/2)`.
//! Camera frame: `x` right, `y` down, `z` forward along the optical axis.
//!
//! The focal length is stored relative to the image's **longer side** ([`CameraIntrinsics`]), so
//! that one calibration serves every resolution of the same field of view and both portrait and
//! landscape frames: a 16:9 video stream cropped from a 4:3 sensor keeps the sensor's long side.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::error::{check_range, SightlineError};

/// Diagonal of the 35 mm film frame (36 × 24 mm), in millimetres.
pub const FULL_FRAME_DIAGONAL_MM: f64 = 43.27;
/// 35 mm-equivalent focal length of a typical phone main camera, in millimetres.
pub const DEFAULT_EQUIVALENT_FOCAL_MM: f64 = 26.0;
/// Diagonal of a 4:3 sensor over its long side (`√(1 + 0.75²)`), dimensionless.
const DIAGONAL_PER_LONG_SIDE_4_3: f64 = 1.25;

/// Resolution-independent intrinsics: what a calibration produces and settings store.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CameraIntrinsics {
    /// Focal length over the image's longer side (dimensionless): `f_px = focal_per_long_side × max(W, H)`.
    pub focal_per_long_side: f64,
    /// Principal point as fractions of the image width and height (`[0.5, 0.5]` is the centre).
    pub principal_point_rel: [f64; 2],
    /// True when the focal length was measured (calibration, EXIF), false for the default prior.
    pub calibrated: bool,
    /// Relative standard deviation of the focal length (dimensionless, e.g. 0.02 for 2 %).
    pub focal_rel_sigma: f64,
}

/// Relative SD of the default prior's focal length: phone main cameras span about 24–28 mm
/// equivalent, and video crops change the field of view further.
pub const PRIOR_FOCAL_REL_SIGMA: f64 = 0.10;
/// Relative SD assumed for a focal length that was given as a number or field of view.
pub const GIVEN_FOCAL_REL_SIGMA: f64 = 0.02;

/// A focal length the user stated (a setting or a link), as a number or as a field of view. It
/// counts as calibrated, with [`GIVEN_FOCAL_REL_SIGMA`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum StatedFocal {
    /// Focal length over the image's longer side (dimensionless).
    FocalPerLongSide(f64),
    /// Field of view across the image's longer side (degrees, 1–170).
    HfovDeg(f64),
}

impl StatedFocal {
    /// The intrinsics it states, principal point at the centre.
    ///
    /// # Errors
    /// [`SightlineError::InvalidConfig`] for a field of view out of range (a bad focal length is
    /// caught by [`CameraModel::new`]).
    pub fn intrinsics(self) -> Result<CameraIntrinsics, SightlineError> {
        match self {
            Self::HfovDeg(deg) => CameraIntrinsics::from_long_side_fov_deg(deg, true),
            Self::FocalPerLongSide(focal_per_long_side) => Ok(CameraIntrinsics {
                focal_per_long_side,
                principal_point_rel: [0.5, 0.5],
                calibrated: true,
                focal_rel_sigma: GIVEN_FOCAL_REL_SIGMA,
            }),
        }
    }
}

impl Default for CameraIntrinsics {
    fn default() -> Self {
        Self::phone_default()
    }
}

impl CameraIntrinsics {
    /// The uncalibrated prior: a 26 mm-equivalent lens on a 4:3 sensor,
    /// `f ≈ (26 / 43.27) × diagonal`, principal point at the centre.
    #[must_use]
    pub fn phone_default() -> Self {
        Self {
            focal_per_long_side: DEFAULT_EQUIVALENT_FOCAL_MM / FULL_FRAME_DIAGONAL_MM
                * DIAGONAL_PER_LONG_SIDE_4_3,
            principal_point_rel: [0.5, 0.5],
            calibrated: false,
            focal_rel_sigma: PRIOR_FOCAL_REL_SIGMA,
        }
    }

    /// Intrinsics for a field of view `hfov_deg` (degrees) across the image's longer side.
    ///
    /// # Errors
    /// [`SightlineError::InvalidConfig`] unless `1 ≤ hfov_deg ≤ 170`.
    pub fn from_long_side_fov_deg(hfov_deg: f64, calibrated: bool) -> Result<Self, SightlineError> {
        let fov = check_range(
            "hfov_deg",
            hfov_deg,
            1.0,
            170.0,
            "a field of view of 1–170 degrees",
        )?;
        Ok(Self {
            focal_per_long_side: 0.5 / (fov.to_radians() / 2.0).tan(),
            principal_point_rel: [0.5, 0.5],
            calibrated,
            focal_rel_sigma: GIVEN_FOCAL_REL_SIGMA,
        })
    }

    /// Intrinsics from a focal length `focal_px` (pixels) measured on a `width_px × height_px` image.
    ///
    /// # Errors
    /// [`SightlineError::InvalidConfig`] for a zero size or a focal length that is not positive and finite.
    pub fn from_focal_px(
        focal_px: f64,
        width_px: u32,
        height_px: u32,
        calibrated: bool,
    ) -> Result<Self, SightlineError> {
        let long = f64::from(check_size(width_px, height_px)?.0.max(height_px));
        let focal = check_range(
            "focal_px",
            focal_px,
            1e-3,
            1e6,
            "a focal length in pixels > 0",
        )?;
        Ok(Self {
            focal_per_long_side: focal / long,
            principal_point_rel: [0.5, 0.5],
            calibrated,
            focal_rel_sigma: GIVEN_FOCAL_REL_SIGMA,
        })
    }

    /// Field of view across the longer side (degrees).
    #[must_use]
    pub fn long_side_fov_deg(&self) -> f64 {
        (2.0 * (0.5 / self.focal_per_long_side).atan()).to_degrees()
    }

    /// Checks every field: the focal length gives a field of view of 1–170°, the principal
    /// point lies inside the image.
    ///
    /// # Errors
    /// [`SightlineError::InvalidConfig`] naming the first bad field.
    pub fn validate(&self) -> Result<(), SightlineError> {
        // 0.0454 and 57.3 are the focal lengths of 170° and 1° fields of view.
        check_range(
            "focal_per_long_side",
            self.focal_per_long_side,
            0.0437,
            57.3,
            "0.044–57.3 (FOV 1–170°)",
        )?;
        check_range(
            "focal_rel_sigma",
            self.focal_rel_sigma,
            0.0,
            1.0,
            "a relative SD in 0–1",
        )?;
        for value in self.principal_point_rel {
            check_range(
                "principal_point_rel",
                value,
                0.0,
                1.0,
                "fractions of the image size in 0–1",
            )?;
        }
        Ok(())
    }
}

/// The camera at one working resolution, in pixels.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CameraModel {
    /// Image width (pixels).
    pub width_px: u32,
    /// Image height (pixels).
    pub height_px: u32,
    /// Focal length (pixels).
    pub focal_px: f64,
    /// Principal point column (pixels).
    pub cx_px: f64,
    /// Principal point row (pixels, downwards).
    pub cy_px: f64,
    /// True when the focal length was measured, false for the default prior.
    pub calibrated: bool,
    /// Relative standard deviation of the focal length (dimensionless).
    pub focal_rel_sigma: f64,
}

impl CameraModel {
    /// The camera described by `intrinsics` producing `width_px × height_px` images.
    ///
    /// # Errors
    /// [`SightlineError::InvalidConfig`] for a zero or huge size or invalid intrinsics.
    pub fn new(
        intrinsics: &CameraIntrinsics,
        width_px: u32,
        height_px: u32,
    ) -> Result<Self, SightlineError> {
        intrinsics.validate()?;
        let (w, h) = check_size(width_px, height_px)?;
        let (w, h) = (f64::from(w), f64::from(h));
        Ok(Self {
            width_px,
            height_px,
            focal_px: intrinsics.focal_per_long_side * w.max(h),
            cx_px: intrinsics.principal_point_rel[0] * w,
            cy_px: intrinsics.principal_point_rel[1] * h,
            calibrated: intrinsics.calibrated,
            focal_rel_sigma: intrinsics.focal_rel_sigma,
        })
    }

    /// The same camera at another resolution of the same field of view: `f' = f · W'/W`.
    ///
    /// # Errors
    /// [`SightlineError::InvalidConfig`] for a zero or huge size.
    pub fn scaled_to(&self, width_px: u32, height_px: u32) -> Result<Self, SightlineError> {
        Self::new(&self.intrinsics(), width_px, height_px)
    }

    /// The resolution-independent intrinsics of this camera.
    #[must_use]
    pub fn intrinsics(&self) -> CameraIntrinsics {
        let (w, h) = (f64::from(self.width_px), f64::from(self.height_px));
        CameraIntrinsics {
            focal_per_long_side: self.focal_px / w.max(h),
            principal_point_rel: [self.cx_px / w, self.cy_px / h],
            calibrated: self.calibrated,
            focal_rel_sigma: self.focal_rel_sigma,
        }
    }

    /// The ray through image point `(u_px, v_px)` in the camera frame, with `z = 1`.
    #[must_use]
    pub fn ray(&self, u_px: f64, v_px: f64) -> DVec3 {
        DVec3::new(
            (u_px - self.cx_px) / self.focal_px,
            (v_px - self.cy_px) / self.focal_px,
            1.0,
        )
    }

    /// Angle of image row `v_px` below the optical axis (radians): `atan((v − cy) / f)`.
    #[must_use]
    pub fn row_angle_rad(&self, v_px: f64) -> f64 {
        ((v_px - self.cy_px) / self.focal_px).atan()
    }

    /// Angle of image column `u_px` right of the optical axis (radians): `atan((u − cx) / f)`.
    #[must_use]
    pub fn column_angle_rad(&self, u_px: f64) -> f64 {
        ((u_px - self.cx_px) / self.focal_px).atan()
    }

    /// The image point where a camera-frame direction lands, or `None` behind the camera.
    #[must_use]
    pub fn project(&self, dir: DVec3) -> Option<(f64, f64)> {
        (dir.z > 1e-9).then(|| {
            (
                self.cx_px + self.focal_px * dir.x / dir.z,
                self.cy_px + self.focal_px * dir.y / dir.z,
            )
        })
    }
}

/// Largest accepted image side (pixels): beyond any phone camera, small enough that sizes never overflow.
pub const MAX_SIDE_PX: u32 = 16_384;

/// Checks that both sides are in `1..=MAX_SIDE_PX`.
fn check_size(width_px: u32, height_px: u32) -> Result<(u32, u32), SightlineError> {
    for (field, value) in [("width_px", width_px), ("height_px", height_px)] {
        if value == 0 || value > MAX_SIDE_PX {
            return Err(SightlineError::config(
                field,
                value,
                "an image side of 1–16384 pixels",
            ));
        }
    }
    Ok((width_px, height_px))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stated_focal_is_calibrated_with_the_given_sd_in_either_form() {
        let parse = |json: &str| serde_json::from_str::<StatedFocal>(json);
        let fov = parse(r#"{"hfov_deg": 90}"#).unwrap().intrinsics().unwrap();
        assert!((fov.focal_per_long_side - 0.5).abs() < 1e-12);
        assert!(fov.calibrated && fov.focal_rel_sigma == GIVEN_FOCAL_REL_SIGMA);
        let focal = parse(r#"{"focal_per_long_side": 1.2}"#).unwrap();
        assert_eq!(focal.intrinsics().unwrap().focal_per_long_side, 1.2);
        assert!(parse(r#"{"hfov_deg": 0}"#).unwrap().intrinsics().is_err());
        let zero = parse(r#"{"focal_per_long_side": 0}"#)
            .unwrap()
            .intrinsics()
            .unwrap();
        assert!(CameraModel::new(&zero, 320, 240).is_err());
        assert!(parse(r#"{"zoom": 2}"#).is_err());
    }

    #[test]
    fn default_is_26mm_equivalent_and_uncalibrated() {
        let cam = CameraModel::new(&CameraIntrinsics::phone_default(), 4000, 3000).unwrap();
        // 26/43.27 × 5000 px diagonal.
        assert!((cam.focal_px - 3004.39).abs() < 0.01, "{}", cam.focal_px);
        assert!(!cam.calibrated);
        // A 16:9 crop of the same sensor keeps the long side and so the focal length.
        let crop = CameraModel::new(&CameraIntrinsics::phone_default(), 4000, 2250).unwrap();
        assert_eq!(crop.focal_px, cam.focal_px);
    }

    #[test]
    fn focal_length_scales_with_resolution() {
        // iPhone 8 Plus: 3278.7 px at 4032×3024 is 819.7 px at 1008×756 (shared/data).
        let full = CameraIntrinsics::from_focal_px(3278.7, 4032, 3024, true).unwrap();
        let quarter = CameraModel::new(&full, 1008, 756).unwrap();
        assert!((quarter.focal_px - 3278.7 / 4.0).abs() < 1e-9);
        let back = quarter.scaled_to(4032, 3024).unwrap();
        assert!((back.focal_px - 3278.7).abs() < 1e-9);
        // Portrait frames of the same camera: the long side is the height.
        let portrait = CameraModel::new(&full, 756, 1008).unwrap();
        assert!((portrait.focal_px - quarter.focal_px).abs() < 1e-9);
        // Seed 000's per-resolution "pixel constants" 1.24543e-4 and 8.14338e-4 cm/px at 3024 and
        // 453 px wide are one camera: their ratio is the resolution ratio, to 2.1 %.
        let ratio: f64 = 8.14338e-4 / 1.24543e-4;
        assert!((ratio / (3024.0 / 453.0) - 1.0).abs() < 0.025, "{ratio}");
    }

    #[test]
    fn field_of_view_round_trip() {
        let i = CameraIntrinsics::from_long_side_fov_deg(66.0, false).unwrap();
        assert!((i.long_side_fov_deg() - 66.0).abs() < 1e-9);
        assert!(CameraIntrinsics::from_long_side_fov_deg(f64::NAN, false).is_err());
        assert!(CameraIntrinsics::from_long_side_fov_deg(180.0, false).is_err());
    }

    #[test]
    fn rows_and_rays() {
        let cam = CameraModel::new(
            &CameraIntrinsics::from_focal_px(500.0, 640, 480, true).unwrap(),
            640,
            480,
        )
        .unwrap();
        assert!((cam.row_angle_rad(240.0 + 500.0) - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
        let (u, v) = cam.project(cam.ray(100.0, 400.0)).unwrap();
        assert!((u - 100.0).abs() < 1e-9 && (v - 400.0).abs() < 1e-9);
        assert!(cam.project(DVec3::new(0.0, 0.0, -1.0)).is_none());
    }

    #[test]
    fn bad_sizes_and_intrinsics_are_errors() {
        let i = CameraIntrinsics::phone_default();
        assert!(CameraModel::new(&i, 0, 480).is_err());
        assert!(CameraModel::new(&i, 640, 100_000).is_err());
        let bad = CameraIntrinsics {
            focal_per_long_side: f64::INFINITY,
            ..i
        };
        assert!(CameraModel::new(&bad, 640, 480).is_err());
        let bad = CameraIntrinsics {
            principal_point_rel: [f64::NAN, 0.5],
            ..i
        };
        assert!(bad.validate().is_err());
    }
}

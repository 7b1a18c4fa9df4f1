//! Focal length from a reference object of known width at a measured distance (seed 001).
//!
//! Each shot gives `f = w · D / W` (pixels): `w` the object's width in the image (pixels), `D` its
//! measured distance (metres), `W` its real width (metres). Several shots are combined robustly:
//! outliers by median / MAD, then the mean. The result is stored relative to the image's long
//! side ([`CameraIntrinsics`]), so it serves every resolution, with its relative uncertainty.
//!
//! The width `w` is the mean length of the quadrilateral's **long** side pair (from a detected
//! 4-point contour, seed 001's method, or a box the user confirmed), matched with the object's
//! long side. [`guidance_from_quad`] tells the user whether a shot is usable.

use serde::{Deserialize, Serialize};

use super::robust::{inliers, keep, mean_sd, median};
use super::{check, CalibrationError};
use crate::camera::{CameraIntrinsics, CameraModel};
use crate::heapsort::sort_by_key_f64;
use crate::methods::pinhole::{estimate_known_size, focal_px_from_shot};

/// A reference object whose size the user knows.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ReferenceObject {
    /// An ID-1 card (bank or ID card, ISO/IEC 7810): 85.60 × 53.98 mm.
    Id1Card,
    /// An A4 sheet (ISO 216): 297 × 210 mm.
    A4,
    /// A US letter sheet: 279.4 × 215.9 mm (11 × 8.5 in).
    UsLetter,
    /// Any flat rectangle the user measured.
    Custom {
        /// Its longer side (metres).
        long_side_m: f64,
        /// Its shorter side (metres), when known: enables the tilt check.
        short_side_m: Option<f64>,
    },
}

impl ReferenceObject {
    /// The longer side (metres): the width a shot's pixel width is matched with.
    #[must_use]
    pub fn long_side_m(&self) -> f64 {
        match *self {
            Self::Id1Card => 0.08560,
            Self::A4 => 0.297,
            Self::UsLetter => 0.2794,
            Self::Custom { long_side_m, .. } => long_side_m,
        }
    }

    /// The shorter side (metres), when known.
    #[must_use]
    pub fn short_side_m(&self) -> Option<f64> {
        match *self {
            Self::Id1Card => Some(0.05398),
            Self::A4 => Some(0.210),
            Self::UsLetter => Some(0.2159),
            Self::Custom { short_side_m, .. } => short_side_m,
        }
    }

    /// Checks a custom object's sides: 1 cm – 10 m, the short side not longer than the long one.
    ///
    /// # Errors
    /// [`CalibrationError::InvalidInput`] naming the bad side.
    pub fn validate(&self) -> Result<(), CalibrationError> {
        let long = check(
            "long_side_m",
            self.long_side_m(),
            0.01,
            10.0,
            "a side of 0.01–10 m",
        )?;
        if let Some(short) = self.short_side_m() {
            check(
                "short_side_m",
                short,
                0.01,
                long,
                "0.01 m up to the long side",
            )?;
        }
        Ok(())
    }
}

/// Corners of a convex quadrilateral in the image (pixels, `[x, y]`), in any order: they are
/// put in order around it before the sides are measured (labelled data and detectors differ).
pub type Quad = [[f64; 2]; 4];

/// The side lengths of a quadrilateral, paired as opposite sides.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct QuadSides {
    /// Mean length of the longer pair of opposite sides (pixels): the shot's width `w`.
    pub long_px: f64,
    /// Mean length of the shorter pair (pixels).
    pub short_px: f64,
    /// Largest relative difference within a pair of opposite sides (dimensionless): 0 for a
    /// rectangle facing the camera, growing with perspective.
    pub pair_mismatch: f64,
}

impl QuadSides {
    /// The sides of `quad`.
    #[must_use]
    pub fn from_quad(quad: &Quad) -> Self {
        let quad = around_centroid(quad);
        let side = |i: usize| {
            let (a, b) = (quad[i], quad[(i + 1) % 4]);
            (b[0] - a[0]).hypot(b[1] - a[1])
        };
        let pairs = [(side(0), side(2)), (side(1), side(3))];
        let [(a0, a1), (b0, b1)] = pairs;
        let (mean_a, mean_b) = (0.5 * (a0 + a1), 0.5 * (b0 + b1));
        let mismatch = |x: f64, y: f64, mean: f64| (x - y).abs() / mean;
        Self {
            long_px: mean_a.max(mean_b),
            short_px: mean_a.min(mean_b),
            pair_mismatch: mismatch(a0, a1, mean_a).max(mismatch(b0, b1, mean_b)),
        }
    }
}

/// The corners sorted by their angle about the centroid: in order around a convex quadrilateral.
fn around_centroid(quad: &Quad) -> Quad {
    let cx = quad.iter().map(|p| p[0]).sum::<f64>() / 4.0;
    let cy = quad.iter().map(|p| p[1]).sum::<f64>() / 4.0;
    let mut sorted = *quad;
    sort_by_key_f64(&mut sorted, |p| (p[1] - cy).atan2(p[0] - cx));
    sorted
}

/// What the app tells the user about one attempt to capture the reference object.
#[must_use]
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
pub enum Guidance {
    /// Usable: the object spans `width_px` pixels.
    Found {
        /// The shot's width `w` (pixels): the long side pair's mean length.
        width_px: f64,
    },
    /// Too small in the image to measure well: "move closer".
    TooSmall {
        /// Its width (pixels).
        width_px: f64,
        /// The smallest accepted width (pixels).
        min_width_px: f64,
    },
    /// A corner touches the frame's edge: "the object is cut off, centre it".
    CutOffAtEdge,
    /// Seen at an angle: its side ratio is far from the object's, or opposite sides differ:
    /// "hold it flat, facing the camera".
    Tilted {
        /// Long over short side in the image (dimensionless).
        measured_aspect: f64,
        /// Long over short side of the object (dimensionless); the measured one when unknown.
        expected_aspect: f64,
    },
    /// No quadrilateral was detected: "no card found".
    NotFound,
}

/// Accepted distances of the reference object from the camera (metres), for a shot or a check.
pub const OBJECT_DISTANCE_M: [f64; 2] = [0.05, 50.0];

/// Smallest usable width as a fraction of the image's long side: 1 px of edge error is then
/// at most 1 % of the width on a 1000 px image.
const MIN_WIDTH_PER_LONG_SIDE: f64 = 0.10;
/// Smallest usable width (pixels) whatever the resolution.
const MIN_WIDTH_PX: f64 = 50.0;
/// Corners closer than this fraction of the long side to the frame's edge are cut off.
const EDGE_MARGIN_PER_LONG_SIDE: f64 = 0.005;
/// Largest accepted relative deviation of the side ratio from the object's (dimensionless):
/// about a 30° turn of the object about one axis.
const MAX_ASPECT_DEVIATION: f64 = 0.15;
/// Largest accepted relative difference of opposite sides (perspective of a tilted object).
const MAX_PAIR_MISMATCH: f64 = 0.10;

/// Judges one capture attempt: `quad` the detected (or user-confirmed) outline, `None` when
/// nothing was found, in a `width_px × height_px` image. Checks in the order the user can act on:
/// cut off, too small, tilted.
pub fn guidance_from_quad(
    quad: Option<&Quad>,
    object: &ReferenceObject,
    width_px: u32,
    height_px: u32,
) -> Guidance {
    let Some(quad) = quad.filter(|q| q.iter().flatten().all(|v| v.is_finite())) else {
        return Guidance::NotFound;
    };
    let (w, h) = (f64::from(width_px), f64::from(height_px));
    let long_side = w.max(h);
    let margin = (EDGE_MARGIN_PER_LONG_SIDE * long_side).max(2.0);
    let inside =
        |p: &[f64; 2]| p[0] >= margin && p[1] >= margin && p[0] <= w - margin && p[1] <= h - margin;
    if !quad.iter().all(inside) {
        return Guidance::CutOffAtEdge;
    }
    let sides = QuadSides::from_quad(quad);
    let min_width_px = (MIN_WIDTH_PER_LONG_SIDE * long_side).max(MIN_WIDTH_PX);
    if sides.long_px < min_width_px || sides.short_px <= 0.0 {
        return Guidance::TooSmall {
            width_px: sides.long_px,
            min_width_px,
        };
    }
    let measured_aspect = sides.long_px / sides.short_px;
    let expected_aspect = object
        .short_side_m()
        .map_or(measured_aspect, |short| object.long_side_m() / short);
    if (measured_aspect / expected_aspect - 1.0).abs() > MAX_ASPECT_DEVIATION
        || sides.pair_mismatch > MAX_PAIR_MISMATCH
    {
        return Guidance::Tilted {
            measured_aspect,
            expected_aspect,
        };
    }
    Guidance::Found {
        width_px: sides.long_px,
    }
}

/// One calibration shot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Shot {
    /// The object's width in the image (pixels), e.g. [`Guidance::Found`]'s `width_px`.
    pub width_px: f64,
    /// The measured distance from the camera to the object (metres).
    pub distance_m: f64,
}

/// The measurement uncertainty of one shot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ShotNoise {
    /// SD of the object's width in the image (pixels).
    pub width_sigma_px: f64,
    /// SD of the measured distance (metres): a tape measure held by hand.
    pub distance_sigma_m: f64,
}

impl Default for ShotNoise {
    fn default() -> Self {
        Self {
            width_sigma_px: 1.0,
            distance_sigma_m: 0.01,
        }
    }
}

/// The result of a known-width calibration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KnownWidthCalibration {
    /// Resolution-independent intrinsics, `calibrated = true`, with `focal_rel_sigma`.
    pub intrinsics: CameraIntrinsics,
    /// The focal length at the shots' resolution (pixels): the mean over the inliers.
    pub focal_px: f64,
    /// `f = w · D / W` of every shot (pixels), in the order given.
    pub focal_px_per_shot: Vec<f64>,
    /// Whether each shot was used (false: rejected as an outlier).
    pub used: Vec<bool>,
}

/// Shots whose focal lengths differ by less than this (relative) are never outliers of each other.
const MIN_FOCAL_REL_SD: f64 = 0.005;

/// Calibrates the focal length from `shots` of `object`, taken at `width_px × height_px`.
///
/// `focal_rel_sigma` is the larger of the spread's standard error (`SD / (mean · √n)`) and what
/// the shots' noise allows (`√(mean((σ_w/w)² + (σ_D/D)²) / n)`).
///
/// # Errors
/// [`CalibrationError::InvalidInput`] for a bad object, noise, size or shot;
/// [`CalibrationError::TooFewMeasurements`] with no shot.
pub fn calibrate_known_width(
    shots: &[Shot],
    object: &ReferenceObject,
    noise: &ShotNoise,
    width_px: u32,
    height_px: u32,
) -> Result<KnownWidthCalibration, CalibrationError> {
    // 1. Validate the inputs and compute each shot's focal length.
    object.validate()?;
    check(
        "width_sigma_px",
        noise.width_sigma_px,
        0.0,
        1e3,
        "0–1000 px",
    )?;
    check(
        "distance_sigma_m",
        noise.distance_sigma_m,
        0.0,
        10.0,
        "0–10 m",
    )?;
    if shots.is_empty() {
        return Err(CalibrationError::TooFewMeasurements {
            what: "shots",
            got: 0,
            needed: 1,
        });
    }
    let focal_px_per_shot = shots
        .iter()
        .map(|s| {
            check(
                "distance_m",
                s.distance_m,
                OBJECT_DISTANCE_M[0],
                OBJECT_DISTANCE_M[1],
                "0.05–50 m",
            )?;
            focal_px_from_shot(s.width_px, s.distance_m, object.long_side_m())
                .map_err(|_| CalibrationError::input("width_px", s.width_px, "a width > 0 px"))
        })
        .collect::<Result<Vec<f64>, CalibrationError>>()?;
    // 2. Reject outliers (median / MAD) and average the rest.
    let floor = median(&focal_px_per_shot).unwrap_or(0.0) * MIN_FOCAL_REL_SD;
    let used = inliers(&focal_px_per_shot, floor);
    let kept: Vec<f64> = keep(&focal_px_per_shot, &used);
    let (focal_px, sd) = mean_sd(&kept).ok_or(CalibrationError::Degenerate {
        reason: "every shot was rejected",
    })?;
    // 3. The uncertainty: the spread or the noise model, whichever is larger.
    let n = kept.len() as f64;
    let model_var = keep(shots, &used)
        .iter()
        .map(|s| {
            (noise.width_sigma_px / s.width_px).powi(2)
                + (noise.distance_sigma_m / s.distance_m).powi(2)
        })
        .sum::<f64>()
        / n;
    let rel_sigma = (sd / focal_px / n.sqrt()).max((model_var / n).sqrt());
    let mut intrinsics = CameraIntrinsics::from_focal_px(focal_px, width_px, height_px, true)?;
    intrinsics.focal_rel_sigma = rel_sigma.min(1.0);
    Ok(KnownWidthCalibration {
        intrinsics,
        focal_px,
        focal_px_per_shot,
        used,
    })
}

/// A check of a calibration against a shot at a known distance: "checked: 1.02 m measured,
/// 1.00 m expected".
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Validation {
    /// Distance the calibrated camera measures (metres), pinhole `D = W · f / w`.
    pub measured_m: f64,
    /// Distance the user measured (metres).
    pub expected_m: f64,
    /// SD of `measured_m` from the pinhole error model (metres).
    pub sigma_m: f64,
    /// `(measured − expected) / expected` (dimensionless).
    pub error_rel: f64,
    /// True when `|error_rel|` is within the tolerance asked for.
    pub passed: bool,
}

/// Measures `shot` (taken with `camera`, at its resolution) with the pinhole method and compares
/// it with the shot's measured distance; passes within `tolerance_rel` (e.g. 0.05 for 5 %).
///
/// # Errors
/// [`CalibrationError::InvalidInput`] for a bad object, shot or tolerance.
pub fn validate_known_width(
    camera: &CameraModel,
    object: &ReferenceObject,
    shot: &Shot,
    noise: &ShotNoise,
    tolerance_rel: f64,
) -> Result<Validation, CalibrationError> {
    object.validate()?;
    let expected_m = check(
        "distance_m",
        shot.distance_m,
        OBJECT_DISTANCE_M[0],
        OBJECT_DISTANCE_M[1],
        "0.05–50 m",
    )?;
    let tolerance = check("tolerance_rel", tolerance_rel, 0.0, 1.0, "0–1")?;
    let estimate = estimate_known_size(
        camera,
        object.long_side_m(),
        0.0,
        shot.width_px,
        noise.width_sigma_px,
    )
    .map_err(|_| CalibrationError::input("width_px", shot.width_px, "a width > 0 px"))?;
    let error_rel = estimate.distance_m / expected_m - 1.0;
    Ok(Validation {
        measured_m: estimate.distance_m,
        expected_m,
        sigma_m: estimate.sigma_m,
        error_rel,
        passed: error_rel.abs() <= tolerance,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const W: u32 = 1920;
    const H: u32 = 1440;

    fn card_quad(cx: f64, cy: f64, long_px: f64, short_px: f64) -> Quad {
        let (a, b) = (long_px / 2.0, short_px / 2.0);
        [
            [cx - a, cy - b],
            [cx + a, cy - b],
            [cx + a, cy + b],
            [cx - a, cy + b],
        ]
    }

    #[test]
    fn presets_have_their_standard_sizes() {
        assert_eq!(ReferenceObject::Id1Card.long_side_m(), 0.0856);
        assert_eq!(ReferenceObject::Id1Card.short_side_m(), Some(0.05398));
        assert_eq!(ReferenceObject::A4.long_side_m(), 0.297);
        assert_eq!(ReferenceObject::UsLetter.short_side_m(), Some(0.2159));
        let bad = ReferenceObject::Custom {
            long_side_m: 0.1,
            short_side_m: Some(0.2),
        };
        assert!(bad.validate().is_err());
        let nan = ReferenceObject::Custom {
            long_side_m: f64::NAN,
            short_side_m: None,
        };
        assert!(nan.validate().is_err());
    }

    #[test]
    fn guidance_says_what_to_do() {
        let card = ReferenceObject::Id1Card;
        let aspect = 85.60 / 53.98;
        let found = guidance_from_quad(
            Some(&card_quad(960.0, 720.0, 400.0, 400.0 / aspect)),
            &card,
            W,
            H,
        );
        assert_eq!(found, Guidance::Found { width_px: 400.0 });
        // The same corners in another order (top-left, top-right, bottom-left, bottom-right).
        let [a, b, c, d] = card_quad(960.0, 720.0, 400.0, 400.0 / aspect);
        let zigzag = guidance_from_quad(Some(&[a, b, d, c]), &card, W, H);
        assert_eq!(zigzag, found);
        let small = guidance_from_quad(
            Some(&card_quad(960.0, 720.0, 100.0, 100.0 / aspect)),
            &card,
            W,
            H,
        );
        assert!(matches!(small, Guidance::TooSmall { min_width_px, .. } if min_width_px == 192.0));
        let cut = guidance_from_quad(Some(&card_quad(100.0, 720.0, 400.0, 250.0)), &card, W, H);
        assert_eq!(cut, Guidance::CutOffAtEdge);
        // Turned by 45° about its vertical axis: the long side shrinks to 71 %.
        let turned = card_quad(960.0, 720.0, 400.0 * 0.707, 400.0 / aspect);
        assert!(matches!(
            guidance_from_quad(Some(&turned), &card, W, H),
            Guidance::Tilted { .. }
        ));
        // Perspective: one long side 20 % longer than the other.
        let mut keystone = card_quad(960.0, 720.0, 400.0, 400.0 / aspect);
        keystone[2][0] += 40.0;
        keystone[3][0] -= 40.0;
        assert!(matches!(
            guidance_from_quad(Some(&keystone), &card, W, H),
            Guidance::Tilted { .. }
        ));
        assert_eq!(guidance_from_quad(None, &card, W, H), Guidance::NotFound);
        let broken = [[f64::NAN, 0.0]; 4];
        assert_eq!(
            guidance_from_quad(Some(&broken), &card, W, H),
            Guidance::NotFound
        );
    }

    #[test]
    fn calibration_averages_rejects_outliers_and_is_resolution_independent() {
        // f = 1500 px at 1920×1440; an A4 sheet at 1–3 m, one shot mis-measured by 30 %.
        let a4 = ReferenceObject::A4;
        let f = 1500.0;
        let mut shots: Vec<Shot> = [1.0, 1.5, 2.0, 2.5, 3.0]
            .iter()
            .enumerate()
            .map(|(i, &d)| Shot {
                width_px: a4.long_side_m() * f / d * (1.0 + 0.002 * (i as f64 - 2.0)),
                distance_m: d,
            })
            .collect();
        shots.push(Shot {
            width_px: a4.long_side_m() * f / 2.0,
            distance_m: 2.6,
        });
        let cal = calibrate_known_width(&shots, &a4, &ShotNoise::default(), W, H).unwrap();
        assert_eq!(cal.used, [true, true, true, true, true, false]);
        assert!((cal.focal_px / f - 1.0).abs() < 1e-3, "{}", cal.focal_px);
        assert!(cal.intrinsics.calibrated);
        assert!(cal.intrinsics.focal_rel_sigma > 0.0 && cal.intrinsics.focal_rel_sigma < 0.01);
        // The same camera at 640×480 (same field of view).
        let small = CameraModel::new(&cal.intrinsics, 640, 480).unwrap();
        assert!((small.focal_px - cal.focal_px / 3.0).abs() < 1e-9);
        // Validation at another distance, at the working resolution.
        let check_shot = Shot {
            // What a 1.02 m shot looks like at 640×480: the check "measures 1.02 m, 1.00 expected".
            width_px: a4.long_side_m() * (f / 3.0) / 1.02,
            distance_m: 1.0,
        };
        let v =
            validate_known_width(&small, &a4, &check_shot, &ShotNoise::default(), 0.05).unwrap();
        assert!((v.measured_m - 1.02).abs() < 0.005, "{v:?}");
        assert!(v.passed && v.sigma_m > 0.0);
        assert!(
            !validate_known_width(&small, &a4, &check_shot, &ShotNoise::default(), 0.01)
                .unwrap()
                .passed
        );
    }

    #[test]
    fn one_shot_takes_its_uncertainty_from_the_noise_model() {
        let card = ReferenceObject::Id1Card;
        let shot = Shot {
            width_px: 200.0,
            distance_m: 0.5,
        };
        let cal = calibrate_known_width(&[shot], &card, &ShotNoise::default(), W, H).unwrap();
        assert!((cal.focal_px - 200.0 * 0.5 / 0.0856).abs() < 1e-9);
        let expected = (1.0f64 / 200.0).hypot(0.01 / 0.5);
        assert!((cal.intrinsics.focal_rel_sigma - expected).abs() < 1e-12);
    }

    #[test]
    fn bad_shots_are_errors() {
        let card = ReferenceObject::Id1Card;
        let noise = ShotNoise::default();
        assert!(matches!(
            calibrate_known_width(&[], &card, &noise, W, H),
            Err(CalibrationError::TooFewMeasurements { .. })
        ));
        for (w, d) in [
            (0.0, 1.0),
            (100.0, 0.0),
            (f64::NAN, 1.0),
            (100.0, f64::INFINITY),
        ] {
            let shot = Shot {
                width_px: w,
                distance_m: d,
            };
            assert!(
                calibrate_known_width(&[shot], &card, &noise, W, H).is_err(),
                "{w} {d}"
            );
        }
        let shot = Shot {
            width_px: 100.0,
            distance_m: 1.0,
        };
        assert!(calibrate_known_width(&[shot], &card, &noise, 0, H).is_err());
    }
}

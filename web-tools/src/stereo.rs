//! The stereo pair page's maths at the boundary (seeds 000 and 003): two RGBA pictures of a
//! coloured object taken a measured baseline apart → its depth with the uncertainty, through
//! [`sightline::methods::stereo`]; and the two-shot check that the phone did not turn between
//! the pictures ([`sightline::methods::stereo::two_shot`]).
//!
//! The object is found as seed 003 finds it: an HSV colour blob, eroded then dilated, its
//! centroid from moments in each view; the centroids' column difference is the disparity
//! `d = xL − xR` and the depth `Z = B·f/d`. Then, as seed 003 measures it, the points inside the
//! blob are matched along the row (NCC, sub-pixel, left–right check, searched within a few
//! pixels of the centroids' disparity) and their depths averaged, `D_EST = (1/N)·Σ B·f/d_i`;
//! where too few points match (a flat colour has texture only at its edges) the centroids'
//! depth is the answer. The focal length comes from the same camera model as every other method
//! (the calibration's, or the phone default), scaled to the pictures' size.

use serde::Serialize;
use sightline::camera::{CameraIntrinsics, CameraModel};
use sightline::detect::colour::ColourDetector;
use sightline::methods::stereo::two_shot::{check_two_shot, TwoShotOutcome};
use sightline::methods::stereo::{
    estimate_colour_blob, estimate_region, BlobScratch, RegionEstimate, StereoRig,
};
use sightline::methods::Estimate;
use sightline::pose::{OrientationSample, Pose};
use sightline::vision::gray::gray_from_rgba;
use sightline::vision::hsv::HsvRange;
use sightline::vision::stereo_match::{MatchParams, Rect};
use sightline::vision::Plane;
use wasm_bindgen::prelude::*;

use crate::anchor::not_applicable_error;
use sightline_web_edge::{core_error, named_error};

/// SD of a baseline measured with a ruler or tape (metres).
pub const BASELINE_SIGMA_M: f64 = 0.002;
/// How far from the centroids' disparity the points inside the blob are searched (pixels).
const POINT_SEARCH_PX: f64 = 8.0;

/// The object colours the page offers, in OpenCV's 8-bit HSV (hue 0–179).
fn colour_range(colour: &str) -> Option<HsvRange> {
    let range = |hue_lo, hue_hi| HsvRange {
        hue_lo,
        hue_hi,
        sat_lo: 120,
        val_lo: 70,
    };
    match colour {
        "red" => Some(HsvRange::RED),
        "yellow" => Some(range(22, 35)),
        "green" => Some(range(40, 85)),
        "blue" => Some(range(95, 130)),
        _ => None,
    }
}

/// What [`stereo_colour_blob`] returns.
#[derive(Debug, Clone, Copy, Serialize)]
struct StereoReading {
    /// Depth of the object along the optical axis (metres).
    distance_m: f64,
    /// One SD of `distance_m` (metres): disparity noise, focal length and baseline together.
    sigma_m: f64,
    /// The disparity used, `xL − xR` (pixels): the points' mean, or the centroids' difference.
    disparity_px: f64,
    /// `points` (seed 003's average over matched points), `region` (seed 000's shift of the whole
    /// region, where too few points match) or `centroid` (the blobs' centroids).
    way: &'static str,
    /// Points whose depths were averaged (0 for the centroids).
    points_used: usize,
    /// The centroids' depth (metres), reported beside the points' for comparison.
    centroid_distance_m: f64,
    /// Focal length used (pixels of these pictures).
    focal_px: f64,
    /// False when the focal length is the phone default rather than a calibration.
    calibrated: bool,
}

/// The depth of the `colour` object (`red`, `yellow`, `green` or `blue`) seen in a rectified
/// pair of RGBA pictures `width_px × height_px`, the right one taken `baseline_m` metres to the
/// right of the left one. `camera` is the core's `CameraIntrinsics` object (the calibration's),
/// or `undefined` for the phone default.
///
/// Returns `{ distance_m, sigma_m, disparity_px, way, points_used, centroid_distance_m, focal_px,
/// calibrated }`; `way` is `points` when seed 003's matched points gave the depth, `region` when
/// the blob's square matched only as a whole, `centroid` when neither matched; `sigma_m` combines the disparity's noise, the focal length's relative SD and a
/// baseline SD of [`BASELINE_SIGMA_M`].
///
/// # Errors
/// A JS `Error` named `InvalidConfig` for a bad camera object, baseline or size,
/// `FrameSizeMismatch` when a picture is not `width_px × height_px × 4` bytes, `InvalidInput`
/// for an unknown colour, `NoMatch` when the colour is missing from either picture and
/// `BeyondRange` when the disparity is not positive (the pictures swapped, or the object too far).
#[wasm_bindgen]
pub fn stereo_colour_blob(
    left_rgba: &[u8],
    right_rgba: &[u8],
    width_px: u32,
    height_px: u32,
    baseline_m: f64,
    camera: JsValue,
    colour: &str,
) -> Result<JsValue, JsValue> {
    let intrinsics = if camera.is_undefined() || camera.is_null() {
        CameraIntrinsics::phone_default()
    } else {
        serde_wasm_bindgen::from_value(camera)
            .map_err(|err| named_error("InvalidConfig", &format!("camera: {err}")))?
    };
    let model = CameraModel::new(&intrinsics, width_px, height_px).map_err(|e| core_error(&e))?;
    let rig = StereoRig::new(model.focal_px, baseline_m, 0.0).map_err(|e| core_error(&e))?;
    let range = colour_range(colour).ok_or_else(|| {
        named_error(
            "InvalidInput",
            &format!("colour: {colour:?} is not red, yellow, green or blue"),
        )
    })?;
    let (w, h) = (width_px as usize, height_px as usize);
    let mut scratch = BlobScratch::new(w, h);
    let centroid = estimate_colour_blob(&rig, left_rgba, right_rgba, &range, &mut scratch)
        .map_err(|e| core_error(&e))?
        .map_err(|reason| not_applicable_error(reason, "stereo colour blob"))?;
    let centroid_disparity_px = rig.baseline_m * rig.focal_px / centroid.distance_m;
    let points = points_inside(
        &rig,
        left_rgba,
        right_rgba,
        (w, h),
        &range,
        centroid_disparity_px,
    )
    .map_err(|e| core_error(&e))?;
    let (estimate, disparity_px, way, points_used): (Estimate, f64, _, _) = match points {
        Some(p) if p.points_used > 1 => (p.estimate, p.disparity_px, "points", p.points_used),
        Some(p) => (p.estimate, p.disparity_px, "region", 0),
        None => (centroid, centroid_disparity_px, "centroid", 0),
    };
    let z = estimate.distance_m;
    let relative = model.focal_rel_sigma.hypot(BASELINE_SIGMA_M / baseline_m);
    let reading = StereoReading {
        distance_m: z,
        sigma_m: estimate.sigma_m.hypot(z * relative),
        disparity_px,
        way,
        points_used,
        centroid_distance_m: centroid.distance_m,
        focal_px: model.focal_px,
        calibrated: model.calibrated,
    };
    serde_wasm_bindgen::to_value(&reading)
        .map_err(|err| named_error("SerializeError", &err.to_string()))
}

/// Seed 003's points: the left blob's square of equal area around its centroid, matched on the
/// grey pictures within [`POINT_SEARCH_PX`] of the centroids' disparity (points, else the whole
/// square); `None` when nothing matches there.
///
/// # Errors
/// [`sightline::SightlineError::FrameSizeMismatch`] when a picture is not `w × h × 4` bytes.
fn points_inside(
    rig: &StereoRig,
    left_rgba: &[u8],
    right_rgba: &[u8],
    (w, h): (usize, usize),
    range: &HsvRange,
    centroid_disparity_px: f64,
) -> Result<Option<RegionEstimate>, sightline::SightlineError> {
    let mut detector = ColourDetector::new(w, h, *range);
    let Some(blob) = detector.detect(left_rgba)? else {
        return Ok(None);
    };
    let (mut left, mut right) = (Plane::new(w, h), Plane::new(w, h));
    gray_from_rgba(left_rgba, &mut left)?;
    gray_from_rgba(right_rgba, &mut right)?;
    let half = blob.area_px2.sqrt() / 2.0;
    let (cx, cy) = blob.centroid_px;
    let clamp = |v: f64, hi: usize| v.clamp(0.0, hi.saturating_sub(1) as f64) as usize;
    let region = Rect {
        x0: clamp(cx - half, w),
        y0: clamp(cy - half, h),
        x1: clamp(cx + half, w),
        y1: clamp(cy + half, h),
    };
    let params = MatchParams {
        min_disparity_px: (centroid_disparity_px - POINT_SEARCH_PX).max(0.0) as usize,
        max_disparity_px: (centroid_disparity_px + POINT_SEARCH_PX).max(0.0) as usize,
        ..MatchParams::default()
    };
    let mut disparities = Vec::new();
    Ok(estimate_region(rig, &left, &right, &region, &params, &mut disparities).ok())
}

/// What [`two_shot_check`] returns.
#[derive(Debug, Clone, Serialize)]
struct TwoShotReading {
    /// `steady`, `rotated_too_much` or `no_orientation`.
    outcome: &'static str,
    /// The key of the words to say, in the core's messages (`messages.js`).
    message: &'static str,
    /// Rotation between the shots (degrees), when both had an orientation.
    rotation_deg: Option<f64>,
}

/// Checks that the phone did not turn more than `max_rotation_deg` (degrees) between the two
/// shots of the two-shot mode, from the orientation samples (the core's `OrientationSample`
/// objects, or `null`) at each shot. Returns `{ outcome, message, rotation_deg }`.
///
/// # Errors
/// A JS `Error` named `InvalidInput` when a sample is not shaped like an `OrientationSample`.
#[wasm_bindgen]
pub fn two_shot_check(
    before: JsValue,
    after: JsValue,
    max_rotation_deg: f64,
) -> Result<JsValue, JsValue> {
    let pose_of = |sample: JsValue| -> Result<Option<Pose>, JsValue> {
        if sample.is_null() || sample.is_undefined() {
            return Ok(None);
        }
        let sample: OrientationSample = serde_wasm_bindgen::from_value(sample)
            .map_err(|err| named_error("InvalidInput", &format!("orientation sample: {err}")))?;
        Ok(Pose::from_sample(&sample))
    };
    let outcome = check_two_shot(
        pose_of(before)?.as_ref(),
        pose_of(after)?.as_ref(),
        max_rotation_deg,
    );
    let rotation_deg = match outcome {
        TwoShotOutcome::Steady { rotation_deg }
        | TwoShotOutcome::RotatedTooMuch { rotation_deg } => Some(rotation_deg),
        TwoShotOutcome::NoOrientation => None,
    };
    let reading = TwoShotReading {
        outcome: outcome.key(),
        message: outcome.message_key(),
        rotation_deg,
    };
    serde_wasm_bindgen::to_value(&reading)
        .map_err(|err| named_error("SerializeError", &err.to_string()))
}

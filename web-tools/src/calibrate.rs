//! Calibration at the JS boundary (issue 3): one [`Calibrator`] handle for the known-width flow
//! (seed 001) and three functions for the camera height, over `sightline::calibrate`.
//!
//! The page feeds RGBA frames of the calibration view; each is judged by the core
//! ([`quad_from_plane`], then [`guidance_from_quad`]) and the page speaks the outcome. Shots are
//! the widths of frames judged `found`, at the distance the user measured; [`Calibrator::finish`]
//! combines them (outliers rejected) into a resolution-independent focal length with its relative
//! uncertainty, and [`Calibrator::check`] measures a later shot with it.
//!
//! Errors are JS `Error`s named after the core's kinds (`CalibrationInvalidInput`,
//! `CalibrationTooFewMeasurements`, `CalibrationDegenerate`, `FrameSizeMismatch`), plus
//! `CalibrationNoObject` when a shot is asked for while the object is not found. Nothing here
//! panics on any input.

use serde::{Deserialize, Serialize};
use sightline::calibrate::exif::intrinsics_from_35mm_equivalent;
use sightline::calibrate::height::{
    height_entered, height_from_body, height_from_floor_aims, CameraHeight, FloorAim, HeightSource,
    HoldPosition,
};
use sightline::calibrate::known_width::{
    calibrate_known_width, guidance_from_quad, validate_known_width, Guidance, Quad,
    ReferenceObject, Shot, ShotNoise, Validation,
};
use sightline::calibrate::quad::quad_from_plane;
use sightline::calibrate::CalibrationError;
use sightline::camera::{CameraIntrinsics, CameraModel, StatedFocal};
use sightline::pose::OrientationSample;
use sightline::vision::gray::gray_from_rgba;
use sightline::vision::Plane;
use wasm_bindgen::prelude::*;

use sightline_web_edge::{core_error, named_error};

/// Smallest and largest side of a calibration frame (pixels).
const MIN_SIDE_PX: u32 = 16;
const MAX_SIDE_PX: u32 = 4096;

/// A core calibration error as a named JS `Error`.
fn calibration_error(err: &CalibrationError) -> JsValue {
    named_error(err.name(), &err.to_string())
}

/// Serializes `value` as a plain JS object (no `Map`s).
fn to_js<T: Serialize>(value: &T) -> Result<JsValue, JsValue> {
    let serializer =
        serde_wasm_bindgen::Serializer::json_compatible().serialize_maps_as_objects(true);
    value
        .serialize(&serializer)
        .map_err(|err| named_error("SerializeError", &err.to_string()))
}

/// One frame's judgement, as the page reads it.
#[derive(Serialize)]
struct Analysis {
    /// `found`, `too_small`, `cut_off_at_edge`, `tilted` or `not_found`, with their fields.
    #[serde(flatten)]
    guidance: Guidance,
    /// The detected outline (pixels of the frame, corners in order), or `null`.
    quad: Option<Quad>,
}

/// The result of [`Calibrator::finish`], as stored by the page.
#[derive(Serialize)]
struct Finished {
    /// Focal length over the image's long side (dimensionless): valid at every resolution.
    focal_per_long_side: f64,
    /// Relative standard deviation of the focal length (dimensionless).
    focal_rel_sigma: f64,
    /// The focal length at the frames' resolution (pixels).
    focal_px: f64,
    /// `f = w · D / W` of every shot (pixels), in the order taken.
    focal_px_per_shot: Vec<f64>,
    /// Whether each shot was used (false: rejected as an outlier).
    used: Vec<bool>,
    /// The frames' size (pixels).
    width_px: u32,
    /// The frames' size (pixels).
    height_px: u32,
}

/// The known-width calibration of one reference object on frames of one size.
#[wasm_bindgen]
pub struct Calibrator {
    object: ReferenceObject,
    width_px: u32,
    height_px: u32,
    /// Grey scratch plane of the frame size.
    grey: Plane,
    /// The object's width in the latest frame (pixels), when that frame was judged `found`.
    found_width_px: Option<f64>,
    shots: Vec<Shot>,
}

#[wasm_bindgen]
impl Calibrator {
    /// A calibrator for `object` — `{ kind: "id1_card" | "a4" | "us_letter" }` or
    /// `{ kind: "custom", long_side_m, short_side_m? }` (metres) — on `width_px × height_px`
    /// RGBA frames (16–4096 px a side).
    ///
    /// # Errors
    /// A JS `Error` named `CalibrationInvalidInput` for an unknown object, a custom side outside
    /// 0.01–10 m, or a frame size out of range.
    #[wasm_bindgen(constructor)]
    pub fn new(object: JsValue, width_px: u32, height_px: u32) -> Result<Calibrator, JsValue> {
        let object: ReferenceObject = serde_wasm_bindgen::from_value(object).map_err(|err| {
            named_error(
                "CalibrationInvalidInput",
                &format!("reference object: {err}"),
            )
        })?;
        object.validate().map_err(|err| calibration_error(&err))?;
        for (field, side) in [("width_px", width_px), ("height_px", height_px)] {
            if !(MIN_SIDE_PX..=MAX_SIDE_PX).contains(&side) {
                let err = CalibrationError::InvalidInput {
                    field,
                    value: side.to_string(),
                    expected: "a frame side of 16–4096 px",
                };
                return Err(calibration_error(&err));
            }
        }
        Ok(Calibrator {
            object,
            width_px,
            height_px,
            grey: Plane::new(width_px as usize, height_px as usize),
            found_width_px: None,
            shots: Vec::new(),
        })
    }

    /// Judges one RGBA frame (`width_px × height_px × 4` bytes): `{ outcome, …, quad }` where
    /// `outcome` is `found` (with `width_px`, the object's long side in pixels), `too_small`
    /// (`width_px`, `min_width_px`), `cut_off_at_edge`, `tilted` (`measured_aspect`,
    /// `expected_aspect`) or `not_found`, and `quad` the outline's corners (pixels) or `null`.
    ///
    /// # Errors
    /// A JS `Error` named `FrameSizeMismatch` for a buffer of the wrong length.
    pub fn analyse(&mut self, rgba: &[u8]) -> Result<JsValue, JsValue> {
        gray_from_rgba(rgba, &mut self.grey).map_err(|err| core_error(&err))?;
        let quad = quad_from_plane(&self.grey);
        let guidance =
            guidance_from_quad(quad.as_ref(), &self.object, self.width_px, self.height_px);
        self.found_width_px = match guidance {
            Guidance::Found { width_px } => Some(width_px),
            _ => None,
        };
        to_js(&Analysis { guidance, quad })
    }

    /// Takes a shot: the object's width in the latest frame, at `distance_m` (metres, measured
    /// by the user from the camera to the object, 0.05–50). Returns the number of shots so far.
    ///
    /// # Errors
    /// `CalibrationNoObject` unless the latest frame was judged `found`;
    /// `CalibrationInvalidInput` for a distance out of range.
    pub fn take_shot(&mut self, distance_m: f64) -> Result<usize, JsValue> {
        let shot = self.shot_at(distance_m)?;
        self.shots.push(shot);
        Ok(self.shots.len())
    }

    /// The number of shots taken.
    #[must_use]
    pub fn shot_count(&self) -> usize {
        self.shots.len()
    }

    /// Combines the shots (outliers rejected by median / MAD, the rest averaged) into
    /// `{ focal_per_long_side, focal_rel_sigma, focal_px, focal_px_per_shot, used, width_px,
    /// height_px }`; noise per shot: 1 px of width, 1 cm of distance.
    ///
    /// # Errors
    /// `CalibrationTooFewMeasurements` with no shot; `CalibrationDegenerate` when every shot
    /// was rejected.
    pub fn finish(&self) -> Result<JsValue, JsValue> {
        let result = calibrate_known_width(
            &self.shots,
            &self.object,
            &ShotNoise::default(),
            self.width_px,
            self.height_px,
        )
        .map_err(|err| calibration_error(&err))?;
        to_js(&Finished {
            focal_per_long_side: result.intrinsics.focal_per_long_side,
            focal_rel_sigma: result.intrinsics.focal_rel_sigma,
            focal_px: result.focal_px,
            focal_px_per_shot: result.focal_px_per_shot,
            used: result.used,
            width_px: self.width_px,
            height_px: self.height_px,
        })
    }

    /// Checks a calibration (`focal_per_long_side`, `focal_rel_sigma`, dimensionless) on the
    /// latest frame, the object placed at `distance_m` (metres): `{ measured_m, expected_m,
    /// sigma_m, error_rel, passed }`, passed within `tolerance_rel` (e.g. 0.05 for 5 %).
    ///
    /// # Errors
    /// `CalibrationNoObject` unless the latest frame was judged `found`;
    /// `CalibrationInvalidInput` for a bad focal length, distance or tolerance.
    pub fn check(
        &self,
        focal_per_long_side: f64,
        focal_rel_sigma: f64,
        distance_m: f64,
        tolerance_rel: f64,
    ) -> Result<JsValue, JsValue> {
        let shot = self.shot_at(distance_m)?;
        let intrinsics = CameraIntrinsics {
            focal_per_long_side,
            principal_point_rel: [0.5, 0.5],
            calibrated: true,
            focal_rel_sigma,
        };
        let camera = CameraModel::new(&intrinsics, self.width_px, self.height_px)
            .map_err(|err| calibration_error(&err.into()))?;
        let validation: Validation = validate_known_width(
            &camera,
            &self.object,
            &shot,
            &ShotNoise::default(),
            tolerance_rel,
        )
        .map_err(|err| calibration_error(&err))?;
        to_js(&validation)
    }
}

impl Calibrator {
    /// The shot the latest frame gives at `distance_m`, checked.
    fn shot_at(&self, distance_m: f64) -> Result<Shot, JsValue> {
        let width_px = self.found_width_px.ok_or_else(|| {
            named_error(
                "CalibrationNoObject",
                "the reference object is not found in the latest frame",
            )
        })?;
        if !(distance_m.is_finite() && (0.05..=50.0).contains(&distance_m)) {
            let err = CalibrationError::InvalidInput {
                field: "distance_m",
                value: distance_m.to_string(),
                expected: "0.05–50 m",
            };
            return Err(calibration_error(&err));
        }
        Ok(Shot {
            width_px,
            distance_m,
        })
    }
}

/// The camera of a photo `width_px × height_px` (pixels, any scale) whose EXIF gives the
/// 35 mm-equivalent focal length `focal_35mm_mm` (millimetres): the core's `CameraIntrinsics`
/// (`focal_per_long_side`, `principal_point_rel`, `calibrated`, `focal_rel_sigma`).
///
/// # Errors
/// A JS `Error` named `CalibrationInvalidInput` for a focal length outside 8–1000 mm (0 means
/// "unknown" in EXIF) or an empty size.
#[wasm_bindgen]
pub fn camera_from_35mm_equivalent(
    focal_35mm_mm: f64,
    width_px: u32,
    height_px: u32,
) -> Result<JsValue, JsValue> {
    let camera = intrinsics_from_35mm_equivalent(focal_35mm_mm, width_px, height_px)
        .map_err(|err| calibration_error(&err))?;
    to_js(&camera)
}

/// The camera in force for the page's settings, as the engine takes it: the focal length the user
/// stated (`stated_focal`, the `EngineConfig` field: `{ hfov_deg }` in degrees or
/// `{ focal_per_long_side }`), else `camera` (a stored calibration's `CameraIntrinsics`), else the
/// phone default. Returns the core's `CameraIntrinsics`.
///
/// # Errors
/// A JS `Error` named `InvalidConfig` for an object that is neither, or a field of view out of
/// range.
#[wasm_bindgen]
pub fn camera_in_force(camera: JsValue, stated_focal: JsValue) -> Result<JsValue, JsValue> {
    let given = |value: &JsValue| !(value.is_undefined() || value.is_null());
    let intrinsics = if given(&stated_focal) {
        let stated: StatedFocal = serde_wasm_bindgen::from_value(stated_focal)
            .map_err(|err| named_error("InvalidConfig", &format!("stated_focal: {err}")))?;
        stated.intrinsics().map_err(|e| core_error(&e))?
    } else if given(&camera) {
        serde_wasm_bindgen::from_value(camera)
            .map_err(|err| named_error("InvalidConfig", &format!("camera: {err}")))?
    } else {
        CameraIntrinsics::phone_default()
    };
    to_js(&intrinsics)
}

/// The camera height typed in by the user (metres, 0.2–2.5): `{ height_m, sigma_m, source }`.
///
/// # Errors
/// A JS `Error` named `CalibrationInvalidInput` for a height out of range.
#[wasm_bindgen]
pub fn camera_height_entered(height_m: f64) -> Result<JsValue, JsValue> {
    height(height_entered(height_m))
}

/// The camera height of a user `body_height_m` tall (metres, 0.5–2.6) holding the phone at
/// `hold` (`eye`, `chest` or `waist`): `{ height_m, sigma_m, source }` (metres).
///
/// # Errors
/// A JS `Error` named `CalibrationInvalidInput` for a body height out of range or an unknown hold.
#[wasm_bindgen]
pub fn camera_height_from_body(body_height_m: f64, hold: &str) -> Result<JsValue, JsValue> {
    let hold = match hold {
        "eye" => HoldPosition::Eye,
        "chest" => HoldPosition::Chest,
        "waist" => HoldPosition::Waist,
        other => {
            let err = CalibrationError::InvalidInput {
                field: "hold",
                value: other.to_owned(),
                expected: "one of: eye, chest, waist",
            };
            return Err(calibration_error(&err));
        }
    };
    height(height_from_body(body_height_m, hold))
}

/// The result of [`camera_height_from_floor_aims`], flat like the other heights.
#[derive(Serialize)]
struct Aimed {
    /// The camera height (metres): the mean over the inlier aims.
    height_m: f64,
    /// Its standard deviation (metres).
    sigma_m: f64,
    /// `floor_aims`.
    source: HeightSource,
    /// The height from each aim (metres), in the order given.
    per_aim_height_m: Vec<f64>,
    /// Whether each aim was used (false: rejected as an outlier).
    used: Vec<bool>,
    /// The orientation sensor's noise within aims (degrees).
    pitch_noise_deg: f64,
}

/// One aim at a floor mark, as the page records it.
#[derive(Deserialize)]
struct AimInput {
    /// Horizontal distance from the camera to the mark (metres).
    distance_m: f64,
    /// The orientation samples recorded while the user held the aim (the core's JSON shape).
    samples: Vec<OrientationSample>,
}

/// The camera height from aims at floor marks: `aims` is `[{ distance_m, samples }]`, each the
/// mark's horizontal distance (metres, 0.3–10) and the `OrientationSample`s recorded while the
/// centre of the view was held on it (at least 15). Returns `{ height_m, sigma_m, source,
/// per_aim_height_m, used, pitch_noise_deg }` (metres; the sensor's noise in degrees).
///
/// # Errors
/// A JS `Error` named `CalibrationInvalidInput` for a malformed list, a distance, aim angle or
/// height out of range; `CalibrationTooFewMeasurements` for no aim or too few samples in one.
#[wasm_bindgen]
pub fn camera_height_from_floor_aims(aims: JsValue) -> Result<JsValue, JsValue> {
    let aims: Vec<AimInput> = serde_wasm_bindgen::from_value(aims)
        .map_err(|err| named_error("CalibrationInvalidInput", &format!("floor aims: {err}")))?;
    let aims: Vec<FloorAim<'_>> = aims
        .iter()
        .map(|aim| FloorAim {
            distance_m: aim.distance_m,
            samples: &aim.samples,
        })
        .collect();
    // The view centre's ray is the optical axis (principal point centred): any focal will do.
    let camera = CameraModel::new(&CameraIntrinsics::default(), 640, 480)
        .map_err(|err| calibration_error(&err.into()))?;
    let result = height_from_floor_aims(&aims, &camera).map_err(|err| calibration_error(&err))?;
    to_js(&Aimed {
        height_m: result.height.height_m,
        sigma_m: result.height.sigma_m,
        source: result.height.source,
        per_aim_height_m: result.per_aim_height_m,
        used: result.used,
        pitch_noise_deg: result.pitch_noise_deg,
    })
}

/// A height result as a plain object, or its error.
fn height(result: Result<CameraHeight, CalibrationError>) -> Result<JsValue, JsValue> {
    to_js(&result.map_err(|err| calibration_error(&err))?)
}

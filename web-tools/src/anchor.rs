//! The AR anchor mode's maths at the boundary (seed 002 §3.3): WebXR poses in, the camera →
//! anchor distance with its uncertainty out, through [`sightline::methods::anchor`].
//!
//! Frame: the WebXR reference space the page asked for (`local`): right-handed, `y` up, metres.
//! A pose is an `XRRigidTransform`'s `position` `[x, y, z]` and `orientation` `[x, y, z, w]`
//! (view space → reference space). Wrong array lengths and values the core rejects arrive as
//! JS `Error`s named after the reason (`InvalidInput`, `BeyondRange`, …); nothing here panics.

use serde::Serialize;
use sightline::methods::anchor::{
    estimate_euclidean, estimate_horizontal, geometry, point_from_depth, AnchorNoise, XrPose,
};
use sightline::methods::NotApplicable;
use wasm_bindgen::prelude::*;

use sightline_web_edge::named_error;

/// A JS `Error` named after why a method does not apply (`InvalidInput`, `BeyondRange`,
/// `NoMatch`, …), its message saying what was being computed.
pub(crate) fn not_applicable_error(reason: NotApplicable, what: &str) -> JsValue {
    let name = match reason {
        NotApplicable::NoPose => "NoPose",
        NotApplicable::AtOrAboveHorizon => "AtOrAboveHorizon",
        NotApplicable::BeyondRange => "BeyondRange",
        NotApplicable::NoKnownSize => "NoKnownSize",
        NotApplicable::InvalidInput => "InvalidInput",
        NotApplicable::Unsupported => "Unsupported",
        NotApplicable::NoMatch => "NoMatch",
    };
    named_error(name, &format!("{what}: {name}"))
}

/// Copies a JS array of exactly `N` numbers, or names the mismatch (`InvalidInput`).
pub(crate) fn exactly<const N: usize>(values: &[f64], what: &str) -> Result<[f64; N], JsValue> {
    values.try_into().map_err(|_| {
        named_error(
            "InvalidInput",
            &format!("{what}: expected {N} numbers, got {}", values.len()),
        )
    })
}

/// The camera pose from its position (metres) and orientation quaternion `(x, y, z, w)`.
fn pose(position_m: &[f64], orientation_xyzw: &[f64], what: &str) -> Result<XrPose, JsValue> {
    Ok(XrPose {
        position_m: exactly(position_m, &format!("{what} position"))?,
        orientation_xyzw: exactly(orientation_xyzw, &format!("{what} orientation"))?,
    })
}

/// Where the anchor is, seen from the camera: what [`anchor_distance`] returns.
#[derive(Debug, Clone, Copy, Serialize)]
struct AnchorReading {
    /// Straight-line distance camera → anchor (metres): seed 002's measure.
    distance_m: f64,
    /// One SD of `distance_m` (metres).
    sigma_m: f64,
    /// Distance along the floor (metres).
    horizontal_m: f64,
    /// One SD of `horizontal_m` (metres).
    horizontal_sigma_m: f64,
    /// Bearing relative to where the camera faces (degrees, positive to the right).
    bearing_deg: f64,
    /// Height of the anchor above the camera (metres; negative below).
    height_m: f64,
}

/// The distance from the camera at `camera_position_m` (`[x, y, z]`, metres) with orientation
/// `camera_orientation_xyzw` (a quaternion `[x, y, z, w]`) to the anchor at `anchor_m`
/// (`[x, y, z]`, metres), all in one WebXR reference space. `depth_sensing` says the anchor came
/// from a depth-sensing sample (its error grows as `d²`) rather than a hit test on a detected
/// plane (2 % of the distance).
///
/// Returns `{ distance_m, sigma_m, horizontal_m, horizontal_sigma_m, bearing_deg, height_m }`.
///
/// # Errors
/// A JS `Error` named `InvalidInput` for arrays of the wrong length, non-finite values or a zero
/// quaternion (and for an anchor straight above or below the camera), `BeyondRange` beyond the
/// methods' range ([`sightline::methods::MAX_RANGE_M`]).
#[wasm_bindgen]
pub fn anchor_distance(
    camera_position_m: &[f64],
    camera_orientation_xyzw: &[f64],
    anchor_m: &[f64],
    depth_sensing: bool,
) -> Result<JsValue, JsValue> {
    let what = "anchor distance";
    let camera = pose(camera_position_m, camera_orientation_xyzw, "camera")?;
    let anchor = exactly(anchor_m, "anchor")?;
    let noise = if depth_sensing {
        AnchorNoise::DEPTH_SENSING
    } else {
        AnchorNoise::HIT_TEST
    };
    let failed = |reason| not_applicable_error(reason, what);
    let g = geometry(&camera, anchor).map_err(failed)?;
    let euclidean = estimate_euclidean(&camera, anchor, &noise).map_err(failed)?;
    let horizontal = estimate_horizontal(&camera, anchor, &noise).map_err(failed)?;
    let reading = AnchorReading {
        distance_m: euclidean.distance_m,
        sigma_m: euclidean.sigma_m,
        horizontal_m: horizontal.distance_m,
        horizontal_sigma_m: horizontal.sigma_m,
        bearing_deg: g.bearing_rad.to_degrees(),
        height_m: g.height_m,
    };
    serde_wasm_bindgen::to_value(&reading)
        .map_err(|err| named_error("SerializeError", &err.to_string()))
}

/// The reference-space point `[x, y, z]` (metres) of a depth-sensing sample: `depth_m` (metres
/// along the view's `−z`, as `XRCPUDepthInformation.getDepthInMeters(u, v)` gives it) at
/// normalised view coordinates `(u, v)` (0–1 from the image's top left), for the view at
/// `view_position_m` / `view_orientation_xyzw` with `projection` (`XRView.projectionMatrix`,
/// 16 numbers, column-major).
///
/// # Errors
/// A JS `Error` named `InvalidInput` for arrays of the wrong length, a bad pose, a singular
/// projection, coordinates outside 0–1 or a depth that is not finite and positive.
#[wasm_bindgen]
pub fn anchor_from_depth(
    view_position_m: &[f64],
    view_orientation_xyzw: &[f64],
    projection: &[f64],
    u: f64,
    v: f64,
    depth_m: f64,
) -> Result<Vec<f64>, JsValue> {
    let view = pose(view_position_m, view_orientation_xyzw, "view")?;
    let projection: [f64; 16] = exactly(projection, "projection matrix")?;
    point_from_depth(&view, &projection, u, v, depth_m)
        .map(|p| p.to_vec())
        .map_err(|reason| not_applicable_error(reason, "depth-sensing anchor"))
}

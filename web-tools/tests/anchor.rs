//! The AR anchor binding, tested in headless Chromium: WebXR-shaped poses in, the camera →
//! anchor distance and its SD out; wrong shapes and values arrive as named JS `Error`s.
//!
//! Run: `WASM_BINDGEN_USE_BROWSER=1 cargo test --target wasm32-unknown-unknown -p sightline-web-tools`.
#![cfg(target_arch = "wasm32")]
#![allow(clippy::expect_used, reason = "tests fail loudly")]

use js_sys::Reflect;
use sightline::methods::MAX_RANGE_M;
use sightline_web_tools::anchor::{anchor_distance, anchor_from_depth};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};

wasm_bindgen_test_configure!(run_in_browser);

/// A camera 1.4 m above the floor of the reference space.
const CAMERA_M: [f64; 3] = [0.0, 1.4, 0.0];
/// Facing the reference space's −z.
const IDENTITY: [f64; 4] = [0.0, 0.0, 0.0, 1.0];

/// A number property of a JS object.
fn number(object: &JsValue, key: &str) -> f64 {
    Reflect::get(object, &JsValue::from_str(key))
        .expect("readable property")
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is a number"))
}

/// The `name` of a JS error value.
fn error_name(value: &JsValue) -> String {
    let error: &js_sys::Error = value.dyn_ref().expect("a JS Error");
    String::from(error.name())
}

fn close(got: f64, want: f64, what: &str) {
    assert!((got - want).abs() < 1e-9, "{what}: got {got}, want {want}");
}

#[wasm_bindgen_test]
fn distance_bearing_and_sigma_of_a_floor_anchor() {
    // On the floor 3 m ahead and 1 m to the right.
    let r = anchor_distance(&CAMERA_M, &IDENTITY, &[1.0, 0.0, -3.0], false).expect("valid");
    let euclidean = (1.0f64 + 1.96 + 9.0).sqrt();
    close(number(&r, "distance_m"), euclidean, "distance");
    close(number(&r, "horizontal_m"), 10f64.sqrt(), "horizontal");
    close(
        number(&r, "bearing_deg"),
        (1.0f64 / 3.0).atan().to_degrees(),
        "bearing",
    );
    close(number(&r, "height_m"), -1.4, "height");
    // Hit test: 2 cm tracking and 2 % of the distance.
    close(
        number(&r, "sigma_m"),
        0.02f64.hypot(0.02 * euclidean),
        "sigma",
    );
    // Depth sensing: 2 cm and 1 cm·(d/1 m)², larger than the hit test's at this range.
    let depth = anchor_distance(&CAMERA_M, &IDENTITY, &[1.0, 0.0, -3.0], true).expect("valid");
    close(
        number(&depth, "sigma_m"),
        0.02f64.hypot(0.01 * euclidean * euclidean),
        "depth sigma",
    );
}

#[wasm_bindgen_test]
fn the_camera_orientation_turns_the_bearing_not_the_distance() {
    // Turned 90° to the left (about +y): now facing −x. An anchor 3 m along −x is dead ahead.
    let half = std::f64::consts::FRAC_PI_4;
    let left = [0.0, half.sin(), 0.0, half.cos()];
    let r = anchor_distance(&CAMERA_M, &left, &[-3.0, 1.4, 0.0], false).expect("valid");
    close(number(&r, "distance_m"), 3.0, "distance");
    close(number(&r, "bearing_deg"), 0.0, "bearing");
    // The same anchor from the unturned camera lies 90° to the left.
    let r = anchor_distance(&CAMERA_M, &IDENTITY, &[-3.0, 1.4, 0.0], false).expect("valid");
    close(number(&r, "bearing_deg"), -90.0, "bearing unturned");
    // An unnormalised quaternion means the same rotation.
    let scaled = left.map(|c| c * 3.0);
    let r = anchor_distance(&CAMERA_M, &scaled, &[-3.0, 1.4, 0.0], false).expect("valid");
    close(number(&r, "bearing_deg"), 0.0, "bearing scaled quaternion");
}

/// Camera position, camera orientation, anchor and the error's expected name.
type Case<'a> = (&'a [f64], &'a [f64], &'a [f64], &'a str);

#[wasm_bindgen_test]
fn bad_shapes_and_values_are_named_errors_not_panics() {
    // Straight ahead, a metre beyond the farthest distance any method reports.
    const BEYOND: [f64; 3] = [0.0, 1.4, -(MAX_RANGE_M + 1.0)];
    let cases: [Case; 7] = [
        (&[0.0, 1.4], &IDENTITY, &[0.0, 0.0, -1.0], "InvalidInput"),
        (
            &CAMERA_M,
            &[0.0, 0.0, 1.0],
            &[0.0, 0.0, -1.0],
            "InvalidInput",
        ),
        (&CAMERA_M, &IDENTITY, &[], "InvalidInput"),
        (&CAMERA_M, &[0.0; 4], &[0.0, 0.0, -1.0], "InvalidInput"),
        (
            &[f64::NAN, 0.0, 0.0],
            &IDENTITY,
            &[0.0, 0.0, -1.0],
            "InvalidInput",
        ),
        (
            &CAMERA_M,
            &IDENTITY,
            &[0.0, f64::INFINITY, -1.0],
            "InvalidInput",
        ),
        (&CAMERA_M, &IDENTITY, &BEYOND, "BeyondRange"),
    ];
    for (position, orientation, anchor, name) in cases {
        let err = anchor_distance(position, orientation, anchor, false).expect_err("refused");
        assert_eq!(
            error_name(&err),
            name,
            "{position:?} {orientation:?} {anchor:?}"
        );
    }
    // The camera itself as the anchor: no distance, so no estimate (zero is not a distance).
    let err = anchor_distance(&CAMERA_M, &IDENTITY, &CAMERA_M, false).expect_err("refused");
    assert_eq!(error_name(&err), "InvalidInput");
}

/// An OpenGL-style perspective projection (column-major), 90° vertical field of view, square.
fn projection() -> [f64; 16] {
    let (near, far) = (0.1, 100.0);
    let mut m = [0.0; 16];
    m[0] = 1.0;
    m[5] = 1.0;
    m[10] = (far + near) / (near - far);
    m[11] = -1.0;
    m[14] = 2.0 * far * near / (near - far);
    m
}

#[wasm_bindgen_test]
fn a_depth_sample_becomes_a_reference_space_point() {
    // The image centre at 2 m: straight ahead of the camera.
    let p = anchor_from_depth(&CAMERA_M, &IDENTITY, &projection(), 0.5, 0.5, 2.0).expect("valid");
    assert_eq!(p.len(), 3);
    for (got, want) in p.iter().zip([0.0, 1.4, -2.0]) {
        close(*got, want, "centre point");
    }
    // The bottom edge of a 90° view at 2 m depth: 2 m below the axis.
    let p = anchor_from_depth(&CAMERA_M, &IDENTITY, &projection(), 0.5, 1.0, 2.0).expect("valid");
    for (got, want) in p.iter().zip([0.0, -0.6, -2.0]) {
        close(*got, want, "bottom point");
    }
    // And that point's distance from the camera is the slanted ray's: 2·√2.
    let r = anchor_distance(&CAMERA_M, &IDENTITY, &p, true).expect("valid");
    close(
        number(&r, "distance_m"),
        2.0 * 2f64.sqrt(),
        "slant distance",
    );
}

#[wasm_bindgen_test]
fn bad_depth_samples_are_named_errors() {
    let m = projection();
    let singular = [0.0; 16];
    let bad: [(&[f64], f64, f64, f64); 5] = [
        (&m[..15], 0.5, 0.5, 2.0),
        (&singular, 0.5, 0.5, 2.0),
        (&m, 1.5, 0.5, 2.0),
        (&m, 0.5, 0.5, 0.0),
        (&m, 0.5, 0.5, f64::NAN),
    ];
    for (projection, u, v, depth) in bad {
        let err =
            anchor_from_depth(&CAMERA_M, &IDENTITY, projection, u, v, depth).expect_err("refused");
        assert_eq!(error_name(&err), "InvalidInput", "{u} {v} {depth}");
    }
}

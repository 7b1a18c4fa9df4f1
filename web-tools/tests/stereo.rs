//! The bindings of the stereo pair page and the two-shot check, tested in
//! headless Chromium: values in the units the page uses, reasons as named JS `Error`s.
//!
//! Run: `WASM_BINDGEN_USE_BROWSER=1 cargo test --target wasm32-unknown-unknown -p sightline-web-tools`.
#![cfg(target_arch = "wasm32")]
#![allow(clippy::expect_used, reason = "tests fail loudly")]

use js_sys::{Reflect, JSON};
use sightline_web_tools::stereo::{stereo_colour_blob, two_shot_check, BASELINE_SIGMA_M};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};

wasm_bindgen_test_configure!(run_in_browser);

/// A property of a JS object.
fn get(object: &JsValue, key: &str) -> JsValue {
    Reflect::get(object, &JsValue::from_str(key)).expect("readable property")
}

/// A number property of a JS object.
fn number(object: &JsValue, key: &str) -> f64 {
    get(object, key)
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is a number"))
}

/// The `name` of a JS error value.
fn error_name(value: &JsValue) -> String {
    let error: &js_sys::Error = value.dyn_ref().expect("a JS Error");
    String::from(error.name())
}

fn json(text: &str) -> JsValue {
    JSON::parse(text).expect("test JSON parses")
}

const W: u32 = 160;
const H: u32 = 100;

/// A grey RGBA picture with a saturated square of `rgb`, `side` px, its left edge at `x0`.
fn square(x0: u32, side: u32, rgb: [u8; 3]) -> Vec<u8> {
    let mut rgba = vec![90u8; (W * H * 4) as usize];
    let y0 = (H - side) / 2;
    for y in y0..y0 + side {
        for x in x0..x0 + side {
            let i = ((y * W + x) * 4) as usize;
            rgba[i..i + 3].copy_from_slice(&rgb);
        }
    }
    rgba
}

const RED: [u8; 3] = [210, 25, 35];
const BLUE: [u8; 3] = [30, 60, 220];

/// A calibrated camera whose focal length is 2.5 × the long side: 400 px at 160 px.
fn camera() -> JsValue {
    json(
        r#"{"focal_per_long_side": 2.5, "principal_point_rel": [0.5, 0.5],
            "calibrated": true, "focal_rel_sigma": 0.02}"#,
    )
}

#[wasm_bindgen_test]
fn a_coloured_square_shifted_by_20_px_is_2_m_away() {
    // Z = B·f/d = 0.1 m · 400 px / 20 px.
    let (left, right) = (square(80, 20, RED), square(60, 20, RED));
    let r = stereo_colour_blob(&left, &right, W, H, 0.1, camera(), "red").expect("found");
    assert!((number(&r, "disparity_px") - 20.0).abs() < 0.1);
    assert!((number(&r, "focal_px") - 400.0).abs() < 1e-9);
    let z = number(&r, "distance_m");
    // Seed 003's way: the points matched inside the blob (its vertical edges) give the depth.
    let way = get(&r, "way").as_string().expect("a way");
    assert_eq!(way, "points");
    assert!(
        number(&r, "points_used") >= 10.0,
        "{}",
        number(&r, "points_used")
    );
    assert!((z - 2.0).abs() < 0.01, "{z}");
    assert!((number(&r, "centroid_distance_m") - 2.0).abs() < 1e-9);
    // σ: disparity at least 0.3 px → Z²·0.3/(B·f) = 0.03 m (more with the points' spread);
    // focal 2 %; baseline 2 mm of 10 cm.
    let least = 0.03f64.hypot(z * 0.02f64.hypot(BASELINE_SIGMA_M / 0.1));
    let sigma = number(&r, "sigma_m");
    assert!(
        sigma > least * 0.999 && sigma < least * 1.1,
        "{sigma} vs {least}"
    );
    assert_eq!(get(&r, "calibrated").as_bool(), Some(true));
    // Without a calibration: the phone default (f ≈ 0.75 × long side), flagged, and less sure.
    let d = stereo_colour_blob(&left, &right, W, H, 0.1, JsValue::UNDEFINED, "red").expect("ok");
    assert_eq!(get(&d, "calibrated").as_bool(), Some(false));
    assert!(number(&d, "focal_px") < 130.0);
    assert!(number(&d, "sigma_m") / number(&d, "distance_m") > 0.09);
    // The colour chosen is the one found: a blue square is no red object.
    let (bl, br) = (square(80, 20, BLUE), square(70, 20, BLUE));
    let b = stereo_colour_blob(&bl, &br, W, H, 0.1, camera(), "blue").expect("blue found");
    assert!((number(&b, "distance_m") - 4.0).abs() < 0.02);
    let err = stereo_colour_blob(&bl, &br, W, H, 0.1, camera(), "red").expect_err("no red");
    assert_eq!(error_name(&err), "NoMatch");
}

#[wasm_bindgen_test]
fn stereo_failures_are_named_errors_not_panics() {
    let (left, right) = (square(80, 20, RED), square(60, 20, RED));
    let grey = vec![90u8; (W * H * 4) as usize];
    let cam = camera;
    let cases: [(Result<JsValue, JsValue>, &str); 7] = [
        // Swapped pictures: the disparity is negative.
        (
            stereo_colour_blob(&right, &left, W, H, 0.1, cam(), "red"),
            "BeyondRange",
        ),
        (
            stereo_colour_blob(&left, &grey, W, H, 0.1, cam(), "red"),
            "NoMatch",
        ),
        (
            stereo_colour_blob(&left, &right[..400], W, H, 0.1, cam(), "red"),
            "FrameSizeMismatch",
        ),
        (
            stereo_colour_blob(&left, &right, W, H, 0.0, cam(), "red"),
            "InvalidConfig",
        ),
        (
            stereo_colour_blob(&left, &right, W, H, f64::NAN, cam(), "red"),
            "InvalidConfig",
        ),
        (
            stereo_colour_blob(
                &left,
                &right,
                W,
                H,
                0.1,
                json(r#"{"focal_per_long_side": -1}"#),
                "red",
            ),
            "InvalidConfig",
        ),
        (
            stereo_colour_blob(&left, &right, W, H, 0.1, cam(), "purple"),
            "InvalidInput",
        ),
    ];
    for (i, (result, name)) in cases.into_iter().enumerate() {
        let err = result.expect_err("refused");
        assert_eq!(error_name(&err), name, "case {i}");
    }
    let err = stereo_colour_blob(&[], &[], 0, 0, 0.1, cam(), "red").expect_err("empty");
    assert_eq!(error_name(&err), "InvalidConfig");
}

/// A `deviceorientation` sample as the page sends it.
fn sample(alpha: f64, beta: f64) -> JsValue {
    json(&format!(
        r#"{{"t_ms": 0, "screen_angle_deg": 0,
            "reading": {{"kind": "euler", "alpha_deg": {alpha}, "beta_deg": {beta}, "gamma_deg": 0}}}}"#
    ))
}

#[wasm_bindgen_test]
fn the_two_shot_check_catches_a_turn_of_the_phone() {
    let steady = two_shot_check(sample(30.0, 85.0), sample(30.4, 85.0), 1.0).expect("valid");
    assert_eq!(
        get(&steady, "outcome").as_string().as_deref(),
        Some("steady")
    );
    assert!((number(&steady, "rotation_deg") - 0.4).abs() < 1e-6);
    let turned = two_shot_check(sample(30.0, 85.0), sample(35.0, 85.0), 1.0).expect("valid");
    assert_eq!(
        get(&turned, "outcome").as_string().as_deref(),
        Some("rotated_too_much")
    );
    let message = get(&turned, "message").as_string().expect("a message key");
    assert_eq!(message, "twoShotTurned");
    let none = two_shot_check(JsValue::NULL, sample(30.0, 85.0), 1.0).expect("valid");
    assert_eq!(
        get(&none, "outcome").as_string().as_deref(),
        Some("no_orientation")
    );
    assert!(get(&none, "rotation_deg").is_undefined());
    let err = two_shot_check(json(r#"{"t_ms": 0}"#), sample(30.0, 85.0), 1.0).expect_err("bad");
    assert_eq!(error_name(&err), "InvalidInput");
}

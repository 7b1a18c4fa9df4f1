//! The calibration boundary, in headless Chromium: a drawn sheet is found and measured (±1 %),
//! shots combine into the focal length it was drawn with, a check measures the distance back,
//! and every bad input arrives as a named JS `Error` (never a panic).
//!
//! Run: `WASM_BINDGEN_USE_BROWSER=1 cargo test --target wasm32-unknown-unknown -p sightline-web-tools`.
#![cfg(target_arch = "wasm32")]
#![allow(clippy::expect_used, reason = "tests fail loudly")]

use js_sys::{Reflect, JSON};
use sightline_web_tools::{
    camera_from_35mm_equivalent, camera_height_entered, camera_height_from_body,
    camera_height_from_floor_aims, camera_in_force, Calibrator,
};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};

wasm_bindgen_test_configure!(run_in_browser);

const W: u32 = 320;
const H: u32 = 240;
/// The focal length the frames are drawn with (pixels at 320 × 240).
const FOCAL_PX: f64 = 260.0;
/// A4's long and short sides (metres).
const A4: (f64, f64) = (0.297, 0.210);

/// A JS value parsed from JSON.
fn json(text: &str) -> JsValue {
    JSON::parse(text).expect("test JSON parses")
}

/// A property of a JS object.
fn get(object: &JsValue, key: &str) -> JsValue {
    Reflect::get(object, &JsValue::from_str(key)).expect("readable property")
}

/// A number property of a JS object.
fn number(object: &JsValue, key: &str) -> f64 {
    get(object, key).as_f64().expect("a number")
}

/// The `name` of a JS error value.
fn error_name(value: &JsValue) -> String {
    let error: &js_sys::Error = value.dyn_ref().expect("a JS Error");
    String::from(error.name())
}

/// An RGBA frame: a light `w_px × h_px` rectangle centred on a dark background (edges drawn
/// with their area coverage).
fn sheet_frame(w_px: f64, h_px: f64) -> Vec<u8> {
    let (cx, cy) = (f64::from(W) / 2.0, f64::from(H) / 2.0);
    let cover = |p: f64, lo: f64, hi: f64| ((p + 1.0).min(hi) - p.max(lo)).max(0.0);
    let mut rgba = Vec::with_capacity((W * H * 4) as usize);
    for y in 0..H {
        let fy = cover(f64::from(y), cy - h_px / 2.0, cy + h_px / 2.0);
        for x in 0..W {
            let fx = cover(f64::from(x), cx - w_px / 2.0, cx + w_px / 2.0);
            let v = (50.0 + 190.0 * fx * fy).round() as u8;
            rgba.extend_from_slice(&[v, v, v, 255]);
        }
    }
    rgba
}

/// The frame of an A4 sheet at `distance_m`.
fn a4_at(distance_m: f64) -> Vec<u8> {
    sheet_frame(FOCAL_PX * A4.0 / distance_m, FOCAL_PX * A4.1 / distance_m)
}

fn a4_calibrator() -> Calibrator {
    Calibrator::new(json(r#"{"kind": "a4"}"#), W, H).expect("valid calibrator")
}

#[wasm_bindgen_test]
fn a_drawn_sheet_calibrates_to_the_focal_length_it_was_drawn_with() {
    let mut calibrator = a4_calibrator();
    let analysis = calibrator.analyse(&a4_at(1.0)).expect("right size");
    assert_eq!(
        get(&analysis, "outcome").as_string().as_deref(),
        Some("found")
    );
    let width_px = number(&analysis, "width_px");
    assert!(
        (width_px / (FOCAL_PX * A4.0) - 1.0).abs() < 0.01,
        "width {width_px}"
    );
    assert_eq!(js_sys::Array::from(&get(&analysis, "quad")).length(), 4);
    for n in 1..=3 {
        assert_eq!(calibrator.take_shot(1.0).expect("found"), n);
    }
    let result = calibrator.finish().expect("three shots");
    let focal = number(&result, "focal_per_long_side");
    let drawn = FOCAL_PX / f64::from(W);
    assert!((focal / drawn - 1.0).abs() < 0.01, "{focal} vs {drawn}");
    let sigma = number(&result, "focal_rel_sigma");
    assert!(sigma > 0.0 && sigma < 0.05, "sigma {sigma}");
    assert_eq!(number(&result, "width_px"), f64::from(W));

    // The check at 1.5 m measures 1.5 m back (the same drawing, the same bias).
    calibrator.analyse(&a4_at(1.5)).expect("right size");
    let check = calibrator.check(focal, sigma, 1.5, 0.05).expect("found");
    assert!((number(&check, "measured_m") - 1.5).abs() < 0.05);
    assert_eq!(number(&check, "expected_m"), 1.5);
    assert_eq!(get(&check, "passed").as_bool(), Some(true));
}

#[wasm_bindgen_test]
fn guidance_names_what_is_wrong_and_no_shot_is_taken_then() {
    let mut calibrator = a4_calibrator();
    let outcome = |c: &mut Calibrator, frame: &[u8]| {
        get(&c.analyse(frame).expect("right size"), "outcome")
            .as_string()
            .expect("a string")
    };
    assert_eq!(outcome(&mut calibrator, &a4_at(3.0)), "too_small");
    assert_eq!(
        outcome(&mut calibrator, &sheet_frame(120.0, 120.0)),
        "tilted"
    );
    assert_eq!(
        outcome(&mut calibrator, &vec![128; (W * H * 4) as usize]),
        "not_found"
    );
    let err = calibrator.take_shot(1.0).expect_err("nothing found");
    assert_eq!(error_name(&err), "CalibrationNoObject");
    assert_eq!(calibrator.shot_count(), 0);
    let err = calibrator.finish().expect_err("no shot");
    assert_eq!(error_name(&err), "CalibrationTooFewMeasurements");
}

#[wasm_bindgen_test]
fn bad_inputs_are_named_errors() {
    let err = Calibrator::new(json(r#"{"kind": "napkin"}"#), W, H)
        .err()
        .expect("unknown");
    assert_eq!(error_name(&err), "CalibrationInvalidInput");
    let custom = json(r#"{"kind": "custom", "long_side_m": 40.0, "short_side_m": null}"#);
    let err = Calibrator::new(custom, W, H).err().expect("too long");
    assert_eq!(error_name(&err), "CalibrationInvalidInput");
    let err = Calibrator::new(json(r#"{"kind": "a4"}"#), 8, H)
        .err()
        .expect("too small");
    assert_eq!(error_name(&err), "CalibrationInvalidInput");
    let mut calibrator = a4_calibrator();
    let err = calibrator.analyse(&[0; 16]).expect_err("wrong size");
    assert_eq!(error_name(&err), "FrameSizeMismatch");
    calibrator.analyse(&a4_at(1.0)).expect("right size");
    for distance in [f64::NAN, 0.0, 1e9] {
        let err = calibrator.take_shot(distance).expect_err("bad distance");
        assert_eq!(error_name(&err), "CalibrationInvalidInput");
    }
    let err = calibrator
        .check(f64::NAN, 0.01, 1.0, 0.05)
        .expect_err("bad focal");
    assert_eq!(error_name(&err), "CalibrationInvalidInput");
}

#[wasm_bindgen_test]
fn camera_height_entered_or_from_body_height() {
    let body = camera_height_from_body(1.75, "chest").expect("valid");
    assert!((number(&body, "height_m") - 0.72 * 1.75).abs() < 1e-9);
    assert_eq!(
        get(&body, "source").as_string().as_deref(),
        Some("body_height")
    );
    let entered = camera_height_entered(1.3).expect("valid");
    assert_eq!(number(&entered, "height_m"), 1.3);
    assert_eq!(number(&entered, "sigma_m"), 0.02);
    for err in [
        camera_height_from_body(1.75, "pocket").expect_err("unknown hold"),
        camera_height_from_body(3.5, "eye").expect_err("too tall"),
        camera_height_entered(f64::NAN).expect_err("not a number"),
    ] {
        assert_eq!(error_name(&err), "CalibrationInvalidInput");
    }
}

/// An aim at a mark `distance_m` away with the phone pitched `pitch_deg` down: 20 samples
/// (`deviceorientation` beta = 90° − pitch, ±0.5° of alternating noise).
fn aim_json(distance_m: f64, pitch_deg: f64) -> String {
    let samples: Vec<String> = (0..20)
        .map(|k| {
            let noise = if k % 2 == 0 { 0.5 } else { -0.5 };
            format!(
                r#"{{"t_ms": {}, "reading": {{"kind": "euler", "alpha_deg": 0, "beta_deg": {}, "gamma_deg": 0}}}}"#,
                k * 50,
                90.0 - pitch_deg + noise
            )
        })
        .collect();
    format!(
        r#"{{"distance_m": {distance_m}, "samples": [{}]}}"#,
        samples.join(",")
    )
}

#[wasm_bindgen_test]
fn camera_height_from_floor_aims_is_the_tilt_method_inverted() {
    // h = d · tan(pitch): 2 m at 35° and 1 m at 54.46° both give 1.40 m.
    let aims = format!("[{}, {}]", aim_json(2.0, 35.0), aim_json(1.0, 54.46));
    let result = camera_height_from_floor_aims(json(&aims)).expect("valid aims");
    let height_m = number(&result, "height_m");
    assert!(
        (height_m - 2.0 * 35f64.to_radians().tan()).abs() < 0.01,
        "{height_m}"
    );
    assert_eq!(
        get(&result, "source").as_string().as_deref(),
        Some("floor_aims")
    );
    let noise = number(&result, "pitch_noise_deg");
    assert!((noise - 0.5).abs() < 0.1, "noise {noise}");
    assert!(number(&result, "sigma_m") > 0.0);
    for (bad, name) in [
        ("[]".to_owned(), "CalibrationTooFewMeasurements"),
        (
            "[{\"distance_m\": 2}]".to_owned(),
            "CalibrationInvalidInput",
        ),
        (
            format!("[{}]", aim_json(20.0, 35.0)),
            "CalibrationInvalidInput",
        ),
        (
            "[{\"distance_m\": 2, \"samples\": []}]".to_owned(),
            "CalibrationTooFewMeasurements",
        ),
    ] {
        let err = camera_height_from_floor_aims(json(&bad)).expect_err("bad aims");
        assert_eq!(error_name(&err), name, "{bad}");
    }
}

#[wasm_bindgen_test]
fn a_photos_35mm_equivalent_becomes_its_camera_or_a_named_error() {
    // 26 mm on a 4:3 photo: diagonal / long side = 1.25, so 26 / 43.27 × 1.25 (the core's
    // diagonal convention), calibrated, with at least the rounding's SD (0.29 mm / 26 mm).
    let camera = camera_from_35mm_equivalent(26.0, 4032, 3024).expect("valid");
    let focal = number(&camera, "focal_per_long_side");
    assert!((focal - 26.0 / 43.27 * 1.25).abs() < 1e-9, "{focal}");
    assert_eq!(get(&camera, "calibrated").as_bool(), Some(true));
    assert!(number(&camera, "focal_rel_sigma") >= 0.29 / 26.0);
    // 0 is EXIF's "unknown"; 2000 mm is no phone's.
    for bad in [0.0, 2000.0, f64::NAN] {
        let err = camera_from_35mm_equivalent(bad, 4032, 3024).expect_err("out of range");
        assert_eq!(error_name(&err), "CalibrationInvalidInput", "{bad}");
    }
}

#[wasm_bindgen_test]
fn the_camera_in_force_is_the_stated_focal_then_the_calibration_then_the_default() {
    let calibration = json(
        r#"{"focal_per_long_side": 0.9, "principal_point_rel": [0.5, 0.5], "calibrated": true, "focal_rel_sigma": 0.04}"#,
    );
    // A field of view of 90° across the long side: f = 0.5 / tan 45° = 0.5, stated, σ 2 %.
    let stated = camera_in_force(calibration.clone(), json(r#"{"hfov_deg": 90}"#)).expect("valid");
    assert!((number(&stated, "focal_per_long_side") - 0.5).abs() < 1e-12);
    assert_eq!(get(&stated, "calibrated").as_bool(), Some(true));
    assert!((number(&stated, "focal_rel_sigma") - 0.02).abs() < 1e-12);
    let focal = camera_in_force(JsValue::UNDEFINED, json(r#"{"focal_per_long_side": 1.2}"#))
        .expect("valid");
    assert!((number(&focal, "focal_per_long_side") - 1.2).abs() < 1e-12);
    // No stated focal: the calibration as it is; nothing: the uncalibrated phone default.
    let calibrated = camera_in_force(calibration, JsValue::NULL).expect("valid");
    assert!((number(&calibrated, "focal_rel_sigma") - 0.04).abs() < 1e-12);
    let default = camera_in_force(JsValue::UNDEFINED, JsValue::UNDEFINED).expect("valid");
    assert_eq!(get(&default, "calibrated").as_bool(), Some(false));
    for bad in [
        r#"{"hfov_deg": 0}"#,
        r#"{"hfov_deg": 60, "extra": 1}"#,
        r#"{"zoom": 2}"#,
    ] {
        let err = camera_in_force(JsValue::UNDEFINED, json(bad)).expect_err("invalid");
        assert_eq!(error_name(&err), "InvalidConfig", "{bad}");
    }
}

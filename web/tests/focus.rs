//! The optical cue's binding (the engine's focus readings), tested in headless Chromium: the
//! estimate in metres, "unsupported" or "invalid_input" where it gives none.
//!
//! Run: `WASM_BINDGEN_USE_BROWSER=1 cargo test --target wasm32-unknown-unknown -p sightline-web`.
#![cfg(target_arch = "wasm32")]
#![allow(clippy::expect_used, reason = "tests fail loudly")]

use js_sys::{Reflect, JSON};
use sightline_web::Engine;
use wasm_bindgen::JsValue;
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

fn json(text: &str) -> JsValue {
    JSON::parse(text).expect("test JSON parses")
}

#[wasm_bindgen_test]
fn a_reported_focus_distance_becomes_an_optical_estimate() {
    let mut engine = Engine::new(json(r#"{"width_px": 64, "height_px": 48}"#)).expect("valid");
    let at_1m = engine.push_focus(0.0, Some(1.0), Some(0.1), Some(10.0), Some(0.01));
    let d = number(&at_1m, "distance_m");
    let sigma = number(&at_1m, "sigma_m");
    assert!((d - 1.0).abs() < 1e-12, "{d}");
    // The phone lens's depth of field: σ = d²/(H·√3) with H ≈ 2.97 m, about 0.19 m at 1 m.
    assert!((0.15..0.25).contains(&sigma), "{sigma}");
    // At 2 m the σ is four times larger (it grows as d²).
    let at_2m = engine.push_focus(10.0, Some(2.0), None, None, None);
    let ratio = number(&at_2m, "sigma_m") / sigma;
    assert!((ratio - 4.0).abs() < 0.05, "{ratio}");
    // No focus distance reported: the cue does not apply, and says so.
    let none = engine.push_focus(20.0, None, None, None, None);
    assert_eq!(
        get(&none, "not_applicable").as_string().as_deref(),
        Some("unsupported")
    );
    // Outside the reported range, or not a distance: invalid input, never a panic.
    for bad in [Some(0.05), Some(f64::NAN), Some(-1.0), Some(0.0)] {
        let r = engine.push_focus(30.0, bad, Some(0.1), Some(10.0), None);
        assert_eq!(
            get(&r, "not_applicable").as_string().as_deref(),
            Some("invalid_input"),
            "{bad:?}"
        );
    }
    // A non-finite time is simply not used; the engine goes on.
    engine.push_focus(f64::NAN, Some(1.0), None, None, None);
    engine
        .process_frame(40.0)
        .expect("frame after focus readings");
}

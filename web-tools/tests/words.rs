//! The single-shot answers' words at the boundary, in headless Chromium: the core's measured
//! lengths in the page's `{ units, step_m, language }`, and named errors (never a panic) for a
//! bad wording or a length that cannot be said.
//!
//! Run: `WASM_BINDGEN_USE_BROWSER=1 cargo test --target wasm32-unknown-unknown -p sightline-web-tools`.
#![cfg(target_arch = "wasm32")]
#![allow(clippy::expect_used, reason = "tests fail loudly")]

use js_sys::JSON;
use sightline_web_tools::words::{length_words, measurement_words};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};

wasm_bindgen_test_configure!(run_in_browser);

/// The page's wording object.
fn wording(units: &str, step_m: f64, language: &str) -> JsValue {
    JSON::parse(&format!(
        r#"{{"units": "{units}", "step_m": {step_m}, "language": "{language}"}}"#
    ))
    .expect("test JSON parses")
}

/// The `name` of a JS error value.
fn error_name(value: &JsValue) -> String {
    let error: &js_sys::Error = value.dyn_ref().expect("a JS Error");
    String::from(error.name())
}

#[wasm_bindgen_test]
fn lengths_in_the_users_units_and_language() {
    let said = |d, s, w| measurement_words(d, s, w).expect("valid");
    assert_eq!(
        said(2.43, 0.1, wording("metres", 0.7, "en")),
        "2.4 metres, give or take 10 centimetres"
    );
    assert_eq!(
        said(2.4, 0.1, wording("feet", 0.7, "en")),
        "7.9 feet, give or take 4 inches"
    );
    assert_eq!(
        said(2.38, 0.07, wording("steps", 0.7, "de")),
        "3,4 Schritte, plus minus 0,1 Schritte"
    );
    assert_eq!(
        length_words(0.07, wording("metres", 0.7, "de")).expect("valid"),
        "7 Zentimeter"
    );
}

#[wasm_bindgen_test]
fn a_bad_wording_or_length_is_a_named_error() {
    for (case, w) in [
        ("yards", wording("yards", 0.7, "en")),
        ("a 9 m step", wording("metres", 9.0, "en")),
        ("French", wording("metres", 0.7, "fr")),
        ("nothing", JsValue::UNDEFINED),
    ] {
        let err = measurement_words(2.0, 0.1, w).expect_err(case);
        assert_eq!(error_name(&err), "InvalidConfig", "{case}");
    }
    for (d, s) in [(f64::NAN, 0.1), (2.0, f64::INFINITY), (-1.0, 0.1)] {
        let err = measurement_words(d, s, wording("metres", 0.7, "en")).expect_err("unsayable");
        assert_eq!(error_name(&err), "InvalidInput", "{d} ± {s}");
    }
}

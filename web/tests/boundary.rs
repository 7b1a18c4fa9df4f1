//! The JS boundary, tested in headless Chromium: errors arrive as named JS `Error`s (never
//! panics), invalid samples are ignored without poisoning the next report, and the report has
//! the JSON shape the page reads; the optical cue's focus readings give an estimate in metres,
//! or say why not.
//!
//! Run: `WASM_BINDGEN_USE_BROWSER=1 cargo test --target wasm32-unknown-unknown -p sightline-web`
//! (chromedriver on PATH). A plain `#[test]` does not run under the wasm runner: every test here
//! is a `wasm_bindgen_test`.
#![cfg(target_arch = "wasm32")]
#![allow(clippy::expect_used, reason = "tests fail loudly")]

use js_sys::{Array, Object, Reflect, Uint8Array, JSON};
use sightline::methods::disnet::DisNetModel;
use sightline_web::Engine;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};

wasm_bindgen_test_configure!(run_in_browser);

const W: u32 = 64;
const H: u32 = 48;

/// A configuration object parsed from JSON, as the page builds it.
fn config_json(json: &str) -> JsValue {
    JSON::parse(json).expect("test JSON parses")
}

/// A small valid engine.
fn engine() -> Engine {
    Engine::new(
        config_json(&format!(
            r#"{{"width_px": {W}, "height_px": {H}, "camera_height_m": 1.4}}"#
        )),
        None,
    )
    .expect("valid config")
}

/// The `name` of a JS error value (panics, failing the test, when it is not an `Error`).
fn error_name(value: &JsValue) -> String {
    let error: &js_sys::Error = value.dyn_ref().expect("a JS Error");
    String::from(error.name())
}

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

/// Every key of a plain object, sorted.
fn keys(object: &JsValue) -> Vec<String> {
    let object: &Object = object.unchecked_ref();
    let mut keys: Vec<String> = Object::keys(object)
        .iter()
        .filter_map(|k| k.as_string())
        .collect();
    keys.sort();
    keys
}

/// Collects the path of every non-finite number found anywhere inside `value`.
fn non_finite_paths(value: &JsValue, path: &str, found: &mut Vec<String>) {
    if let Some(number) = value.as_f64() {
        if !number.is_finite() {
            found.push(format!("{path} = {number}"));
        }
    } else if Array::is_array(value) {
        for (i, item) in Array::from(value).iter().enumerate() {
            non_finite_paths(&item, &format!("{path}[{i}]"), found);
        }
    } else if value.is_object() {
        for key in keys(value) {
            non_finite_paths(&get(value, &key), &format!("{path}.{key}"), found);
        }
    }
}

/// Writes a grey gradient frame through a fresh view of WASM memory, as `engine.js` does.
fn write_frame_in_place(engine: &mut Engine) {
    let (ptr, len) = (engine.input_ptr(), engine.input_len());
    let memory: js_sys::WebAssembly::Memory = wasm_bindgen::memory().unchecked_into();
    let view = Uint8Array::new_with_byte_offset_and_length(
        &memory.buffer(),
        u32::try_from(ptr).expect("32-bit address"),
        u32::try_from(len).expect("32-bit length"),
    );
    let pixels: Vec<u8> = (0..len)
        .map(|i| {
            if i % 4 == 3 {
                255
            } else {
                ((i / 4) % 251) as u8
            }
        })
        .collect();
    view.copy_from(&pixels);
}

#[wasm_bindgen_test]
fn input_buffer_is_width_times_height_times_four() {
    let mut engine = engine();
    assert_eq!(engine.input_len(), (W * H * 4) as usize);
    assert_ne!(engine.input_ptr(), 0);
}

#[wasm_bindgen_test]
fn wrong_buffer_length_is_a_named_error_not_a_panic() {
    let mut engine = engine();
    for len in [0, 10, (W * H * 4) as usize - 1, (W * H * 4) as usize + 4] {
        let err = engine
            .set_input(&vec![0; len])
            .expect_err("wrong length refused");
        assert_eq!(error_name(&err), "FrameSizeMismatch", "length {len}");
    }
    // The engine still works afterwards.
    engine
        .set_input(&vec![128; (W * H * 4) as usize])
        .expect("right length accepted");
    engine
        .process_frame(0.0)
        .expect("frame after a refused buffer");
}

#[wasm_bindgen_test]
fn non_finite_time_is_invalid_time() {
    let mut engine = engine();
    for t_ms in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let err = engine
            .process_frame(t_ms)
            .expect_err("non-finite time refused");
        assert_eq!(error_name(&err), "InvalidTime", "t_ms {t_ms}");
        let message = String::from(err.unchecked_ref::<js_sys::Error>().message());
        assert!(!message.is_empty());
    }
}

#[wasm_bindgen_test]
fn non_finite_angles_are_ignored_and_never_reach_the_report() {
    let mut engine = engine();
    let nan = f64::NAN;
    let inf = f64::INFINITY;
    let bad = [
        (Some(0.0), Some(nan), Some(0.0), 0.0),
        (Some(0.0), Some(inf), Some(0.0), 0.0),
        (Some(0.0), Some(70.0), Some(f64::NEG_INFINITY), 0.0),
        (Some(nan), Some(70.0), Some(0.0), 0.0),
        (Some(0.0), Some(70.0), Some(0.0), nan),
        (Some(0.0), Some(1e300), Some(0.0), 0.0),
    ];
    for (i, (alpha, beta, gamma, screen)) in bad.into_iter().enumerate() {
        let outcome = engine.push_orientation(i as f64, alpha, beta, gamma, screen);
        assert_eq!(outcome, "ignored_invalid", "sample {i}");
    }
    assert_eq!(
        engine.push_gravity(10.0, nan, 9.8, 0.0, 0.0),
        "ignored_invalid"
    );
    assert_eq!(
        engine.push_orientation(11.0, Some(nan), Some(70.0), Some(0.0), 0.0),
        "ignored_invalid"
    );
    assert_eq!(
        engine.push_orientation(12.0, None, None, None, 0.0),
        "ignored_null"
    );

    // Nothing valid arrived: the report has no pose, and no NaN anywhere.
    write_frame_in_place(&mut engine);
    let report = engine.process_frame(20.0).expect("report");
    assert_eq!(
        get(&report, "status").as_string().as_deref(),
        Some("no_pose")
    );
    assert!(get(&report, "pose").is_null());
    let mut found = Vec::new();
    non_finite_paths(&report, "report", &mut found);
    assert!(found.is_empty(), "non-finite numbers: {found:?}");

    // A valid sample after the bad ones is used, and still no NaN comes out.
    assert_eq!(
        engine.push_orientation(30.0, Some(0.0), Some(70.0), Some(0.0), 0.0),
        "accepted"
    );
    assert_eq!(
        engine.push_orientation(25.0, Some(0.0), Some(70.0), Some(0.0), 0.0),
        "ignored_out_of_order"
    );
    let report = engine.process_frame(40.0).expect("report");
    assert_eq!(get(&report, "status").as_string().as_deref(), Some("ok"));
    non_finite_paths(&report, "report", &mut found);
    assert!(found.is_empty(), "non-finite numbers: {found:?}");
}

#[wasm_bindgen_test]
fn bad_config_is_invalid_config() {
    for json in [
        r#"{"width_px": 0, "height_px": 240}"#,
        r#"{"width_px": 320, "height_px": 0}"#,
        r#"{"width_px": 320, "height_px": 240, "camera_height_m": -1}"#,
        r#"{"width_px": 320}"#,
        r#"{"width_px": "wide", "height_px": 240}"#,
        r#"null"#,
    ] {
        let err = Engine::new(config_json(json), None)
            .err()
            .expect("bad config refused");
        assert_eq!(error_name(&err), "InvalidConfig", "{json}");
    }
    // NaN cannot be written in JSON: set it on the object.
    let config = config_json(r#"{"width_px": 320, "height_px": 240}"#);
    Reflect::set(&config, &"height_px".into(), &JsValue::from_f64(f64::NAN)).expect("set");
    let err = Engine::new(config, None).err().expect("NaN height refused");
    assert_eq!(error_name(&err), "InvalidConfig");
    let config = config_json(r#"{"width_px": 320, "height_px": 240}"#);
    Reflect::set(
        &config,
        &"camera_height_m".into(),
        &JsValue::from_f64(f64::NAN),
    )
    .expect("set");
    let err = Engine::new(config, None)
        .err()
        .expect("NaN camera height refused");
    assert_eq!(error_name(&err), "InvalidConfig");
}

#[wasm_bindgen_test]
fn a_valid_frame_returns_a_report_of_the_documented_shape() {
    let mut engine = engine();
    // A person (class 4) standing ahead, seen by the learned detector in five frames 100 ms
    // apart: enough for the tracker to confirm it.
    let person = [4.0, 0.9, 28.0, 6.0, 36.0, 40.0, 0.0];
    // Looked for in one tile holding the whole (wide) frame.
    let tiles = [0.0, 0.0, f64::from(W.max(H))];
    let mut report = JsValue::NULL;
    for frame in 0..5 {
        let t_ms = 10.0 + 100.0 * f64::from(frame);
        assert_eq!(
            engine.push_orientation(t_ms, Some(0.0), Some(70.0), Some(0.0), 0.0),
            "accepted"
        );
        write_frame_in_place(&mut engine);
        engine.push_detections(t_ms, &person, &tiles, 1.0);
        report = engine.process_frame(t_ms).expect("report");
    }

    assert_eq!(
        keys(&report),
        [
            "camera_calibrated",
            "observed",
            "obstacles",
            "pending",
            "pose",
            "status",
            "t_ms",
            "warning"
        ]
    );
    assert_eq!(get(&report, "t_ms").as_f64(), Some(410.0));
    assert_eq!(get(&report, "status").as_string().as_deref(), Some("ok"));
    assert_eq!(get(&report, "camera_calibrated").as_bool(), Some(false));
    assert!(get(&report, "observed").as_f64().expect("a count") >= 1.0);

    let pose = get(&report, "pose");
    assert_eq!(
        keys(&pose),
        ["floor", "horizon_row", "pitch_deg", "roll_deg"]
    );
    assert_eq!(keys(&get(&pose, "floor")), ["far_m", "near_m"]);
    // beta 70 → the camera looks 20° below the horizontal.
    let pitch = get(&pose, "pitch_deg").as_f64().expect("pitch is a number");
    assert!((pitch - 20.0).abs() < 1e-6, "pitch {pitch}");

    let obstacles = Array::from(&get(&report, "obstacles"));
    assert!(
        obstacles.length() >= 1,
        "the person is a confirmed obstacle"
    );
    for obstacle in obstacles.iter() {
        assert_eq!(
            keys(&obstacle),
            [
                "bearing_deg",
                "box",
                "closing_speed_mps",
                "confirmed",
                "distance_m",
                "id",
                "label",
                "lateral_m",
                "method",
                "methods_disagree",
                "phrase",
                "sigma_m",
                "time_to_contact_s"
            ]
        );
        assert_eq!(Array::from(&get(&obstacle, "box")).length(), 4);
        let distance = get(&obstacle, "distance_m").as_f64().expect("a number");
        assert!(
            distance.is_finite() && distance > 0.0,
            "distance {distance}"
        );
        let phrase = get(&obstacle, "phrase").as_string().expect("words");
        assert!(!phrase.is_empty() && !phrase.contains("NaN"), "{phrase}");
    }
    let warning = get(&report, "warning");
    if !warning.is_null() {
        assert_eq!(
            keys(&warning),
            [
                "band_phrase",
                "bearing_deg",
                "direction",
                "distance_m",
                "interrupt",
                "method",
                "phrase",
                "repeat",
                "urgency"
            ]
        );
    }
    // The report is plain data: it survives JSON.
    let text = JSON::stringify(&report).expect("stringify");
    assert!(String::from(text).contains("\"status\":\"ok\""));
}

#[wasm_bindgen_test]
fn disnet_weights_pass_as_the_page_passes_them_and_broken_ones_are_refused() {
    // What the page does: the shipped weights as the core's flat list (`disnet-weights.js`).
    let config = || config_json(&format!(r#"{{"width_px": {W}, "height_px": {H}}}"#));
    let flat = DisNetModel::shipped()
        .expect("the shipped weights")
        .to_flat();
    assert!(Engine::new(config(), Some(flat.clone())).is_ok());
    // The same list without its last bias, and with a NaN weight.
    let mut nan = flat.clone();
    nan[40] = f64::NAN;
    for broken in [flat[..flat.len() - 1].to_vec(), nan] {
        let err = Engine::new(config(), Some(broken))
            .err()
            .expect("broken weights refused");
        assert_eq!(error_name(&err), "InvalidConfig");
    }
}

/// A `VideoFrame` of `w × h` RGBA pixels, all zero.
fn blank_frame(w: u32, h: u32) -> web_sys::VideoFrame {
    let init = web_sys::VideoFrameBufferInit::new(h, w, web_sys::VideoPixelFormat::Rgba, 0);
    web_sys::VideoFrame::new_with_u8_array_and_video_frame_buffer_init(
        &Uint8Array::new_with_length(w * h * 4),
        &init,
    )
    .expect("a VideoFrame from RGBA bytes")
}

#[wasm_bindgen_test]
async fn a_video_frame_goes_into_the_engine_then_is_processed() {
    let mut engine = engine();
    let copied = engine
        .copy_frame(&blank_frame(W, H))
        .expect("the working size");
    wasm_bindgen_futures::JsFuture::from(copied)
        .await
        .expect("copyTo resolves");
    let report = engine
        .process_frame(0.0)
        .expect("the copied frame is processed");
    assert!(report.is_object());
    let err = engine
        .copy_frame(&blank_frame(W / 2, H))
        .expect_err("half the width");
    assert_eq!(error_name(&err), "FrameSizeMismatch");
}

#[wasm_bindgen_test]
fn a_reported_focus_distance_becomes_an_optical_estimate() {
    let mut engine = engine();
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

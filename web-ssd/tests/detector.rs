//! The learned detector's Rust half through its bindings, as the worker drives it: the frame
//! and the network's outputs written through views of WASM memory, tiles, decoding, NMS, and
//! bad input as named JS `Error`s. Runs in Node (no browser needed: the network is not here).
//!
//! Run: `cargo test --target wasm32-unknown-unknown -p sightline-web-ssd`.
#![cfg(target_arch = "wasm32")]
#![allow(clippy::expect_used, reason = "tests fail loudly")]

use js_sys::{Float32Array, Uint8Array, WebAssembly};
use sightline_web_ssd::Detector;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

/// The module's memory buffer (fresh: memory may have grown).
fn buffer() -> JsValue {
    wasm_bindgen::memory()
        .unchecked_into::<WebAssembly::Memory>()
        .buffer()
}

fn f32_view(ptr: usize, len: usize) -> Float32Array {
    Float32Array::new_with_byte_offset_and_length(&buffer(), ptr as u32, len as u32)
}

fn error_name(value: &JsValue) -> String {
    let error: &js_sys::Error = value.dyn_ref().expect("a JS Error");
    String::from(error.name())
}

/// Writes the network's outputs for one tile: every anchor background, but `anchor`'s class
/// `class` at `logit`, all box encodings zero (the anchor's own box).
fn write_outputs(detector: &mut Detector, anchor: Option<(usize, usize, f32)>) {
    f32_view(detector.boxes_ptr(), detector.boxes_len()).fill(0.0, 0, u32::MAX);
    let logits = f32_view(detector.logits_ptr(), detector.logits_len());
    logits.fill(-10.0, 0, u32::MAX);
    if let Some((anchor, class, logit)) = anchor {
        logits.set_index((anchor * 24 + class) as u32, logit);
    }
}

#[wasm_bindgen_test]
fn a_frame_size_out_of_range_is_an_invalid_config() {
    for (w, h) in [(0, 480), (640, 0), (100_000, 480)] {
        let Err(err) = Detector::new(w, h) else {
            panic!("{w}×{h} accepted");
        };
        assert_eq!(error_name(&err), "InvalidConfig", "{w}×{h}");
    }
}

#[wasm_bindgen_test]
fn the_input_is_the_frame_in_minus_one_to_one_channels_last() {
    let mut detector = Detector::new(640, 480).expect("valid");
    assert_eq!(detector.input_len(), 640 * 480 * 4);
    let frame = Uint8Array::new_with_byte_offset_and_length(
        &buffer(),
        detector.input_ptr() as u32,
        detector.input_len() as u32,
    );
    frame.fill(255, 0, u32::MAX);
    // Pixels (0–1, 0–1) black: the first input pixel samples only them (bilinear), so its
    // three values are −1.
    for (x, y) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
        for c in 0..3 {
            frame.set_index(((y * 640 + x) * 4 + c) as u32, 0);
        }
    }
    assert!(
        detector.plan(Some(240.0), false) >= 2,
        "a square and horizon tiles"
    );
    detector.tile_input(0).expect("tile 0");
    // The copy's room first: allocating may grow the memory and detach an older view.
    let mut tensor = vec![0.0; detector.tensor_len()];
    f32_view(detector.tensor_ptr(), detector.tensor_len()).copy_to(&mut tensor);
    assert_eq!(tensor.len(), 300 * 300 * 3);
    assert!(
        tensor[..3].iter().all(|&v| (v + 1.0).abs() < 1e-3),
        "{:?}",
        &tensor[..3]
    );
    assert!(tensor[3 * 150..3 * 151]
        .iter()
        .all(|&v| (v - 1.0).abs() < 1e-3));
}

#[wasm_bindgen_test]
fn one_confident_anchor_becomes_one_detection_in_frame_pixels() {
    let mut detector = Detector::new(640, 480).expect("valid");
    let tiles = detector.plan(None, false);
    assert!(tiles >= 1);
    for tile in 0..tiles {
        // Tile 0 holds a Person (class 1) at logit 5; the other tiles hold nothing.
        write_outputs(&mut detector, (tile == 0).then_some((1000, 1, 5.0)));
        detector.decode_tile(tile, 0.4).expect("decoded");
    }
    let flat = detector.finish();
    assert_eq!(flat.len(), 7, "{flat:?}");
    assert_eq!(flat[0], 1.0, "the class");
    assert!(
        (flat[1] - 1.0 / (1.0 + (-5.0f64).exp())).abs() < 1e-4,
        "score {}",
        flat[1]
    );
    let (x1, y1, x2, y2) = (flat[2], flat[3], flat[4], flat[5]);
    assert!(x1 < x2 && y1 < y2, "{flat:?}");
    assert!(x2 > 0.0 && y2 > 0.0 && x1 < 640.0 && y1 < 480.0, "{flat:?}");
    // Below the score threshold, nothing.
    detector.plan(None, false);
    write_outputs(&mut detector, Some((1000, 1, -1.0)));
    detector.decode_tile(0, 0.4).expect("decoded");
    assert!(detector.finish().is_empty());
}

#[wasm_bindgen_test]
fn a_tile_the_plan_does_not_have_is_an_invalid_config() {
    let mut detector = Detector::new(320, 240).expect("valid");
    let tiles = detector.plan(None, false);
    for err in [
        detector.tile_input(tiles).expect_err("rejected"),
        detector.decode_tile(tiles, 0.4).expect_err("rejected"),
    ] {
        assert_eq!(error_name(&err), "InvalidConfig");
    }
}

#[wasm_bindgen_test]
fn a_level_frames_tiles_run_two_a_frame_in_turn() {
    let mut detector = Detector::new(640, 480).expect("valid");
    let mut seen: Vec<Vec<f64>> = vec![];
    for _ in 0..4 {
        assert_eq!(detector.plan(Some(240.0), false), 2, "two tiles a frame");
        assert_eq!(detector.round(), 3, "6 tiles in 3 frames");
        let looked = detector.looked();
        assert_eq!(looked.len(), 2 * 3, "{looked:?}");
        seen.push(looked);
    }
    // The first three frames run six different tiles; the fourth starts the round again.
    let tiles: Vec<&[f64]> = seen[..3].iter().flat_map(|l| l.chunks(3)).collect();
    for (i, a) in tiles.iter().enumerate() {
        assert!(tiles[i + 1..].iter().all(|b| b != a), "{tiles:?}");
    }
    assert_eq!(seen[3], seen[0]);
    // Pitched down (no horizon in view): its two tiles every frame.
    assert_eq!(detector.plan(None, false), 2);
    assert_eq!(detector.round(), 1);
}

#[wasm_bindgen_test]
fn calm_a_level_frames_full_frame_tiles_run_every_other_frame() {
    let mut detector = Detector::new(640, 480).expect("valid");
    let mut seen: Vec<Vec<f64>> = vec![];
    for _ in 0..5 {
        assert_eq!(detector.plan(Some(240.0), true), 2, "two tiles a frame");
        assert_eq!(detector.round(), 2, "the full-frame tiles every 2 frames");
        seen.push(detector.looked());
    }
    // Full-frame, horizon (first half), full-frame, horizon (second half), full-frame.
    assert!(seen[0] == seen[2] && seen[2] == seen[4], "{seen:?}");
    assert!(seen[0].chunks(3).all(|t| t[2] == 480.0), "{seen:?}");
    assert!(seen[1]
        .chunks(3)
        .chain(seen[3].chunks(3))
        .all(|t| t[2] == 240.0));
    assert_ne!(seen[1], seen[3]);
}

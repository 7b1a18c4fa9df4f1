//! # sightline-web-ssd: the learned detector in the browser
//!
//! A second WASM module, loaded by the worker only after the classical path is already warning
//! (tract makes it megabytes; the app must not wait for it). One opaque [`Detector`] handle:
//! the model's bytes cross once, frames are written by JS straight into the detector's input
//! buffer, each call returns the detections (a few dozen small objects).
//!
//! Errors become JS `Error`s named `ModelError` or the core's error name.
#![deny(missing_docs)]

use std::sync::Once;

use sightline::detect::ssd::{Detection, TilePlan};
use sightline_ssd::{SsdDetector, SsdError};
use wasm_bindgen::prelude::*;

static PANIC_HOOK: Once = Once::new();

fn js_error(err: &SsdError) -> JsValue {
    let error = js_sys::Error::new(&err.to_string());
    error.set_name(err.name());
    error.into()
}

/// The SSD detector for frames of one size, with its RGBA input buffer.
#[wasm_bindgen]
pub struct Detector {
    inner: SsdDetector,
    rgba: Vec<u8>,
    width: usize,
    height: usize,
    out: Vec<Detection>,
}

#[wasm_bindgen]
impl Detector {
    /// Loads the ONNX model (`model`: the file's bytes) for `width × height` RGBA frames.
    ///
    /// # Errors
    /// A JS `Error` named `ModelError` when the bytes are not the model, `InvalidConfig` for a
    /// zero or huge frame size.
    #[wasm_bindgen(constructor)]
    pub fn new(model: &[u8], width: u32, height: u32) -> Result<Detector, JsValue> {
        PANIC_HOOK.call_once(console_error_panic_hook::set_once);
        let max = sightline::camera::MAX_SIDE_PX;
        if width == 0 || height == 0 || width > max || height > max {
            let error =
                js_sys::Error::new(&format!("detector frame {width}×{height} is out of range"));
            error.set_name("InvalidConfig");
            return Err(error.into());
        }
        let inner = SsdDetector::from_onnx(model).map_err(|e| js_error(&e))?;
        let (width, height) = (width as usize, height as usize);
        Ok(Detector {
            inner,
            rgba: vec![0; width * height * 4],
            width,
            height,
            out: Vec::with_capacity(64),
        })
    }

    /// Address of the RGBA input buffer in WASM memory; make a fresh view right before writing.
    #[must_use]
    pub fn input_ptr(&mut self) -> usize {
        self.rgba.as_ptr() as usize
    }

    /// Length of the input buffer (bytes): width × height × 4.
    #[must_use]
    pub fn input_len(&self) -> usize {
        self.rgba.len()
    }

    /// Detects objects in the input frame: square tiles over the frame, plus tiles of half the
    /// side along the horizon when `horizon_row` (pixels) is given. Returns a flat
    /// `Float64Array` of `[class, score, x1, y1, x2, y2]` per detection, in pixels of the input
    /// frame — what the engine's `push_detections` takes.
    ///
    /// # Errors
    /// A JS `Error` named `ModelError` when the network fails.
    pub fn detect(
        &mut self,
        horizon_row: Option<f64>,
        min_score: f32,
    ) -> Result<Vec<f64>, JsValue> {
        let plan = TilePlan::new(self.width, self.height, horizon_row, horizon_row.is_some());
        self.inner
            .detect(
                &self.rgba,
                self.width,
                self.height,
                &plan,
                min_score,
                &mut self.out,
            )
            .map_err(|e| js_error(&e))?;
        let mut flat = Vec::with_capacity(self.out.len() * Detection::FLAT_LEN);
        for d in &self.out {
            d.push_flat(&mut flat);
        }
        Ok(flat)
    }
}

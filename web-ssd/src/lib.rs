//! # sightline-web-ssd: the learned detector's Rust half in the browser
//!
//! The network itself runs in LiteRT.js (Google's TFLite runtime for the web, XNNPACK in WASM),
//! on the model's original TFLite file: on one page it ran an inference in 0.56× tract's time
//! (issue 14's table), and it spares the page tract's megabytes. Everything around the network
//! is the core's (`sightline::detect::ssd`), as natively: the tile plan, the input resampling,
//! the anchors, the box decoding and the NMS. So the worker drives one frame in steps:
//!
//! 1. the frame's RGBA bytes are written straight into [`Detector::input_ptr`];
//! 2. [`Detector::plan`] lays the tiles out, keeps this frame's turn of them (two; the others
//!    run in the next frames) and says how many there are;
//! 3. for each tile, [`Detector::tile_input`] writes the network's input (300 × 300 × 3, RGB,
//!    channels last, in [−1, 1]) at [`Detector::tensor_ptr`]; LiteRT runs it; its two outputs
//!    are copied to [`Detector::boxes_ptr`] and [`Detector::logits_ptr`]; [`Detector::decode_tile`]
//!    decodes them;
//! 4. [`Detector::finish`] merges the tiles' boxes and returns them; [`Detector::looked`] says
//!    which tiles they were looked for in, which the engine is given with them.
//!
//! Every buffer is allocated once, by [`Detector::new`]. Errors become JS `Error`s named after
//! the core's error (`InvalidConfig`, `FrameSizeMismatch`).
#![deny(missing_docs)]

use std::sync::Once;

use sightline::detect::ssd::{
    input_from_rgba, non_max_suppression, Detection, InputLayout, Pace, SsdDecoder, Tile, TilePlan,
    INPUT_LEN, NMS_IOU, NUM_ANCHORS, NUM_CLASSES,
};
use sightline_web_edge::{copy_rgba, core_error, named_error};
use wasm_bindgen::prelude::*;

static PANIC_HOOK: Once = Once::new();

/// The learned detector's state for frames of one size: the frame, this frame's tiles and
/// which turn of the plan comes next, the network's input and outputs, and the boxes found so
/// far in the frame.
#[wasm_bindgen]
pub struct Detector {
    rgba: Vec<u8>,
    width: usize,
    height: usize,
    plan: TilePlan,
    tensor: Vec<f32>,
    boxes: Vec<f32>,
    logits: Vec<f32>,
    decoder: SsdDecoder,
    found: Vec<Detection>,
    /// The next frame's turn of the plan.
    turn: u64,
    /// Frames a round of the last plan takes.
    round: u32,
}

#[wasm_bindgen]
impl Detector {
    /// A detector for `width × height` RGBA frames (pixels).
    ///
    /// # Errors
    /// A JS `Error` named `InvalidConfig` for a zero or huge frame size.
    #[wasm_bindgen(constructor)]
    pub fn new(width: u32, height: u32) -> Result<Detector, JsValue> {
        PANIC_HOOK.call_once(console_error_panic_hook::set_once);
        let max = sightline::camera::MAX_SIDE_PX;
        if width == 0 || height == 0 || width > max || height > max {
            let message = format!("detector frame {width}×{height} is out of range");
            return Err(named_error("InvalidConfig", &message));
        }
        let (width, height) = (width as usize, height as usize);
        Ok(Detector {
            rgba: vec![0; width * height * 4],
            width,
            height,
            plan: TilePlan {
                tiles: Vec::with_capacity(TilePlan::MAX_TILES),
            },
            tensor: vec![0.0; INPUT_LEN],
            boxes: vec![0.0; NUM_ANCHORS * 4],
            logits: vec![0.0; NUM_ANCHORS * NUM_CLASSES],
            decoder: SsdDecoder::new(),
            found: Vec::with_capacity(64),
            turn: 0,
            round: 1,
        })
    }

    /// Address of the RGBA frame buffer in WASM memory; make a fresh view right before writing.
    #[must_use]
    pub fn input_ptr(&mut self) -> usize {
        self.rgba.as_ptr() as usize
    }

    /// Length of the frame buffer (bytes): width × height × 4.
    #[must_use]
    pub fn input_len(&self) -> usize {
        self.rgba.len()
    }

    /// Starts copying `frame` (a `VideoFrame` of the detector's size) into the frame buffer as
    /// RGBA, straight into WASM memory: the frame's one copy (`sightline_web_edge::copy_rgba`).
    /// Returns `copyTo`'s promise; plan the frame once it resolves, and call nothing else before.
    ///
    /// # Errors
    /// A JS `Error` named `FrameSizeMismatch` for a frame of another size; the browser's own
    /// error for a closed frame (`InvalidStateError`).
    #[wasm_bindgen(js_name = copyFrame)]
    pub fn copy_frame(&mut self, frame: &web_sys::VideoFrame) -> Result<js_sys::Promise, JsValue> {
        let (width, height) = (self.width as u32, self.height as u32);
        Ok(copy_rgba(frame, &mut self.rgba, width, height)?)
    }

    /// Starts a frame: of the plan's square tiles over it, plus tiles of half the side along
    /// the horizon when `horizon_row` (pixels) is given and in the frame, this frame's turn
    /// ([`TilePlan::keep_turn`]: `calm`, the full-frame tiles every other frame and half the
    /// horizon tiles in the others; else every tile in turn, two a frame). Returns the number of
    /// tiles to run; [`Detector::round`] says in how many frames every full-frame tile runs
    /// once.
    pub fn plan(&mut self, horizon_row: Option<f64>, calm: bool) -> u32 {
        let pace = if calm { Pace::Calm } else { Pace::Busy };
        self.plan = TilePlan::new(self.width, self.height, horizon_row, horizon_row.is_some());
        self.round = self.plan.turns_per_round(pace) as u32;
        self.plan.keep_turn(self.turn, pace);
        self.turn = self.turn.wrapping_add(1);
        self.found.clear();
        self.plan.tiles.len() as u32
    }

    /// In how many detector frames every full-frame tile of the last plan runs once (1 when it
    /// runs whole; each horizon tile runs once in [`sightline::detect::ssd::ZOOMED_ROUNDS`]
    /// rounds).
    #[must_use]
    pub fn round(&self) -> u32 {
        self.round
    }

    /// The tiles this frame runs, as a flat `Float64Array` of `[x0, y0, side]` per tile, in
    /// pixels of the frame: where the detector looked, which the engine's `push_detections`
    /// takes with the detections.
    #[must_use]
    pub fn looked(&self) -> Vec<f64> {
        let mut flat = Vec::with_capacity(self.plan.tiles.len() * Tile::FLAT_LEN);
        for t in &self.plan.tiles {
            t.push_flat(&mut flat);
        }
        flat
    }

    /// Writes tile `index`'s network input at [`Detector::tensor_ptr`].
    ///
    /// # Errors
    /// A JS `Error` named `InvalidConfig` for a tile the plan does not have.
    pub fn tile_input(&mut self, index: u32) -> Result<(), JsValue> {
        let tile = self.tile(index)?;
        input_from_rgba(
            &self.rgba,
            self.width,
            self.height,
            &tile,
            InputLayout::ChannelsLast,
            &mut self.tensor,
        )
        .map_err(|e| core_error(&e))
    }

    /// Address of the network's input (`f32`, 1 × 300 × 300 × 3).
    #[must_use]
    pub fn tensor_ptr(&mut self) -> usize {
        self.tensor.as_ptr() as usize
    }

    /// Length of the network's input (values): 270 000.
    #[must_use]
    pub fn tensor_len(&self) -> usize {
        self.tensor.len()
    }

    /// Address where the network's box encodings go (`f32`, 1917 × 4).
    #[must_use]
    pub fn boxes_ptr(&mut self) -> usize {
        self.boxes.as_ptr() as usize
    }

    /// Address where the network's class logits go (`f32`, 1917 × 24).
    #[must_use]
    pub fn logits_ptr(&mut self) -> usize {
        self.logits.as_ptr() as usize
    }

    /// Length of the box encodings (values): 7668.
    #[must_use]
    pub fn boxes_len(&self) -> usize {
        self.boxes.len()
    }

    /// Length of the class logits (values): 46 008.
    #[must_use]
    pub fn logits_len(&self) -> usize {
        self.logits.len()
    }

    /// Decodes the outputs written for tile `index`: every box whose best class scores at
    /// least `min_score` (0–1) is kept for [`Detector::finish`].
    ///
    /// # Errors
    /// A JS `Error` named `InvalidConfig` for a tile the plan does not have.
    pub fn decode_tile(&mut self, index: u32, min_score: f32) -> Result<(), JsValue> {
        let tile = self.tile(index)?;
        self.decoder
            .decode(&self.boxes, &self.logits, &tile, min_score, &mut self.found)
            .map_err(|e| core_error(&e))
    }

    /// Ends the frame: the tiles' boxes merged by per-class NMS, as a flat `Float64Array` of
    /// `[class, score, x1, y1, x2, y2, cut]` per detection, in pixels of the frame, `cut` the
    /// sides its tile cut (`Detection::FLAT_LEN`) — what the engine's `push_detections` takes.
    #[must_use]
    pub fn finish(&mut self) -> Vec<f64> {
        non_max_suppression(&mut self.found, NMS_IOU);
        let mut flat = Vec::with_capacity(self.found.len() * Detection::FLAT_LEN);
        for d in &self.found {
            d.push_flat(&mut flat);
        }
        flat
    }

    /// Tile `index` of the current plan.
    fn tile(&self, index: u32) -> Result<sightline::detect::ssd::Tile, JsValue> {
        self.plan.tiles.get(index as usize).copied().ok_or_else(|| {
            let count = self.plan.tiles.len();
            named_error(
                "InvalidConfig",
                &format!("tile {index} of a plan of {count}"),
            )
        })
    }
}

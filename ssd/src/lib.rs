//! Sightline's learned detector: MediaPipe's SSD-MobileNetV2 trained on OpenImages v4
//! (Apache-2.0), converted to ONNX at build time (`cargo xtask model`), run by `tract`.
//!
//! This crate only runs the network; tiling, input preparation, anchors, box decoding and
//! non-maximum suppression are pure functions of the core (`sightline::detect::ssd`).

use std::fmt;

use sightline::detect::ssd::{
    input_from_rgba, non_max_suppression, Detection, InputLayout, SsdDecoder, TilePlan, INPUT_LEN,
    INPUT_SIDE, NMS_IOU,
};
use sightline::SightlineError;
use tract_onnx::prelude::*;

/// What can go wrong loading or running the model.
#[derive(Debug)]
pub enum SsdError {
    /// The model file could not be parsed, optimised or run.
    Model(String),
    /// A frame or output of the wrong size.
    Frame(SightlineError),
}

impl SsdError {
    /// The stable name of the error kind (the JS `Error.name` at the boundary).
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Self::Model(_) => "ModelError",
            Self::Frame(e) => e.name(),
        }
    }
}

impl fmt::Display for SsdError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Model(reason) => write!(f, "detector model: {reason}"),
            Self::Frame(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for SsdError {}

impl From<SightlineError> for SsdError {
    fn from(e: SightlineError) -> Self {
        Self::Frame(e)
    }
}

fn model_error(e: impl fmt::Display) -> SsdError {
    SsdError::Model(e.to_string())
}

type Plan = std::sync::Arc<TypedRunnableModel>;

/// The network, optimised for a 1 × 3 × 300 × 300 input, with its input buffer.
pub struct SsdModel {
    plan: Plan,
    input: Vec<f32>,
}

impl fmt::Debug for SsdModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("SsdModel").finish_non_exhaustive()
    }
}

impl SsdModel {
    /// Loads and optimises the ONNX model from its bytes.
    ///
    /// # Errors
    /// [`SsdError::Model`] when the bytes are not the expected model.
    pub fn from_onnx(mut bytes: &[u8]) -> Result<Self, SsdError> {
        let shape = [1, 3, INPUT_SIDE, INPUT_SIDE];
        let plan = tract_onnx::onnx()
            .model_for_read(&mut bytes)
            .and_then(|m| m.with_input_fact(0, f32::fact(shape).into()))
            .and_then(|m| m.into_optimized())
            .and_then(|m| m.into_runnable())
            .map_err(model_error)?;
        Ok(Self {
            plan,
            input: vec![0.0; INPUT_LEN],
        })
    }

    /// The input buffer: 3 × 300 × 300, RGB channels first, values in [−1, 1].
    pub fn input_mut(&mut self) -> &mut [f32] {
        &mut self.input
    }

    /// Runs the network on the input buffer; hands the raw box encodings (1917 × 4) and class
    /// logits (1917 × 24) to `use_outputs`.
    ///
    /// # Errors
    /// [`SsdError::Model`] when tract fails or the outputs are not f32.
    pub fn run<T>(&mut self, use_outputs: impl FnOnce(&[f32], &[f32]) -> T) -> Result<T, SsdError> {
        let input = Tensor::from_shape(&[1, 3, INPUT_SIDE, INPUT_SIDE], &self.input)
            .map_err(model_error)?;
        let outputs = self
            .plan
            .run(tvec!(input.into_tvalue()))
            .map_err(model_error)?;
        let [boxes, logits] = &outputs[..] else {
            return Err(SsdError::Model(format!(
                "expected 2 outputs, got {}",
                outputs.len()
            )));
        };
        let (boxes, logits) = (
            boxes.try_as_plain_ram().map_err(model_error)?,
            logits.try_as_plain_ram().map_err(model_error)?,
        );
        let boxes = boxes.as_slice::<f32>().map_err(model_error)?;
        let logits = logits.as_slice::<f32>().map_err(model_error)?;
        Ok(use_outputs(boxes, logits))
    }
}

/// Side of the benchmark frame (pixels): one network input, one tile.
pub const BENCH_SIDE: usize = INPUT_SIDE;

/// The deterministic `BENCH_SIDE × BENCH_SIDE` RGBA frame the detector's benchmarks time:
/// gradients and blocks (the content does not change the cost). `web/tools/bench-ssd.mjs` makes
/// the same frame in JS, so the WASM and native times are of the same work.
#[must_use]
pub fn bench_frame() -> Vec<u8> {
    (0..BENCH_SIDE * BENCH_SIDE)
        .flat_map(|i| {
            let (x, y) = (i % BENCH_SIDE, i / BENCH_SIDE);
            let block = ((x >> 5) + (y >> 5)) & 1 == 1;
            [
                (x % 256) as u8,
                (y % 256) as u8,
                if block { 200 } else { 40 },
                255,
            ]
        })
        .collect()
}

/// The detector: the network plus the core's decoder, run over the tiles of a frame.
#[derive(Debug)]
pub struct SsdDetector {
    model: SsdModel,
    decoder: SsdDecoder,
}

impl SsdDetector {
    /// A detector for the ONNX model in `bytes`.
    ///
    /// # Errors
    /// [`SsdError::Model`] when the bytes are not the expected model.
    pub fn from_onnx(bytes: &[u8]) -> Result<Self, SsdError> {
        Ok(Self {
            model: SsdModel::from_onnx(bytes)?,
            decoder: SsdDecoder::new(),
        })
    }

    /// Detects objects in an RGBA `width × height` frame over the tiles of `plan`: every box
    /// scoring at least `min_score`, merged across tiles by per-class NMS, into `out` (cleared).
    ///
    /// # Errors
    /// [`SsdError::Frame`] for a buffer of the wrong size, [`SsdError::Model`] when tract fails.
    pub fn detect(
        &mut self,
        rgba: &[u8],
        width: usize,
        height: usize,
        plan: &TilePlan,
        min_score: f32,
        out: &mut Vec<Detection>,
    ) -> Result<(), SsdError> {
        out.clear();
        for tile in &plan.tiles {
            input_from_rgba(
                rgba,
                width,
                height,
                tile,
                InputLayout::ChannelsFirst,
                self.model.input_mut(),
            )?;
            let decoder = &self.decoder;
            self.model
                .run(|boxes, logits| decoder.decode(boxes, logits, tile, min_score, out))??;
        }
        non_max_suppression(out, NMS_IOU);
        Ok(())
    }
}

//! # sightline-web: the browser edge of Sightline
//!
//! The module a walk loads: one opaque [`Engine`] handle over [`sightline::engine::Engine`],
//! nothing more (STYLE.md #1, #3); calibration, stereo and the AR anchor are in
//! `sightline-web-tools`, which only their screens load.
//!
//! configuration crosses once through serde, frames are written by JS straight into the engine's
//! own input buffer (see [`Engine::input_ptr`]), and each call returns a small report.
//!
//! Every core error becomes a JS `Error` whose `name` is the core's stable error name
//! (`FrameSizeMismatch`, `InvalidConfig`, `InvalidTime`, `InvalidRecording`) and whose message is
//! its `Display` text, so the JS side can switch on `err.name` (STYLE.md #7). A panic is printed
//! to the console by `console_error_panic_hook`; the JS side then treats the instance as dead.
#![deny(missing_docs)]

use std::sync::Once;

use sightline::detect::ssd::{Detection, Tile, TilePlan};
use sightline::engine::{Engine as CoreEngine, EngineConfig};
use sightline::methods::disnet::DisNet;
use sightline::methods::optical::{estimate_from_focus, FocusReading, Lens};
use sightline::observe::MAX_DETECTIONS;
use sightline::pose::{OrientationSample, Reading, SampleOutcome};
use sightline_web_edge::{copy_rgba, core_error, named_error};
use wasm_bindgen::prelude::*;

/// Installs the panic hook the first time an engine is made.
static PANIC_HOOK: Once = Once::new();

/// The stable snake_case name of a sample outcome (`accepted`, `ignored_null`, …).
fn outcome_name(outcome: SampleOutcome) -> String {
    match outcome {
        SampleOutcome::Accepted => "accepted",
        SampleOutcome::IgnoredNull => "ignored_null",
        SampleOutcome::IgnoredInvalid => "ignored_invalid",
        SampleOutcome::IgnoredOutOfOrder => "ignored_out_of_order",
    }
    .to_owned()
}

/// What [`Engine::push_focus`] returns: the optical estimate, or why there is none.
#[derive(serde::Serialize)]
#[serde(untagged)]
enum FocusOutcome {
    /// The focus distance as an estimate (metres).
    Estimate { distance_m: f64, sigma_m: f64 },
    /// Why the focus reading gives no distance.
    NotApplicable {
        not_applicable: sightline::methods::NotApplicable,
    },
}

/// One obstacle-detection engine: owns its input frame buffer and all per-frame state.
#[wasm_bindgen]
pub struct Engine {
    inner: CoreEngine,
    /// The serializer for reports: JSON-like plain objects rather than `Map`s.
    serializer: serde_wasm_bindgen::Serializer,
    /// Scratch for decoding detections (capacity [`MAX_DETECTIONS`]).
    detections: Vec<Detection>,
    /// Scratch for decoding the tiles they were looked for in (capacity
    /// [`TilePlan::MAX_TILES`]).
    tiles: Vec<Tile>,
}

#[wasm_bindgen]
impl Engine {
    /// Makes an engine from a configuration object shaped like the core's `EngineConfig`
    /// (`{ width_px, height_px, camera?, camera_height_m?, warn? }`) and DisNet weights as the
    /// core's flat list (`DisNetModel::from_flat`; the page passes the shipped ones,
    /// `web/js/disnet-weights.js`); without them DisNet does not apply.
    ///
    /// # Errors
    /// A JS `Error` named `InvalidConfig` when the object does not deserialize, a value is out
    /// of range, or the weights are malformed.
    #[wasm_bindgen(constructor)]
    pub fn new(config: JsValue, disnet: Option<Vec<f64>>) -> Result<Engine, JsValue> {
        PANIC_HOOK.call_once(console_error_panic_hook::set_once);
        let config: EngineConfig = serde_wasm_bindgen::from_value(config)
            .map_err(|err| named_error("InvalidConfig", &format!("configuration: {err}")))?;
        let disnet = disnet
            .map(|flat| DisNet::from_flat(&flat))
            .transpose()
            .map_err(|err| core_error(&err))?;
        let inner = CoreEngine::with_disnet(config, disnet).map_err(|err| core_error(&err))?;
        Ok(Engine {
            inner,
            serializer: serde_wasm_bindgen::Serializer::json_compatible()
                .serialize_maps_as_objects(true),
            detections: Vec::with_capacity(MAX_DETECTIONS),
            tiles: Vec::with_capacity(TilePlan::MAX_TILES),
        })
    }

    /// Address of the engine's RGBA input buffer in WASM memory (bytes). JS makes a fresh
    /// `Uint8Array(memory.buffer, input_ptr(), input_len())` right before each write: any
    /// allocation inside WASM may detach an older view.
    #[must_use]
    pub fn input_ptr(&mut self) -> usize {
        self.inner.input_rgba_mut().as_ptr() as usize
    }

    /// Length of the input buffer (bytes): `width_px × height_px × 4`.
    #[must_use]
    pub fn input_len(&mut self) -> usize {
        self.inner.input_rgba_mut().len()
    }

    /// Copies an RGBA frame into the input buffer (for callers that cannot write in place).
    ///
    /// # Errors
    /// A JS `Error` named `FrameSizeMismatch` when `rgba` is not `width_px × height_px × 4` bytes.
    pub fn set_input(&mut self, rgba: &[u8]) -> Result<(), JsValue> {
        self.inner
            .set_input_rgba(rgba)
            .map_err(|err| core_error(&err))
    }

    /// Starts copying `frame` (a `VideoFrame` the size of the working frame) into the input
    /// buffer as RGBA, by `VideoFrame.copyTo` into a view of WASM memory: the frame's one copy
    /// into the engine. Returns `copyTo`'s promise; once it resolves the frame is in and
    /// [`Engine::process_frame`] may run. Until then nothing may allocate in WASM memory (a
    /// grown memory detaches the view): the worker holds every other call back meanwhile.
    ///
    /// # Errors
    /// A JS `Error` named `FrameSizeMismatch` when the frame, as RGBA, is not
    /// `width_px × height_px × 4` bytes; `copyTo`'s or `allocationSize`'s own errors (a closed
    /// frame: `InvalidStateError`).
    #[wasm_bindgen(js_name = copyFrame)]
    pub fn copy_frame(&mut self, frame: &web_sys::VideoFrame) -> Result<js_sys::Promise, JsValue> {
        let (width, height) = (self.inner.camera().width_px, self.inner.camera().height_px);
        Ok(copy_rgba(
            frame,
            self.inner.input_rgba_mut(),
            width,
            height,
        )?)
    }

    /// Pushes a `deviceorientation` reading (degrees; `null` angles allowed) taken at `t_ms`
    /// with the screen turned by `screen_angle_deg`. Returns what became of it: `accepted`,
    /// `ignored_null`, `ignored_invalid` or `ignored_out_of_order`.
    pub fn push_orientation(
        &mut self,
        t_ms: f64,
        alpha: Option<f64>,
        beta: Option<f64>,
        gamma: Option<f64>,
        screen_angle_deg: f64,
    ) -> String {
        self.push(OrientationSample {
            t_ms,
            screen_angle_deg,
            reading: Reading::Euler {
                alpha_deg: alpha,
                beta_deg: beta,
                gamma_deg: gamma,
            },
        })
    }

    /// Gives the learned detector's detections of the frame taken at `t_ms`: a flat array of
    /// `[class, score, x1, y1, x2, y2, cut]` per detection (what the detector module's `finish`
    /// returns), and `tiles`, a flat array of `[x0, y0, side]` per tile the detector ran on that
    /// frame (its `looked`), all in pixels of the detector's frame, multiplied by `scale` to
    /// reach the working frame. Entries that are not detections or tiles are skipped.
    pub fn push_detections(&mut self, t_ms: f64, flat: &[f64], tiles: &[f64], scale: f64) {
        self.detections.clear();
        Detection::each_from_flat(flat, scale, |d| {
            if self.detections.len() < MAX_DETECTIONS {
                self.detections.push(d);
            }
        });
        let camera = self.inner.camera();
        let (width, height) = (f64::from(camera.width_px), f64::from(camera.height_px));
        self.tiles.clear();
        Tile::each_from_flat(tiles, scale, width, height, |t| {
            if self.tiles.len() < TilePlan::MAX_TILES {
                self.tiles.push(t);
            }
        });
        self.inner
            .push_detections(t_ms, &self.tiles, &self.detections);
    }

    /// Gives the camera's focus as the video track reports it at `t_ms` (ms):
    /// `getSettings().focusDistance` and `getCapabilities().focusDistance.{min, max, step}`
    /// (metres; `undefined` where not reported). The engine fuses it into the obstacle under the
    /// autofocus point for frames up to a second away. Returns what the optical cue makes of it:
    /// `{ distance_m, sigma_m }`, or `{ not_applicable }` with the reason (`unsupported`,
    /// `invalid_input`, `beyond_range`).
    pub fn push_focus(
        &mut self,
        t_ms: f64,
        focus_distance_m: Option<f64>,
        min_m: Option<f64>,
        max_m: Option<f64>,
        step_m: Option<f64>,
    ) -> JsValue {
        let reading = FocusReading {
            focus_distance_m,
            min_m,
            max_m,
            step_m,
        };
        self.inner.push_focus(t_ms, reading);
        let outcome = match estimate_from_focus(&reading, &Lens::PHONE) {
            Ok(e) => serde::Serialize::serialize(
                &FocusOutcome::Estimate {
                    distance_m: e.distance_m,
                    sigma_m: e.sigma_m,
                },
                &self.serializer,
            ),
            Err(reason) => serde::Serialize::serialize(
                &FocusOutcome::NotApplicable {
                    not_applicable: reason,
                },
                &self.serializer,
            ),
        };
        outcome.unwrap_or(JsValue::NULL)
    }

    /// Pushes a gravity reading (`accelerationIncludingGravity`, m/s², device frame) taken at
    /// `t_ms`. Returns the outcome as [`Engine::push_orientation`] does.
    pub fn push_gravity(
        &mut self,
        t_ms: f64,
        x: f64,
        y: f64,
        z: f64,
        screen_angle_deg: f64,
    ) -> String {
        self.push(OrientationSample {
            t_ms,
            screen_angle_deg,
            reading: Reading::Gravity { x, y, z },
        })
    }

    /// Processes the frame in the input buffer, taken at `t_ms`, and returns the report as a
    /// plain object (`{ t_ms, status, camera_calibrated, pose, obstacles, observed, warning }`).
    ///
    /// # Errors
    /// A JS `Error` named `InvalidTime` for a timestamp that is not finite.
    pub fn process_frame(&mut self, t_ms: f64) -> Result<JsValue, JsValue> {
        let report = self
            .inner
            .process_frame(t_ms)
            .map_err(|err| core_error(&err))?;
        serde::Serialize::serialize(report, &self.serializer)
            .map_err(|err| named_error("SerializeError", &err.to_string()))
    }
}

impl Engine {
    /// Pushes one sample into the core and names the outcome.
    fn push(&mut self, sample: OrientationSample) -> String {
        outcome_name(self.inner.push_orientation(&sample))
    }
}

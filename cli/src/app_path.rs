//! The page's pipeline, natively: a camera stream fed to the engine exactly as `web/js/` feeds
//! it, so that what is measured here is what a user's phone runs (issue 12).
//!
//! What the page does, and where:
//! 1. Each camera frame is scaled to the working size: long side 320 px, the aspect kept, never
//!    upscaled, both sides even (`settings.js` `workingSize`), and written to the engine.
//! 2. Frames are taken at the pacer's rate (`pace.js`): every [`FAST_FRAME_MS`] while a report
//!    in the last [`SLOW_DOWN_AFTER_MS`] had an obstacle within [`NEAR_FACTOR`] × the warning
//!    distance, every [`SLOW_FRAME_MS`] otherwise.
//! 3. After each frame, the learned detector, when idle and within its budget (while nothing was
//!    near and the latest report had no track pending confirmation, no sooner than
//!    [`DETECTIONS_STALE_MS`] less twice the time a round of its full-frame tiles takes, shared
//!    over the round's frames, after its last frame, `pace.js`), takes the
//!    same camera frame scaled to the detector size (long side [`DETECTOR_LONG_SIDE`],
//!    `detector-link.js`), with the horizon row of the latest report, and runs this frame's
//!    turn of its tile plan ([`TilePlan::keep_turn`], `sightline-web-ssd`); its detections
//!    scoring at least [`DETECTOR_MIN_SCORE`] reach the engine when it has finished, with the
//!    tiles it ran, stamped with their frame's time and scaled to the working frame.
//!
//! The detector's run time in the page is modelled, not timed, so that every evaluation is
//! repeatable: [`Cadence::inference_ms`] per tile of the frame's [`TilePlan`]. The detector is
//! taken as loaded (a walker's steady state). With `SIGHTLINE_TRACE=1` in the environment every
//! frame's confirmed obstacles and every detector answer are written to stderr.

use image::imageops::{self, FilterType};
use image::RgbaImage;
use sightline::detect::ssd::{Detection, Pace, Tile, TilePlan};
use sightline::engine::{Engine, EngineConfig, FrameReport};
use sightline::methods::disnet::DisNet;
use sightline::observe::DETECTIONS_STALE_MS;
use sightline::pose::OrientationSample;
use sightline::settings::WORKING_LONG_SIDE_PX;
use sightline_ssd::SsdDetector;

/// Long side of the learned detector's frame (pixels), as `detector-link.js`.
pub const DETECTOR_LONG_SIDE: u32 = 640;
/// Lowest score of a detection the page forwards, as `detector-link.js` `MIN_SCORE`.
pub const DETECTOR_MIN_SCORE: f32 = 0.4;
/// Frame interval while something is near (ms), as `pace.js`.
pub const FAST_FRAME_MS: f64 = 1000.0 / 15.0;
/// Frame interval while nothing is near (ms), as `pace.js`.
pub const SLOW_FRAME_MS: f64 = 200.0;
/// "Near" is within this multiple of the warning distance, as `pace.js`.
pub const NEAR_FACTOR: f64 = 1.5;
/// The pacer stays fast this long after the last near report (ms), as `pace.js`.
pub const SLOW_DOWN_AFTER_MS: f64 = 2000.0;
/// One tile of the page's detector frame (ms): LiteRT.js (XNNPACK, relaxed SIMD) in Chromium on
/// this project's machines, with the core's input and decoding: `web/tools/bench-ssd.mjs`'s
/// 6-tile frame took 357 and 385 ms in two idle runs (tract, before it, took 87.6 ms a tile).
pub const PAGE_INFERENCE_MS: f64 = 62.0;

/// The working size of a `width × height` camera frame, as `settings.js` `workingSize`.
#[must_use]
pub fn working_size(width: u32, height: u32) -> (u32, u32) {
    let scale = (f64::from(WORKING_LONG_SIDE_PX) / f64::from(width.max(height))).min(1.0);
    let even = |v: u32| (2.0 * (f64::from(v) * scale / 2.0).round()).max(2.0) as u32;
    (even(width), even(height))
}

/// The detector size for a working size, as `detector-link.js` `detectorSize`.
#[must_use]
pub fn detector_size(working: (u32, u32)) -> (u32, u32) {
    let scale = f64::from(DETECTOR_LONG_SIDE) / f64::from(working.0.max(working.1));
    let side = |v: u32| (f64::from(v) * scale).round() as u32;
    (side(working.0), side(working.1))
}

/// How the page's learned detector keeps pace with the camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cadence {
    /// Time of one network inference in the page (ms); a detector frame takes one per tile.
    pub inference_ms: f64,
}

impl Default for Cadence {
    fn default() -> Self {
        Self {
            inference_ms: PAGE_INFERENCE_MS,
        }
    }
}

/// One camera frame: its pixels and an identity. Frames with the same `id` are the same picture
/// (a still held), so the detector's answer for one is the answer for all.
pub struct CameraFrame<'a> {
    /// Which picture it is.
    pub id: u64,
    /// Its pixels at the camera's resolution.
    pub image: &'a RgbaImage,
}

/// A detector run in flight: when it ends, the frame it saw, the tiles it ran, what it found.
struct Pending {
    ready_ms: f64,
    frame_ms: f64,
    tiles: Vec<Tile>,
    detections: Vec<Detection>,
}

/// What the detector found in one picture with one horizon row, in one turn's tiles (a still
/// gives the same answer every round).
struct Memo {
    id: u64,
    horizon: Option<u64>,
    plan: TilePlan,
    found: Vec<Detection>,
}

/// The learned detector as the page runs it, with the answers it gave each picture.
struct PageDetector {
    ssd: SsdDetector,
    size: (u32, u32),
    cadence: Cadence,
    pending: Option<Pending>,
    /// When the last frame it took was taken (ms).
    last_taken_ms: f64,
    /// How long its last frame took (ms; 0 before the first).
    last_frame_ms: f64,
    /// The next frame's turn of the plan, and the frames a round of the last plan took.
    turn: u64,
    last_round: usize,
    /// The answers for the current picture and horizon row, one a turn.
    memo: Vec<Memo>,
}

impl PageDetector {
    /// Runs the detector on `frame` (taken at `t_ms`) with `horizon_row` in working-frame
    /// pixels, unless it is busy or, when `calm` (nothing near, nothing pending), its budget
    /// says wait.
    fn offer(
        &mut self,
        frame: &CameraFrame<'_>,
        t_ms: f64,
        calm: bool,
        horizon_row: Option<f64>,
        working: (u32, u32),
    ) -> Result<(), String> {
        let period_ms = if calm {
            let frames = self.last_round as f64;
            (DETECTIONS_STALE_MS - 2.0 * self.last_frame_ms * frames).max(0.0) / frames
        } else {
            0.0
        };
        if self.pending.is_some() || t_ms - self.last_taken_ms < period_ms {
            return Ok(());
        }
        self.last_taken_ms = t_ms;
        let (w, h) = self.size;
        let horizon = horizon_row.map(|r| r * f64::from(h) / f64::from(working.1));
        let mut plan = TilePlan::new(w as usize, h as usize, horizon, horizon.is_some());
        let pace = if calm { Pace::Calm } else { Pace::Busy };
        self.last_round = plan.turns_per_round(pace);
        plan.keep_turn(self.turn, pace);
        self.turn = self.turn.wrapping_add(1);
        let detections = self.detect(frame, horizon.map(f64::to_bits), &plan)?;
        self.last_frame_ms = self.cadence.inference_ms * plan.tiles.len() as f64;
        self.pending = Some(Pending {
            ready_ms: t_ms + self.last_frame_ms,
            frame_ms: t_ms,
            tiles: plan.tiles,
            detections,
        });
        Ok(())
    }

    /// The detections in `plan`'s tiles of `frame` (with horizon row bits `horizon`), run or
    /// remembered.
    fn detect(
        &mut self,
        frame: &CameraFrame<'_>,
        horizon: Option<u64>,
        plan: &TilePlan,
    ) -> Result<Vec<Detection>, String> {
        self.memo
            .retain(|m| (m.id, m.horizon) == (frame.id, horizon));
        if let Some(m) = self.memo.iter().find(|m| m.plan == *plan) {
            return Ok(m.found.clone());
        }
        let (w, h) = self.size;
        let scaled = imageops::resize(frame.image, w, h, FilterType::Triangle);
        let mut found = Vec::new();
        self.ssd
            .detect(
                scaled.as_raw(),
                w as usize,
                h as usize,
                plan,
                DETECTOR_MIN_SCORE,
                &mut found,
            )
            .map_err(|e| e.to_string())?;
        self.memo.push(Memo {
            id: frame.id,
            horizon,
            plan: plan.clone(),
            found: found.clone(),
        });
        Ok(found)
    }
}

/// The engine fed as the page feeds it.
pub struct AppPath {
    engine: Engine,
    working: (u32, u32),
    detector: Option<PageDetector>,
    near_m: f64,
    last_near_ms: f64,
    /// Whether the latest report had tracks pending confirmation.
    tracks_pending: bool,
    horizon_row: Option<f64>,
    scaled: RgbaImage,
}

impl AppPath {
    /// The page's pipeline for camera frames of `camera` size: `config` is the engine's, for the
    /// working size of `camera`, and `disnet` its DisNet (the page's: the shipped weights);
    /// `detector`, when given, runs with `cadence`.
    ///
    /// # Errors
    /// A one-line reason when `config` is invalid or not for the working size.
    pub fn new(
        config: EngineConfig,
        disnet: Option<DisNet>,
        camera: (u32, u32),
        detector: Option<SsdDetector>,
        cadence: Cadence,
    ) -> Result<Self, String> {
        let working = working_size(camera.0, camera.1);
        if (config.width_px, config.height_px) != working {
            return Err(format!(
                "the engine is configured for {}×{}, but the page works {}×{} frames at {}×{}",
                config.width_px, config.height_px, camera.0, camera.1, working.0, working.1
            ));
        }
        let near_m = config.warn.warn_distance_m * NEAR_FACTOR;
        let engine = Engine::with_disnet(config, disnet).map_err(|e| e.to_string())?;
        Ok(Self {
            engine,
            working,
            detector: detector.map(|ssd| PageDetector {
                ssd,
                size: detector_size(working),
                cadence,
                pending: None,
                last_taken_ms: f64::NEG_INFINITY,
                last_frame_ms: 0.0,
                turn: 0,
                last_round: 1,
                memo: Vec::new(),
            }),
            near_m,
            last_near_ms: f64::NEG_INFINITY,
            tracks_pending: false,
            horizon_row: None,
            scaled: RgbaImage::new(working.0, working.1),
        })
    }

    /// Ends the run, handing back the learned detector (it is slow to load).
    #[must_use]
    pub fn into_detector(self) -> Option<SsdDetector> {
        self.detector.map(|d| d.ssd)
    }

    /// The working frame size (pixels).
    #[must_use]
    pub fn working(&self) -> (u32, u32) {
        self.working
    }

    /// Gives the engine an orientation sample.
    pub fn orientation(&mut self, sample: &OrientationSample) {
        let _ = self.engine.push_orientation(sample);
    }

    /// The interval to the next frame after a frame at `t_ms` (ms), as the pacer chooses it.
    #[must_use]
    pub fn next_frame_in_ms(&self, t_ms: f64) -> f64 {
        if t_ms - self.last_near_ms < SLOW_DOWN_AFTER_MS {
            FAST_FRAME_MS
        } else {
            SLOW_FRAME_MS
        }
    }

    /// One camera frame taken at `t_ms`: detections that have arrived go to the engine, the
    /// frame is scaled and analysed, then offered to the detector.
    ///
    /// # Errors
    /// A one-line reason when the engine or the detector fails.
    pub fn frame(&mut self, frame: &CameraFrame<'_>, t_ms: f64) -> Result<&FrameReport, String> {
        let (w, h) = self.working;
        let (fw, fh) = frame.image.dimensions();
        if working_size(fw, fh) != (w, h) {
            return Err(format!(
                "a {fw}×{fh} frame does not match the recording's frame size ({w}×{h} working)"
            ));
        }
        // The page offers the frame to the detector before this frame's report is in.
        let calm = t_ms - self.last_near_ms >= SLOW_DOWN_AFTER_MS && !self.tracks_pending;
        self.deliver(t_ms);
        if (fw, fh) == (w, h) {
            self.scaled.copy_from_slice(frame.image.as_raw());
        } else {
            self.scaled = imageops::resize(frame.image, w, h, FilterType::Triangle);
        }
        self.engine
            .set_input_rgba(self.scaled.as_raw())
            .map_err(|e| e.to_string())?;
        let report = self.engine.process_frame(t_ms).map_err(|e| e.to_string())?;
        if tracing() {
            trace_report(report);
        }
        let nearest = report
            .obstacles
            .iter()
            .map(|o| o.track.distance_m)
            .fold(f64::INFINITY, f64::min);
        if nearest <= self.near_m {
            self.last_near_ms = t_ms;
        }
        self.tracks_pending = report.pending > 0;
        let horizon = self.horizon_row;
        self.horizon_row = report.pose.and_then(|p| p.horizon_row);
        if let Some(detector) = &mut self.detector {
            detector.offer(frame, t_ms, calm, horizon, self.working)?;
        }
        Ok(report)
    }

    /// Pushes the detector's answer to the engine once it has arrived by `t_ms`.
    fn deliver(&mut self, t_ms: f64) {
        let Some(detector) = &mut self.detector else {
            return;
        };
        if detector
            .pending
            .as_ref()
            .is_some_and(|p| p.ready_ms <= t_ms)
        {
            if let Some(p) = detector.pending.take() {
                let scale = f64::from(self.working.0) / f64::from(detector.size.0);
                let scaled: Vec<Detection> = p
                    .detections
                    .iter()
                    .map(|d| Detection {
                        box_px: d.box_px.scaled(scale),
                        ..*d
                    })
                    .collect();
                let tiles: Vec<Tile> = p.tiles.iter().map(|t| t.scaled(scale)).collect();
                if tracing() {
                    trace_delivery(p.frame_ms, t_ms, &scaled);
                }
                self.engine.push_detections(p.frame_ms, &tiles, &scaled);
            }
        }
    }
}

/// True when `SIGHTLINE_TRACE` is set: every frame's confirmed obstacles and every delivery of
/// the detector's answer are written to stderr, to see what the app made of a scene.
fn tracing() -> bool {
    std::env::var_os("SIGHTLINE_TRACE").is_some()
}

/// One frame's line of the trace: its time, observations and confirmed tracks.
fn trace_report(report: &FrameReport) {
    let tracks: Vec<String> = report
        .obstacles
        .iter()
        .map(|o| {
            let t = &o.track;
            let [x1, y1, x2, y2] = t.box_px.to_array();
            let label = t.label.unwrap_or("Obstacle");
            format!(
                "#{} {label} {:.2} m [{x1:.0},{y1:.0},{x2:.0},{y2:.0}]",
                t.id, t.distance_m
            )
        })
        .collect();
    eprintln!(
        "t={:.0} observed={} confirmed: {}",
        report.t_ms,
        report.observed,
        tracks.join("; ")
    );
}

/// The trace's line for detections of the frame at `frame_ms` reaching the engine at `t_ms`.
fn trace_delivery(frame_ms: f64, t_ms: f64, detections: &[Detection]) {
    let found: Vec<String> = detections
        .iter()
        .map(|d| {
            let [x1, y1, x2, y2] = d.box_px.to_array();
            format!(
                "{} {:.2} [{x1:.0},{y1:.0},{x2:.0},{y2:.0}]",
                d.label(),
                d.score
            )
        })
        .collect();
    eprintln!(
        "  detections of t={frame_ms:.0} at {t_ms:.0}: {}",
        found.join("; ")
    );
}

/// Interval of the orientation samples of a still (ms): 60 a second, as phones send them.
const SAMPLE_MS: f64 = 1000.0 / 60.0;

/// Holds one picture still in front of the app, level, for at least `hold_ms` and `min_frames`
/// frames; returns the last frame's report.
///
/// # Errors
/// As [`AppPath::frame`].
pub fn hold_still<'a>(
    app: &'a mut AppPath,
    image: &RgbaImage,
    hold_ms: f64,
    min_frames: usize,
) -> Result<&'a FrameReport, String> {
    let frame = CameraFrame { id: 0, image };
    let (mut t_ms, mut sample_ms, mut frames) = (0.0, 0.0, 0);
    loop {
        while sample_ms <= t_ms {
            app.orientation(&OrientationSample::portrait_pitched(sample_ms, 0.0));
            sample_ms += SAMPLE_MS;
        }
        app.frame(&frame, t_ms)?;
        frames += 1;
        if frames >= min_frames && t_ms >= hold_ms {
            break;
        }
        t_ms += app.next_frame_in_ms(t_ms);
    }
    Ok(app.engine.last_report())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_are_the_pages() {
        // workingSize(640, 480) = 320×240; detectorSize(320, 240) = 640×480.
        assert_eq!(working_size(640, 480), (320, 240));
        assert_eq!(detector_size((320, 240)), (640, 480));
        // Never upscaled; both sides even.
        assert_eq!(working_size(200, 150), (200, 150));
        assert_eq!(working_size(1242, 375), (320, 96));
        assert_eq!(working_size(459, 344), (320, 240));
    }
}

//! The engine: frames, orientation samples and time in; one report per frame out.
//!
//! [`Engine::new`] validates the configuration and allocates every buffer; after the first
//! frames, [`Engine::process_frame`] allocates nothing (tested in `tests/alloc_free.rs`).

use serde::{Deserialize, Serialize, Serializer};

use crate::box_px::BoxPx;
use crate::camera::{CameraIntrinsics, CameraModel, StatedFocal};
use crate::context::FrameContext;
use crate::detect::ground::{FootRun, GroundParams, GroundPlaneDetector};
use crate::detect::ssd::{full_frame_min_side_px, Detection, Tile};
use crate::detect::{Looked, Obstacle, MAX_OBSTACLES};
use crate::error::{check_range, SightlineError};
use crate::heapsort::sort_by_key_f64;
use crate::methods::disnet::DisNet;
use crate::methods::optical::FocusReading;
use crate::methods::tilt::TiltNoise;
use crate::observe::{merge_detections, merge_focus, Detections, Focus, GroundMeasure};
use crate::phrase::{Locale, Phrase, Wording};
use crate::pose::{FloorView, OrientationSample, Pose, PoseTrack, SampleOutcome};
use crate::priors::SizeTable;
use crate::track::{Track, TrackParams, Tracker, MAX_TRACKS};
use crate::vision::check_len;
use crate::warn::{most_urgent, WarnPolicy, WarnSettings, Warning};

/// Everything the engine is configured with; crosses from JS once, as JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineConfig {
    /// Width of the frames given to the engine (pixels).
    pub width_px: u32,
    /// Height of the frames given to the engine (pixels).
    pub height_px: u32,
    /// The camera's intrinsics (default: the uncalibrated 26 mm-equivalent prior).
    #[serde(default)]
    pub camera: CameraIntrinsics,
    /// A focal length the user stated, in place of `camera` (none: `camera` applies).
    #[serde(default)]
    pub stated_focal: Option<StatedFocal>,
    /// Height of the camera above the floor (metres, 0.2–2.5).
    #[serde(default = "default_camera_height_m")]
    pub camera_height_m: f64,
    /// Standard deviation of the camera height (metres).
    #[serde(default = "default_camera_height_sigma_m")]
    pub camera_height_sigma_m: f64,
    /// Standard deviation of the orientation sensor's pitch (degrees).
    #[serde(default = "default_pitch_sigma_deg")]
    pub pitch_sigma_deg: f64,
    /// Warning distances, repeat interval and wording.
    #[serde(default)]
    pub warn: WarnSettings,
    /// Class size priors the user changed (the rest are built in).
    #[serde(default)]
    pub size_priors: SizeTable,
    /// The language of the phrases (a BCP 47 tag of [`crate::phrase::LOCALES`]: "en", "de").
    #[serde(default = "default_language")]
    pub language: String,
}

fn default_language() -> String {
    "en".to_owned()
}

fn default_camera_height_m() -> f64 {
    1.4
}
fn default_camera_height_sigma_m() -> f64 {
    0.05
}
fn default_pitch_sigma_deg() -> f64 {
    1.0
}

/// SD of a detected foot point's row (pixels): the blur and the colour classification smear the
/// boundary by about this much.
const FOOT_ROW_SIGMA_PX: f64 = 1.5;

impl EngineConfig {
    /// A configuration with every default for `width_px × height_px` frames.
    #[must_use]
    pub fn new(width_px: u32, height_px: u32) -> Self {
        Self {
            width_px,
            height_px,
            camera: CameraIntrinsics::default(),
            stated_focal: None,
            camera_height_m: default_camera_height_m(),
            camera_height_sigma_m: default_camera_height_sigma_m(),
            pitch_sigma_deg: default_pitch_sigma_deg(),
            warn: WarnSettings::default(),
            language: default_language(),
            size_priors: SizeTable::default(),
        }
    }

    /// The locale of [`EngineConfig::language`].
    ///
    /// # Errors
    /// [`SightlineError::InvalidConfig`] for a language without phrases.
    pub fn locale(&self) -> Result<Locale, SightlineError> {
        Locale::by_tag(&self.language)
            .ok_or_else(|| SightlineError::config("language", &self.language, "one of: en, de"))
    }

    /// Checks every field.
    ///
    /// # Errors
    /// [`SightlineError::InvalidConfig`] naming the first bad field.
    pub fn validate(&self) -> Result<CameraModel, SightlineError> {
        check_range(
            "camera_height_m",
            self.camera_height_m,
            0.2,
            2.5,
            "0.2–2.5 metres",
        )?;
        check_range(
            "camera_height_sigma_m",
            self.camera_height_sigma_m,
            0.0,
            1.0,
            "0–1 metres",
        )?;
        check_range(
            "pitch_sigma_deg",
            self.pitch_sigma_deg,
            0.0,
            20.0,
            "0–20 degrees",
        )?;
        self.warn.validate()?;
        self.locale()?;
        self.size_priors.validate()?;
        CameraModel::new(&self.intrinsics()?, self.width_px, self.height_px)
    }

    /// The intrinsics in force: the stated focal length's, else `camera`.
    ///
    /// # Errors
    /// [`SightlineError::InvalidConfig`] for a stated field of view out of range.
    pub fn intrinsics(&self) -> Result<CameraIntrinsics, SightlineError> {
        self.stated_focal
            .map_or(Ok(self.camera), StatedFocal::intrinsics)
    }
}

/// Whether this frame could be analysed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FrameStatus {
    /// Analysed.
    Ok,
    /// No orientation sample within 500 ms of the frame: nothing can be said about distances.
    NoPose,
}

/// The camera's attitude at the frame's time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PoseSummary {
    /// Optical axis below the horizontal (degrees).
    pub pitch_deg: f64,
    /// Rotation about the optical axis (degrees, positive when the image's right edge points down).
    pub roll_deg: f64,
    /// Row of the horizon at the image's centre column (pixels), if the horizon crosses it.
    pub horizon_row: Option<f64>,
    /// The floor in view along the image's centre column, if any.
    pub floor: Option<FloorView>,
}

/// One confirmed obstacle in a report: its track and the words for it ("what's ahead?").
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReportedObstacle {
    /// The tracked obstacle.
    #[serde(flatten)]
    pub track: Track,
    /// "Person, about 3 metres, 11 o'clock", in the user's wording.
    pub phrase: Phrase,
}

/// What the engine found in one frame. Reused from frame to frame.
#[derive(Debug, Clone)]
pub struct FrameReport {
    /// The frame's time (ms).
    pub t_ms: f64,
    /// Whether it could be analysed.
    pub status: FrameStatus,
    /// False while the camera runs on the default focal length.
    pub camera_calibrated: bool,
    /// The pose used, if any.
    pub pose: Option<PoseSummary>,
    /// Confirmed tracked obstacles, the most urgent first, each with its phrase.
    pub obstacles: Vec<ReportedObstacle>,
    /// How many obstacles were observed in this frame (before tracking).
    pub observed: usize,
    /// How many tracks are begun and not yet confirmed: the page runs the learned detector as
    /// often as it can while there are any, to confirm or drop them (and name them) soon.
    pub pending: usize,
    has_warning: bool,
    warning_slot: Warning,
}

impl FrameReport {
    /// Clears the report for the frame at `t_ms` (keeping its memory).
    fn begin(&mut self, t_ms: f64) {
        self.t_ms = t_ms;
        self.obstacles.clear();
        self.has_warning = false;
        self.pose = None;
        self.observed = 0;
        self.pending = 0;
    }

    /// The warning to give now, if any.
    #[must_use]
    pub fn warning(&self) -> Option<&Warning> {
        self.has_warning.then_some(&self.warning_slot)
    }
}

impl Serialize for FrameReport {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct View<'a> {
            t_ms: f64,
            status: FrameStatus,
            camera_calibrated: bool,
            pose: Option<PoseSummary>,
            obstacles: &'a [ReportedObstacle],
            observed: usize,
            pending: usize,
            warning: Option<&'a Warning>,
        }
        View {
            t_ms: self.t_ms,
            status: self.status,
            camera_calibrated: self.camera_calibrated,
            pose: self.pose,
            obstacles: &self.obstacles,
            observed: self.observed,
            pending: self.pending,
            warning: self.warning(),
        }
        .serialize(serializer)
    }
}

/// The engine. One per camera stream; all its memory is allocated by [`Engine::new`].
#[derive(Debug, Clone)]
pub struct Engine {
    config: EngineConfig,
    camera: CameraModel,
    noise: TiltNoise,
    poses: PoseTrack,
    input: Vec<u8>,
    detector: GroundPlaneDetector,
    /// The ground-plane detector's runs of this frame (scratch), measured into `observations`.
    runs: Vec<FootRun>,
    ground: GroundMeasure,
    observations: Vec<Obstacle>,
    detections: Detections,
    /// The boxes of the latest detections whose size fits their class, where the floor is not
    /// learnt (scratch; [`Detections::believed_boxes`]).
    known_boxes: Vec<BoxPx>,
    disnet: Option<DisNet>,
    focus: Option<Focus>,
    tracker: Tracker,
    policy: WarnPolicy,
    wording: Wording,
    report: FrameReport,
}

impl Engine {
    /// An engine for `config`, without DisNet.
    ///
    /// # Errors
    /// [`SightlineError::InvalidConfig`] naming the first invalid field.
    pub fn new(config: EngineConfig) -> Result<Self, SightlineError> {
        Self::with_disnet(config, None)
    }

    /// An engine for `config` that measures the learned detector's boxes with `disnet` too
    /// (seed 002 §3.5; none: DisNet does not apply). The app passes the shipped weights
    /// ([`crate::methods::disnet::SHIPPED_JSON`], as [`DisNet::from_flat`] reads them).
    ///
    /// # Errors
    /// [`SightlineError::InvalidConfig`] naming the first invalid field.
    pub fn with_disnet(
        config: EngineConfig,
        disnet: Option<DisNet>,
    ) -> Result<Self, SightlineError> {
        let camera = config.validate()?;
        let (w, h) = (config.width_px as usize, config.height_px as usize);
        Ok(Self {
            noise: TiltNoise {
                pitch_sigma_rad: config.pitch_sigma_deg.to_radians(),
                height_sigma_m: config.camera_height_sigma_m,
                row_sigma_px: FOOT_ROW_SIGMA_PX,
            },
            poses: PoseTrack::default(),
            input: vec![0; w * h * 4],
            detector: GroundPlaneDetector::new(w, h, GroundParams::default()),
            runs: Vec::with_capacity(MAX_OBSTACLES),
            ground: GroundMeasure::new(w),
            observations: Vec::with_capacity(MAX_OBSTACLES),
            detections: Detections::default(),
            known_boxes: Vec::with_capacity(crate::observe::MAX_DETECTIONS),
            disnet,
            focus: None,
            tracker: Tracker::new(
                TrackParams {
                    far_side_px: full_frame_min_side_px(w as f64, h as f64),
                    ..TrackParams::default()
                },
                MAX_OBSTACLES,
            ),
            policy: WarnPolicy::new(config.warn, config.locale()?)?,
            wording: config.warn.wording(config.locale()?),
            report: FrameReport {
                t_ms: 0.0,
                status: FrameStatus::NoPose,
                camera_calibrated: camera.calibrated,
                pose: None,
                obstacles: Vec::with_capacity(MAX_TRACKS),
                observed: 0,
                pending: 0,
                has_warning: false,
                warning_slot: Warning::default(),
            },
            camera,
            config,
        })
    }

    /// The configuration the engine runs with.
    #[must_use]
    pub fn config(&self) -> &EngineConfig {
        &self.config
    }

    /// The report of the latest frame processed (empty, with status `NoPose`, before the first).
    #[must_use]
    pub fn last_report(&self) -> &FrameReport {
        &self.report
    }

    /// The camera at the working resolution.
    #[must_use]
    pub fn camera(&self) -> &CameraModel {
        &self.camera
    }

    /// The input frame buffer, RGBA, `width × height × 4` bytes: write the next frame here.
    pub fn input_rgba_mut(&mut self) -> &mut [u8] {
        &mut self.input
    }

    /// Copies a frame into the input buffer.
    ///
    /// # Errors
    /// [`SightlineError::FrameSizeMismatch`] unless `rgba` is `width × height × 4` bytes.
    pub fn set_input_rgba(&mut self, rgba: &[u8]) -> Result<(), SightlineError> {
        check_len(rgba.len(), self.input.len())?;
        self.input.copy_from_slice(rgba);
        Ok(())
    }

    /// Gives the learned detector's latest detections, found in `tiles` of the frame taken at
    /// `t_ms`, all in pixels of the working frame; each is used for frames up to
    /// [`crate::observe::DETECTIONS_STALE_MS`] away ([`crate::observe::ZOOMED_STALE_MS`] when
    /// `tiles` are all zoomed ones), until those tiles are looked at again
    /// ([`Detections::set`]). Boxes that are not finite or lie outside the frame are dropped.
    pub fn push_detections(&mut self, t_ms: f64, tiles: &[Tile], detections: &[Detection]) {
        let (w, h) = (
            f64::from(self.camera.width_px),
            f64::from(self.camera.height_px),
        );
        self.detections.set(t_ms, tiles, detections, w, h);
    }

    /// Gives the camera's focus reading at `t_ms` (the optical cue); used for frames up to
    /// [`crate::observe::FOCUS_STALE_MS`] away.
    pub fn push_focus(&mut self, t_ms: f64, reading: FocusReading) {
        self.focus = t_ms.is_finite().then_some(Focus { t_ms, reading });
    }

    /// Adds an orientation sample; null, invalid and out-of-order samples are ignored.
    pub fn push_orientation(&mut self, sample: &OrientationSample) -> SampleOutcome {
        self.poses.push(sample)
    }

    /// Analyses the frame in the input buffer, taken at `t_ms`: (1) the pose at that time, (2)
    /// the learned detector's held boxes measured, (3) the ground-plane detector's obstacles
    /// merged with them, (4) the tracks updated, (5) what to say.
    ///
    /// # Errors
    /// [`SightlineError::InvalidTime`] when `t_ms` is not finite.
    pub fn process_frame(&mut self, t_ms: f64) -> Result<&FrameReport, SightlineError> {
        if !t_ms.is_finite() {
            return Err(SightlineError::InvalidTime { t_ms });
        }
        self.report.begin(t_ms);
        // 1. Without a pose nothing can be measured.
        let Some(pose) = self.poses.pose_at(t_ms) else {
            self.report.status = FrameStatus::NoPose;
            return Ok(&self.report);
        };
        self.report.status = FrameStatus::Ok;
        self.report.pose = Some(self.pose_summary(&pose));
        // 2–3.
        self.observe(t_ms, &pose)?;
        // 4.
        let looked = Looked {
            ground: true,
            learned: &self.detections.looked,
        };
        self.tracker.update(t_ms, &self.observations, looked);
        self.detections.used();
        // 5.
        self.speak(t_ms);
        Ok(&self.report)
    }

    /// The pose as a report gives it: angles in degrees, the horizon's row (working pixels) and
    /// the floor in view.
    fn pose_summary(&self, pose: &Pose) -> PoseSummary {
        PoseSummary {
            pitch_deg: pose.pitch_rad().to_degrees(),
            roll_deg: pose.roll_rad().to_degrees(),
            horizon_row: pose
                .horizon_row(&self.camera, self.camera.cx_px)
                .filter(|r| r.is_finite()),
            floor: pose.floor_in_view(&self.camera, self.camera.cx_px, self.config.camera_height_m),
        }
    }

    /// Steps 2–3: the learned detector's boxes measured; the ground-plane detector's runs, the
    /// floor not learnt under the boxes believed, measured; the two merged, and the focus
    /// distance fused in.
    fn observe(&mut self, t_ms: f64, pose: &Pose) -> Result<(), SightlineError> {
        let ctx = FrameContext {
            camera: self.camera,
            pose: Some(*pose),
            camera_height_m: self.config.camera_height_m,
            tilt_noise: self.noise,
            sizes: &self.config.size_priors,
        };
        let tracker = &self.tracker;
        self.detections
            .measure(t_ms, &ctx, self.disnet.as_mut(), |b| tracker.motion_at(b));
        self.known_boxes.clear();
        self.known_boxes.extend(self.detections.believed_boxes());
        self.detector
            .detect(&self.input, &ctx, &self.known_boxes, &mut self.runs)?;
        self.ground
            .measure(&self.runs, &self.detector, &ctx, &mut self.observations);
        merge_detections(&mut self.observations, &self.detections, &ctx);
        merge_focus(
            &mut self.observations,
            self.focus.as_ref(),
            t_ms,
            &self.camera,
        );
        self.report.observed = self.observations.len();
        Ok(())
    }

    /// Step 5: every confirmed track with its phrase, at most one warning from the policy, the
    /// most urgent obstacle first and the rest by distance.
    fn speak(&mut self, t_ms: f64) {
        let report = &mut self.report;
        report.pending = self
            .tracker
            .tracks()
            .iter()
            .filter(|t| !t.confirmed)
            .count();
        for track in self.tracker.confirmed() {
            let mut phrase = Phrase::default();
            self.wording.write_phrase(
                &mut phrase,
                track.label,
                track.distance_m,
                track.bearing_deg,
            );
            report.obstacles.push(ReportedObstacle {
                track: *track,
                phrase,
            });
        }
        let hazards = report.obstacles.iter().map(|o| o.track.hazard());
        let urgent = most_urgent(hazards, &self.config.warn);
        report.has_warning = self
            .policy
            .decide(t_ms, urgent.as_ref(), &mut report.warning_slot);
        sort_by_key_f64(&mut report.obstacles, |o| o.track.distance_m);
        let position =
            urgent.and_then(|u| report.obstacles.iter().position(|o| o.track.hazard() == u));
        if let Some(i) = position {
            report.obstacles[..=i].rotate_right(1);
        }
    }
}

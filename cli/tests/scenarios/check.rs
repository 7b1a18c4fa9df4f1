//! What a scenario's run must show, against the truth: `expected.json` (its tolerances, each
//! with the reason it is what it is) and the checks of one `sightline replay --per-frame true`
//! output against the recording's truth.
//!
//! 1. Every warning's distance against the truth distance of the frame it was said at, within
//!    the tilt method's error model (k σ_d, scaled by the stated/true camera height).
//! 2. Every warning's bearing within the obstacle's angular half-width (plus the blur's 2 px), and its
//!    side word right wherever the truth is not within that tolerance of a side's boundary.
//! 3. The first warning no later than allowed after the (scaled) truth comes within the warning
//!    distance; and a warning at all when it does.
//! 4. No phantom: no frame's reported obstacle nearer than the truth by more than allowed.
//! 5. No wrong "Path clear.": the page's rule (web/js/clear.js) replayed on the reports never
//!    fires while the obstacle is within the warning distance plus the clear margin.

use serde::{Deserialize, Serialize};
use sightline::record::{Recording, TruthEntry};

/// The page's "Path clear." rule (web/js/clear.js): hold, fewest reports, largest gap.
const CLEAR_HOLD_MS: f64 = 3000.0;
const CLEAR_MIN_REPORTS: u32 = 5;
const CLEAR_MAX_GAP_MS: f64 = 1000.0;
/// How far the detectors' 5×5 blur spreads an edge (pixels): a box may reach this much beyond
/// the object.
const BLUR_SPREAD_PX: f64 = 2.0;
/// The core's side words: within ±10° is "ahead".
const AHEAD_DEG: f64 = 10.0;

/// The distance tolerance: tilt's error model, `σ_d = (d² + h²)/h · σ_a`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DistanceModel {
    /// Expected ratio of the spoken distance to the true one (the stated over the true camera
    /// height; 1 when it is right).
    pub scale: f64,
    /// Allowed error in σ_d.
    pub k_sigma: f64,
    /// SD (RMS) of the pitch error the scene feeds the engine (degrees).
    pub pitch_error_deg: f64,
    /// SD of the foot point's row (pixels).
    pub row_sigma_px: f64,
    /// Why these figures.
    pub why: String,
}

impl DistanceModel {
    /// The allowed error at true distance `d_m` for a camera `height_m` up with focal length
    /// `focal_px` (metres, before scaling).
    pub fn allowed_m(&self, d_m: f64, height_m: f64, focal_px: f64) -> f64 {
        let sigma_a = self
            .pitch_error_deg
            .to_radians()
            .hypot(self.row_sigma_px / focal_px);
        self.k_sigma * (d_m * d_m + height_m * height_m) / height_m * sigma_a
    }
}

/// When the first warning must come.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FirstWarning {
    /// Latest delay after the truth (scaled) comes within the warning distance (ms).
    pub within_ms: f64,
    pub why: String,
}

/// A scenario's `expected.json`: what kind of scenario, and its expectations.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Scenario {
    /// A recorded walk (synthetic), replayed.
    Walk(Expected),
    /// A KITTI frame held still, through the CLI's app path.
    Kitti(crate::kitti::KittiExpected),
}

impl Scenario {
    /// As pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap() + "\n"
    }
}

/// A walk's expectations.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Expected {
    /// What the scenario shows.
    pub description: String,
    /// Run with the learned detector (`--detector true`).
    pub detector: bool,
    pub distance: DistanceModel,
    /// Half the obstacle's width (metres): the bearing must point at it.
    pub half_width_m: f64,
    pub first_warning: Option<FirstWarning>,
    /// "Path clear." must not be said while the obstacle is nearer than the warning distance
    /// plus this (metres; the page's `CLEAR_MARGIN_M`).
    pub clear_margin_m: f64,
}

/// One warning of `sightline replay`.
#[derive(Debug, Deserialize)]
pub struct Warning {
    pub t_ms: f64,
    pub phrase: String,
    pub distance_m: f64,
    pub bearing_deg: f64,
}

/// One frame of `sightline replay --per-frame true`.
#[derive(Debug, Deserialize)]
pub struct Frame {
    pub t_ms: f64,
    pub nearest_m: Option<f64>,
}

/// `sightline replay --per-frame true`'s document.
#[derive(Debug, Deserialize)]
pub struct Replay {
    pub frames: usize,
    pub warnings: Vec<Warning>,
    pub per_frame: Vec<Frame>,
}

/// The measured figures of a run, for the table.
#[derive(Debug, Default)]
pub struct Figures {
    /// What was checked: "4 warnings", "3 of 3 found, 2 named".
    pub checked: String,
    /// Largest |error| over the allowed error.
    pub worst_share: f64,
    /// Median of (reported − expected)/expected.
    pub median_rel: f64,
    /// First warning after the truth came within the warning distance (ms).
    pub first_delay_ms: Option<f64>,
    /// Frames with an obstacle nearer than the truth allows (walks, judged), or obstacles at
    /// no labelled object (KITTI, not judged).
    pub phantoms: String,
    /// Times "Path clear." would be said with the obstacle there.
    pub wrong_clears: Option<usize>,
}

/// The result of a run: the failures found and the figures.
#[derive(Debug, Default)]
pub struct Outcome {
    pub failures: Vec<String>,
    pub figures: Figures,
}

/// The checks of `replay` against `recording`'s truth and `expected`.
pub fn check(recording: &Recording, expected: &Expected, replay: &Replay) -> Outcome {
    let mut out = Outcome::default();
    let camera = recording.config.validate().unwrap();
    let (h, f) = (recording.config.camera_height_m, camera.focal_px);
    let model = &expected.distance;
    let warn_m = recording.config.warn.warn_distance_m;
    let truth_at = |t: f64| recording.truth.iter().find(|e| e.t_ms == t);
    let allowed =
        |truth: &TruthEntry| model.scale * model.allowed_m(truth.distance_m, h / model.scale, f);
    if replay.frames != recording.frames.len() {
        out.failures.push(format!(
            "{} of {} frames replayed",
            replay.frames,
            recording.frames.len()
        ));
    }
    let mut rel = vec![];
    for w in &replay.warnings {
        let Some(truth) = truth_at(w.t_ms) else {
            out.failures
                .push(format!("{} ms: \"{}\" with no truth", w.t_ms, w.phrase));
            continue;
        };
        let want = model.scale * truth.distance_m;
        let err = w.distance_m - want;
        out.figures.worst_share = out.figures.worst_share.max(err.abs() / allowed(truth));
        rel.push(err / want);
        if err.abs() > allowed(truth) {
            out.failures.push(format!(
                "{} ms: \"{}\" at {:.2} m, truth {:.2} m (expected {want:.2} ± {:.2} m)",
                w.t_ms,
                w.phrase,
                w.distance_m,
                truth.distance_m,
                allowed(truth)
            ));
        }
        check_bearing(w, truth, expected.half_width_m, f, &mut out.failures);
    }
    out.figures.checked = format!("{} warnings", replay.warnings.len());
    rel.sort_by(f64::total_cmp);
    out.figures.median_rel = rel.get(rel.len() / 2).copied().unwrap_or(f64::NAN);
    check_first_warning(recording, expected, replay, warn_m, &mut out);
    let phantoms = replay
        .per_frame
        .iter()
        .filter(|frame| {
            let (Some(d), Some(truth)) = (frame.nearest_m, truth_at(frame.t_ms)) else {
                return false;
            };
            d < model.scale * truth.distance_m - allowed(truth)
        })
        .count();
    out.figures.phantoms = format!("{phantoms} frames");
    if phantoms > 0 {
        out.failures.push(format!(
            "{phantoms} frames report an obstacle nearer than the truth allows"
        ));
    }
    let mut wrong_clears = 0;
    for t in clear_times(replay, warn_m + expected.clear_margin_m) {
        let there = truth_at(t)
            .is_some_and(|e| model.scale * e.distance_m <= warn_m + expected.clear_margin_m);
        if there {
            wrong_clears += 1;
            out.failures.push(format!(
                "{t} ms: \"Path clear.\" would be said with the obstacle {:.2} m away",
                truth_at(t).map_or(f64::NAN, |e| e.distance_m)
            ));
        }
    }
    out.figures.wrong_clears = Some(wrong_clears);
    out
}

/// Check 2 for one warning.
fn check_bearing(
    w: &Warning,
    truth: &TruthEntry,
    half_width_m: f64,
    focal_px: f64,
    failures: &mut Vec<String>,
) {
    let tolerance = (half_width_m / truth.distance_m).atan().to_degrees()
        + (BLUR_SPREAD_PX / focal_px).atan().to_degrees();
    if (w.bearing_deg - truth.bearing_deg).abs() > tolerance {
        failures.push(format!(
            "{} ms: \"{}\" at {:.1}°, truth {:.1}° (± {tolerance:.1}°)",
            w.t_ms, w.phrase, w.bearing_deg, truth.bearing_deg
        ));
    }
    let side = |b: f64| match b {
        b if b < -AHEAD_DEG => "left",
        b if b > AHEAD_DEG => "right",
        _ => "ahead",
    };
    let clear_of_boundary = (truth.bearing_deg.abs() - AHEAD_DEG).abs() > tolerance;
    let said = w.phrase.rsplit(", ").next().unwrap_or("");
    if clear_of_boundary && said != side(truth.bearing_deg) {
        failures.push(format!(
            "{} ms: \"{}\" says {said}, the obstacle is {} ({:.1}°)",
            w.t_ms,
            w.phrase,
            side(truth.bearing_deg),
            truth.bearing_deg
        ));
    }
}

/// Check 3.
fn check_first_warning(
    recording: &Recording,
    expected: &Expected,
    replay: &Replay,
    warn_m: f64,
    out: &mut Outcome,
) {
    let Some(first) = &expected.first_warning else {
        return;
    };
    let scale = expected.distance.scale;
    let Some(enter) = recording
        .truth
        .iter()
        .find(|e| scale * e.distance_m <= warn_m)
        .map(|e| e.t_ms)
    else {
        return;
    };
    match replay.warnings.first() {
        Some(w) => {
            let delay = w.t_ms - enter;
            out.figures.first_delay_ms = Some(delay);
            if delay > first.within_ms {
                out.failures.push(format!(
                    "first warning {delay} ms after the obstacle came within {warn_m} m (allowed {} ms)",
                    first.within_ms
                ));
            }
        }
        None => out.failures.push(format!(
            "no warning: the obstacle came within {warn_m} m at {enter} ms"
        )),
    }
}

/// When the page would say "Path clear.", replaying clear.js's rule on the frames' reports
/// (frame times for arrival times): after a warning, reports with no warning and nothing nearer
/// than `clear_beyond_m`, unbroken for the hold time.
pub fn clear_times(replay: &Replay, clear_beyond_m: f64) -> Vec<f64> {
    let (mut owed, mut since, mut count, mut last) = (false, None, 0u32, f64::NEG_INFINITY);
    let mut out = vec![];
    for frame in &replay.per_frame {
        let t = frame.t_ms;
        let warned = replay.warnings.iter().any(|w| w.t_ms == t);
        owed |= warned;
        let clear = !warned && frame.nearest_m.is_none_or(|d| d > clear_beyond_m);
        let gap = t - last;
        last = t;
        if !clear || gap > CLEAR_MAX_GAP_MS {
            since = clear.then_some(t);
            count = u32::from(clear);
            continue;
        }
        let start = *since.get_or_insert(t);
        count += 1;
        if owed && t - start >= CLEAR_HOLD_MS && count >= CLEAR_MIN_REPORTS {
            owed = false;
            out.push(t);
        }
    }
    out
}

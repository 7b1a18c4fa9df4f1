//! `sightline replay RECORDING [--per-frame true] [--detector true]`: runs a recording through
//! the engine as the page feeds it ([`crate::app_path`]) and prints the warnings. Frames larger
//! than the recording's working size are scaled as the page scales the camera's; with
//! `--detector true` the learned detector runs on them as in the page.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use image::RgbaImage;

use serde::Serialize;

use crate::app_path::{AppPath, Cadence, CameraFrame};
use crate::detect::{load_detector, model_path};
use crate::flags::Flags;
use sightline::methods::disnet::{DisNet, SHIPPED_JSON};
use sightline::record::{FrameEntry, Recording};
use sightline::warn::Urgency;

/// One warning in the output, as the contract names its fields.
#[derive(Serialize)]
struct WarningOut {
    t_ms: f64,
    phrase: String,
    distance_m: f64,
    bearing_deg: f64,
    urgency: Urgency,
    method: &'static str,
}

/// The nearest obstacle of one frame, with the recording's truth (`--per-frame`).
#[derive(Serialize)]
struct FrameOut {
    t_ms: f64,
    nearest_m: Option<f64>,
    bearing_deg: Option<f64>,
    truth_m: Option<f64>,
}

#[derive(Serialize)]
struct ReplayOut {
    frames: usize,
    warnings: Vec<WarningOut>,
    #[serde(skip_serializing_if = "Option::is_none")]
    per_frame: Option<Vec<FrameOut>>,
}

/// Runs the subcommand on `args` (the recording's path); returns the JSON document.
pub fn run(args: &[String]) -> Result<String, String> {
    let flags = Flags::parse(args, &["per-frame", "detector"])?;
    let per_frame = flags.get::<bool>("per-frame")?.unwrap_or(false);
    let with_detector = flags.get::<bool>("detector")?.unwrap_or(false);
    let [path] = &flags.positional[..] else {
        return Err(
            "replay takes one recording (a directory or its recording.json) [--per-frame true] [--detector true]"
                .into(),
        );
    };
    let (dir, manifest) = locate(Path::new(path));
    let json = std::fs::read_to_string(&manifest)
        .map_err(|e| format!("cannot read {}: {e}", manifest.display()))?;
    let recording =
        Recording::from_json(&json).map_err(|e| format!("{}: {e}", manifest.display()))?;
    let detector = if with_detector {
        Some(load_detector(&model_path(None))?)
    } else {
        None
    };
    let first = recording
        .frames
        .first()
        .ok_or_else(|| format!("{}: no frames", manifest.display()))?;
    let camera = load_png(&dir, first)?.dimensions();
    let disnet = DisNet::from_json(SHIPPED_JSON).map_err(|e| e.to_string())?;
    let mut app = AppPath::new(
        recording.config.clone(),
        Some(disnet),
        camera,
        detector,
        Cadence::default(),
    )?;
    let mut samples = recording.orientation.iter().peekable();
    let mut warnings = Vec::new();
    let mut frames_out = Vec::new();
    let mut ids: HashMap<&str, u64> = HashMap::new();
    for frame in &recording.frames {
        while let Some(sample) = samples.next_if(|s| s.t_ms <= frame.t_ms) {
            app.orientation(sample);
        }
        let image = load_png(&dir, frame)?;
        let next_id = ids.len() as u64;
        let id = *ids.entry(frame.file.as_str()).or_insert(next_id);
        let report = app.frame(&CameraFrame { id, image: &image }, frame.t_ms)?;
        let nearest = report.obstacles.first();
        frames_out.push(FrameOut {
            t_ms: report.t_ms,
            nearest_m: nearest.map(|o| o.track.distance_m),
            bearing_deg: nearest.map(|o| o.track.bearing_deg),
            truth_m: recording
                .truth
                .iter()
                .find(|e| e.t_ms == report.t_ms)
                .map(|e| e.distance_m),
        });
        if let Some(w) = report.warning() {
            eprintln!("{:>8.0} ms  {}", report.t_ms, w.phrase);
            warnings.push(WarningOut {
                t_ms: report.t_ms,
                phrase: w.phrase.clone(),
                distance_m: w.distance_m,
                bearing_deg: w.bearing_deg,
                urgency: w.urgency,
                method: w.method.as_str(),
            });
        }
    }
    let frames = recording.frames.len();
    serde_json::to_string(&ReplayOut {
        frames,
        warnings,
        per_frame: per_frame.then_some(frames_out),
    })
    .map_err(|e| e.to_string())
}

/// The recording's directory and manifest path, given either.
fn locate(path: &Path) -> (PathBuf, PathBuf) {
    if path.is_dir() {
        (path.to_path_buf(), path.join("recording.json"))
    } else {
        (
            path.parent().unwrap_or(Path::new(".")).to_path_buf(),
            path.to_path_buf(),
        )
    }
}

/// Decodes a frame's image (PNG, RGB or RGBA) at whatever size it was recorded.
fn load_png(dir: &Path, frame: &FrameEntry) -> Result<RgbaImage, String> {
    let path = dir.join(&frame.file);
    image::open(&path)
        .map(image::DynamicImage::into_rgba8)
        .map_err(|e| format!("{}: {e}", path.display()))
}

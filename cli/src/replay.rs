//! `sightline replay RECORDING`: runs a recording through the engine and prints the warnings.

use std::error::Error;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::flags::Flags;
use sightline::record::{replay, FrameEntry, Recording};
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
    let flags = Flags::parse(args, &["per-frame"])?;
    let per_frame = flags.get::<bool>("per-frame")?.unwrap_or(false);
    let [path] = &flags.positional[..] else {
        return Err(
            "replay takes one recording (a directory or its recording.json) [--per-frame true]"
                .into(),
        );
    };
    let (dir, manifest) = locate(Path::new(path));
    let json = std::fs::read_to_string(&manifest)
        .map_err(|e| format!("cannot read {}: {e}", manifest.display()))?;
    let recording =
        Recording::from_json(&json).map_err(|e| format!("{}: {e}", manifest.display()))?;
    let mut warnings = Vec::new();
    let mut frames_out = Vec::new();
    let frames = replay(
        &recording,
        |frame, buffer| load_png(&dir, frame, buffer),
        |report| {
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
        },
    )
    .map_err(|e| e.to_string())?;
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

/// Decodes a frame's PNG into the engine's RGBA buffer, checking its size.
fn load_png(dir: &Path, frame: &FrameEntry, buffer: &mut [u8]) -> Result<(), Box<dyn Error>> {
    let path = dir.join(&frame.file);
    let image = image::open(&path)
        .map_err(|e| format!("{}: {e}", path.display()))?
        .into_rgba8();
    let (w, h) = image.dimensions();
    if image.as_raw().len() != buffer.len() {
        return Err(format!(
            "{}: {w}×{h} does not match the recording's frame size",
            path.display()
        )
        .into());
    }
    buffer.copy_from_slice(image.as_raw());
    Ok(())
}

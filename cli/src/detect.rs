//! `sightline detect [--model M] [--min-score S] [--no-zoom] IMAGE…`: runs the learned detector on
//! photos; boxes in pixels of each image as given.

use std::path::{Path, PathBuf};

use serde::Serialize;
use sightline::box_px::BoxPx;
use sightline::detect::ssd::{Detection, TilePlan};
use sightline_lab::eval::kitti::KittiObject;
use sightline_ssd::SsdDetector;

use crate::flags::Flags;

/// Where `cargo xtask model` puts the converted model, relative to the workspace root.
pub const MODEL_PATH: &str = "web/models/ssd_mobilenetv2_oidv4.onnx";
/// Default score threshold.
pub const MIN_SCORE: f32 = 0.4;

#[derive(Serialize)]
struct ImageOut {
    image: String,
    width: u32,
    height: u32,
    detections: Vec<Detection>,
}

#[derive(Serialize)]
struct DetectOut {
    images: Vec<ImageOut>,
}

/// The model file: `--model`, else `$SIGHTLINE_SSD_MODEL`, else the build's output in the workspace.
pub fn model_path(flag: Option<String>) -> PathBuf {
    flag.or_else(|| std::env::var("SIGHTLINE_SSD_MODEL").ok())
        .map_or_else(
            || {
                Path::new(env!("CARGO_MANIFEST_DIR"))
                    .join("..")
                    .join(MODEL_PATH)
            },
            PathBuf::from,
        )
}

/// Loads the detector from `path`, with a one-line hint when the model has not been built.
pub fn load_detector(path: &Path) -> Result<SsdDetector, String> {
    let bytes = std::fs::read(path).map_err(|e| {
        format!(
            "cannot read the detector model {} ({e}); run `cargo xtask model`",
            path.display()
        )
    })?;
    SsdDetector::from_onnx(&bytes).map_err(|e| e.to_string())
}

/// Detections in an RGBA image: square tiles, plus horizon-band zoom tiles when `horizon_row` is
/// given.
pub fn detect_rgba(
    detector: &mut SsdDetector,
    rgba: &[u8],
    width: u32,
    height: u32,
    horizon_row: Option<f64>,
    min_score: f32,
) -> Result<Vec<Detection>, String> {
    let plan = TilePlan::new(
        width as usize,
        height as usize,
        horizon_row,
        horizon_row.is_some(),
    );
    let mut out = Vec::new();
    detector
        .detect(
            rgba,
            width as usize,
            height as usize,
            &plan,
            min_score,
            &mut out,
        )
        .map_err(|e| e.to_string())?;
    Ok(out)
}

/// The detector labels that count as finding a KITTI class, or `None` for classes not scored.
#[must_use]
pub fn matching_labels(kitti_class: &str) -> Option<&'static [&'static str]> {
    match kitti_class {
        "Car" | "Van" | "Truck" => Some(&["Car", "Vehicle"]),
        "Pedestrian" => Some(&["Person"]),
        "Cyclist" => Some(&["Person", "Bicycle"]),
        _ => None,
    }
}

/// The detection of a matching label that overlaps `box_px` most, if its IoU is at least `min_iou`.
#[must_use]
pub fn best_match<'a>(
    detections: &'a [Detection],
    kitti_class: &str,
    box_px: &BoxPx,
    min_iou: f64,
) -> Option<&'a Detection> {
    let accepted = matching_labels(kitti_class)?;
    detections
        .iter()
        .filter(|d| accepted.contains(&d.label()))
        .map(|d| (d.box_px.iou(box_px), d))
        .filter(|(overlap, _)| *overlap >= min_iou)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, d)| d)
}

/// Every frame of `objects` once, with its horizon row (`cy`), in order.
#[must_use]
pub fn frames_of(objects: &[KittiObject]) -> Vec<(String, f64)> {
    let mut frames: Vec<(String, f64)> =
        objects.iter().map(|o| (o.frame.clone(), o.cy_px)).collect();
    frames.dedup_by(|a, b| a.0 == b.0);
    frames
}

/// The detections of every KITTI frame named in `frames` (`000042`…), from `image_2/` under
/// `kitti_dir`, zoomed along the horizon row `cy` of each frame; frames in the order given.
/// The frames are shared out over the machine's cores,
/// each with its own detector loaded from `model` (a frame's detections do not depend on the
/// others': the same as one detector in turn, in half the time on two cores).
pub fn detect_kitti_frames(
    model: &Path,
    kitti_dir: &Path,
    frames: &[(String, f64)],
    min_score: f32,
) -> Result<Vec<(String, Vec<Detection>)>, String> {
    let workers = std::thread::available_parallelism()
        .map_or(1, usize::from)
        .clamp(1, frames.len().max(1));
    let share = frames.len().div_ceil(workers).max(1);
    std::thread::scope(|scope| {
        let handles: Vec<_> = frames
            .chunks(share)
            .map(|chunk| scope.spawn(move || detect_in_turn(model, kitti_dir, chunk, min_score)))
            .collect();
        let mut all = Vec::with_capacity(frames.len());
        for handle in handles {
            let found = handle
                .join()
                .map_err(|_| "a detector thread panicked".to_string())??;
            all.extend(found);
        }
        Ok(all)
    })
}

/// [`detect_kitti_frames`] for `frames`, one after another, with one detector.
fn detect_in_turn(
    model: &Path,
    kitti_dir: &Path,
    frames: &[(String, f64)],
    min_score: f32,
) -> Result<Vec<(String, Vec<Detection>)>, String> {
    let mut detector = load_detector(model)?;
    frames
        .iter()
        .map(|(frame, cy)| {
            let path = kitti_dir.join("image_2").join(format!("{frame}.jpg"));
            let rgba = image::open(&path)
                .map_err(|e| format!("{}: {e}", path.display()))?
                .into_rgba8();
            let (w, h) = rgba.dimensions();
            let found = detect_rgba(&mut detector, rgba.as_raw(), w, h, Some(*cy), min_score)?;
            eprintln!("{frame}: {} detections", found.len());
            Ok((frame.clone(), found))
        })
        .collect()
}

/// Runs the subcommand; returns the JSON document.
pub fn run(args: &[String]) -> Result<String, String> {
    let flags = Flags::parse(args, &["model", "min-score", "horizon-row"])?;
    if flags.positional.is_empty() {
        return Err("detect needs at least one image".into());
    }
    let min_score = flags.get::<f32>("min-score")?.unwrap_or(MIN_SCORE);
    if !(0.0..1.0).contains(&min_score) {
        return Err(format!("--min-score {min_score} must be in [0, 1)"));
    }
    let horizon = flags.get::<f64>("horizon-row")?;
    let mut detector = load_detector(&model_path(flags.get("model")?))?;
    let mut images = Vec::new();
    for path in &flags.positional {
        let rgba = image::open(path)
            .map_err(|e| format!("{path}: {e}"))?
            .into_rgba8();
        let (width, height) = rgba.dimensions();
        // Without a horizon, zoom on the middle row: a level camera's horizon is near cy.
        let horizon_row = horizon.or(Some(f64::from(height) / 2.0));
        let detections = detect_rgba(
            &mut detector,
            rgba.as_raw(),
            width,
            height,
            horizon_row,
            min_score,
        )?;
        eprintln!("{path}: {} detections", detections.len());
        images.push(ImageOut {
            image: path.clone(),
            width,
            height,
            detections,
        });
    }
    serde_json::to_string(&DetectOut { images }).map_err(|e| e.to_string())
}

//! `sightline eval kitti DIR --through app --per-object OUT.csv [--view crop|full]
//! [--hold-ms MS] [--inference-ms MS] [--frames 000001,…]`: the accuracy a user gets. Folds
//! (which DisNet model never saw a frame) are those of the whole label file, whatever
//! `--frames` picks. Each KITTI frame is held still
//! in front of the app's own pipeline ([`crate::app_path`]): scaled as the page scales a camera
//! frame, analysed by `Engine::process_frame` at the pacer's rate, the learned detector's
//! detections pushed as the page pushes them. What the app reports at the end is scored.
//!
//! - View: `crop` (default) is the 4:3 picture a phone's camera gives, cut from the frame
//!   symmetrically around its principal point (so that the page's centred principal point is
//!   right); `full` is the whole 1242×375 frame, its principal point taken at the centre as the
//!   page takes it.
//! - Camera: level, at the rig's 1.65 m, the view's focal length given as the page's `hfov`
//!   gives it (calibrated, 2 % SD); DisNet from the model of the frame's fold, which never saw
//!   it; every other setting the page's default.
//! - An object is found when a confirmed obstacle lies at its bearing: the two boxes share at
//!   least half of the narrower one's columns (a person's leg, which the ground detector may
//!   see alone, is at the person's bearing); of several, the one overlapping the object's box
//!   most. Its distance is the obstacle's. Obstacles that match no labelled object are listed
//!   by bearing.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;
use sightline::box_px::BoxPx;
use sightline::camera::{CameraIntrinsics, GIVEN_FOCAL_REL_SIGMA};
use sightline::engine::{EngineConfig, ReportedObstacle};
use sightline_lab::eval::kitti::{KittiObject, NOMINAL_CAMERA_HEIGHT_M};
use sightline_lab::eval::stats::{band_stats, Band, BandStats, Sample};
use sightline_ssd::SsdDetector;

use super::Models;
use crate::app_path::{hold_still, working_size, AppPath, Cadence};
use crate::detect::{load_detector, model_path};

/// The bands of the app's table (metres, to the nearest face).
pub const APP_BANDS: [Band; 4] = [
    Band::new(0.0, 5.0),
    Band::new(5.0, 10.0),
    Band::new(10.0, 20.0),
    Band::new(20.0, 30.0),
];

/// How long each frame is held still before the app's report is read (ms), by default.
pub const HOLD_MS: f64 = 3000.0;
/// Fewest frames a still is held for.
const MIN_FRAMES: usize = 10;

/// What the camera shows of a KITTI frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum View {
    /// A 4:3 crop centred on the principal point.
    Crop,
    /// The whole frame.
    Full,
}

impl View {
    /// The view named `name`.
    ///
    /// # Errors
    /// A one-line reason for another name.
    pub fn parse(name: &str) -> Result<Self, String> {
        match name {
            "crop" => Ok(Self::Crop),
            "full" => Ok(Self::Full),
            other => Err(format!("--view {other:?}: expected crop or full")),
        }
    }

    /// The rectangle `[x0, y0, width, height]` (pixels) of a `w × h` frame with principal point
    /// `(cx, cy)` that the camera shows.
    #[must_use]
    pub fn rect(self, w: u32, h: u32, cx: f64, cy: f64) -> [u32; 4] {
        match self {
            Self::Full => [0, 0, w, h],
            Self::Crop => {
                let half_h = cy.min(f64::from(h) - cy).floor();
                let half_w = cx.min(f64::from(w) - cx).floor();
                let half_h = half_h.min(half_w * 0.75);
                let (ch, cw) = (2.0 * half_h, (2.0 * half_h * 4.0 / 3.0).round());
                let x0 = (cx - cw / 2.0).round().max(0.0);
                let y0 = (cy - ch / 2.0).round().max(0.0);
                [x0 as u32, y0 as u32, cw as u32, ch as u32]
            }
        }
    }
}

/// One labelled object's result.
#[derive(Debug, Clone, Serialize)]
pub struct ObjectResult {
    /// Its frame.
    pub frame: String,
    /// Its index in the frame's labels.
    pub obj_index: u32,
    /// Its KITTI class.
    pub class: String,
    /// True when its box's centre lies in the camera's view (the crop); objects out of view
    /// are in the per-object CSV, with no distance, but not in the table.
    pub in_view: bool,
    /// The truth: horizontal distance to its nearest face (metres).
    pub truth_m: f64,
    /// The distance the app reports at its bearing (metres), if any.
    pub distance_m: Option<f64>,
    /// That obstacle's SD (metres).
    pub sigma_m: Option<f64>,
    /// That obstacle's class, as the app names it.
    pub label: Option<&'static str>,
}

/// A confirmed obstacle that matches no labelled object.
#[derive(Debug, Clone, Serialize)]
pub struct Unlabelled {
    /// Its frame.
    pub frame: String,
    /// Its bearing (degrees, positive right).
    pub bearing_deg: f64,
    /// Its distance (metres).
    pub distance_m: f64,
    /// Its name, if the app gives one.
    pub label: Option<&'static str>,
    /// Its box in the working frame (pixels).
    #[serde(rename = "box")]
    pub box_px: BoxPx,
}

/// Share of the found objects of a class that the app names as expected.
#[derive(Debug, Clone, Serialize)]
pub struct Naming {
    /// The KITTI class.
    pub class: &'static str,
    /// The name the app should say.
    pub name: &'static str,
    /// Found objects of the class.
    pub found: usize,
    /// Of those, named `name`.
    pub named: usize,
    /// `named / found`, none when none was found.
    pub share: Option<f64>,
}

/// One band of the app's table.
#[derive(Debug, Clone, Serialize)]
pub struct AppBand {
    /// The band's accuracy: `objects` usable, `n` found, errors of the found.
    #[serde(flatten)]
    pub stats: BandStats,
    /// Pedestrians named Person, cars named Car, in the band.
    pub naming: Vec<Naming>,
}

/// The summary printed on stdout.
#[derive(Debug, Serialize)]
pub struct ThroughAppOut {
    /// Always `app`.
    pub through: &'static str,
    /// The camera's view of each frame.
    pub view: View,
    /// How long each frame was held (ms).
    pub hold_ms: f64,
    /// The page detector's modelled time per inference (ms).
    pub inference_ms: f64,
    /// Frames evaluated.
    pub frames: usize,
    /// Usable objects in view (the table's; the per-object CSV has every usable object).
    pub usable: usize,
    /// Per band.
    pub bands: Vec<AppBand>,
    /// Over every band.
    pub naming: Vec<Naming>,
    /// How many confirmed obstacles matched no labelled object.
    pub unlabelled_count: usize,
    /// Those obstacles.
    pub unlabelled: Vec<Unlabelled>,
    /// Every usable object, with what the app reported at its bearing.
    pub objects: Vec<ObjectResult>,
}

/// The options of `--through app`.
#[derive(Debug, Clone, Copy)]
pub struct Options {
    /// The camera's view.
    pub view: View,
    /// Hold time per frame (ms).
    pub hold_ms: f64,
    /// The page detector's cadence.
    pub cadence: Cadence,
}

/// Runs every frame of `objects` (images under `kitti_dir`) through the app path; returns the
/// summary and the per-object CSV. Each frame is its own held-still recording through a fresh
/// engine, so the frames are shared out over the machine's cores (each with its own detector
/// and models), and their results gathered in frame order: the same as one after another.
///
/// # Errors
/// A one-line reason when an image, the model or the engine fails.
pub fn evaluate(
    kitti_dir: &Path,
    objects: &[KittiObject],
    models: &Models,
    options: Options,
) -> Result<(ThroughAppOut, String), String> {
    let mut by_frame: BTreeMap<&str, Vec<&KittiObject>> = BTreeMap::new();
    for o in objects {
        by_frame.entry(o.frame.as_str()).or_default().push(o);
    }
    let frames: Vec<(&str, Vec<&KittiObject>)> = by_frame.into_iter().collect();
    let workers = std::thread::available_parallelism()
        .map_or(1, usize::from)
        .clamp(1, frames.len().max(1));
    let share = frames.len().div_ceil(workers).max(1);
    let (mut results, mut unlabelled) = (Vec::new(), Vec::new());
    std::thread::scope(|scope| {
        let handles: Vec<_> = frames
            .chunks(share)
            .map(|chunk| scope.spawn(move || run_frames(kitti_dir, chunk, models.clone(), options)))
            .collect();
        for handle in handles {
            let (found, extra) = handle
                .join()
                .map_err(|_| "a frame thread panicked".to_string())??;
            results.extend(found);
            unlabelled.extend(extra);
        }
        Ok::<(), String>(())
    })?;
    let out = summary(&results, unlabelled, frames.len(), options);
    Ok((out, per_object_csv(&results)))
}

/// [`evaluate`]'s frames `frames`, one after another, with one detector and `models`.
fn run_frames(
    kitti_dir: &Path,
    frames: &[(&str, Vec<&KittiObject>)],
    mut models: Models,
    options: Options,
) -> Result<(Vec<ObjectResult>, Vec<Unlabelled>), String> {
    let mut detector = Some(load_detector(&model_path(None))?);
    let (mut results, mut unlabelled) = (Vec::new(), Vec::new());
    for (frame, labelled) in frames {
        let (found, extra) = run_frame(
            kitti_dir,
            frame,
            labelled,
            &mut models,
            options,
            &mut detector,
        )?;
        eprintln!(
            "{frame}: {} of {} usable objects found, {} unlabelled obstacles",
            found.iter().filter(|r| r.distance_m.is_some()).count(),
            found.len(),
            extra.len()
        );
        results.extend(found);
        unlabelled.extend(extra);
    }
    Ok((results, unlabelled))
}

/// One frame held still: the usable objects in view with what the app reports at their
/// bearings, and the obstacles it reports elsewhere.
fn run_frame(
    kitti_dir: &Path,
    frame: &str,
    labelled: &[&KittiObject],
    models: &mut Models,
    options: Options,
    detector: &mut Option<SsdDetector>,
) -> Result<(Vec<ObjectResult>, Vec<Unlabelled>), String> {
    let Some(first) = labelled.first() else {
        return Ok((Vec::new(), Vec::new()));
    };
    let path = kitti_dir.join("image_2").join(format!("{frame}.jpg"));
    let image = image::open(&path)
        .map_err(|e| format!("{}: {e}", path.display()))?
        .into_rgba8();
    let [x0, y0, w, h] = options
        .view
        .rect(image.width(), image.height(), first.cx_px, first.cy_px);
    let view = image::imageops::crop_imm(&image, x0, y0, w, h).to_image();
    let config = config_for(first, (w, h))?;
    let disnet = models.for_fold(first.fold()).clone();
    let mut app = AppPath::new(
        config,
        Some(disnet),
        (w, h),
        detector.take(),
        options.cadence,
    )?;
    let obstacles: Vec<ReportedObstacle> =
        hold_still(&mut app, &view, options.hold_ms, MIN_FRAMES)?
            .obstacles
            .clone();
    let working_w = f64::from(app.working().0);
    let scale = working_w / f64::from(w);
    *detector = app.into_detector();
    let to_working = |b: &BoxPx| {
        let (x0, y0) = (f64::from(x0), f64::from(y0));
        BoxPx::new(b.left - x0, b.top - y0, b.right - x0, b.bottom - y0).scaled(scale)
    };
    let mut matched = vec![false; obstacles.len()];
    for o in labelled {
        if let Some(i) = best_at_bearing(&obstacles, &to_working(&o.box_px)) {
            matched[i] = true;
        }
    }
    let mut results = Vec::new();
    for o in labelled.iter().filter(|o| o.usable()) {
        let b = to_working(&o.box_px);
        let in_view = (0.0..working_w).contains(&b.centre_x());
        let found = best_at_bearing(&obstacles, &b)
            .filter(|_| in_view)
            .map(|i| &obstacles[i].track);
        results.push(ObjectResult {
            frame: frame.to_owned(),
            obj_index: o.obj_index,
            class: o.class.clone(),
            in_view,
            truth_m: o.nearest_m(),
            distance_m: found.map(|t| t.distance_m),
            sigma_m: found.map(|t| t.sigma_m),
            label: found.and_then(|t| t.label),
        });
    }
    let extra = obstacles
        .iter()
        .zip(&matched)
        .filter(|(_, m)| !**m)
        .map(|(o, _)| Unlabelled {
            frame: frame.to_owned(),
            bearing_deg: o.track.bearing_deg,
            distance_m: o.track.distance_m,
            label: o.track.label,
            box_px: o.track.box_px,
        })
        .collect();
    Ok((results, extra))
}

/// The engine's configuration for a KITTI view, as the page makes it from
/// `?height=1.65&hfov=<the view's field of view>`.
fn config_for(object: &KittiObject, view: (u32, u32)) -> Result<EngineConfig, String> {
    let (w, h) = working_size(view.0, view.1);
    let camera = CameraIntrinsics {
        focal_per_long_side: object.fx_px / f64::from(view.0.max(view.1)),
        principal_point_rel: [0.5, 0.5],
        calibrated: true,
        focal_rel_sigma: GIVEN_FOCAL_REL_SIGMA,
    };
    let config = EngineConfig {
        camera,
        camera_height_m: NOMINAL_CAMERA_HEIGHT_M,
        ..EngineConfig::new(w, h)
    };
    config.validate().map_err(|e| e.to_string())?;
    Ok(config)
}

/// Share of the narrower of two boxes' columns they must share to be at one bearing.
const SAME_BEARING_OVERLAP: f64 = 0.5;

/// The confirmed obstacle at the bearing of the object boxed `b` (working pixels); of several,
/// the one overlapping `b` most.
fn best_at_bearing(obstacles: &[ReportedObstacle], b: &BoxPx) -> Option<usize> {
    obstacles
        .iter()
        .enumerate()
        .filter(|(_, o)| o.track.box_px.column_overlap(b) >= SAME_BEARING_OVERLAP)
        .max_by(|a, c| a.1.track.box_px.iou(b).total_cmp(&c.1.track.box_px.iou(b)))
        .map(|(i, _)| i)
}

/// Pedestrians named Person and cars named Car among `results`.
fn naming(results: &[&ObjectResult]) -> Vec<Naming> {
    [("Pedestrian", "Person"), ("Car", "Car")]
        .iter()
        .map(|&(class, name)| {
            let found: Vec<_> = results
                .iter()
                .filter(|r| r.class == class && r.distance_m.is_some())
                .collect();
            let named = found.iter().filter(|r| r.label == Some(name)).count();
            Naming {
                class,
                name,
                found: found.len(),
                named,
                share: (!found.is_empty()).then(|| named as f64 / found.len() as f64),
            }
        })
        .collect()
}

/// The table over `results`.
fn summary(
    all: &[ObjectResult],
    unlabelled: Vec<Unlabelled>,
    frames: usize,
    options: Options,
) -> ThroughAppOut {
    let results: Vec<ObjectResult> = all.iter().filter(|r| r.in_view).cloned().collect();
    let samples: Vec<Sample> = results
        .iter()
        .map(|r| Sample {
            truth_m: r.truth_m,
            estimate_m: r.distance_m,
            sigma_m: r.sigma_m,
        })
        .collect();
    let bands = APP_BANDS
        .iter()
        .map(|band| {
            let inside: Vec<&ObjectResult> = results
                .iter()
                .filter(|r| band.contains(r.truth_m))
                .collect();
            AppBand {
                stats: band_stats(&samples, band),
                naming: naming(&inside),
            }
        })
        .collect();
    ThroughAppOut {
        through: "app",
        view: options.view,
        hold_ms: options.hold_ms,
        inference_ms: options.cadence.inference_ms,
        frames,
        usable: results.len(),
        bands,
        naming: naming(&results.iter().collect::<Vec<_>>()),
        unlabelled_count: unlabelled.len(),
        unlabelled,
        objects: all.to_vec(),
    }
}

/// `frame,obj_index,method,distance_m,sigma_m` with method `app`, one row per usable object.
fn per_object_csv(results: &[ObjectResult]) -> String {
    let mut csv = String::from("frame,obj_index,method,distance_m,sigma_m\n");
    for r in results {
        let fmt = |v: Option<f64>| v.map_or_else(String::new, |v| format!("{v:.4}"));
        let _ = writeln!(
            csv,
            "{},{},app,{},{}",
            r.frame,
            r.obj_index,
            fmt(r.distance_m),
            fmt(r.sigma_m)
        );
    }
    csv
}

/// The table on stderr: per band, found / usable, the median error with its interval, naming.
pub fn print(out: &ThroughAppOut) {
    eprintln!(
        "\nKITTI through the app ({:?} view, held {} ms, {} ms an inference): {} usable objects in {} frames",
        out.view, out.hold_ms, out.inference_ms, out.usable, out.frames
    );
    eprintln!(
        "{:<8} {:>11} {:>10} {:>16} {:>11} {:>11}",
        "band", "found", "|e|~ %", "95 % interval", "Person", "Car"
    );
    let share = |n: &Naming| format!("{}/{}", n.named, n.found);
    for b in &out.bands {
        let s = &b.stats;
        let ci = s
            .median_abs_pct_ci95
            .map_or_else(|| "-".into(), |c| format!("[{:.1}, {:.1}]", c[0], c[1]));
        eprintln!(
            "{:<8} {:>11} {:>10} {:>16} {:>11} {:>11}",
            s.band,
            format!("{}/{}", s.n, s.objects),
            s.median_abs_pct
                .map_or_else(|| "-".into(), |m| format!("{m:.1}")),
            ci,
            share(&b.naming[0]),
            share(&b.naming[1])
        );
    }
    eprintln!(
        "{} confirmed obstacles match no labelled object:",
        out.unlabelled_count
    );
    for u in &out.unlabelled {
        eprintln!(
            "  {} {:>6.1}° {:>6.2} m {}",
            u.frame,
            u.bearing_deg,
            u.distance_m,
            u.label.unwrap_or("Obstacle")
        );
    }
}

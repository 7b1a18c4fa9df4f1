//! `sightline eval kitti DIR [--boxes truth|detector] --per-object OUT.csv [--disnet FILE]`.
//!
//! With detector boxes the learned detector runs on every frame (its box matching each labelled
//! object at IoU ≥ 0.5 stands for it), and its recall is reported too.

use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;
use sightline_lab::eval::kitti::{summarise, KittiObject, KittiSummary, Knowing, READING};
use sightline_lab::eval::methods::MethodBands;
use std::collections::BTreeMap;

use sightline::detect::ssd::Detection;
use sightline::estimate::{estimate_box, BoxEstimates, EVAL_METHODS};
use sightline::priors::built_in;

use super::{disnet, report, through_app, Models};
use crate::datasets::{kitti_csv_in, kitti_objects};
use crate::detect::{best_match, detect_kitti_frames, frames_of, model_path, MIN_SCORE};
use crate::flags::Flags;

/// The flags `eval kitti` accepts.
const FLAGS: &[&str] = &[
    "boxes",
    "through",
    "view",
    "hold-ms",
    "inference-ms",
    "frames",
    "per-object",
    "disnet",
];

/// The summary printed on stdout.
#[derive(Serialize)]
pub struct KittiOut {
    boxes: &'static str,
    objects: usize,
    /// Every usable object (DisNet from the model of each frame's fold, which never saw it,
    /// unless one model was given with `--disnet`).
    pub usable: KittiSummary,
    /// The usable objects of the frames held out from DisNet's training.
    pub held_out_frames: KittiSummary,
    /// With detector boxes: the detector's recall (issue 4's criterion).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub detector_recall: Option<Recall>,
    /// With truth boxes: what each method's assumption costs (see [`Knowing`]).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub what_priors_cost: Vec<PriorCost>,
}

/// Every method on the usable objects' truth boxes, told more than the app knows.
#[derive(Serialize)]
pub struct PriorCost {
    /// What the methods were told.
    pub knowing: Knowing,
    /// Against the distance to the nearest face, per method and band.
    pub nearest_face: Vec<MethodBands>,
}

/// [`PriorCost`] for each case of [`Knowing::DIAGNOSTICS`], DisNet from each frame's fold model.
fn what_priors_cost(objects: &[KittiObject], models: &mut Models) -> Vec<PriorCost> {
    Knowing::DIAGNOSTICS
        .iter()
        .map(|&knowing| {
            let estimates: Vec<BoxEstimates> = objects
                .iter()
                .map(|o| o.estimate(knowing, Some(models.for_fold(o.fold()))))
                .collect();
            PriorCost {
                knowing,
                nearest_face: summarise(objects, &estimates, KittiObject::usable).nearest_face,
            }
        })
        .collect()
}

/// Runs the subcommand; returns the JSON document.
pub fn run(args: &[String]) -> Result<String, String> {
    let flags = Flags::parse(args, FLAGS)?;
    let [dir] = &flags.positional[..] else {
        return Err(
            "eval kitti takes one directory: the KITTI folder or the data directory".into(),
        );
    };
    if let Some(through) = flags.get::<String>("through")? {
        if through != "app" {
            return Err(format!("--through {through:?}: expected app"));
        }
        if flags.get::<String>("boxes")?.is_some() {
            return Err("--through app measures the app's own boxes: drop --boxes".into());
        }
        return run_through_app(Path::new(dir), &flags);
    }
    let boxes = match flags.get::<String>("boxes")?.as_deref().unwrap_or("truth") {
        "truth" => Boxes::Truth,
        "detector" => Boxes::Detector,
        other => return Err(format!("--boxes {other:?}: expected truth or detector")),
    };
    let per_object: String = flags.required("per-object")?;
    let mut models = disnet(&flags)?;
    let (objects, estimates, recall) = match boxes {
        Boxes::Truth => {
            let (objects, estimates) = evaluate(Path::new(dir), &mut models)?;
            (objects, estimates, None)
        }
        Boxes::Detector => {
            let (objects, estimates, recall) = evaluate_detected(Path::new(dir), &mut models)?;
            (objects, estimates, Some(recall))
        }
    };
    std::fs::write(&per_object, per_object_csv(&objects, &estimates))
        .map_err(|e| format!("cannot write {per_object}: {e}"))?;
    let mut out = summary(&objects, &estimates);
    out.boxes = boxes.name();
    out.detector_recall = recall;
    if boxes == Boxes::Truth {
        out.what_priors_cost = what_priors_cost(&objects, &mut models);
    }
    report::kitti(
        &out.usable,
        &format!("KITTI {} boxes, usable objects", out.boxes),
    );
    report::kitti(
        &out.held_out_frames,
        &format!("KITTI {} boxes, held-out frames", out.boxes),
    );
    for cost in &out.what_priors_cost {
        report::prior_cost(&cost.nearest_face, cost.knowing);
    }
    serde_json::to_string(&out).map_err(|e| e.to_string())
}

/// `--through app`: every frame held still in front of the app's own pipeline.
fn run_through_app(dir: &Path, flags: &Flags) -> Result<String, String> {
    let per_object: String = flags.required("per-object")?;
    let view = through_app::View::parse(flags.get::<String>("view")?.as_deref().unwrap_or("crop"))?;
    let hold_ms = flags.get::<f64>("hold-ms")?.unwrap_or(through_app::HOLD_MS);
    let inference_ms = flags
        .get::<f64>("inference-ms")?
        .unwrap_or(crate::app_path::PAGE_INFERENCE_MS);
    if !(hold_ms.is_finite() && (0.0..=600_000.0).contains(&hold_ms)) {
        return Err(format!("--hold-ms {hold_ms}: expected 0–600000"));
    }
    if !(inference_ms.is_finite() && (0.0..=10_000.0).contains(&inference_ms)) {
        return Err(format!("--inference-ms {inference_ms}: expected 0–10000"));
    }
    let csv = kitti_csv_in(dir);
    let mut objects = kitti_objects(&csv)?;
    if let Some(list) = flags.get::<String>("frames")? {
        let wanted: Vec<&str> = list.split(',').map(str::trim).collect();
        objects.retain(|o| wanted.contains(&o.frame.as_str()));
        if objects.is_empty() {
            return Err(format!(
                "--frames {list}: no labelled objects in those frames"
            ));
        }
    }
    let kitti_dir = csv.parent().unwrap_or(Path::new("."));
    let models = disnet(flags)?;
    let options = through_app::Options {
        view,
        hold_ms,
        cadence: crate::app_path::Cadence { inference_ms },
    };
    let (out, rows) = through_app::evaluate(kitti_dir, &objects, &models, options)?;
    std::fs::write(&per_object, rows).map_err(|e| format!("cannot write {per_object}: {e}"))?;
    through_app::print(&out);
    serde_json::to_string(&out).map_err(|e| e.to_string())
}

/// Whose boxes the methods measure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Boxes {
    /// The labelled boxes.
    Truth,
    /// The learned detector's box matching each labelled object (IoU ≥ 0.5, same kind).
    Detector,
}

impl Boxes {
    fn name(self) -> &'static str {
        match self {
            Self::Truth => "truth",
            Self::Detector => "detector",
        }
    }
}

/// IoU a detection needs with a labelled box to stand for it.
const MATCH_IOU: f64 = 0.5;
/// Issue 4's recall criterion: unoccluded cars and pedestrians taller than this (pixels).
const RECALL_MIN_HEIGHT_PX: f64 = 25.0;

/// The detector's recall of one class.
#[derive(Debug, Default, Serialize)]
pub struct ClassRecall {
    objects: usize,
    found: usize,
    recall: f64,
}

/// Recall of unoccluded cars and pedestrians taller than 25 px, matched at IoU ≥ 0.5 by a
/// detection of the same kind (issue 4's criterion).
#[derive(Debug, Serialize)]
pub struct Recall {
    per_class: BTreeMap<String, ClassRecall>,
    recall: f64,
}

impl Recall {
    fn of(objects: &[KittiObject], found: &[bool]) -> Self {
        let mut per_class: BTreeMap<String, ClassRecall> = BTreeMap::new();
        let scored = objects.iter().zip(found).filter(|(o, _)| {
            ["Car", "Pedestrian"].contains(&o.class.as_str())
                && o.occluded == 0
                && o.box_px.height() > RECALL_MIN_HEIGHT_PX
        });
        for (o, &hit) in scored {
            let entry = per_class.entry(o.class.clone()).or_default();
            entry.objects += 1;
            entry.found += usize::from(hit);
        }
        let (mut total, mut hits) = (0, 0);
        for c in per_class.values_mut() {
            c.recall = c.found as f64 / c.objects.max(1) as f64;
            total += c.objects;
            hits += c.found;
        }
        Self {
            per_class,
            recall: hits as f64 / total.max(1) as f64,
        }
    }
}

/// Every method on the learned detector's box for every labelled object of `dir` (no estimate
/// where the detector missed it), the size prior chosen by the detector's label as the app does.
pub fn evaluate_detected(
    dir: &Path,
    models: &mut Models,
) -> Result<(Vec<KittiObject>, Vec<BoxEstimates>, Recall), String> {
    let csv = kitti_csv_in(dir);
    let objects = kitti_objects(&csv)?;
    let frames = frames_of(&objects);
    let kitti_dir = csv.parent().unwrap_or(Path::new("."));
    let detections: BTreeMap<String, Vec<Detection>> =
        detect_kitti_frames(&model_path(None), kitti_dir, &frames, MIN_SCORE)?
            .into_iter()
            .collect();
    let matches: Vec<Option<&Detection>> = objects
        .iter()
        .map(|o| {
            detections
                .get(&o.frame)
                .and_then(|d| best_match(d, &o.class, &o.box_px, MATCH_IOU))
        })
        .collect();
    let estimates = objects
        .iter()
        .zip(&matches)
        .map(|(o, found)| {
            found.map_or_else(BoxEstimates::not_seen, |d| {
                let prior = built_in(d.label());
                estimate_box(
                    &o.setup(Knowing::Nothing),
                    &READING,
                    &d.box_px,
                    prior.as_ref(),
                    Some(models.for_fold(o.fold())),
                )
            })
        })
        .collect();
    let found: Vec<bool> = matches.iter().map(Option::is_some).collect();
    let recall = Recall::of(&objects, &found);
    Ok((objects, estimates, recall))
}

/// Every method on every labelled object of the KITTI folder (or data directory) `dir`, DisNet
/// from the model of the object's fold.
pub fn evaluate(
    dir: &Path,
    models: &mut Models,
) -> Result<(Vec<KittiObject>, Vec<BoxEstimates>), String> {
    let objects = kitti_objects(&kitti_csv_in(dir))?;
    let estimates = objects
        .iter()
        .map(|o| o.estimate(Knowing::Nothing, Some(models.for_fold(o.fold()))))
        .collect();
    Ok((objects, estimates))
}

/// The summary over the usable objects and over those of the held-out frames.
pub fn summary(objects: &[KittiObject], estimates: &[BoxEstimates]) -> KittiOut {
    KittiOut {
        boxes: "truth",
        objects: objects.len(),
        usable: summarise(objects, estimates, KittiObject::usable),
        held_out_frames: summarise(objects, estimates, |o| o.usable() && o.held_out()),
        detector_recall: None,
        what_priors_cost: Vec::new(),
    }
}

/// `frame,obj_index,method,distance_m,sigma_m`, one row per (labelled object, method).
fn per_object_csv(objects: &[KittiObject], estimates: &[BoxEstimates]) -> String {
    let mut csv = String::from("frame,obj_index,method,distance_m,sigma_m\n");
    for (o, e) in objects.iter().zip(estimates) {
        for m in EVAL_METHODS {
            let (d, s) = e.get(m).map_or((String::new(), String::new()), |e| {
                (format!("{:.4}", e.distance_m), format!("{:.4}", e.sigma_m))
            });
            let _ = writeln!(csv, "{},{},{},{d},{s}", o.frame, o.obj_index, m.as_str());
        }
    }
    csv
}

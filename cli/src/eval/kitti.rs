//! `sightline eval kitti DIR [--boxes truth|detector] --per-object OUT.csv [--disnet FILE]`.

use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;
use sightline::eval::kitti::{summarise, KittiObject, KittiSummary};
use sightline::eval::per_box::{BoxEstimates, EVAL_METHODS};

use super::{disnet, report, Models};
use crate::datasets::{kitti_csv_in, kitti_objects};
use crate::flags::Flags;

/// The flags `eval kitti` accepts.
const FLAGS: &[&str] = &["boxes", "per-object", "disnet"];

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
}

/// Runs the subcommand; returns the JSON document.
pub fn run(args: &[String]) -> Result<String, String> {
    let flags = Flags::parse(args, FLAGS)?;
    let [dir] = &flags.positional[..] else {
        return Err(
            "eval kitti takes one directory: the KITTI folder or the data directory".into(),
        );
    };
    match flags.get::<String>("boxes")?.as_deref().unwrap_or("truth") {
        "truth" => {}
        "detector" => return Err("detector boxes not available yet".into()),
        other => return Err(format!("--boxes {other:?}: expected truth or detector")),
    }
    let per_object: String = flags.required("per-object")?;
    let mut models = disnet(&flags)?;
    let (objects, estimates) = evaluate(Path::new(dir), &mut models)?;
    std::fs::write(&per_object, per_object_csv(&objects, &estimates))
        .map_err(|e| format!("cannot write {per_object}: {e}"))?;
    let out = summary(&objects, &estimates);
    report::kitti(&out.usable, "KITTI truth boxes, usable objects");
    report::kitti(&out.held_out_frames, "KITTI truth boxes, held-out frames");
    serde_json::to_string(&out).map_err(|e| e.to_string())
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
        .map(|o| o.estimate(Some(models.for_fold(o.fold()))))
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

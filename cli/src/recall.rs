//! `sightline recall kitti DIR [--model M] [--min-score S] [--iou T] [--min-height PX]`: the learned
//! detector's recall on KITTI's labelled cars and pedestrians (unoccluded, taller than
//! `--min-height`), matched at IoU ≥ `--iou` by a detection of the same kind.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;
use sightline::detect::ssd::{iou, Detection};

use crate::detect::{detect_rgba, load_detector, model_path};
use crate::flags::Flags;

/// One labelled object of `kitti_objects_gt.csv` (the columns recall needs).
struct Labelled {
    image: String,
    class: String,
    occluded: u32,
    box_px: [f64; 4],
    cy_px: f64,
}

/// Reads the labelled objects from `kitti_objects_gt.csv` under `dir`.
fn read_labels(dir: &Path) -> Result<Vec<Labelled>, String> {
    let path = dir.join("kitti_objects_gt.csv");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or(format!("{}: no column {name}", path.display()))
    };
    let (image, class, occluded) = (col("image")?, col("class")?, col("occluded")?);
    let (x1, cy) = (col("x1")?, col("cy_px")?);
    lines
        .map(|line| {
            let f: Vec<&str> = line.split(',').collect();
            let num = |i: usize| {
                f.get(i)
                    .and_then(|v| v.parse::<f64>().ok())
                    .ok_or(format!("bad row {line:?}"))
            };
            Ok(Labelled {
                image: f.get(image).unwrap_or(&"").to_string(),
                class: f.get(class).unwrap_or(&"").to_string(),
                occluded: num(occluded)? as u32,
                box_px: [num(x1)?, num(x1 + 1)?, num(x1 + 2)?, num(x1 + 3)?],
                cy_px: num(cy)?,
            })
        })
        .collect()
}

/// The detector labels that count as a hit for a KITTI class, or `None` for classes not scored.
fn matching_labels(kitti_class: &str) -> Option<&'static [&'static str]> {
    match kitti_class {
        "Car" => Some(&["Car", "Vehicle"]),
        "Pedestrian" => Some(&["Person"]),
        _ => None,
    }
}

#[derive(Serialize, Default)]
struct ClassRecall {
    objects: usize,
    found: usize,
    recall: f64,
}

#[derive(Serialize)]
struct RecallOut {
    images: usize,
    min_score: f32,
    iou: f64,
    min_height_px: f64,
    per_class: BTreeMap<String, ClassRecall>,
    recall: f64,
}

/// Runs the subcommand; returns the JSON document.
pub fn run(args: &[String]) -> Result<String, String> {
    let flags = Flags::parse(args, &["model", "min-score", "iou", "min-height"])?;
    let [set, dir] = &flags.positional[..] else {
        return Err("usage: sightline recall kitti DIR [--model M] [--min-score S] [--iou T] [--min-height PX]".into());
    };
    if set != "kitti" {
        return Err(format!("unknown data set {set:?} (only kitti)"));
    }
    let min_score = flags.get::<f32>("min-score")?.unwrap_or(0.4);
    let iou_min = flags.get::<f64>("iou")?.unwrap_or(0.5);
    let min_height = flags.get::<f64>("min-height")?.unwrap_or(25.0);
    let dir = Path::new(dir);
    let labels = read_labels(dir)?;
    let mut by_image: BTreeMap<&str, Vec<&Labelled>> = BTreeMap::new();
    for l in &labels {
        by_image.entry(&l.image).or_default().push(l);
    }
    let mut detector = load_detector(&model_path(flags.get("model")?))?;
    let mut per_class: BTreeMap<String, ClassRecall> = BTreeMap::new();
    for (image, objects) in &by_image {
        let rgba = image::open(dir.join(image))
            .map_err(|e| format!("{image}: {e}"))?
            .into_rgba8();
        let (w, h) = rgba.dimensions();
        let horizon = objects.first().map(|o| o.cy_px);
        let detections = detect_rgba(&mut detector, rgba.as_raw(), w, h, horizon, min_score)?;
        for o in objects
            .iter()
            .filter(|o| o.occluded == 0 && o.box_px[3] - o.box_px[1] > min_height)
        {
            let Some(accepted) = matching_labels(&o.class) else {
                continue;
            };
            let entry = per_class.entry(o.class.clone()).or_default();
            entry.objects += 1;
            if detections.iter().any(|d: &Detection| {
                accepted.contains(&d.label) && iou(&d.box_px, &o.box_px) >= iou_min
            }) {
                entry.found += 1;
            }
        }
        eprintln!("{image}: {} detections", detections.len());
    }
    let (mut objects, mut found) = (0, 0);
    for c in per_class.values_mut() {
        c.recall = c.found as f64 / c.objects.max(1) as f64;
        objects += c.objects;
        found += c.found;
    }
    let out = RecallOut {
        images: by_image.len(),
        min_score,
        iou: iou_min,
        min_height_px: min_height,
        per_class,
        recall: found as f64 / objects.max(1) as f64,
    };
    serde_json::to_string(&out).map_err(|e| e.to_string())
}

//! The KITTI scenarios: real frames held still in front of the app's own pipeline, through the
//! CLI (`sightline eval kitti DATA --through app --frames …`: the 4:3 view around the principal
//! point a phone's camera gives, scaled as the page scales it, the camera level at the rig's
//! 1.65 m with the frame's focal length as its calibration, held ≥ 10 frames over 3 s at the
//! pacer's rate, the learned detector's detections pushed at the page's detector size, tile
//! plan, thresholds and cadence, DisNet from the fold that never saw the frame). The images
//! come from ../shared/data at test time (CC BY-NC-SA 3.0, development data: never in web/).
//!
//! A folder `kitti_<frame>/` holds `expected.json`: the frame, and each usable labelled object
//! with its truth (the footprint's nearest face) and the SD the methods' own error model gives
//! it on its true box (tilt: the road's pitch 0.6°, the camera's height over the object's foot
//! 0.1 m, a row 1 px; pinhole: the class's size SD, a box edge 1 px; fused). The checks:
//!
//! 1. every usable object in view within [`REACH_M`] is found (a confirmed obstacle at its
//!    bearing);
//! 2. every found object's distance is within 3 σ of its truth;
//! 3. no found object is given a wrong name (it may be an "Obstacle");
//! 4. obstacles matching no labelled object are counted, not judged (KITTI labels no poles,
//!    walls or cones).

use std::path::Path;
use std::process::Command;

use serde::{Deserialize, Serialize};
use sightline_lab::eval::kitti::{assign_folds, parse_objects, KittiObject, Knowing};

use crate::check::{Figures, Outcome, Scenario};

/// The frames of the KITTI scenarios: road users within 20 m, cars and pedestrians, near and
/// far, alone and in groups.
pub const FRAMES: [&str; 10] = [
    "000000", "000003", "000010", "000031", "000036", "000046", "000058", "000064", "000074",
    "000089",
];
/// Objects nearer than this must be found (metres): issue 12's goals cover 0–20 m.
pub const REACH_M: f64 = 20.0;
/// Allowed error in the methods' SDs.
const K_SIGMA: f64 = 3.0;
/// The name the app must give each KITTI class, if it names it.
const NAMES: [(&str, &str); 5] = [
    ("Car", "Car"),
    ("Van", "Car"),
    ("Truck", "Truck"),
    ("Pedestrian", "Person"),
    ("Cyclist", "Person"),
];

/// One labelled object's expectation.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KittiTruth {
    pub obj_index: u32,
    pub class: String,
    /// Horizontal distance to the footprint's nearest point (metres).
    pub truth_m: f64,
    /// The fused tilt and pinhole SD on the object's true box (metres).
    pub sigma_m: f64,
}

/// A KITTI scenario's `expected.json`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KittiExpected {
    pub description: String,
    /// The KITTI frame.
    pub frame: String,
    pub objects: Vec<KittiTruth>,
    pub k_sigma: f64,
    pub reach_m: f64,
    pub why: String,
}

/// What the CLI reported for one object (`eval kitti --through app`'s `objects`).
#[derive(Debug, Deserialize)]
pub struct Reported {
    pub frame: String,
    pub obj_index: u32,
    pub in_view: bool,
    pub distance_m: Option<f64>,
    pub label: Option<String>,
}

/// One obstacle matching no labelled object.
#[derive(Debug, Deserialize)]
pub struct Unlabelled {
    pub frame: String,
}

/// `eval kitti --through app`'s document, the parts the checks read.
#[derive(Debug, Deserialize)]
pub struct ThroughApp {
    pub objects: Vec<Reported>,
    pub unlabelled: Vec<Unlabelled>,
}

/// The labelled objects of the data set, folds assigned as the evaluation assigns them.
fn objects(kitti: &Path) -> Vec<KittiObject> {
    let csv = std::fs::read_to_string(kitti.join("kitti_objects_gt.csv")).unwrap();
    let mut objects = parse_objects(&csv).unwrap();
    assign_folds(&mut objects);
    objects
}

/// `expected.json` of frame `frame`.
pub fn expected_json(kitti: &Path, frame: &str) -> String {
    let objects: Vec<KittiTruth> = objects(kitti)
        .iter()
        .filter(|o| o.frame == frame && o.usable())
        .map(|o| {
            let fused = o.estimate(Knowing::Nothing, None).fused;
            KittiTruth {
                obj_index: o.obj_index,
                class: o.class.clone(),
                truth_m: round4(o.nearest_m()),
                sigma_m: round4(fused.map_or(f64::INFINITY, |e| e.sigma_m)),
            }
        })
        .collect();
    let expected = KittiExpected {
        description: format!(
            "KITTI frame {frame} held still in front of the app (4:3 view around the principal \
             point, level at 1.65 m, the frame's focal length)"
        ),
        frame: frame.to_owned(),
        objects,
        k_sigma: K_SIGMA,
        reach_m: REACH_M,
        why: "the distance must lie within 3 SDs of the truth, the SD being what the methods' \
              own error model gives the object on its true box: tilt (the road's pitch 0.6°, the \
              camera's height over the foot 0.1 m, the row 1 px) fused with pinhole (the class's \
              size SD, a box edge 1 px); every usable object within 20 m (issue 12's goals) must \
              be found"
            .to_owned(),
    };
    Scenario::Kitti(expected).to_json()
}

/// The folder's README: what it is and the images' licence.
pub fn readme(frame: &str) -> String {
    format!(
        "# KITTI frame {frame}, held still in front of the app\n\n\
         The image is not here: the test reads `kitti_object_tiny/image_2/{frame}.jpg` from \
         ../shared/data (or `SIGHTLINE_DATA`) and runs it through `sightline eval kitti \
         --through app --frames {frame}`. KITTI (Geiger, Lenz, Urtasun, CVPR 2012) is licensed \
         CC BY-NC-SA 3.0: development data, never copied into the app (`web/`). \
         `expected.json` holds the labelled objects' truth (nearest face) and the methods' SDs \
         on their true boxes; the checks are in cli/tests/scenarios/kitti.rs.\n"
    )
}

fn round4(x: f64) -> f64 {
    (x * 1e4).round() / 1e4
}

/// Runs every KITTI frame of `frames` through the CLI's app path at once (one detector load).
pub fn through_app(kitti: &Path, frames: &[String], csv: &Path) -> Result<ThroughApp, String> {
    let out = Command::new(env!("CARGO_BIN_EXE_sightline"))
        .args(["eval", "kitti", kitti.to_str().unwrap(), "--through", "app"])
        .args(["--frames", &frames.join(",")])
        .args(["--per-object", csv.to_str().unwrap()])
        .output()
        .unwrap();
    if !out.status.success() {
        return Err(String::from_utf8_lossy(&out.stderr).trim().to_owned());
    }
    serde_json::from_slice(&out.stdout).map_err(|e| e.to_string())
}

/// The checks of one frame's results.
pub fn check(expected: &KittiExpected, run: &ThroughApp) -> Outcome {
    let mut out = Outcome::default();
    let mut figures = Figures::default();
    let (mut rel, mut found, mut named, mut due) = (vec![], 0, 0, 0);
    for truth in &expected.objects {
        let Some(r) = run
            .objects
            .iter()
            .find(|r| r.frame == expected.frame && r.obj_index == truth.obj_index && r.in_view)
        else {
            continue;
        };
        let what = format!(
            "{} {} at {:.2} m",
            truth.obj_index, truth.class, truth.truth_m
        );
        due += usize::from(truth.truth_m <= expected.reach_m);
        let Some(d) = r.distance_m else {
            if truth.truth_m <= expected.reach_m {
                out.failures.push(format!("{what}: not found"));
            }
            continue;
        };
        found += 1;
        let err = d - truth.truth_m;
        let allowed = expected.k_sigma * truth.sigma_m;
        figures.worst_share = figures.worst_share.max(err.abs() / allowed);
        rel.push(err / truth.truth_m);
        if err.abs() > allowed {
            out.failures.push(format!(
                "{what}: reported at {d:.2} m (± {allowed:.2} m allowed)"
            ));
        }
        let right = NAMES
            .iter()
            .find(|(c, _)| *c == truth.class)
            .map(|(_, n)| *n);
        match r.label.as_deref() {
            Some(label) if Some(label) == right => named += 1,
            Some(label) => out.failures.push(format!("{what}: named \"{label}\"")),
            None => {}
        }
    }
    rel.sort_by(f64::total_cmp);
    figures.median_rel = rel.get(rel.len() / 2).copied().unwrap_or(f64::NAN);
    figures.checked = format!(
        "{found} found ({due} due within {} m), {named} named",
        expected.reach_m
    );
    let unlabelled = run
        .unlabelled
        .iter()
        .filter(|u| u.frame == expected.frame)
        .count();
    figures.phantoms = format!("{unlabelled} unlabelled (not judged)");
    out.figures = figures;
    out
}

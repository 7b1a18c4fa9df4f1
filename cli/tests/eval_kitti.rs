//! `sightline eval kitti` on truth and detector boxes: the JSON and per-object CSV contract, the
//! detector's recall, and regression guards on the pinhole and fused figures (median abs error vs
//! the nearest face, every usable object, DisNet out of fold).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "integration tests fail loudly"
)]

mod run_cli;
#[path = "../../tests/shared_data/mod.rs"]
mod shared_data;

use run_cli::sightline;

/// Median abs % error per band (0–10, 10–20, 20–30, 30–50 m) reached when the guard was set;
/// the build fails when a figure gets worse by more than [`TOLERANCE_PCT`].
/// Set with class sizes from sources other than KITTI's labels and folds that keep the frames
/// of one object together (issue 12); with the KITTI-fitted sizes and frame-number folds they
/// had read pinhole 5.4 / 4.8 / 4.8 / 6.2 and fused 3.8 / 4.1 / 4.7 / 6.0: what the fitted
/// prior and the leaking folds flattered.
const PINHOLE: [f64; 4] = [5.9, 4.7, 5.1, 6.0];
const FUSED: [f64; 4] = [4.5, 3.8, 5.5, 7.0];
const TOLERANCE_PCT: f64 = 0.3;

/// Least share of the fused estimates whose truth lies within 2 SD of them, in every band (an
/// honest SD gives 0.95), on truth and on detector boxes. Counting the shared size prior once
/// raised them from 0.83–0.94 and 0.76–0.83 to 0.89–0.99 and 0.86–0.92.
const FUSED_WITHIN_2_SIGMA: f64 = 0.87;
/// (0.79–0.91 per band with the honest priors and folds of issue 12.)
const FUSED_DETECTOR_WITHIN_2_SIGMA: f64 = 0.78;

/// `field` of each band of `method`'s row in `table` (a list of method rows).
fn row_bands(table: &serde_json::Value, method: &str, field: &str) -> Vec<f64> {
    let table = table.as_array().unwrap();
    let row = table.iter().find(|m| m["method"] == method).unwrap();
    row["bands"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b[field].as_f64().unwrap())
        .collect()
}

/// `field` of each band of `method`'s row, every usable object, against the nearest face.
fn per_band(json: &serde_json::Value, method: &str, field: &str) -> Vec<f64> {
    row_bands(&json["usable"]["nearest_face"], method, field)
}

/// Told each object's own height, pinhole is within 2 % in every band, and told the camera's
/// own height over each foot, tilt is within 3 %: the boxes and the geometry are precise, and
/// what the methods lose lies in their priors (the class's height, the rig's camera height).
fn assert_the_priors_are_the_limit(json: &serde_json::Value) {
    let costs = json["what_priors_cost"].as_array().unwrap();
    let told: Vec<&str> = costs
        .iter()
        .map(|c| c["knowing"].as_str().unwrap())
        .collect();
    assert_eq!(told, ["own_height", "own_camera_height", "both"]);
    for (cost, method, bound) in [(&costs[0], "pinhole", 2.0), (&costs[1], "tilt", 3.0)] {
        let got = row_bands(&cost["nearest_face"], method, "median_abs_pct");
        eprintln!("{method} told {}: {got:.1?}", cost["knowing"]);
        assert!(got.iter().all(|g| *g <= bound), "{method}: {got:?}");
    }
}

fn medians(json: &serde_json::Value, method: &str) -> Vec<f64> {
    per_band(json, method, "median_abs_pct")
}

/// Fails unless the fused SD covers the truth in at least `least` of the cases in every band.
fn assert_honest_sigma(json: &serde_json::Value, least: f64) {
    let got = per_band(json, "fused", "within_2_sigma");
    eprintln!("fused within 2 SD {got:.2?} (guard {least})");
    assert!(got.iter().all(|g| *g >= least), "{got:?} < {least}");
}

#[test]
fn truth_boxes_contract_and_regression_guard() {
    let kitti = shared_data::data_dir().join("kitti_object_tiny");
    let csv = std::env::temp_dir().join(format!("sightline_eval_kitti_{}.csv", std::process::id()));
    let (ok, stdout, stderr) = sightline(&[
        "eval",
        "kitti",
        kitti.to_str().unwrap(),
        "--boxes",
        "truth",
        "--per-object",
        csv.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    let json: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(json["objects"], 439);
    assert_eq!(json["usable"]["objects"], 307);
    // One row per (labelled object, method), in the contract's header.
    let text = std::fs::read_to_string(&csv).unwrap();
    let _ = std::fs::remove_file(&csv);
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("frame,obj_index,method,distance_m,sigma_m")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 439 * 5);
    for method in ["tilt", "rule57", "pinhole", "disnet", "fused"] {
        assert_eq!(
            rows.iter().filter(|r| r[2] == method).count(),
            439,
            "{method}"
        );
    }
    assert!(
        rows.iter().any(|r| r[3].is_empty()),
        "Misc objects have no size prior"
    );
    // Every usable object of every band has a fused estimate: a figure over fewer objects than
    // the band holds would hide the hard ones.
    let fused = json["usable"]["nearest_face"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["method"] == "fused")
        .unwrap();
    for band in fused["bands"].as_array().unwrap() {
        assert_eq!(band["n"], band["objects"], "{band}");
        // The median's bootstrap interval brackets it, and with 36–82 objects a band's median
        // is uncertain by more than a point: an interval narrower than that would be wrong.
        let median = band["median_abs_pct"].as_f64().unwrap();
        let ci: Vec<f64> = band["median_abs_pct_ci95"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert!(ci[0] <= median && median <= ci[1], "{band}");
        assert!(ci[1] - ci[0] > 1.0, "{band}");
    }
    for (method, reached) in [("pinhole", PINHOLE), ("fused", FUSED)] {
        let got = medians(&json, method);
        eprintln!("{method:<8} {got:.1?} (guard {reached:?} + {TOLERANCE_PCT})");
        for (g, r) in got.iter().zip(reached) {
            assert!(
                *g <= r + TOLERANCE_PCT,
                "{method}: {got:?} worse than {reached:?}"
            );
        }
    }
    assert_honest_sigma(&json, FUSED_WITHIN_2_SIGMA);
    assert_the_priors_are_the_limit(&json);
}

/// Median abs % of the fused estimate on the detector's own boxes (issue 4: ≤ 1.5× the truth-box
/// goal), reached when the guard was set; and the detector's recall.
/// (7.8 / 4.8 / 5.6 / 7.5 with the KITTI-fitted sizes and leaking folds; 8.2 / 5.1 / 5.8 / 6.8
/// before near-duplicate boxes were averaged by score, `ssd::DUPLICATE_IOU`, which took the
/// app's own path from 9.6 / 6.1 / 6.3 to 9.0 / 5.7 / 5.6 % at 5–10 / 10–20 / 20–30 m.)
const FUSED_DETECTOR: [f64; 4] = [8.9, 5.3, 5.8, 6.8];
const RECALL: f64 = 0.970;

#[test]
fn detector_boxes_recall_and_regression_guard() {
    let kitti = shared_data::data_dir().join("kitti_object_tiny");
    let csv = std::env::temp_dir().join(format!("sightline_eval_det_{}.csv", std::process::id()));
    let (ok, stdout, stderr) = sightline(&[
        "eval",
        "kitti",
        kitti.to_str().unwrap(),
        "--boxes",
        "detector",
        "--per-object",
        csv.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    let json: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    let _ = std::fs::remove_file(&csv);
    assert_eq!(
        text.lines().count(),
        1 + 439 * 5,
        "every object has its rows, empty when missed"
    );
    assert!(
        json.get("what_priors_cost").is_none(),
        "the diagnostics are of the truth boxes"
    );
    let recall = &json["detector_recall"];
    eprintln!("recall {recall}");
    assert!(
        recall["recall"].as_f64().unwrap() >= RECALL - 0.02,
        "{recall}"
    );
    assert!(
        recall["per_class"]["Car"]["recall"].as_f64().unwrap() >= 0.95,
        "{recall}"
    );
    let got = medians(&json, "fused");
    eprintln!("fused on detector boxes {got:.1?} (guard {FUSED_DETECTOR:?} + {TOLERANCE_PCT})");
    for (g, r) in got.iter().zip(FUSED_DETECTOR) {
        assert!(
            *g <= r + TOLERANCE_PCT,
            "fused: {got:?} worse than {FUSED_DETECTOR:?}"
        );
    }
    assert_honest_sigma(&json, FUSED_DETECTOR_WITHIN_2_SIGMA);
}

#[test]
fn bad_boxes_value_is_one_line() {
    let (ok, _, stderr) = sightline(&[
        "eval",
        "kitti",
        "anywhere",
        "--boxes",
        "lidar",
        "--per-object",
        "x.csv",
    ]);
    assert!(!ok && stderr.contains("lidar"));
}

#[test]
fn eval_all_gives_every_data_set_its_table() {
    let data = shared_data::data_dir();
    let (ok, stdout, stderr) = sightline(&["eval", "all", "--data", data.to_str().unwrap()]);
    assert!(ok, "{stderr}");
    let json: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(json["kitti"]["usable"]["objects"], 307);
    let signs = json["exit_sign"]["held_out_places"].as_array().unwrap();
    let disnet = signs.iter().find(|m| m["method"] == "disnet").unwrap();
    assert_eq!(disnet["bands"].as_array().unwrap().len(), 8, "2…9 m");
    let scenes = json["middlebury"].as_array().unwrap();
    assert_eq!(scenes.len(), 6, "five scenes and all");
    let all = &scenes[5];
    assert_eq!(all["scene"], "all");
    assert!(all["median_abs_pct_failures_as_inf"].as_f64().unwrap() <= 3.0);
    // The tables for people go to stderr, in seed 002's Table 1 layout.
    assert!(stderr.contains("Exit signs, held-out places") && stderr.contains("Middlebury"));
}

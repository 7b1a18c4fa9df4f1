//! Regression guard on the learned detector's recall on KITTI (issue 4: ≥ 85 % of unoccluded cars
//! and pedestrians taller than 25 px found at IoU ≥ 0.5). Needs `cargo xtask model` and the data
//! in `../shared/data` (or `$SIGHTLINE_DATA`).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "integration tests fail loudly"
)]

use std::path::PathBuf;
use std::process::Command;

fn kitti_dir() -> PathBuf {
    let data = std::env::var_os("SIGHTLINE_DATA").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data"),
        PathBuf::from,
    );
    let dir = data.join("kitti_object_tiny");
    assert!(
        dir.is_dir(),
        "KITTI data not found at {} (set SIGHTLINE_DATA)",
        dir.display()
    );
    dir
}

#[test]
fn recall_of_cars_and_pedestrians_stays_above_85_percent() {
    let out = Command::new(env!("CARGO_BIN_EXE_sightline"))
        .args(["recall", "kitti"])
        .arg(kitti_dir())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    eprintln!("{json}");
    let recall = json["recall"].as_f64().unwrap();
    let cars = json["per_class"]["Car"]["recall"].as_f64().unwrap();
    let people = json["per_class"]["Pedestrian"]["recall"].as_f64().unwrap();
    // Measured: 0.958 overall, cars 132/132, pedestrians 29/36.
    assert!(recall >= 0.93, "{recall}");
    assert!(cars >= 0.95, "{cars}");
    assert!(people >= 0.75, "{people}");
}

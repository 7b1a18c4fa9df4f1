//! `sightline calibrate chessboard` and `calibrate exif` on the real photos in shared/data,
//! against OpenCV's `calibrateCamera` (figures printed with `-- --nocapture`).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "integration tests fail loudly"
)]

#[path = "../../tests/calibration_data/data.rs"]
mod data;

use std::process::Command;

use data::{csv, data_dir, num};

fn calibrate(args: &[String]) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_sightline"))
        .arg("calibrate")
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Runs the chessboard calibration on the `.jpg` files of `folder` starting with `prefix`.
fn chessboard(folder: &str, prefix: &str, inner: &str, square_mm: &str) -> serde_json::Value {
    let dir = data_dir().join(folder);
    let mut images: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "jpg"))
        .filter(|p| p.file_name().unwrap().to_string_lossy().starts_with(prefix))
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    images.sort();
    let mut args: Vec<String> = ["chessboard", "--inner", inner, "--square-mm", square_mm]
        .map(String::from)
        .into();
    args.extend(images);
    calibrate(&args)
}

fn report(name: &str, json: &serde_json::Value, reference_fx: &[f64]) {
    let fx = json["fx"].as_f64().unwrap();
    let errors: Vec<String> = reference_fx
        .iter()
        .map(|r| format!("{r} px: {:+.2} %", 100.0 * (fx / r - 1.0)))
        .collect();
    println!(
        "{name}: fx {fx:.2}, fy {:.2}, cx {:.1}, cy {:.1}, k1 {:.3}, k2 {:.3}, RMS {:.3} px, {} views; vs {}",
        json["fy"].as_f64().unwrap(),
        json["cx"].as_f64().unwrap(),
        json["cy"].as_f64().unwrap(),
        json["k1"].as_f64().unwrap(),
        json["k2"].as_f64().unwrap(),
        json["rms_px"].as_f64().unwrap(),
        json["views_used"],
        errors.join(", ")
    );
    for r in reference_fx {
        assert!((fx / r - 1.0).abs() < 0.01, "{name}: fx {fx} vs {r}");
    }
    assert!(json["rms_px"].as_f64().unwrap() < 1.0);
}

#[test]
fn iphone_8_plus_chessboards_match_opencv() {
    let reference = &csv("iphone8plus_chessboard/iphone8plus_1008x756_intrinsics.csv")[0];
    let json = chessboard(
        "iphone8plus_chessboard/calib_imgs_1008x756",
        "calib",
        "7x6",
        "18",
    );
    report("iPhone 8 Plus 1008×756", &json, &[num(reference, "fx_px")]);
    assert_eq!(json["views_used"], 24);
}

#[test]
fn opencv_left_chessboards_match_opencv() {
    // OpenCV 5.1 with k1, k2, p1, p2, k3 (CSV) and OpenCV's own sample calibration
    // (left_intrinsics.yml, fx = fy): 532.83 and 535.92 px.
    let reference = &csv("opencv_chessboard_stereo/opencv_left_right_intrinsics.csv")[0];
    let yml =
        std::fs::read_to_string(data_dir().join("opencv_chessboard_stereo/left_intrinsics.yml"))
            .unwrap();
    let sample_fx: f64 = yml
        .split("data: [")
        .nth(1)
        .and_then(|rest| rest.split(',').next())
        .and_then(|v| v.trim().parse().ok())
        .unwrap();
    let json = chessboard("opencv_chessboard_stereo", "left", "9x6", "25");
    report(
        "OpenCV left 640×480",
        &json,
        &[num(reference, "fx_px"), sample_fx],
    );
    assert!(json["views_used"].as_u64().unwrap() >= 12);
}

#[test]
fn exif_of_the_iphone_original() {
    let reference =
        &csv("iphone8plus_chessboard/iphone8plus_4032x3024_imgs_not_shipped_intrinsics.csv")[0];
    let image = data_dir().join("iphone8plus_chessboard/IMG_1443_full_4032x3024.jpg");
    let args = [
        "exif".to_string(),
        image.to_string_lossy().into_owned(),
        "--stream".into(),
        "1008x756".into(),
    ];
    let json = calibrate(&args);
    let (fx, fx_ref) = (json["fx"].as_f64().unwrap(), num(reference, "fx_px"));
    println!(
        "EXIF {} mm-eq: fx {fx:.1} px at 4032×3024 vs {fx_ref}: {:+.2} %; {} px at 1008×756 ({})",
        json["focal_length_35mm_mm"],
        100.0 * (fx / fx_ref - 1.0),
        json["stream"]["fx"],
        json["stream"]["fit"]["fit"]
    );
    assert_eq!(
        (json["width"].as_u64(), json["height"].as_u64()),
        (Some(4032), Some(3024))
    );
    assert!((fx / fx_ref - 1.0).abs() < 0.01);
    assert!((json["stream"]["fx"].as_f64().unwrap() - fx / 4.0).abs() < 1e-6);
    assert_eq!(json["stream"]["fit"]["fit"], "same_shape");
}

//! `sightline calibrate`: the JSON contracts, a chessboard calibration on rendered boards with a
//! known camera, and one-line errors on bad input.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "integration tests fail loudly"
)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use sightline::glam::{DMat3, DQuat, DVec3};

fn sightline(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sightline"))
        .args(args)
        .output()
        .unwrap()
}

fn ok_json(args: &[&str]) -> serde_json::Value {
    let out = sightline(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn keys(v: &serde_json::Value) -> Vec<&str> {
    v.as_object().unwrap().keys().map(String::as_str).collect()
}

const F_PX: f64 = 560.0;
const W: u32 = 640;
const H: u32 = 480;

/// Renders a 10 × 7-square board (9 × 6 inner corners, 25 mm squares) seen by a pinhole camera
/// (`F_PX`, centred principal point, no distortion) rotated by `tilt` and `distance_m` away,
/// anti-aliased by 4 × 4 supersampling.
fn render(path: &Path, tilt: DQuat, offset: DVec3) {
    let square = 0.025;
    // Board-centred points: the board spans ±5 squares across, ±3.5 down, with a white margin.
    let r = DMat3::from_quat(tilt);
    let image = image::GrayImage::from_fn(W, H, |u, v| {
        let mut sum = 0.0;
        for s in 0..16 {
            let (du, dv) = (f64::from(s % 4) + 0.5, f64::from(s / 4) + 0.5);
            let ray = DVec3::new(
                (f64::from(u) + du / 4.0 - f64::from(W) / 2.0) / F_PX,
                (f64::from(v) + dv / 4.0 - f64::from(H) / 2.0) / F_PX,
                1.0,
            );
            // Intersect the ray with the board plane: points r·(x, y, 0) + offset.
            let normal = r.col(2);
            let t = normal.dot(offset) / normal.dot(ray);
            let local = r.transpose() * (ray * t - offset);
            let (i, j) = (
                (local.x / square + 5.0).floor(),
                (local.y / square + 3.5).floor(),
            );
            let on_board = (0.0..10.0).contains(&i) && (0.0..7.0).contains(&j);
            let black = on_board && (i + j) as i64 % 2 == 0;
            sum += if black { 30.0 } else { 225.0 };
        }
        image::Luma([(sum / 16.0) as u8])
    });
    image.save(path).unwrap();
}

fn boards(dir: &Path) -> Vec<PathBuf> {
    std::fs::create_dir_all(dir).unwrap();
    let views = [
        (0.35, 0.0, 0.05, DVec3::new(0.01, 0.0, 0.55)),
        (-0.35, 0.1, -0.05, DVec3::new(-0.01, 0.01, 0.6)),
        (0.1, 0.4, 0.2, DVec3::new(0.0, -0.01, 0.5)),
        (0.2, -0.35, -0.3, DVec3::new(0.02, 0.0, 0.58)),
        (-0.25, -0.2, 0.5, DVec3::new(-0.02, 0.01, 0.52)),
    ];
    views
        .iter()
        .enumerate()
        .map(|(k, &(ax, ay, az, offset))| {
            let path = dir.join(format!("board{k}.png"));
            render(
                &path,
                DQuat::from_euler(sightline::glam::EulerRot::XYZ, ax, ay, az),
                offset,
            );
            path
        })
        .collect()
}

#[test]
fn chessboard_recovers_the_rendering_camera() {
    let dir = std::env::temp_dir().join(format!("sightline-calibrate-{}", std::process::id()));
    let paths = boards(&dir);
    let mut args = vec![
        "calibrate",
        "chessboard",
        "--inner",
        "9x6",
        "--square-mm",
        "25",
    ];
    args.extend(paths.iter().map(|p| p.to_str().unwrap()));
    let json = ok_json(&args);
    assert_eq!(
        keys(&json),
        [
            "cx",
            "cy",
            "fx",
            "fy",
            "height",
            "k1",
            "k2",
            "rms_px",
            "views_used",
            "width"
        ]
    );
    assert_eq!(
        (json["width"].as_u64(), json["height"].as_u64()),
        (Some(640), Some(480))
    );
    assert_eq!(json["views_used"], 5);
    for key in ["fx", "fy"] {
        let f = json[key].as_f64().unwrap();
        assert!((f / F_PX - 1.0).abs() < 0.005, "{key} {f}: {json}");
    }
    assert!((json["cx"].as_f64().unwrap() - 320.0).abs() < 2.0, "{json}");
    assert!(json["rms_px"].as_f64().unwrap() < 0.2, "{json}");
    // The board's inner-corner count is checked: 7×6 is not this board.
    let mut wrong = vec![
        "calibrate",
        "chessboard",
        "--inner",
        "7x6",
        "--square-mm",
        "25",
    ];
    wrong.extend(paths.iter().map(|p| p.to_str().unwrap()));
    let out = sightline(&wrong);
    assert!(!out.status.success());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn known_width_prints_the_focal_length_and_the_check() {
    let json = ok_json(&[
        "calibrate",
        "known-width",
        "--object",
        "id1",
        "--image-size",
        "1920x1440",
        "--shot",
        "400@0.5",
        "--shot",
        "399@0.5",
        "--quad",
        "760,600,1160,600,1160,852,760,852@0.5",
        "--check",
        "200@1.0",
    ]);
    let f = json["focal_px"].as_f64().unwrap();
    assert!((f - 400.0 * 0.5 / 0.0856).abs() < 5.0, "{json}");
    assert_eq!(json["shots_used"], 3);
    assert_eq!(json["guidance"][2]["outcome"], "found");
    assert!(json["intrinsics"]["calibrated"].as_bool().unwrap());
    assert!(
        (json["check"]["measured_m"].as_f64().unwrap() - 1.0).abs() < 0.01,
        "{json}"
    );
    assert_eq!(json["check"]["passed"], true);
}

#[test]
fn bad_input_is_one_line_and_non_zero() {
    let png = std::env::temp_dir().join(format!("sightline-noexif-{}.png", std::process::id()));
    image::GrayImage::new(8, 8).save(&png).unwrap();
    let png = png.to_str().unwrap();
    // Each case as one string, split on spaces (no argument here has a space).
    let cases = [
        "calibrate".to_string(),
        "calibrate fly".into(),
        "calibrate chessboard --inner 9x6".into(),
        format!("calibrate chessboard --inner 9 --square-mm 25 {png}"),
        format!("calibrate chessboard --inner 9x6 --square-mm 25 {png}"),
        "calibrate chessboard --inner 9x6 --square-mm 25 /nonexistent.jpg".into(),
        "calibrate known-width --object id1 --image-size 1920x1440".into(),
        "calibrate known-width --object card --image-size 1920x1440 --shot 4@1".into(),
        "calibrate known-width --object id1 --image-size 1920x1440 --shot 400".into(),
        "calibrate known-width --object id1 --image-size 1920x1440 --quad 0,0,1,1@1".into(),
        "calibrate known-width --object id1 --image-size 1920x1440 --shot 4@1 --speed 3".into(),
        "calibrate exif".into(),
        format!("calibrate exif {png}"),
    ];
    for case in &cases {
        let args: Vec<&str> = case.split(' ').collect();
        let out = sightline(&args);
        assert!(!out.status.success(), "{args:?}");
        assert!(out.stdout.is_empty(), "{args:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        // Progress may precede it (a photo skipped); the reason is one line, the last.
        let reasons = stderr
            .lines()
            .filter(|l| l.starts_with("sightline: "))
            .count();
        assert_eq!(reasons, 1, "{args:?}: {stderr}");
        assert!(
            stderr.lines().last().unwrap().starts_with("sightline: "),
            "{stderr}"
        );
    }
    std::fs::remove_file(png).ok();
}

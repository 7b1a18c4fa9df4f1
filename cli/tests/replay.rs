//! `sightline replay` on a recorded synthetic approach: the JSON contract, the warnings' distances
//! against the truth, and one-line errors on bad input.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "integration tests fail loudly"
)]

#[path = "../../tests/common/mod.rs"]
mod common;

use std::path::PathBuf;
use std::process::Command;

use common::{BoxObstacle, Scene};
use sightline::camera::{CameraIntrinsics, CameraModel};
use sightline::engine::EngineConfig;
use sightline::pose::{OrientationSample, Pose, Reading};
use sightline::record::{FrameEntry, Recording, TruthEntry, FORMAT, VERSION};
use sightline::warn::WarnSettings;

/// Writes a recording of a walk at 0.5 m/s, 5 frames a second, `steps` frames, the boxes of each
/// frame given by `boxes(walked_m)`; the truth is the first box's distance.
fn write_walk(dir: &PathBuf, steps: u32, boxes: impl Fn(f64) -> Vec<BoxObstacle>) -> Recording {
    std::fs::create_dir_all(dir).unwrap();
    let config = EngineConfig {
        camera: CameraIntrinsics::from_long_side_fov_deg(60.0, true).unwrap(),
        warn: WarnSettings {
            warn_distance_m: 3.0,
            ..WarnSettings::default()
        },
        ..EngineConfig::new(160, 120)
    };
    let camera = CameraModel::new(&config.camera, 160, 120).unwrap();
    let pose = Pose::from_pitch_roll(25f64.to_radians(), 0.0);
    let (mut frames, mut orientation, mut truth) = (vec![], vec![], vec![]);
    for i in 0..steps {
        let t_ms = f64::from(i) * 200.0;
        let seen = boxes(f64::from(i) * 0.1);
        let rgba = Scene {
            camera_height_m: 1.4,
            boxes: seen.clone(),
            wall_y_m: 10.0,
        }
        .render(&camera, &pose);
        let file = format!("frame_{i:04}.png");
        image::RgbaImage::from_raw(160, 120, rgba)
            .unwrap()
            .save(dir.join(&file))
            .unwrap();
        frames.push(FrameEntry { t_ms, file });
        orientation.push(OrientationSample {
            t_ms: t_ms - 10.0,
            screen_angle_deg: 0.0,
            reading: Reading::Euler {
                alpha_deg: None,
                beta_deg: Some(65.0),
                gamma_deg: Some(0.0),
            },
        });
        truth.push(TruthEntry {
            t_ms,
            distance_m: seen[0].nearest_distance_m(),
            bearing_deg: seen[0].bearing_deg(),
        });
    }
    let recording = Recording {
        format: FORMAT.into(),
        version: VERSION,
        description: "a walk at 0.5 m/s".into(),
        config,
        frames,
        orientation,
        truth,
    };
    std::fs::write(dir.join("recording.json"), recording.to_json()).unwrap();
    recording
}

/// A walk from 4 m to 1 m towards one box straight ahead.
fn write_approach(dir: &PathBuf) -> Recording {
    write_walk(dir, 31, |walked| {
        vec![BoxObstacle::standard(0.0, 4.0 - walked)]
    })
}

fn sightline(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_sightline"))
        .args(args)
        .output()
        .unwrap()
}

/// `sightline replay DIR`, which must succeed: its output and its JSON.
fn replay(dir: &std::path::Path) -> (std::process::Output, serde_json::Value) {
    let out = sightline(&["replay", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json = serde_json::from_slice(&out.stdout).unwrap();
    (out, json)
}

#[test]
fn replay_prints_the_warnings_of_an_approach() {
    let dir = std::env::temp_dir().join(format!("sightline-replay-{}", std::process::id()));
    let recording = write_approach(&dir);
    let (out, json) = replay(&dir);
    assert_eq!(json["frames"], 31);
    let warnings = json["warnings"].as_array().unwrap();
    assert!(warnings.len() >= 3, "{json}");
    let mut last = f64::INFINITY;
    for w in warnings {
        let keys: Vec<&str> = w.as_object().unwrap().keys().map(String::as_str).collect();
        assert_eq!(
            keys,
            [
                "bearing_deg",
                "distance_m",
                "method",
                "phrase",
                "t_ms",
                "urgency"
            ]
        );
        let t = w["t_ms"].as_f64().unwrap();
        let truth = recording
            .truth
            .iter()
            .find(|e| e.t_ms == t)
            .unwrap()
            .distance_m;
        let d = w["distance_m"].as_f64().unwrap();
        assert!((d - truth).abs() / truth < 0.1, "{d} vs {truth} at {t} ms");
        assert!(d < last, "warnings come closer");
        last = d;
        assert!(w["phrase"].as_str().unwrap().ends_with(", ahead"));
    }
    // The box's foot leaves the frame below 1.24 m (pitch 25°, 47° vertical field of view), so
    // the last warning is about 1.3 m: "1.5 metres".
    assert!(last < 1.5, "{last}");
    assert!(warnings
        .iter()
        .all(|w| w["urgency"] == "warning" || w["urgency"] == "close"));
    // The same run through recording.json.
    let again = sightline(&["replay", dir.join("recording.json").to_str().unwrap()]);
    assert_eq!(again.stdout, out.stdout);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn two_obstacles_are_tracked_and_warned_about_in_turn() {
    // A box 2.4 m ahead, a little left, and another 4.2 m ahead, a little right: both in the
    // path. The near one is warned of first; once it has passed below the view, the far one.
    let dir = std::env::temp_dir().join(format!("sightline-two-{}", std::process::id()));
    let near = |walked: f64| BoxObstacle::standard(-0.35, 2.4 - walked);
    let far = |walked: f64| BoxObstacle::standard(0.45, 4.2 - walked);
    write_walk(&dir, 30, |walked| vec![near(walked), far(walked)]);
    let (_, json) = replay(&dir);
    let warnings = json["warnings"].as_array().unwrap();
    let side = |w: &serde_json::Value| w["bearing_deg"].as_f64().unwrap().signum();
    let first_right = warnings
        .iter()
        .position(|w| side(w) > 0.0)
        .expect("the far box is warned of");
    assert!(first_right > 0, "{json}");
    for w in &warnings[..first_right] {
        let (t, d) = (
            w["t_ms"].as_f64().unwrap(),
            w["distance_m"].as_f64().unwrap(),
        );
        let truth = near(t / 2000.0).nearest_distance_m();
        assert!(
            (d - truth).abs() / truth < 0.1,
            "near box: {d} vs {truth} at {t} ms"
        );
    }
    for w in &warnings[first_right..] {
        let (t, d) = (
            w["t_ms"].as_f64().unwrap(),
            w["distance_m"].as_f64().unwrap(),
        );
        let truth = far(t / 2000.0).nearest_distance_m();
        assert!(
            side(w) > 0.0,
            "after the near box is passed only the far one: {json}"
        );
        assert!(
            (d - truth).abs() / truth < 0.1,
            "far box: {d} vs {truth} at {t} ms"
        );
    }
    eprintln!(
        "{}",
        serde_json::to_string_pretty(&json["warnings"]).unwrap()
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_input_is_one_line_and_non_zero() {
    for args in [
        vec!["replay", "/nonexistent/recording"],
        vec!["replay"],
        vec!["fly"],
    ] {
        let out = sightline(&args);
        assert!(!out.status.success());
        assert!(out.stdout.is_empty());
        assert_eq!(
            String::from_utf8_lossy(&out.stderr).lines().count(),
            1,
            "{args:?}"
        );
    }
}

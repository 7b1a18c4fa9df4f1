//! The engine on rendered scenes: a box on a tiled floor at known distances and bearings.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "integration tests fail loudly"
)]

mod common;

use common::{BoxObstacle, Scene};
use sightline::camera::{CameraIntrinsics, CameraModel};
use sightline::engine::{Engine, EngineConfig};
use sightline::phrase::Direction;
use sightline::pose::{OrientationSample, Pose, Reading};
use sightline::warn::WarnSettings;

const W: u32 = 320;
const H: u32 = 240;

fn config() -> EngineConfig {
    EngineConfig {
        camera: CameraIntrinsics::from_long_side_fov_deg(60.0, true).unwrap(),
        warn: WarnSettings {
            warn_distance_m: 5.0,
            ..WarnSettings::default()
        },
        ..EngineConfig::new(W, H)
    }
}

fn sample(t_ms: f64, pitch_deg: f64) -> OrientationSample {
    OrientationSample {
        t_ms,
        screen_angle_deg: 0.0,
        reading: Reading::Euler {
            alpha_deg: Some(0.0),
            beta_deg: Some(90.0 - pitch_deg),
            gamma_deg: Some(0.0),
        },
    }
}

/// Runs a few frames of a static scene; returns the last report's nearest obstacle and warning.
fn run(boxes: Vec<BoxObstacle>, pitch_deg: f64) -> (f64, f64, Option<Direction>) {
    let cfg = config();
    let camera = CameraModel::new(&cfg.camera, W, H).unwrap();
    let scene = Scene {
        camera_height_m: cfg.camera_height_m,
        boxes,
        wall_y_m: 10.0,
    };
    let frame = scene.render(&camera, &Pose::from_pitch_roll(pitch_deg.to_radians(), 0.0));
    let mut engine = Engine::new(cfg).unwrap();
    let mut direction = None;
    for i in 0..3 {
        let t = f64::from(i) * 100.0;
        let _ = engine.push_orientation(&sample(t, pitch_deg));
        engine.set_input_rgba(&frame).unwrap();
        let report = engine.process_frame(t).unwrap();
        if let Some(w) = report.warning() {
            direction = Some(w.direction);
        }
    }
    let report = engine.process_frame(300.0).unwrap();
    let nearest = report.obstacles.first().expect("an obstacle");
    eprintln!(
        "obstacles: {}",
        serde_json::to_string(&report.obstacles).unwrap()
    );
    (
        nearest.track.distance_m,
        nearest.track.bearing_deg,
        direction,
    )
}

#[test]
fn box_two_metres_ahead() {
    let b = BoxObstacle::standard(0.0, 2.0);
    let (d, bearing, dir) = run(vec![b], 20.0);
    let truth = b.nearest_distance_m();
    assert!((d - truth).abs() / truth < 0.05, "{d} vs {truth}");
    assert!(bearing.abs() < 5.0, "{bearing}");
    assert_eq!(dir, Some(Direction::Ahead));
}

#[test]
fn box_four_metres_left() {
    let b = BoxObstacle::standard(-1.0, 4.0);
    let (d, bearing, dir) = run(vec![b], 20.0);
    let truth = b.nearest_distance_m();
    assert!((d - truth).abs() / truth < 0.05, "{d} vs {truth}");
    assert!(
        (bearing - b.bearing_deg()).abs() < 3.0,
        "{bearing} vs {}",
        b.bearing_deg()
    );
    assert_eq!(dir, Some(Direction::Left));
}

#[test]
fn the_box_in_the_path_comes_before_a_nearer_one_beside_it() {
    // 2.5 m ahead but 0.7–1.3 m to the right: beside a 1 m wide path. 4.5 m ahead, its right
    // edge 0.5 m left of the heading: in it.
    let beside = BoxObstacle::standard(1.0, 2.5);
    let in_path = BoxObstacle::standard(-0.8, 4.5);
    let (d, bearing, dir) = run(vec![beside, in_path], 25.0);
    let truth = in_path.nearest_distance_m();
    assert!((d - truth).abs() / truth < 0.05, "{d} vs {truth}");
    assert!(bearing < -5.0, "{bearing}");
    assert_eq!(dir, Some(Direction::Left));
}

#[test]
fn no_pose_means_no_obstacles_and_silence() {
    let mut engine = Engine::new(config()).unwrap();
    let report = engine.process_frame(0.0).unwrap();
    assert!(report.obstacles.is_empty() && report.warning().is_none());
    assert_eq!(serde_json::to_value(report).unwrap()["status"], "no_pose");
}

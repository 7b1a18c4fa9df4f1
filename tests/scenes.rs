//! The engine on rendered scenes: a box on a tiled floor at known distances and bearings.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "integration tests fail loudly"
)]

mod common;

use common::{BoxObstacle, Scene};
use sightline::box_px::BoxPx;
use sightline::camera::{CameraIntrinsics, CameraModel};
use sightline::context::FrameContext;
use sightline::detect::ground::{GroundParams, GroundPlaneDetector};
use sightline::engine::{Engine, EngineConfig};
use sightline::observe::GroundMeasure;
use sightline::phrase::Direction;
use sightline::pose::{OrientationSample, Pose};
use sightline::priors::BUILT_IN_SIZES;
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
        let _ = engine.push_orientation(&OrientationSample::portrait_pitched(t, pitch_deg));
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
fn a_new_obstacle_is_pending_until_its_track_is_confirmed() {
    // The page runs the learned detector at its fastest while a report says tracks are pending.
    let cfg = config();
    let camera = CameraModel::new(&cfg.camera, W, H).unwrap();
    let scene = Scene {
        camera_height_m: cfg.camera_height_m,
        boxes: vec![BoxObstacle::standard(0.0, 3.0)],
        wall_y_m: 10.0,
    };
    let pitch_deg: f64 = 30.0;
    let frame = scene.render(&camera, &Pose::from_pitch_roll(pitch_deg.to_radians(), 0.0));
    let mut engine = Engine::new(cfg).unwrap();
    let mut seen = Vec::new();
    for i in 0..4 {
        let t = f64::from(i) * 100.0;
        let _ = engine.push_orientation(&OrientationSample::portrait_pitched(t, pitch_deg));
        engine.set_input_rgba(&frame).unwrap();
        let report = engine.process_frame(t).unwrap();
        seen.push((report.pending, report.obstacles.len()));
    }
    // Confirmed at the third hit (`TrackParams::confirm_hits`): pending until then, not after.
    assert_eq!(seen, [(1, 0), (1, 0), (0, 1), (0, 1)]);
}

#[test]
fn no_pose_means_no_obstacles_and_silence() {
    let mut engine = Engine::new(config()).unwrap();
    let report = engine.process_frame(0.0).unwrap();
    assert!(report.obstacles.is_empty() && report.warning().is_none());
    assert_eq!(serde_json::to_value(report).unwrap()["status"], "no_pose");
}

/// The pixel box of `b` seen by `camera` at `pose` (its eight corners' bounding rectangle).
fn box_in_image(b: &BoxObstacle, camera: &CameraModel, pose: &Pose, height_m: f64) -> BoxPx {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for x in [
        b.centre_x_m - b.width_m / 2.0,
        b.centre_x_m + b.width_m / 2.0,
    ] {
        for y in [b.near_y_m, b.near_y_m + b.depth_m] {
            for z in [0.0, b.height_m] {
                // World: x right, y ahead, z up, the camera `height_m` above the floor.
                let world = sightline::glam::DVec3::new(x, y, z - height_m);
                let axes = [
                    sightline::glam::DVec3::X,
                    sightline::glam::DVec3::Y,
                    sightline::glam::DVec3::Z,
                ]
                .map(|a| pose.to_world(a));
                let cam = sightline::glam::DVec3::new(
                    world.dot(axes[0]),
                    world.dot(axes[1]),
                    world.dot(axes[2]),
                );
                let (u, v) = camera.project(cam).unwrap();
                lo = [lo[0].min(u), lo[1].min(v)];
                hi = [hi[0].max(u), hi[1].max(v)];
            }
        }
    }
    let (w, h) = (f64::from(camera.width_px), f64::from(camera.height_px));
    BoxPx::new(lo[0].max(0.0), lo[1].max(0.0), hi[0].min(w), hi[1].min(h))
}

/// The ground-plane detector alone on `frame`, run five times so that its floor model settles:
/// the distances (metres) of the obstacles it reports, in its order. `known` are boxes (pixels)
/// of the learned detector.
fn ground_distances(frame: &[u8], camera: &CameraModel, pose: &Pose, known: &[BoxPx]) -> Vec<f64> {
    let noise = sightline::methods::tilt::TiltNoise {
        pitch_sigma_rad: 0.017,
        height_sigma_m: 0.05,
        row_sigma_px: 1.5,
    };
    let ground = FrameContext {
        camera: *camera,
        pose: Some(*pose),
        camera_height_m: config().camera_height_m,
        tilt_noise: noise,
        sizes: &BUILT_IN_SIZES,
    };
    let mut detector = GroundPlaneDetector::new(W as usize, H as usize, GroundParams::default());
    let (mut runs, mut out) = (Vec::new(), Vec::new());
    for _ in 0..5 {
        detector.detect(frame, &ground, known, &mut runs).unwrap();
    }
    GroundMeasure::new(W as usize).measure(&runs, &detector, &ground, &mut out);
    out.iter().map(|o| o.estimate.distance_m).collect()
}

#[test]
fn a_box_in_the_floor_band_from_the_first_frame_is_seen_once_the_learned_detector_boxes_it() {
    // 1.6 m ahead, pitched 20°: the box's foot lies in the band the floor is learnt from, so
    // from the first frame its colours are learnt as floor and the ground detector cannot see
    // it. The learned detector's box keeps the floor model off it (a KITTI car standing in the
    // band from the first frame read 10.2 m for 6.0 m through the app before this).
    let b = BoxObstacle::standard(0.0, 1.6);
    let cfg = config();
    let camera = CameraModel::new(&cfg.camera, W, H).unwrap();
    let pose = Pose::from_pitch_roll(20f64.to_radians(), 0.0);
    let scene = Scene {
        camera_height_m: cfg.camera_height_m,
        boxes: vec![b],
        wall_y_m: 10.0,
    };
    let frame = scene.render(&camera, &pose);
    let boxed = box_in_image(&b, &camera, &pose, cfg.camera_height_m);
    let nearest = |known: &[BoxPx]| {
        ground_distances(&frame, &camera, &pose, known)
            .first()
            .copied()
    };
    let truth = b.nearest_distance_m();
    let within = |d: Option<f64>| d.is_some_and(|d| (d - truth).abs() / truth < 0.05);
    assert!(
        !within(nearest(&[])),
        "the premise: unboxed, the box in the band is learnt as floor ({:?} vs {truth})",
        nearest(&[])
    );
    let seen = nearest(&[boxed]);
    assert!(within(seen), "{seen:?} vs {truth}");
}

#[test]
fn a_chequered_floor_with_nothing_on_it_is_all_floor() {
    // The 5×5 blur blends black and white tiles into greys that the floor model never learns (each
    // under 1 % of the band); along the tile edges that converge on the vanishing point those greys
    // run up whole columns, which read as obstacles 1.6–1.7 m ahead before a pixel on an edge with
    // floor on both sides of it counted as floor.
    use common::world::{Floor, View, World};
    let world = World {
        camera_height_m: config().camera_height_m,
        floor: Floor::Checker {
            tile_m: 0.4,
            a: [30.0, 30.0, 32.0],
            b: [222.0, 220.0, 214.0],
        },
        shadows: Vec::new(),
        objects: Vec::new(),
        wall_y_m: None,
    };
    let cfg = config();
    let camera = CameraModel::new(&cfg.camera, W, H).unwrap();
    let view = View {
        at: glam::DVec2::new(0.2, 0.0),
        pitch_rad: 25f64.to_radians(),
        roll_rad: 0.0,
    };
    let pose = Pose::from_pitch_roll(view.pitch_rad, 0.0);
    let frame = world.render(&camera, &view);
    let nearest = ground_distances(&frame, &camera, &pose, &[])
        .into_iter()
        .reduce(f64::min);
    assert!(
        nearest.is_none_or(|d| d > cfg.warn.warn_distance_m),
        "phantom obstacle at {nearest:?} m on an empty chequered floor"
    );
}

#[test]
fn a_name_goes_once_the_learned_detector_has_looked_where_it_was_and_named_nothing() {
    // A box 3 m ahead, named "Box" by the learned detector. Then the box is gone and a flat
    // board lies where it stood: the ground-plane detector sees the board at the same place and
    // distance, and its track carries on. The learned detector, looking there every third
    // frame, names nothing; its second look unnames the track (a name used to stay with
    // whatever its track matched, for as long as that was seen).
    use sightline::detect::ssd::{Class, Detection, TilePlan};
    use sightline::track::UNNAMED_LOOKS;
    let cfg = config();
    let camera = CameraModel::new(&cfg.camera, W, H).unwrap();
    let pose = Pose::from_pitch_roll(20f64.to_radians(), 0.0);
    let named = BoxObstacle::standard(0.0, 3.0);
    let board = BoxObstacle {
        height_m: 0.05,
        ..named
    };
    let frame_of = |b: BoxObstacle| {
        Scene {
            camera_height_m: cfg.camera_height_m,
            boxes: vec![b],
            wall_y_m: 10.0,
        }
        .render(&camera, &pose)
    };
    let (with_box, with_board) = (frame_of(named), frame_of(board));
    let detection = Detection::of(
        Class::Box,
        0.9,
        box_in_image(&named, &camera, &pose, cfg.camera_height_m),
    )
    .unwrap();
    let tiles = TilePlan::new(W as usize, H as usize, None, false).tiles;
    let mut engine = Engine::new(cfg.clone()).unwrap();
    // The label of the obstacle reported 3 m ahead (None: nothing there).
    let mut step = |i: u32, frame: &[u8], found: &[Detection]| {
        let t = f64::from(i) * 100.0;
        let _ = engine.push_orientation(&OrientationSample::portrait_pitched(t, 20.0));
        if i % 3 == 0 {
            engine.push_detections(t, &tiles, found);
        }
        engine.set_input_rgba(frame).unwrap();
        let report = engine.process_frame(t).unwrap();
        report
            .obstacles
            .iter()
            .find(|o| o.track.bearing_deg.abs() < 8.0 && (o.track.distance_m - 3.0).abs() < 0.6)
            .map(|o| o.track.label)
    };
    let mut last = None;
    for i in 0..9 {
        last = step(i, &with_box, &[detection]);
    }
    assert_eq!(last, Some(Some("Box")), "named while the box is there");
    let mut looks = 0;
    let mut unnamed_after = None;
    for i in 9..24 {
        looks += u32::from(i % 3 == 0);
        let label = step(i, &with_board, &[]);
        assert!(label.is_some(), "frame {i}: the board is an obstacle there");
        if label == Some(None) && unnamed_after.is_none() {
            unnamed_after = Some(looks);
        }
    }
    assert_eq!(
        unnamed_after,
        Some(UNNAMED_LOOKS),
        "unnamed after that many looks"
    );
}

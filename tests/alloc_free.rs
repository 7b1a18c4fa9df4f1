//! The per-frame path allocates nothing after warm-up: a counting global allocator wraps the
//! system one, and frames after the first few must not touch it.
#![allow(clippy::unwrap_used, reason = "integration tests fail loudly")]

mod common;

use common::{BoxObstacle, Scene};
use sightline::box_px::BoxPx;
use sightline::camera::{CameraIntrinsics, CameraModel};
use sightline::detect::ssd::{Class, Detection, TilePlan};
use sightline::engine::{Engine, EngineConfig};
use sightline::methods::disnet::{DisNet, DisNetModel};
use sightline::pose::{OrientationSample, Pose, Reading};
use sightline::warn::WarnSettings;
use std::sync::atomic::Ordering;

use common::counting::{Counting, ALLOCATIONS};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn process_frame_allocates_nothing_after_warm_up() {
    let config = EngineConfig {
        camera: CameraIntrinsics::from_long_side_fov_deg(60.0, true).unwrap(),
        warn: WarnSettings {
            warn_distance_m: 6.0,
            repeat_interval_ms: 1000.0,
            ..WarnSettings::default()
        },
        ..EngineConfig::new(160, 120)
    };
    let camera = CameraModel::new(&config.camera, 160, 120).unwrap();
    let pose = Pose::from_pitch_roll(20f64.to_radians(), 0.0);
    // An approach and a retreat, over and over: the box comes closer and goes again, so
    // obstacles, warnings and interrupts all happen. (Not a jump from 1.2 m back to 5 m, as
    // before: from the third round on, the ground detector no longer saw the box, and the
    // warnings counted came from tracks left behind that took an observation beside their box,
    // which `Track::cost` no longer allows.)
    let frames: Vec<Vec<u8>> = [5.0, 4.0, 3.0, 2.5, 2.0, 1.5, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0]
        .iter()
        .map(|&d| {
            let scene = Scene {
                camera_height_m: 1.4,
                boxes: vec![BoxObstacle::standard(0.2, d)],
                wall_y_m: 10.0,
            };
            scene.render(&camera, &pose)
        })
        .collect();
    let mut engine = Engine::with_disnet(
        config,
        Some(DisNet::new(DisNetModel::shipped().unwrap()).unwrap()),
    )
    .unwrap();
    let mut warnings = 0;
    // The learned detector looks at the whole frame (its two full-frame tiles).
    let tiles = TilePlan::new(160, 120, None, false).tiles;
    let run = |engine: &mut Engine, i: usize| {
        let t = i as f64 * 400.0;
        let sample = OrientationSample {
            t_ms: t,
            screen_angle_deg: 0.0,
            reading: Reading::Euler {
                alpha_deg: None,
                beta_deg: Some(70.0),
                gamma_deg: Some(0.0),
            },
        };
        let _ = engine.push_orientation(&sample);
        // A person seen by the learned detector: the detection path, DisNet included, runs too.
        let person = Detection::of(Class::Person, 0.9, BoxPx::new(40.0, 20.0, 60.0, 80.0)).unwrap();
        engine.push_detections(t, &tiles, &[person]);
        engine
            .input_rgba_mut()
            .copy_from_slice(&frames[i % frames.len()]);
        let report = engine.process_frame(t).unwrap();
        usize::from(report.warning().is_some())
    };
    for i in 0..frames.len() {
        run(&mut engine, i);
    }
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    for i in frames.len()..frames.len() * 6 {
        warnings += run(&mut engine, i);
    }
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert!(
        warnings > 3,
        "the measured frames must exercise the warning path ({warnings})"
    );
    assert_eq!(
        after - before,
        0,
        "allocations during {} frames",
        frames.len() * 5
    );
}

//! Native soak: one engine runs many frames of a looping walk (approach, pass, again) with
//! orientation samples and learned-detector detections, and its memory stays flat: the bytes
//! live on the heap after the whole run equal those after warm-up, and the process's resident
//! memory grows by less than 1 MiB.
//!
//! CI runs 1 000 frames; the on-demand soak is `scripts/soak-native.sh` (10⁵ frames, release):
//! `SOAK_FRAMES=100000 cargo test --release --test soak -- --nocapture`.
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

use common::counting::{Counting, LIVE_BYTES};

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The process's resident memory (bytes), from `/proc/self/statm` (0 where there is none).
fn resident_bytes() -> usize {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    let pages: usize = statm
        .split_whitespace()
        .nth(1)
        .and_then(|p| p.parse().ok())
        .unwrap_or(0);
    pages * 4096
}

/// Frames to run: `SOAK_FRAMES`, else 1 000.
fn frame_count() -> usize {
    std::env::var("SOAK_FRAMES")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(1000)
}

#[test]
fn memory_stays_flat_over_a_long_walk() {
    let (w, h) = (160, 120);
    let config = EngineConfig {
        camera: CameraIntrinsics::from_long_side_fov_deg(60.0, true).unwrap(),
        warn: WarnSettings {
            warn_distance_m: 4.0,
            repeat_interval_ms: 2000.0,
            ..WarnSettings::default()
        },
        ..EngineConfig::new(w, h)
    };
    let camera = CameraModel::new(&config.camera, w, h).unwrap();
    let pose = Pose::from_pitch_roll(20f64.to_radians(), 0.0);
    // A loop of 40 frames: the box from 6 m to 1 m, then gone (the path clear), 10 fps.
    let loop_frames: Vec<Vec<u8>> = (0..40)
        .map(|i| {
            let boxes = if i < 30 {
                vec![BoxObstacle::standard(0.1, 6.0 - f64::from(i) * 5.0 / 30.0)]
            } else {
                Vec::new()
            };
            let scene = Scene {
                camera_height_m: 1.4,
                boxes,
                wall_y_m: 12.0,
            };
            scene.render(&camera, &pose)
        })
        .collect();
    let mut engine = Engine::with_disnet(
        config,
        Some(DisNet::new(DisNetModel::shipped().unwrap()).unwrap()),
    )
    .unwrap();
    let person = Detection::of(Class::Person, 0.9, BoxPx::new(40.0, 20.0, 60.0, 80.0)).unwrap();
    // The learned detector looks at the whole frame (its two full-frame tiles).
    let tiles = TilePlan::new(w as usize, h as usize, None, false).tiles;
    let mut warnings = 0usize;
    let mut step = |engine: &mut Engine, i: usize| {
        let t_ms = i as f64 * 100.0;
        for k in 0..2 {
            let sample = OrientationSample {
                t_ms: t_ms - 50.0 * f64::from(k),
                screen_angle_deg: 0.0,
                reading: Reading::Euler {
                    alpha_deg: Some(f64::from(k)),
                    beta_deg: Some(70.0),
                    gamma_deg: Some(0.0),
                },
            };
            let _ = engine.push_orientation(&sample);
        }
        if i % 3 == 0 {
            engine.push_detections(t_ms, &tiles, &[person]);
        }
        engine
            .input_rgba_mut()
            .copy_from_slice(&loop_frames[i % loop_frames.len()]);
        let report = engine.process_frame(t_ms).unwrap();
        warnings += usize::from(report.warning().is_some());
    };
    let n = frame_count().max(200);
    let warm_up = 100;
    for i in 0..warm_up {
        step(&mut engine, i);
    }
    let (live_after_warm_up, rss_after_warm_up) =
        (LIVE_BYTES.load(Ordering::SeqCst), resident_bytes());
    let mut peak = live_after_warm_up;
    for i in warm_up..n {
        step(&mut engine, i);
        peak = peak.max(LIVE_BYTES.load(Ordering::SeqCst));
    }
    let (live_at_end, rss_at_end) = (LIVE_BYTES.load(Ordering::SeqCst), resident_bytes());
    eprintln!(
        "soak: {n} frames, {warnings} warnings; heap live {live_after_warm_up} B after warm-up, \
         {live_at_end} B at the end (peak {peak} B); resident {:.1} MiB after warm-up, {:.1} MiB at the end",
        rss_after_warm_up as f64 / 1048576.0,
        rss_at_end as f64 / 1048576.0
    );
    assert!(
        warnings * 80 >= n,
        "the walk must keep warning, a loop at a time ({warnings})"
    );
    assert_eq!(live_at_end, live_after_warm_up, "heap bytes live");
    assert_eq!(peak, live_after_warm_up, "no transient growth either");
    assert!(
        rss_at_end < rss_after_warm_up + (1 << 20),
        "resident memory grew"
    );
}

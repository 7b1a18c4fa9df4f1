//! Per-frame cost of the engine and of its blur kernel, against imageproc's blur in the same
//! process, over a size matrix. `cargo bench --bench frame`.
#![allow(
    missing_docs,
    reason = "criterion's macros generate undocumented items"
)]
#![allow(
    clippy::expect_used,
    reason = "a benchmark with bad set-up should stop loudly"
)]

#[path = "../tests/common/mod.rs"]
mod common;

use common::{BoxObstacle, Scene};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use sightline::camera::CameraModel;
use sightline::engine::{Engine, EngineConfig};
use sightline::pose::{OrientationSample, Pose, Reading};
use sightline::vision::{blur::gaussian_blur5, Plane};

const SIZES: [(u32, u32); 3] = [(160, 120), (320, 240), (640, 480)];

fn frame(config: &EngineConfig) -> Vec<u8> {
    let camera =
        CameraModel::new(&config.camera, config.width_px, config.height_px).expect("camera");
    let scene = Scene {
        camera_height_m: 1.4,
        boxes: vec![BoxObstacle::standard(0.3, 2.5)],
        wall_y_m: 10.0,
    };
    scene.render(&camera, &Pose::from_pitch_roll(20f64.to_radians(), 0.0))
}

fn engine_frame(c: &mut Criterion) {
    let mut group = c.benchmark_group("process_frame");
    for (w, h) in SIZES {
        let config = EngineConfig::new(w, h);
        let rgba = frame(&config);
        let mut engine = Engine::new(config).expect("engine");
        engine.set_input_rgba(&rgba).expect("frame");
        let sample = OrientationSample {
            t_ms: 0.0,
            screen_angle_deg: 0.0,
            reading: Reading::Euler {
                alpha_deg: None,
                beta_deg: Some(70.0),
                gamma_deg: Some(0.0),
            },
        };
        let _ = engine.push_orientation(&sample);
        group.throughput(Throughput::Elements(u64::from(w * h)));
        group.bench_function(BenchmarkId::from_parameter(format!("{w}x{h}")), |b| {
            b.iter(|| engine.process_frame(100.0).map(|r| r.obstacles.len()));
        });
    }
    group.finish();
}

fn blur(c: &mut Criterion) {
    let mut group = c.benchmark_group("blur5");
    for (w, h) in SIZES {
        let (w, h) = (w as usize, h as usize);
        let data = (0..w * h).map(|i| (i * 31 % 251) as u8).collect::<Vec<_>>();
        let src = Plane::from_vec(w, h, data.clone()).expect("plane");
        let mut dst = Plane::new(w, h);
        let mut scratch = Vec::new();
        group.throughput(Throughput::Elements((w * h) as u64));
        group.bench_function(BenchmarkId::new("sightline", format!("{w}x{h}")), |b| {
            b.iter(|| gaussian_blur5(&src, &mut dst, &mut scratch));
        });
        let img = image::GrayImage::from_raw(w as u32, h as u32, data).expect("image");
        let kernel = [
            1.0f32 / 16.0,
            4.0 / 16.0,
            6.0 / 16.0,
            4.0 / 16.0,
            1.0 / 16.0,
        ];
        group.bench_function(BenchmarkId::new("imageproc", format!("{w}x{h}")), |b| {
            b.iter(|| imageproc::filter::separable_filter_equal(&img, &kernel));
        });
    }
    group.finish();
}

criterion_group!(benches, engine_frame, blur);
criterion_main!(benches);

//! One 300×300 inference of the learned detector (network, decoding and NMS), natively:
//! `cargo bench -p sightline-ssd`. The WASM figure comes from `web/tools/bench-ssd.mjs`, which
//! times the same frame in Node and reports its ratio to this path (run by `sightline
//! bench-ssd`) in the same run. Needs the model file (`cargo xtask model`).
#![allow(
    missing_docs,
    reason = "criterion's macros generate undocumented items"
)]
#![allow(
    clippy::expect_used,
    reason = "a benchmark with bad set-up should stop loudly"
)]

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use sightline::detect::ssd::TilePlan;
use sightline_ssd::{bench_frame, SsdDetector, BENCH_SIDE};

/// The model `cargo xtask model` writes, relative to this crate.
const MODEL: &str = "../web/models/ssd_mobilenetv2_oidv4.onnx";

fn inference(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(MODEL);
    let bytes = std::fs::read(&path).expect("the model (run `cargo xtask model` first)");
    let mut detector = SsdDetector::from_onnx(&bytes).expect("the model loads");
    let rgba = bench_frame();
    let plan = TilePlan::new(BENCH_SIDE, BENCH_SIDE, None, false);
    let mut out = Vec::new();
    c.bench_function("ssd_300x300", |b| {
        b.iter(|| {
            detector
                .detect(&rgba, BENCH_SIDE, BENCH_SIDE, &plan, 0.4, &mut out)
                .expect("inference");
        });
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = inference
}
criterion_main!(benches);

//! `sightline bench-ssd [--iters N] [--model M]`: median time of one 300×300 inference of the
//! learned detector (native), the reference `web/tools/bench-ssd.mjs` compares WASM against in
//! the same run. Prints `{"iters", "median_ms"}`.

use std::time::Instant;

use serde::Serialize;
use sightline::detect::ssd::TilePlan;

use crate::detect::{load_detector, model_path};
use crate::flags::Flags;

#[derive(Serialize)]
struct BenchOut {
    iters: usize,
    median_ms: f64,
}

/// Runs the subcommand; returns the JSON document.
#[allow(
    clippy::disallowed_methods,
    reason = "a benchmark measures wall time; the core never reads a clock"
)]
pub fn run(args: &[String]) -> Result<String, String> {
    let flags = Flags::parse(args, &["iters", "model"])?;
    let iters = flags.get::<usize>("iters")?.unwrap_or(20).max(1);
    let mut detector = load_detector(&model_path(flags.get("model")?))?;
    // The same frame as the Node script.
    let rgba = sightline_ssd::bench_frame();
    let side = sightline_ssd::BENCH_SIDE;
    let plan = TilePlan::new(side, side, None, false);
    let mut out = Vec::new();
    let mut times = Vec::with_capacity(iters);
    for i in 0..iters + 3 {
        let started = Instant::now();
        detector
            .detect(&rgba, side, side, &plan, 0.4, &mut out)
            .map_err(|e| e.to_string())?;
        if i >= 3 {
            times.push(started.elapsed().as_secs_f64() * 1000.0);
        }
    }
    times.sort_by(f64::total_cmp);
    serde_json::to_string(&BenchOut {
        iters,
        median_ms: times[times.len() / 2],
    })
    .map_err(|e| e.to_string())
}

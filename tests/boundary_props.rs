//! Property tests over everything that crosses the boundary: frame sizes and buffers, orientation
//! values (NaN, ±∞, huge, null), camera and warning settings. Nothing panics, and no NaN, ∞ or
//! negative distance ever comes out.
//!
//! Most cases (≥ 90 %, asserted) are valid configurations, so that they build an engine and run
//! `process_frame` on frames with a pose: the property is about what comes out of a working
//! engine, not only about rejecting bad input. One case in twenty has a wild field (NaN, ∞, out
//! of range), which the engine must reject with a typed error, never a panic.
#![allow(clippy::unwrap_used, reason = "integration tests fail loudly")]

use std::cell::Cell;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};
use sightline::camera::CameraIntrinsics;
use sightline::engine::{Engine, EngineConfig};
use sightline::phrase::{DirectionStyle, Units};
use sightline::pose::{OrientationSample, Reading};
use sightline::warn::WarnSettings;

/// Cases each property runs.
const CASES: u32 = 256;

/// Any f64 a browser or a bad settings file could hand over.
fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -400.0f64..400.0,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1e300),
        1 => Just(-0.0),
        1 => any::<f64>(),
    ]
}

fn reading() -> impl Strategy<Value = Reading> {
    prop_oneof![
        1 => (
            proptest::option::of(wild()),
            proptest::option::of(wild()),
            proptest::option::of(wild())
        )
            .prop_map(|(a, b, g)| Reading::Euler {
                alpha_deg: a,
                beta_deg: b,
                gamma_deg: g
            }),
        1 => (wild(), wild(), wild()).prop_map(|(x, y, z)| Reading::Gravity { x, y, z }),
        // Plausible phones, so that most frames do get a pose.
        6 => (0.0f64..360.0, -180.0f64..180.0, -90.0f64..90.0).prop_map(|(a, b, g)| Reading::Euler {
            alpha_deg: Some(a),
            beta_deg: Some(b),
            gamma_deg: Some(g)
        }),
    ]
}

/// The numeric fields of a configuration that `spoil` can make wild.
const FIELDS: usize = 11;

/// Engine configurations: valid ones, and in one case in twenty one field made wild (NaN, ∞, out
/// of range, a zero or huge size).
fn config() -> impl Strategy<Value = EngineConfig> {
    (
        (8u32..64, 8u32..64),
        (0.3f64..3.0, 0.0f64..0.2, 0.2f64..0.8),
        (0.3f64..2.4, 0.0f64..0.3),
        (0.5f64..8.0, 0.0f64..1.0, 1000.0f64..60_000.0, 0.3f64..3.0),
        (any::<bool>(), 0u8..3, 0.3f64..1.5),
        prop_oneof![19 => Just(None), 1 => (0..FIELDS, wild()).prop_map(Some)],
    )
        .prop_map(
            |(
                (w, h),
                (focal, focal_sigma, cx),
                (height, height_sigma),
                (warn, close_share, repeat, path),
                (clock, units, step),
                spoil,
            )| {
                let mut config = EngineConfig {
                    camera: CameraIntrinsics {
                        focal_per_long_side: focal,
                        focal_rel_sigma: focal_sigma,
                        principal_point_rel: [cx, 0.5],
                        calibrated: true,
                    },
                    camera_height_m: height,
                    camera_height_sigma_m: height_sigma,
                    warn: WarnSettings {
                        warn_distance_m: warn,
                        close_distance_m: 0.5 + close_share * (warn - 0.5),
                        repeat_interval_ms: repeat,
                        path_width_m: path,
                        directions: if clock {
                            DirectionStyle::Clock
                        } else {
                            DirectionStyle::Sides
                        },
                        units: [Units::Metres, Units::Feet, Units::Steps][usize::from(units)],
                        step_length_m: step,
                    },
                    ..EngineConfig::new(w, h)
                };
                if let Some((field, value)) = spoil {
                    spoil_field(&mut config, field, value);
                }
                config
            },
        )
}

/// Sets field number `field` of `config` to the wild `value`.
fn spoil_field(config: &mut EngineConfig, field: usize, value: f64) {
    let size = if value.is_finite() {
        value.abs().min(1e6) as u32 * 200
    } else {
        0
    };
    match field {
        0 => config.width_px = size,
        1 => config.height_px = size,
        2 => config.camera.focal_per_long_side = value,
        3 => config.camera.focal_rel_sigma = value,
        4 => config.camera.principal_point_rel[0] = value,
        5 => config.camera_height_m = value,
        6 => config.camera_height_sigma_m = value,
        7 => config.warn.warn_distance_m = value,
        8 => config.warn.close_distance_m = value,
        9 => config.warn.repeat_interval_ms = value,
        _ => config.warn.path_width_m = value,
    }
}

fn assert_sane(value: &serde_json::Value) {
    let report = value.to_string();
    for bad in ["NaN", "inf"] {
        assert!(!report.contains(bad), "{report}");
    }
    for o in value["obstacles"].as_array().unwrap() {
        let d = o["distance_m"].as_f64().unwrap();
        assert!(d.is_finite() && d > 0.0, "{report}");
        assert!(o["sigma_m"].as_f64().unwrap() >= 0.0);
        assert!(o["bearing_deg"].as_f64().unwrap().is_finite());
    }
    if let Some(w) = value["warning"].as_object() {
        let d = w["distance_m"].as_f64().unwrap();
        assert!(d.is_finite() && d > 0.0);
        let phrase = w["phrase"].as_str().unwrap();
        assert!(
            phrase.starts_with("Obstacle, ") && !phrase.contains("NaN") && !phrase.contains("inf"),
            "{phrase}"
        );
    }
}

/// One case: the configuration, orientation samples, frame times, a buffer-length error and the
/// pixels' seed.
type Case = (EngineConfig, Vec<(f64, f64, Reading)>, Vec<f64>, i64, u64);

fn case() -> impl Strategy<Value = Case> {
    (
        config(),
        proptest::collection::vec(
            (
                prop_oneof![ 4 => 0.0f64..2000.0, 1 => wild() ],
                prop_oneof![ 8 => Just(0.0), 1 => Just(90.0), 1 => Just(270.0), 1 => wild() ],
                reading(),
            ),
            0..8,
        ),
        proptest::collection::vec(prop_oneof![ 6 => 0.0f64..2000.0, 1 => wild() ], 1..4),
        prop_oneof![ 4 => Just(0i64), 1 => -3i64..3 ],
        any::<u64>(),
    )
}

/// Runs one case; true when it built an engine and reached `process_frame`.
fn run_case(
    (cfg, samples, frame_times, buffer_len_delta, pixels): Case,
) -> Result<bool, TestCaseError> {
    let Ok(mut engine) = Engine::new(cfg.clone()) else {
        return Ok(false);
    };
    // A validated config has sane sizes.
    prop_assert!(cfg.width_px > 0 && cfg.height_px > 0);
    let len = (cfg.width_px * cfg.height_px * 4) as usize;
    let bad_len = (len as i64 + buffer_len_delta).max(0) as usize;
    let result = engine.set_input_rgba(&vec![7; bad_len]);
    prop_assert_eq!(result.is_ok(), bad_len == len);
    let mut state = pixels | 1;
    for byte in engine.input_rgba_mut() {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        *byte = (state >> 40) as u8;
    }
    let mut samples = samples;
    samples.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (t_ms, screen, reading) in samples {
        let _ = engine.push_orientation(&OrientationSample {
            t_ms,
            screen_angle_deg: screen,
            reading,
        });
    }
    for t in frame_times {
        match engine.process_frame(t) {
            Ok(report) => assert_sane(&serde_json::to_value(report).unwrap()),
            Err(e) => prop_assert_eq!(e.name(), "InvalidTime"),
        }
    }
    Ok(true)
}

#[test]
fn nothing_panics_nothing_insane_comes_out_and_most_cases_run_frames() {
    let config = Config {
        cases: CASES,
        rng_seed: RngSeed::Fixed(2026),
        failure_persistence: None,
        ..Config::default()
    };
    let reached = Cell::new(0u32);
    let total = Cell::new(0u32);
    TestRunner::new(config)
        .run(&case(), |c| {
            total.set(total.get() + 1);
            if run_case(c)? {
                reached.set(reached.get() + 1);
            }
            Ok(())
        })
        .unwrap();
    let share = f64::from(reached.get()) / f64::from(total.get());
    eprintln!(
        "boundary_props: {} of {} cases built an engine and ran process_frame ({:.1} %)",
        reached.get(),
        total.get(),
        share * 100.0
    );
    assert!(
        share >= 0.9,
        "only {:.1} % of cases reached process_frame",
        share * 100.0
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: CASES, rng_seed: RngSeed::Fixed(2026), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn config_json_from_anywhere_is_an_error_or_an_engine(json in "\\{(\"(width_px|height_px|camera_height_m|warn|camera)\": ?(-?[0-9]{1,6}(\\.[0-9]{1,3})?|null|\"x\"|\\{\\}), ?){0,5}\\}") {
        if let Ok(cfg) = serde_json::from_str::<EngineConfig>(&json) {
            let _ = Engine::new(cfg);
        }
    }
}

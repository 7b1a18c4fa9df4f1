//! Property tests over everything that crosses the boundary: frame sizes and buffers, orientation
//! values (NaN, ±∞, huge, null), camera and warning settings. Nothing panics, and no NaN, ∞ or
//! negative distance ever comes out.
#![allow(clippy::unwrap_used, reason = "integration tests fail loudly")]

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use sightline::camera::CameraIntrinsics;
use sightline::engine::{Engine, EngineConfig};
use sightline::pose::{OrientationSample, Reading};
use sightline::warn::WarnSettings;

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
        (
            proptest::option::of(wild()),
            proptest::option::of(wild()),
            proptest::option::of(wild())
        )
            .prop_map(|(a, b, g)| Reading::Euler {
                alpha_deg: a,
                beta_deg: b,
                gamma_deg: g
            }),
        (wild(), wild(), wild()).prop_map(|(x, y, z)| Reading::Gravity { x, y, z }),
        // Plausible phones, so that many frames do get a pose.
        (0.0f64..360.0, -180.0f64..180.0, -90.0f64..90.0).prop_map(|(a, b, g)| Reading::Euler {
            alpha_deg: Some(a),
            beta_deg: Some(b),
            gamma_deg: Some(g)
        }),
    ]
}

fn config() -> impl Strategy<Value = EngineConfig> {
    (
        0u32..48,
        0u32..48,
        prop_oneof![wild(), 0.3f64..2.0],
        prop_oneof![wild(), 1.4f64..1.5],
        wild(),
        wild(),
        wild(),
    )
        .prop_map(|(w, h, focal, height, warn, close, repeat)| EngineConfig {
            camera: CameraIntrinsics {
                focal_per_long_side: focal,
                ..CameraIntrinsics::default()
            },
            camera_height_m: height,
            warn: WarnSettings {
                warn_distance_m: if warn.is_nan() { 2.5 } else { warn },
                close_distance_m: if close.is_nan() { 1.0 } else { close },
                repeat_interval_ms: if repeat.is_nan() { 4000.0 } else { repeat },
                ..WarnSettings::default()
            },
            ..EngineConfig::new(w, h)
        })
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

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, rng_seed: RngSeed::Fixed(2026), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn nothing_panics_and_nothing_insane_comes_out(
        cfg in config(),
        samples in proptest::collection::vec((wild(), prop_oneof![Just(0.0), Just(90.0), Just(270.0), wild()], reading()), 0..6),
        frame_times in proptest::collection::vec(prop_oneof![0.0f64..2000.0, wild()], 1..4),
        buffer_len_delta in -3i64..3,
        pixels in any::<u64>(),
    ) {
        let Ok(mut engine) = Engine::new(cfg.clone()) else {
            return Ok(());
        };
        // A validated config has sane sizes.
        prop_assert!(cfg.width_px > 0 && cfg.height_px > 0);
        let len = (cfg.width_px * cfg.height_px * 4) as usize;
        let bad_len = (len as i64 + buffer_len_delta).max(0) as usize;
        let result = engine.set_input_rgba(&vec![7; bad_len]);
        prop_assert_eq!(result.is_ok(), bad_len == len);
        let mut state = pixels | 1;
        for byte in engine.input_rgba_mut() {
            state ^= state << 13; state ^= state >> 7; state ^= state << 17;
            *byte = (state >> 40) as u8;
        }
        for (t_ms, screen, reading) in samples {
            let _ = engine.push_orientation(&OrientationSample { t_ms, screen_angle_deg: screen, reading });
        }
        for t in frame_times {
            match engine.process_frame(t) {
                Ok(report) => assert_sane(&serde_json::to_value(report).unwrap()),
                Err(e) => prop_assert_eq!(e.name(), "InvalidTime"),
            }
        }
    }

    #[test]
    fn config_json_from_anywhere_is_an_error_or_an_engine(json in "\\{(\"(width_px|height_px|camera_height_m|warn|camera)\": ?(-?[0-9]{1,6}(\\.[0-9]{1,3})?|null|\"x\"|\\{\\}), ?){0,5}\\}") {
        if let Ok(cfg) = serde_json::from_str::<EngineConfig>(&json) {
            let _ = Engine::new(cfg);
        }
    }
}

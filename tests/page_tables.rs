//! The page's copies of the core's tables: `web/js/settings-schema.js` is
//! [`sightline::settings::schema`] (and every range in it one the engine accepts), and
//! `web/js/messages.js` is [`sightline::messages::all`] (the page's messages and labels), and
//! `web/js/disnet-weights.js` the shipped DisNet weights in the engine's flat layout.
//!
//! `REGENERATE=1 cargo test --test page_tables` rewrites the page's files.
#![allow(clippy::expect_used, reason = "tests fail loudly")]

use std::path::Path;

use sightline::camera::StatedFocal;
use sightline::engine::EngineConfig;
use sightline::messages;
use sightline::methods::disnet::DisNetModel;
use sightline::observe::DETECTIONS_STALE_MS;
use sightline::phrase::{DirectionStyle, Units, LOCALES};
use sightline::settings::{schema, Values};

/// A page module exporting `name` = `value` as JSON, saying where it comes from.
fn page_module(source: &str, name: &str, value: &serde_json::Value) -> String {
    let json = serde_json::to_string_pretty(value).expect("the table serializes");
    format!(
        "// Generated from the core's {source} by\n\
         // `REGENERATE=1 cargo test --test page_tables`: edit the core, not this file.\n\
         export const {name} = Object.freeze({json});\n"
    )
}

/// Checks (or, with `REGENERATE`, writes) the page's file `web/js/<file>`.
fn check_page_file(file: &str, module: &str) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("web/js")
        .join(file);
    if std::env::var_os("REGENERATE").is_some() {
        std::fs::write(&path, module).expect("write the page's file");
    }
    let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        on_disk == module,
        "{} is not the core's: run REGENERATE=1 cargo test --test page_tables",
        path.display()
    );
}

#[test]
fn the_page_reads_the_cores_schema() {
    let schema = serde_json::to_value(schema()).expect("the schema serializes");
    let module = page_module("settings schema (src/settings.rs)", "SCHEMA", &schema);
    check_page_file("settings-schema.js", &module);
}

#[test]
fn the_page_reads_the_cores_messages() {
    // `{"en": {key: text, …}, "de": {…}}` (keys sorted).
    let mut by_locale = serde_json::Map::new();
    for locale in LOCALES {
        let texts = messages::all()
            .map(|m| {
                let text = messages::text(m.key, locale.tag).expect("every locale has every text");
                (m.key.to_owned(), serde_json::Value::from(text))
            })
            .collect();
        by_locale.insert(locale.tag.to_owned(), serde_json::Value::Object(texts));
    }
    let module = page_module(
        "messages and labels (src/messages/)",
        "MESSAGES",
        &serde_json::Value::Object(by_locale),
    );
    check_page_file("messages.js", &module);
}

#[test]
fn the_page_passes_the_shipped_disnet_weights() {
    // The shipped file's weights in the core's flat layout, the form the engine's module reads.
    let flat = DisNetModel::shipped()
        .expect("the shipped weights")
        .to_flat();
    let module = page_module(
        "DisNet weights, flat (models/disnet.json; licence: models/README.md)",
        "DISNET_WEIGHTS",
        &serde_json::Value::from(flat),
    );
    check_page_file("disnet-weights.js", &module);
}

#[test]
fn the_pacer_holds_the_detectors_answers_as_long_as_the_engine_uses_them() {
    // `pace.js` budgets the detector by how long the engine uses its answers.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("web/js/pace.js");
    let pace = std::fs::read_to_string(&path).expect("read pace.js");
    let line = format!("export const DETECTIONS_STALE_MS = {DETECTIONS_STALE_MS};");
    assert!(pace.contains(&line), "{} lacks `{line}`", path.display());
}

/// The engine configuration of the page with one numeric setting at `value`.
fn config_with(key: &str, value: f64) -> EngineConfig {
    let mut config = EngineConfig::new(320, 240);
    match key {
        "height" => config.camera_height_m = value,
        "hfov" => config.stated_focal = Some(StatedFocal::HfovDeg(value)),
        "focal" => config.stated_focal = Some(StatedFocal::FocalPerLongSide(value)),
        // As the page does, the close distance is cut to a shorter warning distance.
        "warn" => {
            config.warn.warn_distance_m = value;
            config.warn.close_distance_m = config.warn.close_distance_m.min(value);
        }
        // The close distance is at most the warning distance: tried at the widest.
        "close" => {
            config.warn.warn_distance_m = 8.0;
            config.warn.close_distance_m = value;
        }
        "repeat" => config.warn.repeat_interval_ms = value * 1000.0,
        "step" => config.warn.step_length_m = value,
        other => panic!("{other}: not a setting of the engine's"),
    }
    config
}

#[test]
fn every_engine_setting_accepts_both_ends_of_its_range_and_its_default() {
    let page_only = ["rate"];
    for setting in schema().settings {
        let Values::Number { range, default, .. } = setting.values else {
            continue;
        };
        if page_only.contains(&setting.key) {
            continue;
        }
        for value in range.into_iter().chain(default) {
            let config = config_with(setting.key, value);
            assert!(
                config.validate().is_ok(),
                "{} = {value}: {:?}",
                setting.key,
                config.validate().err()
            );
        }
    }
}

#[test]
fn the_wording_choices_are_the_cores_names() {
    for setting in schema().settings {
        let Values::Choice { choices, default } = &setting.values else {
            continue;
        };
        assert!(choices.contains(default), "{}", setting.key);
        for choice in choices {
            let quoted = serde_json::Value::from(*choice);
            match setting.key {
                "units" => drop(serde_json::from_value::<Units>(quoted).expect("a unit")),
                "directions" => drop(
                    serde_json::from_value::<DirectionStyle>(quoted).expect("a direction style"),
                ),
                "language" => assert!(sightline::phrase::Locale::by_tag(choice).is_some()),
                _ => {}
            }
        }
    }
}

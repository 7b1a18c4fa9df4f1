//! What the user can set, as the page offers it: every setting's range or choices, its default
//! and its unit, the calibration screen's inputs and the device records' ranges, and the
//! working frame's size. One table, written once here: the page reads it as
//! `web/js/settings-schema.js`, which `tests/page_tables.rs` generates from [`schema`]
//! (`REGENERATE=1`) and fails on when it is stale, so one edit here changes a range everywhere.
//!
//! The defaults are the engine's own ([`EngineConfig`], [`WarnSettings`]); every range lies
//! within what the engine accepts, which the engine's own checks are tested against at both ends.
//! The engine accepts more (a recording may hold any valid value); these are the ranges a user
//! is offered.

use serde::Serialize;

use crate::calibrate::height::{BODY_HEIGHT_M, CAMERA_HEIGHT_M, FLOOR_MARK_M};
use crate::calibrate::known_width::OBJECT_DISTANCE_M;
use crate::engine::EngineConfig;
use crate::phrase::LOCALES;
use crate::warn::{WarnSettings, STEP_LENGTH_M};

/// Long side of the frame the engine analyses (pixels): a camera frame is scaled to it, its
/// aspect kept, never upscaled.
pub const WORKING_LONG_SIDE_PX: u32 = 320;

/// Longest voice name the page accepts (characters).
pub const MAX_VOICE_NAME_CHARS: usize = 200;

/// A closed range `[min, max]`, in its setting's unit.
pub type Range = [f64; 2];

/// The values a setting takes.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Values {
    /// A number in `range`; `default` none: unset (the engine then uses its own model).
    Number {
        /// Its range, in `unit`.
        range: Range,
        /// Its default, in `unit`.
        default: Option<f64>,
        /// Its unit ("m", "s", "deg", or "" for a ratio).
        unit: &'static str,
    },
    /// One of `choices`.
    Choice {
        /// Every value, as links and the store spell it.
        choices: Vec<&'static str>,
        /// Its default.
        default: &'static str,
    },
    /// Free text of at most `max_chars` characters.
    Text {
        /// Longest text accepted (characters).
        max_chars: usize,
        /// Its default ("" for the browser's choice).
        default: &'static str,
    },
}

/// One setting.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Setting {
    /// Its key in links and in the store ("height"); what the user is told it is called is the
    /// message `setting.<key>` ([`crate::messages`]), in the user's language.
    pub key: &'static str,
    /// Its values.
    #[serde(flatten)]
    pub values: Values,
}

/// A device record's numbers (kept on the device, never in a link).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Record {
    /// Its key in the store; its name is the message `setting.<key>`.
    pub key: &'static str,
    /// Each number field and its range.
    pub ranges: Vec<(&'static str, Range)>,
}

/// Everything the page checks a user's value against.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Schema {
    /// The settings, in the order the page lists them.
    pub settings: Vec<Setting>,
    /// The device records: the known-width calibration and the camera height's.
    pub records: Vec<Record>,
    /// The calibration screen's inputs and their ranges (metres): `object_distance_m` (the
    /// reference object's), `body_height_m`, `floor_mark_m`.
    pub inputs: Vec<(&'static str, Range)>,
    /// [`WORKING_LONG_SIDE_PX`].
    pub working_long_side_px: u32,
}

/// A numeric setting.
fn number(key: &'static str, range: Range, default: Option<f64>, unit: &'static str) -> Setting {
    Setting {
        key,
        values: Values::Number {
            range,
            default,
            unit,
        },
    }
}

/// A setting of fixed values.
fn choice(key: &'static str, choices: Vec<&'static str>, default: &'static str) -> Setting {
    Setting {
        key,
        values: Values::Choice { choices, default },
    }
}

/// The schema.
#[must_use]
pub fn schema() -> Schema {
    let engine = EngineConfig::new(WORKING_LONG_SIDE_PX, WORKING_LONG_SIDE_PX * 3 / 4);
    let warn = WarnSettings::default();
    let on_off = || vec!["on", "off"];
    Schema {
        settings: vec![
            number("height", CAMERA_HEIGHT_M, Some(engine.camera_height_m), "m"),
            number("hfov", [20.0, 150.0], None, "deg"),
            number("focal", [0.2, 5.0], None, ""),
            number("warn", [0.5, 8.0], Some(warn.warn_distance_m), "m"),
            number("close", [0.5, 8.0], Some(warn.close_distance_m), "m"),
            number(
                "repeat",
                [2.0, 30.0],
                Some(warn.repeat_interval_ms / 1000.0),
                "s",
            ),
            choice("output", vec!["voice", "reader", "tones"], "voice"),
            choice("tones", on_off(), "on"),
            choice("verbosity", vec!["numbers", "bands", "tones"], "numbers"),
            number("rate", [0.5, 2.0], Some(1.1), ""),
            Setting {
                key: "voice",
                values: Values::Text {
                    max_chars: MAX_VOICE_NAME_CHARS,
                    default: "",
                },
            },
            choice("haptics", on_off(), "on"),
            choice("language", LOCALES.iter().map(|l| l.tag).collect(), "en"),
            choice("directions", vec!["sides", "clock"], "sides"),
            choice("units", vec!["metres", "feet", "steps"], "metres"),
            number("step", STEP_LENGTH_M, Some(warn.step_length_m), "m"),
            choice("source", vec!["camera", "sample"], "camera"),
        ],
        records: vec![
            Record {
                key: "calibration",
                ranges: vec![
                    ("focal_per_long_side", [0.2, 5.0]),
                    ("focal_rel_sigma", [0.0, 0.5]),
                    ("distance_m", OBJECT_DISTANCE_M),
                    ("shots", [1.0, 100.0]),
                ],
            },
            Record {
                key: "camera_height",
                ranges: vec![("height_m", CAMERA_HEIGHT_M), ("sigma_m", [0.0, 1.0])],
            },
        ],
        inputs: vec![
            ("object_distance_m", OBJECT_DISTANCE_M),
            ("body_height_m", BODY_HEIGHT_M),
            ("floor_mark_m", FLOOR_MARK_M),
        ],
        working_long_side_px: WORKING_LONG_SIDE_PX,
    }
}

//! The single-shot methods' answers in words (the stereo pair, the two-shot pictures, the AR
//! anchor): a measured length in the user's units and language, from the core's phrase tables
//! ([`Wording::write_measurement`], [`Wording::write_length`]), so that the page keeps no unit
//! table of its own.

use serde::Deserialize;
use sightline::phrase::{Locale, Units, Wording};
use sightline::warn::WarnSettings;
use wasm_bindgen::prelude::*;

use sightline_web_edge::{core_error, named_error};

/// How the page words a length: the user's units, step length (metres, 0.3–1.5) and language
/// (a BCP 47 tag of the core's locales).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PageWording {
    units: Units,
    step_m: f64,
    language: String,
}

/// The core's wording for the page's `{ units, step_m, language }`.
fn wording_of(value: JsValue) -> Result<Wording, JsValue> {
    let page: PageWording = serde_wasm_bindgen::from_value(value)
        .map_err(|err| named_error("InvalidConfig", &format!("wording: {err}")))?;
    let settings = WarnSettings {
        units: page.units,
        step_length_m: page.step_m,
        ..WarnSettings::default()
    };
    settings.validate().map_err(|e| core_error(&e))?;
    let locale = Locale::by_tag(&page.language).ok_or_else(|| {
        named_error(
            "InvalidConfig",
            &format!("wording: no phrases in {:?}", page.language),
        )
    })?;
    Ok(settings.wording(locale))
}

/// Writes with `write`, or names the error of a length that cannot be said.
fn words(write: impl FnOnce(&mut String) -> std::fmt::Result) -> Result<String, JsValue> {
    let mut out = String::new();
    write(&mut out)
        .map_err(|_| named_error("InvalidInput", "a length must be finite and not negative"))?;
    Ok(out)
}

/// A distance with its uncertainty (`distance_m`, `sigma_m`: metres), as said: "2.4 metres, give
/// or take 10 centimetres", in the `wording` `{ units, step_m, language }`.
///
/// # Errors
/// A JS `Error` named `InvalidConfig` for a bad wording, `InvalidInput` for a length that is not
/// finite or is negative.
#[wasm_bindgen]
pub fn measurement_words(
    distance_m: f64,
    sigma_m: f64,
    wording: JsValue,
) -> Result<String, JsValue> {
    let wording = wording_of(wording)?;
    words(|out| wording.write_measurement(out, distance_m, sigma_m))
}

/// A length (`metres`) as said, small ones in small units: "7 centimetres", "3 inches", in the
/// `wording` `{ units, step_m, language }`.
///
/// # Errors
/// As [`measurement_words`].
#[wasm_bindgen]
pub fn length_words(metres: f64, wording: JsValue) -> Result<String, JsValue> {
    let wording = wording_of(wording)?;
    words(|out| wording.write_length(out, metres))
}

//! Errors as the page sees them: a JS `Error` whose `name` is a stable reason the page switches
//! on (`FrameSizeMismatch`, `InvalidConfig`, …) and whose `message` is a sentence for the log.

use sightline::SightlineError;
use wasm_bindgen::JsValue;

/// A JS `Error` named `name`, with `message`.
#[must_use]
pub fn named_error(name: &str, message: &str) -> JsValue {
    let error = js_sys::Error::new(message);
    error.set_name(name);
    error.into()
}

/// A core error as a JS `Error`: named by [`SightlineError::name`], its `Display` text the message.
#[must_use]
pub fn core_error(err: &SightlineError) -> JsValue {
    named_error(err.name(), &err.to_string())
}

//! # sightline-web-edge: what the page's WASM modules share at the JS boundary
//!
//! The engine's module (`sightline-web`), the learned detector's (`sightline-web-ssd`) and the
//! tools' (`sightline-web-tools`: calibration, stereo, AR) each cross into JS the same way:
//! - [`copy_rgba`]: a camera frame into a buffer in WASM memory in one copy;
//! - [`named_error`], [`core_error`]: every failure as a JS `Error` with a stable `name`.

mod error;
mod frame;

pub use error::{core_error, named_error};
pub use frame::{copy_rgba, CopyError};

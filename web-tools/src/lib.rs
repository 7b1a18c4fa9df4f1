//! # sightline-web-tools: the calibration, stereo and AR-anchor screens' bindings
//!
//! A WASM module of its own, so that a walk never loads it: the engine's module
//! (`sightline-web`) is what a walk needs, and this one is loaded by the page only when the user
//! opens one of these screens. Each binding takes the page's values (pixels, metres, the
//! `deviceorientation` and WebXR shapes) and returns plain JS objects; every failure is a JS
//! `Error` with a stable `name` ([`sightline_web_edge::named_error`]), never a panic.
//!
//! - [`calibrate`]: the known-width focal length ([`Calibrator`]), a photo's EXIF focal length
//!   and the camera height;
//! - [`stereo`]: the stereo pair's colour blob and the two-shot check;
//! - [`anchor`]: the AR anchor's distance;
//! - [`words`]: those answers' lengths in the user's units and language.
#![deny(missing_docs)]

pub mod anchor;
pub mod calibrate;
pub mod stereo;
pub mod words;

pub use calibrate::{
    camera_from_35mm_equivalent, camera_height_entered, camera_height_from_body,
    camera_height_from_floor_aims, camera_in_force, Calibrator,
};

//! # Sightline core
//!
//! The pure core of Sightline, an obstacle-warning app for blind and visually impaired walkers.
//! It is given camera frames, orientation samples and time, and returns reports: obstacles with
//! distances and uncertainties, and at most one warning to speak. It never reads a clock, never
//! performs I/O and has no web dependency, so it builds and tests natively.
//!
//! Units: metres, pixels, milliseconds; degrees at the boundary and radians inside, as names say.
#![deny(missing_docs)]

pub mod calibrate;
pub mod camera;
pub mod error;
pub mod estimate;
pub mod fuse;
pub mod messages;
pub mod methods;
pub mod observe;
pub mod phrase;
pub mod pose;
pub mod priors;

pub use error::SightlineError;
/// The vector and quaternion types of the public API (poses, rays).
pub use glam;
pub mod detect;
pub mod engine;
pub mod record;
pub mod settings;
pub mod track;
pub mod vision;
pub mod warn;

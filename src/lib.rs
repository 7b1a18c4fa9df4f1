//! # Sightline core
//!
//! The pure core of Sightline, an obstacle-warning app for blind and visually impaired walkers.
//! It is given camera frames, orientation samples and time, and returns reports: obstacles with
//! distances and uncertainties, and at most one warning to speak. It never reads a clock, never
//! performs I/O and has no web dependency, so it builds and tests natively.
//!
//! Units: metres, pixels, milliseconds; degrees at the boundary and radians inside, as names say.
//!
//! ## A frame's way through the core
//!
//! [`engine::Engine::process_frame`] takes one frame through the modules in the order they are
//! listed below: [`vision`] (luma and chroma planes, blur) → [`detect`] (boxes and foot points
//! only: the ground-plane detector's runs of columns and their feet; the learned detector's
//! boxes, decoded in [`detect::ssd`] and pushed by the page) → [`observe`] (every run and box
//! measured, and the two merged), which measures with [`estimate`] over the distance
//! [`methods`] and [`fuse`]s them → [`track`] (obstacles followed across frames, confirmed) →
//! [`warn`] (at most one warning, never repeated), worded by [`phrase`]. Every stage is handed
//! the frame's [`context`] and passes on [`box_px`] boxes; under them lie the geometry of
//! [`camera`] and [`pose`] and the class sizes of [`priors`]; beside them, [`calibrate`] (the
//! user's calibrations), [`settings`] and [`messages`] (what the page checks and says),
//! [`record`] (recordings to replay) and [`error`].
#![deny(missing_docs)]

// The engine, then its stages in the order a frame meets them.
pub mod engine;
pub mod vision;
pub mod detect;
pub mod observe;
pub mod estimate;
pub mod methods;
pub mod fuse;
pub mod track;
pub mod warn;
pub mod phrase;
// What every stage stands on.
pub mod box_px;
pub mod camera;
pub mod context;
pub mod heapsort;
pub mod pose;
pub mod priors;
// Beside the walk: calibration, the page's settings and words, recordings, errors.
pub mod calibrate;
pub mod settings;
pub mod messages;
pub mod record;
pub mod error;

pub use error::SightlineError;
/// The vector and quaternion types of the public API (poses, rays).
pub use glam;

//! Obstacle detectors: from a frame (and the pose) to obstacles with distances.

use serde::Serialize;

use crate::methods::Estimate;

pub mod ground;
pub mod ssd;

/// Most obstacles reported per frame; the nearest are kept.
pub const MAX_OBSTACLES: usize = 16;

/// One obstacle found in a frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Obstacle {
    /// Its distance (horizontal, to its nearest point) with uncertainty and method.
    #[serde(flatten)]
    pub estimate: Estimate,
    /// Horizontal bearing of its centre relative to where the camera faces (degrees, positive right).
    pub bearing_deg: f64,
    /// Its box in the frame, `[x1, y1, x2, y2]` (pixels of the working frame, `y2` the foot).
    #[serde(rename = "box")]
    pub box_px: [f64; 4],
}

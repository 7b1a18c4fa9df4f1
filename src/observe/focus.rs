//! The optical cue: the focus distance refines the obstacle under the focus point.

use crate::camera::CameraModel;
use crate::detect::Obstacle;
use crate::fuse::{fuse, methods_disagree};
use crate::methods::optical::{estimate_from_focus, FocusReading, Lens};

/// Focus readings older than this are not used for a frame (milliseconds).
pub const FOCUS_STALE_MS: f64 = 1000.0;

/// The camera's latest focus reading (the optical cue, seed 002 §3.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Focus {
    /// When it was read (ms).
    pub t_ms: f64,
    /// The reading.
    pub reading: FocusReading,
}

/// The optical cue for the obstacle under the autofocus point (the image centre): its focus
/// distance, with the depth of field's uncertainty, fused into that obstacle's estimate when the
/// two agree (within three combined SDs); a focus at infinity or a stale reading changes nothing
/// — its uncertainty, not a special case, keeps it from mattering far away.
pub fn merge_focus(
    observations: &mut [Obstacle],
    focus: Option<&Focus>,
    t_ms: f64,
    camera: &CameraModel,
) {
    let Some(focus) = focus.filter(|f| (t_ms - f.t_ms).abs() <= FOCUS_STALE_MS) else {
        return;
    };
    let Ok(optical) = estimate_from_focus(&focus.reading, &Lens::PHONE) else {
        return;
    };
    let (cx, cy) = (camera.cx_px, camera.cy_px);
    let under_focus = observations
        .iter_mut()
        .filter(|o| o.box_px.contains(cx, cy))
        .min_by(|a, b| a.estimate.distance_m.total_cmp(&b.estimate.distance_m));
    if let Some(o) = under_focus {
        let both = [o.estimate, optical];
        if !methods_disagree(&both) {
            o.estimate = fuse(&both).unwrap_or(o.estimate);
        }
    }
}

//! What one frame was seen with: the one context the ground-plane detector, each detection's
//! measurement and every distance method read.

use crate::camera::CameraModel;
use crate::methods::tilt::TiltNoise;
use crate::pose::Pose;
use crate::priors::SizeTable;

/// The camera, orientation, camera height and noise of one frame, and the class sizes its
/// detections are measured with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameContext<'a> {
    /// The camera model at the frame's resolution.
    pub camera: CameraModel,
    /// The camera's orientation at the frame's time, or `None` when unknown: then no floor can
    /// be found (the ground-plane detector sees nothing), tilt does not apply, and the size
    /// methods report depths along the optical axis.
    pub pose: Option<Pose>,
    /// Camera height above the floor the objects stand on (metres).
    pub camera_height_m: f64,
    /// Uncertainties of the tilt method's inputs (the camera's height and pitch, a foot's row).
    pub tilt_noise: TiltNoise,
    /// Class size priors (built in, with the user's changes).
    pub sizes: &'a SizeTable,
}

//! Obstacle detectors: from a frame (and the pose, to find the floor) to boxes and foot points,
//! which [`crate::observe`] measures; and [`Obstacle`], what a measured one is.

use serde::Serialize;

use crate::box_px::BoxPx;
use crate::camera::CameraModel;
use crate::methods::Estimate;
use crate::pose::Pose;

pub mod colour;
pub mod ground;
pub mod ssd;

/// Most obstacles reported per frame; the nearest are kept.
pub const MAX_OBSTACLES: usize = 16;

/// Which detectors saw an obstacle, or looked for obstacles in a frame.
///
/// The ground-plane detector looks at every frame; the learned detector runs slower than the
/// camera, so it looks only at the frames its detections reach, and there only in the tiles it
/// ran ([`Looked`]). A track is missed only by a frame in which every detector that has seen it
/// looked where it is ([`crate::track`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Sources {
    /// The ground-plane detector ([`ground`]).
    pub ground: bool,
    /// The learned detector ([`ssd`]).
    pub learned: bool,
}

impl Sources {
    /// The ground-plane detector alone.
    pub const GROUND: Self = Self {
        ground: true,
        learned: false,
    };
    /// The learned detector alone.
    pub const LEARNED: Self = Self {
        ground: false,
        learned: true,
    };

    /// Both sets together.
    #[must_use]
    pub fn union(self, other: Self) -> Self {
        Self {
            ground: self.ground || other.ground,
            learned: self.learned || other.learned,
        }
    }
}

/// Where the detectors looked for obstacles in one frame.
#[derive(Debug, Clone, Copy, Default)]
pub struct Looked<'a> {
    /// True when the ground-plane detector looked (it looks at the whole frame).
    pub ground: bool,
    /// The tiles (working-frame pixels) the learned detector's new detections were looked for
    /// in; empty when none arrived for this frame.
    pub learned: &'a [ssd::Tile],
}

impl Looked<'_> {
    /// True when every detector in `sources` looked where box `b` (working-frame pixels) is,
    /// able to see it ([`ssd::tiles_see`]): only then is not finding it evidence of its absence.
    #[must_use]
    pub fn all_saw(&self, sources: Sources, b: &BoxPx) -> bool {
        (!sources.ground || self.ground) && (!sources.learned || self.learned_saw(b))
    }

    /// True when the learned detector looked where box `b` (working-frame pixels) is, able to
    /// see it ([`ssd::tiles_see`]).
    #[must_use]
    pub fn learned_saw(&self, b: &BoxPx) -> bool {
        ssd::tiles_see(self.learned, b)
    }

    /// True when the learned detector looked at the place of box `b` (working-frame pixels), at
    /// whatever scale ([`ssd::tiles_cover`]).
    #[must_use]
    pub fn learned_covered(&self, b: &BoxPx) -> bool {
        ssd::tiles_cover(self.learned, b)
    }
}

/// One obstacle found in a frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Obstacle {
    /// Its distance (horizontal, to its nearest point) with uncertainty and method.
    #[serde(flatten)]
    pub estimate: Estimate,
    /// Horizontal bearing of its foot's centre relative to where the camera faces (degrees,
    /// positive right).
    pub bearing_deg: f64,
    /// Sideways offsets of its left and right edges from the line the camera faces along, at
    /// its distance (metres, positive right): what says whether it is in the walker's path.
    pub lateral_m: [f64; 2],
    /// Its box in the frame (pixels of the working frame; its bottom is the foot).
    #[serde(rename = "box")]
    pub box_px: BoxPx,
    /// The detector's class label, when a learned detector saw it.
    pub label: Option<&'static str>,
    /// True when the methods behind its distance contradict each other (see
    /// [`crate::fuse::methods_disagree`]): flagged, not averaged blindly.
    pub methods_disagree: bool,
    /// Which detectors saw it.
    #[serde(skip)]
    pub sources: Sources,
}

impl Obstacle {
    /// An obstacle at `estimate`'s distance seen in `box_px`: bearing from the centre of the
    /// box's bottom edge, lateral offsets from its bottom corners, through the camera and pose;
    /// seen by the ground-plane detector (another detector sets [`Obstacle::sources`]). `None`
    /// when a bearing is not finite.
    #[must_use]
    pub fn from_box(
        estimate: Estimate,
        box_px: BoxPx,
        camera: &CameraModel,
        pose: &Pose,
        label: Option<&'static str>,
    ) -> Option<Self> {
        let bearing_at = |x: f64| pose.bearing_rad(camera.ray(x, box_px.bottom));
        let centre = bearing_at(box_px.centre_x());
        let (left, right) = (bearing_at(box_px.left), bearing_at(box_px.right));
        let d = estimate.distance_m;
        let lateral_m = [d * left.sin(), d * right.sin()];
        (centre.is_finite() && lateral_m.iter().all(|l| l.is_finite())).then_some(Self {
            estimate,
            bearing_deg: centre.to_degrees(),
            lateral_m,
            box_px,
            label,
            methods_disagree: false,
            sources: Sources::GROUND,
        })
    }
}

//! One frame's observations: the ground-plane detector's obstacles merged with the learned
//! detector's boxes, each with every distance method that applies, fused.
//!
//! 1. Each fresh detection with a size prior gets tilt (from its foot), pinhole (from its
//!    height and the class height) and their fusion (`estimate`). A box touching the frame's
//!    bottom edge has its foot out of view: its height is cut, so pinhole does not apply, and the
//!    bottom row's floor distance is an upper bound — kept as the tilt estimate, as for the
//!    ground-plane detector.
//! 2. A ground-plane obstacle overlapping a detection (most of the narrower one's columns, and a
//!    consistent distance) is the same object: its tilt and the detection's pinhole are fused, and
//!    it takes the detection's label and box. Two tilt estimates of one foot are not both fused:
//!    they are one measurement.
//! 3. Other detections become obstacles of their own (people and cars far away, beyond the
//!    ground-plane detector's reach).

use serde::Serialize;

use crate::camera::CameraModel;
use crate::detect::ssd::Detection;
use crate::detect::{Obstacle, MAX_OBSTACLES};
use crate::estimate::{estimate_box, MonoSetup, SizeAxis};
use crate::fuse::fuse;
use crate::methods::tilt::TiltNoise;
use crate::methods::Estimate;
use crate::pose::Pose;
use crate::priors::built_in;

/// Most detections kept from one run of the learned detector.
pub const MAX_DETECTIONS: usize = 64;
/// Detections older than this are not used for a frame (milliseconds): the detector runs slower
/// than the camera, and the tracker bridges the gaps.
pub const DETECTIONS_STALE_MS: f64 = 600.0;
/// SD of a detected box edge (pixels of the working frame).
const BOX_EDGE_SIGMA_PX: f64 = 2.0;
/// Share of the narrower box's columns two boxes must share to be one object.
const SAME_OBJECT_OVERLAP: f64 = 0.5;

/// The latest detections of the learned detector, in working-frame pixels.
#[derive(Debug, Clone, Serialize)]
pub struct Detections {
    /// Time of the frame they were found in (ms).
    pub t_ms: f64,
    /// The detections (at most [`MAX_DETECTIONS`]).
    pub items: Vec<Detection>,
}

impl Default for Detections {
    fn default() -> Self {
        Self {
            t_ms: f64::NEG_INFINITY,
            items: Vec::with_capacity(MAX_DETECTIONS),
        }
    }
}

impl Detections {
    /// Replaces the detections with those of the frame at `t_ms`, keeping the best-scoring
    /// [`MAX_DETECTIONS`] and dropping boxes that are not finite or not inside `width × height`.
    pub fn set(&mut self, t_ms: f64, detections: &[Detection], width: f64, height: f64) {
        self.t_ms = t_ms;
        self.items.clear();
        let valid = |d: &&Detection| {
            let [x1, y1, x2, y2] = d.box_px;
            d.score.is_finite()
                && x1.is_finite()
                && y1.is_finite()
                && x2.is_finite()
                && y2.is_finite()
                && x1 < x2
                && y1 < y2
                && x2 > 0.0
                && y2 > 0.0
                && x1 < width
                && y1 < height
        };
        for d in detections.iter().filter(valid).take(MAX_DETECTIONS) {
            let [x1, y1, x2, y2] = d.box_px;
            self.items.push(Detection {
                box_px: [x1.max(0.0), y1.max(0.0), x2.min(width), y2.min(height)],
                ..*d
            });
        }
    }
}

/// The camera, pose and noise one frame's observations are made with.
#[derive(Debug, Clone, Copy)]
pub struct FrameSetup<'a> {
    /// The camera at the working resolution.
    pub camera: &'a CameraModel,
    /// The pose at the frame's time.
    pub pose: &'a Pose,
    /// Camera height (metres).
    pub camera_height_m: f64,
    /// Noise of the tilt inputs.
    pub noise: &'a TiltNoise,
}

/// Step 1: a detection as an obstacle with its methods fused, or `None` for a class without a
/// size prior or a box no method can measure.
fn obstacle_of_detection(
    d: &Detection,
    setup: &FrameSetup<'_>,
) -> Option<(Obstacle, Option<Estimate>)> {
    let prior = built_in(d.label)?;
    let mono = MonoSetup {
        camera: *setup.camera,
        pose: Some(*setup.pose),
        camera_height_m: setup.camera_height_m,
        tilt_noise: *setup.noise,
        box_sigma_px: BOX_EDGE_SIGMA_PX,
        axis: SizeAxis::Height,
    };
    let estimates = estimate_box(&mono, &d.box_px, Some(&prior), None);
    let cut_off = d.box_px[3] >= f64::from(setup.camera.height_px) - 1.0;
    let (estimate, pinhole) = if cut_off {
        (estimates.tilt.ok()?, None)
    } else {
        (estimates.fused?, estimates.pinhole.ok())
    };
    let obstacle = Obstacle::from_box(estimate, d.box_px, setup.camera, setup.pose, Some(d.label))?;
    Some((obstacle, pinhole))
}

/// Share of the narrower of two boxes' column ranges that they share.
fn column_overlap(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    let shared = (a[2].min(b[2]) - a[0].max(b[0])).max(0.0);
    let narrower = (a[2] - a[0]).min(b[2] - b[0]);
    if narrower > 0.0 {
        shared / narrower
    } else {
        0.0
    }
}

/// Steps 2–3: merges `detections` into `observations` (the ground-plane obstacles), keeping at
/// most [`MAX_OBSTACLES`].
pub fn merge_detections(
    observations: &mut Vec<Obstacle>,
    detections: &Detections,
    t_ms: f64,
    setup: &FrameSetup<'_>,
) {
    if (t_ms - detections.t_ms).abs() > DETECTIONS_STALE_MS {
        return;
    }
    for d in &detections.items {
        let Some((seen, pinhole)) = obstacle_of_detection(d, setup) else {
            continue;
        };
        let same = observations.iter().position(|o| {
            let sigma = o.estimate.sigma_m.hypot(seen.estimate.sigma_m);
            o.label.is_none()
                && column_overlap(&o.box_px, &seen.box_px) >= SAME_OBJECT_OVERLAP
                && (o.estimate.distance_m - seen.estimate.distance_m).abs() <= 3.0 * sigma + 0.3
        });
        match same {
            Some(i) => {
                let ground = &mut observations[i];
                let merged = pinhole.map_or(Some(ground.estimate), |p| fuse(&[ground.estimate, p]));
                ground.estimate = merged.unwrap_or(ground.estimate);
                ground.label = seen.label;
            }
            None if observations.len() < MAX_OBSTACLES => observations.push(seen),
            None => {}
        }
    }
}

//! Every monocular method on one detected or labelled box: tilt from its foot, pinhole and
//! Rule of 57 from its extent and the class's size, DisNet, and their fusion.
//!
//! The pinhole and Rule of 57 distances are depths of the object's face (along the optical
//! axis); they are turned into horizontal distances along the ray through the box's foot point,
//! like the tilt method's, so that every method answers the same question (without a pose they
//! stay depths).
//!
//! The fusion takes tilt, pinhole and DisNet. Rule of 57 is left out: on an image extent it is
//! the pinhole method restated (the same rows, the same size prior; the two differ by under
//! 0.1 % for boxes of a few degrees), and counting it again would halve the apparent variance of
//! one measurement.

use crate::box_px::BoxPx;
use crate::camera::CameraModel;
use crate::context::FrameContext;
use crate::fuse::{fuse, methods_disagree};
use crate::methods::disnet::{features, DisNet};
use crate::methods::tilt::estimate_at_pixel;
use crate::methods::{pinhole, rule57, Estimate, Method, MethodResult, NotApplicable};
use crate::priors::SizePrior;

/// Which side of the object the size prior and the box extent measure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SizeAxis {
    /// The vertical extent and the class height (upright objects: people, cars).
    Height,
    /// The horizontal extent and the class width (signs, wide flat objects).
    Width,
}

/// How a box is read: which of its extents the class size applies to, and how sharp its edges
/// are.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxReading {
    /// Which extent the size prior applies to.
    pub axis: SizeAxis,
    /// SD of a box edge (pixels); an extent has `√2` times it.
    pub edge_sigma_px: f64,
}

/// Every method's answer for one box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxEstimates {
    /// Tilt / ground plane from the box's foot (bottom centre).
    pub tilt: MethodResult,
    /// Rule of 57 from the box's angular extent and the class size.
    pub rule57: MethodResult,
    /// Pinhole known size from the box's extent.
    pub pinhole: MethodResult,
    /// DisNet, where a model is given.
    pub disnet: MethodResult,
    /// Inverse-variance fusion of tilt, pinhole and DisNet, where any applied.
    pub fused: Option<Estimate>,
    /// True when the fused methods contradict each other.
    pub disagree: bool,
}

/// The methods the evaluation reports, in its order.
pub const EVAL_METHODS: [Method; 5] = [
    Method::Tilt,
    Method::Rule57,
    Method::Pinhole,
    Method::Disnet,
    Method::Fused,
];

impl BoxEstimates {
    /// The estimates of an object no detector box stands for: no method applies.
    #[must_use]
    pub fn not_seen() -> Self {
        let none = Err(NotApplicable::NoMatch);
        Self {
            tilt: none,
            rule57: none,
            pinhole: none,
            disnet: none,
            fused: None,
            disagree: false,
        }
    }

    /// The estimate of `method`, if it applied (`None` too for a method not run on boxes).
    #[must_use]
    pub fn get(&self, method: Method) -> Option<Estimate> {
        match method {
            Method::Tilt => self.tilt.ok(),
            Method::Rule57 => self.rule57.ok(),
            Method::Pinhole => self.pinhole.ok(),
            Method::Disnet => self.disnet.ok(),
            Method::Fused => self.fused,
            _ => None,
        }
    }
}

/// The horizontal distance of the point at depth `depth_m` on the ray through pixel
/// `(u_px, v_px)`, the uncertainty scaled alike. Without a pose the horizontal is unknown and
/// the depth is returned as it is.
fn horizontal(ctx: &FrameContext<'_>, e: Estimate, u_px: f64, v_px: f64) -> MethodResult {
    let Some(pose) = ctx.pose else {
        return Ok(e);
    };
    let factor = pose
        .to_world(ctx.camera.ray(u_px, v_px))
        .truncate()
        .length();
    crate::methods::estimate(e.distance_m * factor, e.sigma_m * factor, e.method)
        .map(|h| h.sharing_size_prior(e.size_prior_share))
}

/// Fills the unused slots of the fixed-size list handed to the fusion (never read).
const PLACEHOLDER: Estimate = Estimate {
    distance_m: f64::NAN,
    sigma_m: f64::NAN,
    method: Method::Fused,
    size_prior_share: 0.0,
};

/// The box's extent along the prior's axis (pixels) and the prior's size and SD (metres).
fn extent_and_size(axis: SizeAxis, b: &BoxPx, prior: &SizePrior) -> (f64, f64, f64) {
    match axis {
        SizeAxis::Height => (b.height(), prior.height_m, prior.height_sigma_m),
        SizeAxis::Width => (b.width(), prior.width_m, prior.width_sigma_m),
    }
}

/// DisNet's estimate with its uncertainty widened to at least the class's size spread: it sees
/// the class's mean size only, so it cannot know one object's distance better than the spread
/// of that class's sizes allows (`σ = D·√(σ_model² + (σ_S/S)²)`, relative SDs).
fn with_class_spread(axis: SizeAxis, prior: &SizePrior, e: Estimate) -> Estimate {
    let (size, size_sigma) = match axis {
        SizeAxis::Height => (prior.height_m, prior.height_sigma_m),
        SizeAxis::Width => (prior.width_m, prior.width_sigma_m),
    };
    Estimate {
        sigma_m: e.sigma_m.hypot(e.distance_m * size_sigma / size),
        ..e
    }
    .sharing_size_prior(size_sigma / size)
}

/// Rule of 57 on the box's angular extent.
fn rule57_of_box(
    camera: &CameraModel,
    reading: &BoxReading,
    b: &BoxPx,
    prior: &SizePrior,
) -> MethodResult {
    let (_, size, size_sigma) = extent_and_size(reading.axis, b, prior);
    let angle = match reading.axis {
        SizeAxis::Height => rule57::angle_from_rows(camera, b.top, b.bottom),
        SizeAxis::Width => rule57::angle_from_columns(camera, b.left, b.right),
    };
    let angle_sigma = std::f64::consts::SQRT_2 * reading.edge_sigma_px / camera.focal_px;
    rule57::estimate_exact(size, size_sigma, angle, angle_sigma)
}

/// Every method on box `b` of the frame `ctx`, read as `reading`, of a class of size `prior`
/// (`None`: a class without a prior, so only tilt applies), with `disnet` where a model is
/// loaded.
pub fn estimate_box(
    ctx: &FrameContext<'_>,
    reading: &BoxReading,
    b: &BoxPx,
    prior: Option<&SizePrior>,
    disnet: Option<&mut DisNet>,
) -> BoxEstimates {
    let (u_foot, v_foot) = (b.centre_x(), b.bottom);
    let tilt = ctx
        .pose
        .as_ref()
        .map_or(Err(NotApplicable::NoPose), |pose| {
            estimate_at_pixel(
                &ctx.camera,
                pose,
                ctx.camera_height_m,
                &ctx.tilt_noise,
                u_foot,
                v_foot,
            )
        });
    let sized =
        |f: &dyn Fn(&SizePrior) -> MethodResult| prior.map_or(Err(NotApplicable::NoKnownSize), f);
    let pinhole = sized(&|p| {
        let (extent, size, size_sigma) = extent_and_size(reading.axis, b, p);
        let sigma_px = std::f64::consts::SQRT_2 * reading.edge_sigma_px;
        let depth = pinhole::estimate_known_size(&ctx.camera, size, size_sigma, extent, sigma_px)?;
        horizontal(ctx, depth, u_foot, v_foot)
    });
    let rule57 = sized(&|p| {
        let depth = rule57_of_box(&ctx.camera, reading, b, p)?;
        horizontal(ctx, depth, u_foot, v_foot)
    });
    let disnet = match (prior, disnet) {
        (Some(p), Some(net)) => features(b.width(), b.height(), ctx.camera.focal_px, p)
            .and_then(|v| net.estimate(&v))
            .map(|e| with_class_spread(reading.axis, p, e)),
        (None, _) => Err(NotApplicable::NoKnownSize),
        (Some(_), None) => Err(NotApplicable::Unsupported),
    };
    // The estimates that applied, in this order, gathered without allocating.
    let mut estimates = [PLACEHOLDER; 3];
    let mut count = 0;
    for e in [tilt, pinhole, disnet].into_iter().flatten() {
        estimates[count] = e;
        count += 1;
    }
    BoxEstimates {
        tilt,
        rule57,
        pinhole,
        disnet,
        fused: fuse(&estimates[..count]),
        disagree: methods_disagree(&estimates[..count]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::CameraIntrinsics;
    use crate::methods::tilt::TiltNoise;
    use crate::pose::Pose;
    use crate::priors::{built_in, BUILT_IN_SIZES};

    const READING: BoxReading = BoxReading {
        axis: SizeAxis::Height,
        edge_sigma_px: 1.0,
    };

    fn setup(pose: Option<Pose>) -> FrameContext<'static> {
        let camera = CameraModel::new(
            &CameraIntrinsics::from_focal_px(720.0, 1240, 376, true).unwrap(),
            1240,
            376,
        )
        .unwrap();
        FrameContext {
            camera,
            pose,
            camera_height_m: 1.65,
            tilt_noise: TiltNoise {
                pitch_sigma_rad: 0.5f64.to_radians(),
                height_sigma_m: 0.1,
                row_sigma_px: 1.0,
            },
            sizes: &BUILT_IN_SIZES,
        }
    }

    /// The box of a person of the prior's height standing `z` m ahead and `x` m right.
    fn person_box(s: &FrameContext<'_>, x: f64, z: f64) -> BoxPx {
        let c = &s.camera;
        let u = c.cx_px + c.focal_px * x / z;
        let foot = c.cy_px + c.focal_px * 1.65 / z;
        let head = c.cy_px + c.focal_px * (1.65 - 1.70) / z;
        BoxPx::new(u - 20.0, head, u + 20.0, foot)
    }

    #[test]
    fn all_methods_agree_on_an_ideal_box() {
        let s = setup(Some(Pose::from_pitch_roll(0.0, 0.0)));
        let person = built_in("Person").unwrap();
        let truth = 12f64.hypot(3.0);
        let e = estimate_box(
            &s,
            &READING,
            &person_box(&s, 3.0, 12.0),
            Some(&person),
            None,
        );
        for r in [e.tilt, e.pinhole] {
            let d = r.unwrap().distance_m;
            assert!((d - truth).abs() / truth < 1e-9, "{d} vs {truth}");
        }
        // The exact Rule of 57 assumes the object centred on the line of sight: 0.4 % off here.
        let d = e.rule57.unwrap().distance_m;
        assert!((d - truth).abs() / truth < 5e-3, "{d} vs {truth}");
        assert_eq!(e.disnet, Err(NotApplicable::Unsupported));
        let fused = e.fused.unwrap();
        assert!((fused.distance_m - truth).abs() / truth < 2e-3);
        assert!(fused.sigma_m < e.pinhole.unwrap().sigma_m);
        assert_eq!(e.get(Method::Fused), e.fused);
        assert_eq!(e.get(Method::Stereo), None);
    }

    #[test]
    fn without_pose_or_prior_the_methods_say_why() {
        let s = setup(None);
        let b = person_box(&setup(None), 0.0, 8.0);
        let e = estimate_box(&s, &READING, &b, None, None);
        assert_eq!(e.tilt, Err(NotApplicable::NoPose));
        assert_eq!(e.pinhole, Err(NotApplicable::NoKnownSize));
        assert!(e.fused.is_none());
        // No pose: the depth along the optical axis.
        let person = built_in("Person").unwrap();
        let d = estimate_box(&s, &READING, &b, Some(&person), None)
            .pinhole
            .unwrap()
            .distance_m;
        assert!((d - 8.0).abs() < 0.02, "{d}");
    }
}

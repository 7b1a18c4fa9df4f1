//! Step 2: the ground-plane detector's runs of columns measured by the tilt method.

use crate::context::FrameContext;
use crate::detect::ground::{nearest_fifth, FootRun, GroundPlaneDetector};
use crate::detect::Obstacle;
use crate::methods::tilt::estimate_at_pixel;
use crate::methods::{Estimate, Method};

/// Measures the ground-plane detector's runs, with the one buffer it needs.
#[derive(Debug, Clone, Default)]
pub struct GroundMeasure {
    /// The tilt distances of one run's columns (metres).
    distances: Vec<f64>,
}

impl GroundMeasure {
    /// A measure for frames `width` pixels wide (nothing is allocated per frame).
    #[must_use]
    pub fn new(width: usize) -> Self {
        Self {
            distances: Vec::with_capacity(width),
        }
    }

    /// Each of `runs`, found by `detector` in the frame of `ctx`, as an obstacle, in their order,
    /// into `out` (cleared first): each column's foot measured by tilt, the run's distance the
    /// 20th percentile of its columns' (its nearest part), its SD their mean; its bearing and
    /// lateral offsets from its box. Without a pose nothing can be measured.
    pub fn measure(
        &mut self,
        runs: &[FootRun],
        detector: &GroundPlaneDetector,
        ctx: &FrameContext<'_>,
        out: &mut Vec<Obstacle>,
    ) {
        out.clear();
        let Some(pose) = ctx.pose.as_ref() else {
            return;
        };
        for run in runs {
            self.distances.clear();
            let mut sigma_sum = 0.0;
            for x in run.start..run.end {
                let Some(foot) = detector.foot_row(x) else {
                    continue;
                };
                let tilt = estimate_at_pixel(
                    &ctx.camera,
                    pose,
                    ctx.camera_height_m,
                    &ctx.tilt_noise,
                    x as f64 + 0.5,
                    foot as f64 + 1.0,
                );
                if let Ok(e) = tilt {
                    self.distances.push(e.distance_m);
                    sigma_sum += e.sigma_m;
                }
            }
            let n = self.distances.len();
            if n == 0 {
                continue;
            }
            let estimate = Estimate {
                distance_m: nearest_fifth(&mut self.distances),
                sigma_m: sigma_sum / n as f64,
                method: Method::Tilt,
                size_prior_share: 0.0,
            };
            if let Some(o) = Obstacle::from_box(estimate, run.box_px, &ctx.camera, pose, None) {
                out.push(o);
            }
        }
    }
}

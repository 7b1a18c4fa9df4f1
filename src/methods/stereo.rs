//! Stereo disparity (seeds 000 and 003, REFERENCE.md §4) on a rectified pair.
//!
//! Depth from disparity `d = xL − xR` (pixels): `Z = B·f/(d + doffs)`, `B` the baseline
//! (metres), `f` the focal length (pixels), `doffs` the difference of the two principal points'
//! columns (`cx_right − cx_left`, pixels; Middlebury's `doffs`, 0 for identical cameras). The
//! uncertainty comes from the disparity noise: `σ_Z = Z²·σ_d/(B·f)`.
//!
//! Three ways to the disparity of an object:
//! - seed 000: the shift of its bounding-box centre between the two views, from a detector's two
//!   boxes ([`box_centre_disparity`]) or, with the box known in the left view only, from matching
//!   the whole box along the row ([`estimate_region_shift`]);
//! - seed 003: the depths `Z_i` of many matched points inside the object, averaged
//!   (`D_EST = (1/N)·Σ Z_i`, [`estimate_region_points`]), each point matched by NCC with
//!   sub-pixel refinement and a left–right check, outliers dropped;
//! - seed 003's colour object: an HSV blob cleaned by erosion then dilation, its centroid from
//!   moments in both views ([`estimate_colour_blob`]).
//!
//! `distance_m` of a stereo [`Estimate`] is the depth `Z` along the optical axis; for a level
//! camera and an object near the image centre it is the horizontal distance.

pub mod pixel_constant;
pub mod two_shot;

use crate::error::{check_range, SightlineError};
use crate::heapsort::sort_by_key_f64;
use crate::methods::{estimate, Estimate, Method, MethodResult, NotApplicable};
use crate::vision::hsv::{mask_from_rgba, HsvRange};
use crate::vision::moments::Moments;
use crate::vision::morph::open_in_place;
use crate::vision::stereo_match::{best_shift, match_point, Direction, MatchParams, Rect};
use crate::vision::Plane;

/// Default SD of one disparity measurement (pixels): NCC's sub-pixel refinement on a textured
/// window is good to a few tenths of a pixel.
pub const DEFAULT_DISPARITY_SIGMA_PX: f64 = 0.3;
/// Fewest matched points for a region estimate.
const MIN_POINTS: usize = 5;
/// Points whose disparity lies farther than this many robust SDs from the median are outliers.
const OUTLIER_SDS: f64 = 3.0;
/// Floor of the outlier window (pixels), so that a nearly flat region keeps its sub-pixel spread.
const OUTLIER_FLOOR_PX: f64 = 1.0;

/// A rectified stereo pair's geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StereoRig {
    /// Focal length of the rectified views (pixels).
    pub focal_px: f64,
    /// Distance between the two camera centres (metres).
    pub baseline_m: f64,
    /// `cx_right − cx_left` (pixels): added to every disparity before dividing.
    pub doffs_px: f64,
    /// SD of one disparity measurement (pixels).
    pub disparity_sigma_px: f64,
}

impl StereoRig {
    /// A rig with the default disparity noise ([`DEFAULT_DISPARITY_SIGMA_PX`]).
    ///
    /// # Errors
    /// [`SightlineError::InvalidConfig`] for a focal length or baseline that is not finite and
    /// positive, or a `doffs` beyond ±10 000 px.
    pub fn new(focal_px: f64, baseline_m: f64, doffs_px: f64) -> Result<Self, SightlineError> {
        Ok(Self {
            focal_px: check_range(
                "focal_px",
                focal_px,
                1e-3,
                1e6,
                "a focal length in pixels > 0",
            )?,
            baseline_m: check_range(
                "baseline_m",
                baseline_m,
                1e-4,
                1e3,
                "a baseline in metres > 0",
            )?,
            doffs_px: check_range(
                "doffs_px",
                doffs_px,
                -1e4,
                1e4,
                "a principal-point offset in pixels",
            )?,
            disparity_sigma_px: DEFAULT_DISPARITY_SIGMA_PX,
        })
    }

    /// `Z = B·f/(d + doffs)` with `σ_Z = Z²·σ_d/(B·f)` for a disparity `disparity_px` of SD
    /// `disparity_sigma_px` (pixels).
    ///
    /// Returns [`NotApplicable::BeyondRange`] when `d + doffs ≤ 0` (at or beyond infinity) or the
    /// depth exceeds the methods' range, [`NotApplicable::InvalidInput`] for non-finite input.
    pub fn estimate_with_sigma(&self, disparity_px: f64, disparity_sigma_px: f64) -> MethodResult {
        if !disparity_px.is_finite() || !disparity_sigma_px.is_finite() {
            return Err(NotApplicable::InvalidInput);
        }
        let total = disparity_px + self.doffs_px;
        if total <= 0.0 {
            return Err(NotApplicable::BeyondRange);
        }
        let bf = self.baseline_m * self.focal_px;
        let z = bf / total;
        estimate(z, z * z * disparity_sigma_px.abs() / bf, Method::Stereo)
    }

    /// [`StereoRig::estimate_with_sigma`] with the rig's disparity noise.
    pub fn estimate(&self, disparity_px: f64) -> MethodResult {
        self.estimate_with_sigma(disparity_px, self.disparity_sigma_px)
    }
}

/// Seed 000, eq. 1: the disparity of an object from its boxes `[x1, y1, x2, y2]` (pixels) in the
/// left and right views, `d = xL − xR` of the box centres.
#[must_use]
pub fn box_centre_disparity(left_box: [f64; 4], right_box: [f64; 4]) -> f64 {
    (left_box[0] + left_box[2]) / 2.0 - (right_box[0] + right_box[2]) / 2.0
}

/// A region's stereo estimate and how it was reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegionEstimate {
    /// The region's disparity (pixels): the mean of the points kept, or the region's shift.
    pub disparity_px: f64,
    /// Its depth with uncertainty.
    pub estimate: Estimate,
    /// Points whose disparity was kept (1 for a whole-region shift).
    pub points_used: usize,
}

/// Seed 000 with the box known in the left view only: the right box is where the whole region
/// matches best along the row (NCC, sub-pixel); its centre shift is the disparity.
///
/// # Errors
/// [`NotApplicable::NoMatch`] when the region is flat, leaves the image or matches nowhere
/// above `params.min_ncc`; otherwise as [`StereoRig::estimate`].
pub fn estimate_region_shift(
    rig: &StereoRig,
    left: &Plane,
    right: &Plane,
    region: &Rect,
    params: &MatchParams,
) -> Result<RegionEstimate, NotApplicable> {
    let m = best_shift(left, right, region, params, Direction::LeftToRight)
        .ok_or(NotApplicable::NoMatch)?;
    Ok(RegionEstimate {
        disparity_px: m.disparity_px,
        estimate: rig.estimate(m.disparity_px)?,
        points_used: 1,
    })
}

/// Seed 003, eq. 5: `D_EST = (1/N)·Σ B·f/(d_i + doffs)` over the points of `region` (every
/// `step`-th column and row) whose match passes the left–right check and lies within
/// [`OUTLIER_SDS`] robust SDs of the median disparity. `disparities` is caller-owned scratch
/// (reused; it grows once to the number of points).
///
/// The uncertainty takes the disparity's SD as `√(s²/N + σ_rig²)`, `s` the spread of the points
/// kept: averaging beats down the matching noise but not a calibration error.
///
/// # Errors
/// [`NotApplicable::NoMatch`] when fewer than 5 points match; [`NotApplicable::InvalidInput`]
/// for a zero `step`; otherwise as [`StereoRig::estimate`].
pub fn estimate_region_points(
    rig: &StereoRig,
    left: &Plane,
    right: &Plane,
    region: &Rect,
    params: &MatchParams,
    step: usize,
    disparities: &mut Vec<f64>,
) -> Result<RegionEstimate, NotApplicable> {
    if step == 0 {
        return Err(NotApplicable::InvalidInput);
    }
    // 1. Match every sampled point.
    disparities.clear();
    for y in (region.y0..=region.y1).step_by(step) {
        for x in (region.x0..=region.x1).step_by(step) {
            if let Some(m) = match_point(left, right, x, y, params) {
                disparities.push(m.disparity_px);
            }
        }
    }
    // 2. Drop outliers around the median.
    keep_inliers(disparities);
    if disparities.len() < MIN_POINTS {
        return Err(NotApplicable::NoMatch);
    }
    // 3. Average the depths (seed 003) and the disparities (for the report).
    let n = disparities.len() as f64;
    let mean_d = disparities.iter().sum::<f64>() / n;
    let spread = (disparities
        .iter()
        .map(|d| (d - mean_d).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    let mut depth_sum = 0.0;
    for &d in disparities.iter() {
        depth_sum += rig.estimate(d)?.distance_m;
    }
    let mean_z = depth_sum / n;
    let sigma_d = (spread * spread / n + rig.disparity_sigma_px.powi(2)).sqrt();
    let bf = rig.baseline_m * rig.focal_px;
    Ok(RegionEstimate {
        disparity_px: mean_d,
        estimate: estimate(mean_z, mean_z * mean_z * sigma_d / bf, Method::Stereo)?,
        points_used: disparities.len(),
    })
}

/// Lowest NCC accepted for a whole-region match in [`estimate_region`]: a region has many
/// more pixels than a point's window, so a lower correlation is as unlikely by chance.
const REGION_MIN_NCC: f64 = 0.3;

/// Most points [`estimate_region`] matches in one region: larger regions are sampled on a
/// coarser grid.
pub const MAX_REGION_POINTS: usize = 1024;

/// A region's depth: seed 003's matched points ([`estimate_region_points`], on a grid of at most
/// [`MAX_REGION_POINTS`]) where enough of them match, else seed 000's whole-region shift
/// ([`estimate_region_shift`]), which needs less texture per pixel.
///
/// # Errors
/// As [`estimate_region_shift`] when neither way finds a match.
pub fn estimate_region(
    rig: &StereoRig,
    left: &Plane,
    right: &Plane,
    region: &Rect,
    params: &MatchParams,
    disparities: &mut Vec<f64>,
) -> Result<RegionEstimate, NotApplicable> {
    let step = (region.area() as f64 / MAX_REGION_POINTS as f64)
        .sqrt()
        .ceil()
        .max(1.0) as usize;
    match estimate_region_points(rig, left, right, region, params, step, disparities) {
        Err(NotApplicable::NoMatch) => {
            let whole = MatchParams {
                min_ncc: params.min_ncc.min(REGION_MIN_NCC),
                ..*params
            };
            estimate_region_shift(rig, left, right, region, &whole)
        }
        other => other,
    }
}

/// Keeps the values within `OUTLIER_SDS` robust SDs (1.4826 × MAD, at least
/// `OUTLIER_FLOOR_PX / OUTLIER_SDS`) of the median, in their sorted order.
fn keep_inliers(values: &mut Vec<f64>) {
    if values.is_empty() {
        return;
    }
    sort_by_key_f64(values, |&v| v);
    let median = values[values.len() / 2];
    let mut deviations: Vec<f64> = values.iter().map(|v| (v - median).abs()).collect();
    sort_by_key_f64(&mut deviations, |&v| v);
    let mad = deviations[deviations.len() / 2];
    let window = (OUTLIER_SDS * 1.4826 * mad).max(OUTLIER_FLOOR_PX);
    values.retain(|v| (v - median).abs() <= window);
}

/// Scratch planes for [`estimate_colour_blob`], allocated once per frame size.
#[derive(Debug, Clone)]
pub struct BlobScratch {
    mask: Plane,
    tmp: Plane,
}

impl BlobScratch {
    /// Scratch for `width × height` frames.
    #[must_use]
    pub fn new(width: usize, height: usize) -> Self {
        Self {
            mask: Plane::new(width, height),
            tmp: Plane::new(width, height),
        }
    }

    /// The centroid of the `range`-coloured pixels of an RGBA frame after one erosion and one
    /// dilation, or `None` when none are left.
    fn centroid(
        &mut self,
        rgba: &[u8],
        range: &HsvRange,
    ) -> Result<Option<(f64, f64)>, SightlineError> {
        mask_from_rgba(rgba, range, &mut self.mask)?;
        open_in_place(&mut self.mask, &mut self.tmp, 1)?;
        Ok(Moments::of_mask(&self.mask).centroid())
    }
}

/// Seed 003's coloured object: HSV threshold → erosion then dilation → moments centroid in each
/// RGBA view; the centroids' column difference is the disparity.
///
/// # Errors
/// [`SightlineError::FrameSizeMismatch`] when a frame does not match the scratch's size. The
/// inner result is [`NotApplicable::NoMatch`] when the colour is absent from either view.
pub fn estimate_colour_blob(
    rig: &StereoRig,
    left_rgba: &[u8],
    right_rgba: &[u8],
    range: &HsvRange,
    scratch: &mut BlobScratch,
) -> Result<MethodResult, SightlineError> {
    let left = scratch.centroid(left_rgba, range)?;
    let right = scratch.centroid(right_rgba, range)?;
    Ok(match (left, right) {
        (Some((xl, _)), Some((xr, _))) => rig.estimate(xl - xr),
        _ => Err(NotApplicable::NoMatch),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vision::stereo_match::tests::pair;

    fn rig() -> StereoRig {
        StereoRig::new(1000.0, 0.1, 0.0).unwrap()
    }

    #[test]
    fn depth_and_uncertainty_from_disparity() {
        let e = rig().estimate_with_sigma(50.0, 0.5).unwrap();
        assert!((e.distance_m - 2.0).abs() < 1e-12);
        // σ_Z = Z²·σ_d/(B·f) = 4 · 0.5 / 100.
        assert!((e.sigma_m - 0.02).abs() < 1e-12);
        // Middlebury Adirondack, region (0.25, 0.25): d = 13.165, doffs = 53.271 → 2753.8 mm.
        let adirondack = StereoRig::new(1038.018, 0.176_252, 53.271).unwrap();
        let z = adirondack.estimate(13.165).unwrap().distance_m;
        assert!((z - 2.7538).abs() < 5e-4, "{z}");
        // Without doffs the same disparity reads 13.9 m.
        assert!(rig().estimate(-1.0).is_err());
        assert_eq!(rig().estimate(0.0), Err(NotApplicable::BeyondRange));
        assert_eq!(rig().estimate(f64::NAN), Err(NotApplicable::InvalidInput));
        assert!(StereoRig::new(1000.0, 0.0, 0.0).is_err());
    }

    #[test]
    fn box_centres_give_the_disparity() {
        assert_eq!(
            box_centre_disparity([100.0, 0.0, 140.0, 50.0], [80.0, 2.0, 116.0, 49.0]),
            22.0
        );
    }

    #[test]
    fn region_by_points_and_by_shift_agree_with_the_truth() {
        let (left, right) = pair(240, 80, 25.0);
        let region = Rect {
            x0: 120,
            y0: 30,
            x1: 150,
            y1: 50,
        };
        let params = MatchParams::default();
        let mut buf = Vec::new();
        let by_points =
            estimate_region_points(&rig(), &left, &right, &region, &params, 2, &mut buf).unwrap();
        assert!((by_points.disparity_px - 25.0).abs() < 0.1);
        assert!((by_points.estimate.distance_m - 4.0).abs() < 0.02);
        assert!(by_points.points_used > 50);
        let by_shift = estimate_region_shift(&rig(), &left, &right, &region, &params).unwrap();
        assert!((by_shift.disparity_px - 25.0).abs() < 0.1);
        assert!(by_shift.estimate.sigma_m > by_points.estimate.sigma_m * 0.99);
        let both = estimate_region(&rig(), &left, &right, &region, &params, &mut buf).unwrap();
        assert_eq!(both.points_used, region.area());
        assert!((both.disparity_px - 25.0).abs() < 0.1);
        let flat = Plane::new(240, 80);
        assert_eq!(
            estimate_region_points(&rig(), &flat, &flat, &region, &params, 2, &mut buf),
            Err(NotApplicable::NoMatch)
        );
        assert_eq!(
            estimate_region(&rig(), &flat, &flat, &region, &params, &mut buf),
            Err(NotApplicable::NoMatch)
        );
    }

    #[test]
    fn outliers_are_dropped() {
        let mut v = vec![10.0, 10.2, 9.9, 10.1, 30.0, 10.0, -4.0];
        keep_inliers(&mut v);
        assert_eq!(v, vec![9.9, 10.0, 10.0, 10.1, 10.2]);
    }

    /// A grey RGBA frame with a red disc of radius `r` at `(cx, cy)` and one stray red pixel.
    fn red_disc(w: usize, h: usize, cx: f64, cy: f64, r: f64) -> Vec<u8> {
        let mut rgba = vec![90u8; w * h * 4];
        for y in 0..h {
            for x in 0..w {
                let inside = (x as f64 + 0.5 - cx).hypot(y as f64 + 0.5 - cy) <= r;
                if inside || (x, y) == (2, 2) {
                    rgba[(y * w + x) * 4..][..3].copy_from_slice(&[210, 25, 35]);
                }
            }
        }
        rgba
    }

    #[test]
    fn colour_blob_centroids_give_the_disparity() {
        let (w, h) = (160, 100);
        let left = red_disc(w, h, 90.0, 50.0, 12.0);
        let right = red_disc(w, h, 65.0, 50.0, 12.0);
        let mut scratch = BlobScratch::new(w, h);
        let e = estimate_colour_blob(&rig(), &left, &right, &HsvRange::RED, &mut scratch)
            .unwrap()
            .unwrap();
        assert!((e.distance_m - 4.0).abs() < 0.02, "{}", e.distance_m);
        let grey = vec![90u8; w * h * 4];
        let none =
            estimate_colour_blob(&rig(), &left, &grey, &HsvRange::RED, &mut scratch).unwrap();
        assert_eq!(none, Err(NotApplicable::NoMatch));
        assert!(
            estimate_colour_blob(&rig(), &left, &[0; 4], &HsvRange::RED, &mut scratch).is_err()
        );
    }
}

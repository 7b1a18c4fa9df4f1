//! Ground-plane boundary detector (Sightline's own, after Ulrich & Nourbakhsh's appearance-based
//! obstacle detection, AAAI 2000): what does not look like the floor, standing on the floor, is
//! an obstacle, and the row where it meets the floor is its foot. It finds boxes and foot
//! points ([`FootRun`]); `observe` measures them by the tilt method.
//!
//! 1. Luma and chroma planes of the frame, blurred 5×5 to calm floor texture and sensor noise.
//! 2. A floor model: histograms of luma and chroma over a reference band at the bottom of the
//!    frame (where a walker's next steps are), blended over frames and never fed pixels that lie
//!    above, or within a margin below, an obstacle's foot in the previous frame (so an obstacle
//!    walked towards is never learnt as floor when it reaches the band), nor inside the boxes
//!    the learned detector found whose size fits their class (a car standing in the band from
//!    the first frame).
//! 3. Per column, from the bottom up to the horizon: the first run of at least `min_run_rows`
//!    non-floor pixels; its lowest row is the foot point, moved to the strongest vertical luma
//!    step within ±2 rows (the edge the run starts at). A pixel on a luma edge with floor on both
//!    sides of it is floor: the blur blends two floor colours there (the edges of tiles).
//! 4. The foot point's floor distance (the floor's geometry through the camera model and pose),
//!    up to [`GroundParams::max_distance_m`].
//! 5. Neighbouring columns with similar floor distances form one run; the nearest runs are kept.
//!    `observe` measures each by the tilt of its columns' feet: the 20th percentile of their
//!    distances (its nearest part, robust to a stray column).
//!
//! Obstacles of any class are found — doors, poles, walls, bins — which a class-based detector
//! misses. It assumes the band at the bottom of the frame is floor: an obstacle filling it from
//! the first frame is not seen until the model has learnt the floor elsewhere.

use crate::box_px::BoxPx;
use crate::camera::CameraModel;
use crate::context::FrameContext;
use crate::detect::MAX_OBSTACLES;
use crate::error::SightlineError;
use crate::heapsort::sort_by_key_f64;
use crate::pose::Pose;
use crate::vision::{blur::gaussian_blur5, color::ycbcr_from_rgba, Plane};

/// Luma histogram bins (8 levels each).
const LUMA_BINS: usize = 32;
/// Chroma histogram bins per axis (16 levels each), over (Cb, Cr).
const CHROMA_BINS: usize = 16;

/// Tuning of the ground-plane detector, as fractions of the frame so that it holds at any size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundParams {
    /// Height of the floor reference band at the bottom of the frame (fraction of the height).
    pub reference_band: f64,
    /// Shortest run of non-floor pixels that counts as an obstacle (fraction of the height).
    pub min_run: f64,
    /// Narrowest obstacle (fraction of the width).
    pub min_width: f64,
    /// A histogram bin (with half its neighbours) holding less than this share of the reference
    /// pixels is "not floor".
    pub floor_share: f64,
    /// Weight of the current frame in the floor model (0–1).
    pub model_update: f64,
    /// Rows below last frame's foot point that are still kept out of the floor model, as a
    /// fraction of the height: how far a foot point may move down between two frames (and, as a
    /// fraction of the width, how far an obstacle may widen).
    pub foot_margin: f64,
    /// Weight, relative to a floor-like pixel, of a reference pixel the model does not call floor.
    pub unfamiliar_weight: f64,
    /// Relative distance step between neighbouring columns that splits two obstacles.
    pub split_ratio: f64,
    /// Farthest foot point considered (metres).
    pub max_distance_m: f64,
}

impl Default for GroundParams {
    fn default() -> Self {
        Self {
            reference_band: 0.12,
            min_run: 1.0 / 30.0,
            min_width: 0.03,
            floor_share: 0.01,
            model_update: 0.1,
            foot_margin: 0.08,
            unfamiliar_weight: 0.3,
            split_ratio: 0.15,
            max_distance_m: 15.0,
        }
    }
}

/// Smallest luma difference (levels) across two pixels that makes an edge whose both sides may
/// be floor.
const EDGE_MIN_STEP: i32 = 16;
/// How far to each side of an edge the floor is looked for (pixels): past the 5×5 blur's reach.
const EDGE_SIDE_PX: f64 = 3.0;

/// Per-column scan result: the foot row, the top of the run above it, and the foot's floor
/// distance (metres).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Column {
    foot_row: usize,
    top_row: usize,
    floor_m: f64,
}

/// An obstacle the ground-plane detector found: columns `start..end` of the frame, each with a
/// foot ([`GroundPlaneDetector::foot_row`]), and the box they span (pixels).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootRun {
    /// Its first column.
    pub start: usize,
    /// One past its last column.
    pub end: usize,
    /// The box its columns span: from the highest top of their runs to just below the lowest
    /// foot (pixels).
    pub box_px: BoxPx,
    /// The floor distance of its nearest fifth of columns (metres): which runs are kept.
    pub floor_m: f64,
}

/// The floor's appearance: normalised luma and chroma histograms.
#[derive(Debug, Clone)]
struct FloorModel {
    luma: [f64; LUMA_BINS],
    chroma: [f64; CHROMA_BINS * CHROMA_BINS],
    ready: bool,
    /// Scratch histograms of the current frame's reference band.
    frame_luma: [f64; LUMA_BINS],
    frame_chroma: [f64; CHROMA_BINS * CHROMA_BINS],
    /// Which bins are floor, derived from the histograms.
    luma_is_floor: [bool; LUMA_BINS],
    chroma_is_floor: [bool; CHROMA_BINS * CHROMA_BINS],
}

impl Default for FloorModel {
    fn default() -> Self {
        Self {
            luma: [0.0; LUMA_BINS],
            chroma: [0.0; CHROMA_BINS * CHROMA_BINS],
            ready: false,
            frame_luma: [0.0; LUMA_BINS],
            frame_chroma: [0.0; CHROMA_BINS * CHROMA_BINS],
            luma_is_floor: [false; LUMA_BINS],
            chroma_is_floor: [false; CHROMA_BINS * CHROMA_BINS],
        }
    }
}

fn chroma_bin(cb: u8, cr: u8) -> usize {
    usize::from(cb >> 4) * CHROMA_BINS + usize::from(cr >> 4)
}

impl FloorModel {
    fn clear_frame(&mut self) {
        self.frame_luma.fill(0.0);
        self.frame_chroma.fill(0.0);
    }

    /// Adds one reference pixel. Once the model is ready, pixels it does not call floor count
    /// only `unfamiliar_weight`: the model adapts to a new floor slowly and is hard to teach an
    /// obstacle.
    fn add(&mut self, y: u8, cb: u8, cr: u8, unfamiliar_weight: f64) {
        let weight = if !self.ready || self.is_floor(y, cb, cr) {
            1.0
        } else {
            unfamiliar_weight
        };
        self.frame_luma[usize::from(y >> 3)] += weight;
        self.frame_chroma[chroma_bin(cb, cr)] += weight;
    }

    /// Blends the frame's histograms (normalised) into the model and derives the floor bins.
    fn update(&mut self, weight: f64, floor_share: f64) {
        let total: f64 = self.frame_luma.iter().sum();
        if total < 1.0 {
            return;
        }
        let w = if self.ready { weight } else { 1.0 };
        for (m, f) in self.luma.iter_mut().zip(&self.frame_luma) {
            *m = (1.0 - w) * *m + w * f / total;
        }
        for (m, f) in self.chroma.iter_mut().zip(&self.frame_chroma) {
            *m = (1.0 - w) * *m + w * f / total;
        }
        self.ready = true;
        for i in 0..LUMA_BINS {
            // Shading varies more than hue: neighbours up to two bins (16 levels) away count.
            let at = |offset: isize| {
                let j = (i as isize + offset).clamp(0, LUMA_BINS as isize - 1) as usize;
                self.luma[j]
            };
            let near = at(0) + 0.5 * (at(-1) + at(1)) + 0.25 * (at(-2) + at(2));
            self.luma_is_floor[i] = near >= floor_share;
        }
        for cb in 0..CHROMA_BINS {
            for cr in 0..CHROMA_BINS {
                let at = |b: usize, r: usize| self.chroma[b * CHROMA_BINS + r];
                let (b0, b1) = (cb.saturating_sub(1), (cb + 1).min(CHROMA_BINS - 1));
                let (r0, r1) = (cr.saturating_sub(1), (cr + 1).min(CHROMA_BINS - 1));
                let near = at(cb, cr) + 0.5 * (at(b0, cr) + at(b1, cr) + at(cb, r0) + at(cb, r1));
                self.chroma_is_floor[cb * CHROMA_BINS + cr] = near >= floor_share;
            }
        }
    }

    fn is_floor(&self, y: u8, cb: u8, cr: u8) -> bool {
        // Both tables read, without a branch: whole frames are classified (`classify_pixels`).
        self.luma_is_floor[usize::from(y >> 3)] & self.chroma_is_floor[chroma_bin(cb, cr)]
    }
}

/// The ground-plane boundary detector with every buffer it needs, allocated once for one frame size.
#[derive(Debug, Clone)]
pub struct GroundPlaneDetector {
    params: GroundParams,
    raw: [Plane; 3],
    smooth: [Plane; 3],
    /// The floor model's verdict per pixel of `smooth` (1 floor, 0 not), for the column scans.
    floor: Plane,
    scratch: Vec<u16>,
    model: FloorModel,
    columns: Vec<Option<Column>>,
    /// Foot rows of the previous frame, to keep obstacles out of the floor model.
    previous_foot: Vec<Option<usize>>,
    distances: Vec<f64>,
}

impl GroundPlaneDetector {
    /// A detector for `width × height` frames.
    #[must_use]
    pub fn new(width: usize, height: usize, params: GroundParams) -> Self {
        let plane = Plane::new(width, height);
        Self {
            params,
            raw: [plane.clone(), plane.clone(), plane.clone()],
            smooth: [plane.clone(), plane.clone(), plane.clone()],
            floor: plane,
            scratch: Vec::with_capacity(width * height),
            model: FloorModel::default(),
            columns: vec![None; width],
            previous_foot: vec![None; width],
            distances: Vec::with_capacity(width),
        }
    }

    /// Forgets the floor model (e.g. after the camera was pointed elsewhere for long).
    pub fn reset(&mut self) {
        self.model = FloorModel::default();
        self.previous_foot.fill(None);
    }

    /// Finds the obstacles in an RGBA frame as runs of columns with their feet, nearest first,
    /// into `out` (cleared first, at most [`MAX_OBSTACLES`]; `out` should have that capacity so
    /// that nothing is allocated). `known` are boxes (pixels) where other detectors see
    /// objects: the floor is not learnt there. Without a pose in `ctx` the floor cannot be
    /// placed, and nothing is found.
    ///
    /// # Errors
    /// [`SightlineError::FrameSizeMismatch`] when `rgba` is not the detector's frame size.
    pub fn detect(
        &mut self,
        rgba: &[u8],
        ctx: &FrameContext<'_>,
        known: &[BoxPx],
        out: &mut Vec<FootRun>,
    ) -> Result<(), SightlineError> {
        out.clear();
        let [y, cb, cr] = &mut self.raw;
        ycbcr_from_rgba(rgba, y, cb, cr)?;
        let Some(pose) = ctx.pose.as_ref() else {
            return Ok(());
        };
        for (raw, smooth) in self.raw.iter().zip(self.smooth.iter_mut()) {
            gaussian_blur5(raw, smooth, &mut self.scratch)?;
        }
        let horizons = Horizons::new(
            &ctx.camera,
            pose,
            self.smooth[0].width(),
            self.smooth[0].height(),
        );
        self.learn_floor(&horizons, known);
        self.classify_pixels(&horizons);
        for x in 0..self.columns.len() {
            self.columns[x] = self.scan_column(x, &horizons, ctx, pose);
            self.previous_foot[x] = self.columns[x].map(|c| c.foot_row);
        }
        self.group_columns(out);
        sort_by_key_f64(out, |run| run.floor_m);
        Ok(())
    }

    /// The foot row of column `x` in the last frame, if an obstacle stands there: the last row
    /// above the floor (pixels; its floor point is the row's bottom edge, `row + 1`).
    #[must_use]
    pub fn foot_row(&self, x: usize) -> Option<usize> {
        self.columns.get(x).copied().flatten().map(|c| c.foot_row)
    }

    /// Step 2: feeds the reference band to the model: rows below the horizon, and below the
    /// lowest foot point of last frame near the column (obstacles widen as they come closer),
    /// or the bottom of a `known` box over it, by more than the margin.
    fn learn_floor(&mut self, horizons: &Horizons, known: &[BoxPx]) {
        let [y, cb, cr] = &self.smooth;
        let (w, h) = (y.width(), y.height());
        let band = ((h as f64 * self.params.reference_band).ceil() as usize).clamp(1, h);
        let margin = (h as f64 * self.params.foot_margin).ceil() as usize;
        let reach = (w as f64 * self.params.foot_margin).ceil() as usize;
        self.model.clear_frame();
        for x in 0..w {
            let near = &self.previous_foot[x.saturating_sub(reach)..(x + reach + 1).min(w)];
            let below_foot = near.iter().flatten().max().map_or(0, |f| f + 1 + margin);
            let centre = x as f64 + 0.5;
            let below_known = known
                .iter()
                .filter(|b| b.left - reach as f64 <= centre && centre < b.right + reach as f64)
                .map(|b| b.bottom.max(0.0).ceil() as usize + margin)
                .max()
                .unwrap_or(0);
            let floor_from = horizons.first_floor_row(x).max(below_foot).max(below_known);
            for row in (h - band).max(floor_from)..h {
                self.model.add(
                    y.get(x, row),
                    cb.get(x, row),
                    cr.get(x, row),
                    self.params.unfamiliar_weight,
                );
            }
        }
        self.model
            .update(self.params.model_update, self.params.floor_share);
    }

    /// Step 3's pixel test by the model, in one row-major pass over every row that the column
    /// scans or their edge test ([`EDGE_SIDE_PX`] above a scanned row) read: the scans then
    /// read one byte per pixel instead of three planes and two tables.
    fn classify_pixels(&mut self, horizons: &Horizons) {
        let [y, cb, cr] = &self.smooth;
        let w = y.width();
        let highest_scanned = horizons
            .first_floor_row(0)
            .min(horizons.first_floor_row(w.saturating_sub(1)));
        let start = highest_scanned.saturating_sub(EDGE_SIDE_PX as usize) * w;
        let model = &self.model;
        let pixels = y.data()[start..]
            .iter()
            .zip(&cb.data()[start..])
            .zip(&cr.data()[start..]);
        for (verdict, ((&y, &cb), &cr)) in self.floor.data_mut()[start..].iter_mut().zip(pixels) {
            *verdict = u8::from(model.is_floor(y, cb, cr));
        }
    }

    /// Step 3–4 for one column.
    fn scan_column(
        &self,
        x: usize,
        horizons: &Horizons,
        ctx: &FrameContext<'_>,
        pose: &Pose,
    ) -> Option<Column> {
        let y = &self.smooth[0];
        let h = y.height();
        let min_run = ((h as f64 * self.params.min_run).round() as usize).max(2);
        let top_limit = horizons.first_floor_row(x);
        let mut run = 0;
        let mut foot = None;
        for row in (top_limit..h).rev() {
            if self.floor_at(x, row) {
                if foot.is_some() {
                    break;
                }
                run = 0;
            } else {
                run += 1;
                if run == min_run {
                    foot = Some((row + min_run - 1, row));
                } else if let Some((f, _)) = foot {
                    foot = Some((f, row));
                }
            }
        }
        let (foot_row, top_row) = foot?;
        let foot_row = strongest_step(y, x, foot_row);
        let floor_m = pose.floor_distance_m(
            &ctx.camera,
            x as f64 + 0.5,
            foot_row as f64 + 1.0,
            ctx.camera_height_m,
        )?;
        (floor_m <= self.params.max_distance_m).then_some(Column {
            foot_row,
            top_row,
            floor_m,
        })
    }

    /// True when the pixel at `(x, row)` is floor: by the model, or as a blend of floor on both
    /// sides of a luma edge through it.
    fn floor_at(&self, x: usize, row: usize) -> bool {
        self.floor.get(x, row) != 0 || self.between_floor(x, row)
    }

    /// True when `(x, row)` lies on a luma edge and the pixels [`EDGE_SIDE_PX`] away across it,
    /// along the gradient, are floor by the model.
    fn between_floor(&self, x: usize, row: usize) -> bool {
        let y = &self.smooth[0];
        let (w, h) = (y.width(), y.height());
        if x == 0 || row == 0 || x + 1 >= w || row + 1 >= h {
            return false;
        }
        let luma = |u: usize, v: usize| i32::from(y.get(u, v));
        let (gx, gy) = (
            luma(x + 1, row) - luma(x - 1, row),
            luma(x, row + 1) - luma(x, row - 1),
        );
        if gx.abs().max(gy.abs()) < EDGE_MIN_STEP {
            return false;
        }
        let norm = f64::from(gx).hypot(f64::from(gy));
        let (ux, uy) = (f64::from(gx) / norm, f64::from(gy) / norm);
        let floor_beside = |sign: f64| {
            let u = (x as f64 + 0.5 + sign * EDGE_SIDE_PX * ux).floor();
            let v = (row as f64 + 0.5 + sign * EDGE_SIDE_PX * uy).floor();
            if u < 0.0 || v < 0.0 || u >= w as f64 || v >= h as f64 {
                return false;
            }
            self.floor.get(u as usize, v as usize) != 0
        };
        floor_beside(1.0) && floor_beside(-1.0)
    }

    /// Step 5: neighbouring columns at similar floor distances → runs, the nearest kept.
    fn group_columns(&mut self, out: &mut Vec<FootRun>) {
        let w = self.columns.len();
        let min_width = ((w as f64 * self.params.min_width).round() as usize).max(2);
        let mut start = 0;
        while start < w {
            let Some(first) = self.columns[start] else {
                start += 1;
                continue;
            };
            let mut end = start + 1;
            let mut last = first.floor_m;
            while let Some(Some(c)) = self.columns.get(end) {
                if (c.floor_m - last).abs() > self.params.split_ratio * last.min(c.floor_m) {
                    break;
                }
                last = c.floor_m;
                end += 1;
            }
            if end - start >= min_width {
                let run = self.run_of(start, end);
                push_keeping_nearest(out, run);
            }
            start = end;
        }
    }

    /// The run of columns `start..end` (all `Some`).
    fn run_of(&mut self, start: usize, end: usize) -> FootRun {
        self.distances.clear();
        let (mut top, mut foot) = (usize::MAX, 0);
        for c in self.columns[start..end].iter().flatten() {
            self.distances.push(c.floor_m);
            top = top.min(c.top_row);
            foot = foot.max(c.foot_row);
        }
        FootRun {
            start,
            end,
            box_px: BoxPx::new(start as f64, top as f64, end as f64, foot as f64 + 1.0),
            floor_m: nearest_fifth(&mut self.distances),
        }
    }
}

/// The 20th percentile of `distances` (at least one; reordered): an obstacle's nearest part,
/// robust to a stray column.
#[must_use]
pub fn nearest_fifth(distances: &mut [f64]) -> f64 {
    sort_by_key_f64(distances, |&d| d);
    distances[distances.len() / 5]
}

/// Keeps `out` at most [`MAX_OBSTACLES`] long, dropping the farthest.
fn push_keeping_nearest(out: &mut Vec<FootRun>, run: FootRun) {
    if out.len() < MAX_OBSTACLES {
        out.push(run);
        return;
    }
    let farthest = out
        .iter_mut()
        .max_by(|a, b| a.floor_m.total_cmp(&b.floor_m));
    if let Some(f) = farthest {
        if run.floor_m < f.floor_m {
            *f = run;
        }
    }
}

/// The row with the largest luma step `|Y(r) − Y(r+1)|` within ±2 rows of `row` in column `x`:
/// the foot is the last obstacle row above that step.
fn strongest_step(luma: &Plane, x: usize, row: usize) -> usize {
    let h = luma.height();
    let step = |r: usize| u8::abs_diff(luma.get(x, r), luma.get(x, (r + 1).min(h - 1)));
    (row.saturating_sub(2)..=(row + 2).min(h - 1))
        .max_by_key(|&r| (step(r), usize::MAX - r.abs_diff(row)))
        .unwrap_or(row)
}

/// Per column, the first row below the horizon (rows above it are never floor).
struct Horizons {
    left: f64,
    slope: f64,
    height: usize,
}

impl Horizons {
    fn new(camera: &CameraModel, pose: &Pose, width: usize, height: usize) -> Self {
        let at = |u: f64| pose.horizon_row(camera, u);
        match (at(0.0), at(width as f64)) {
            (Some(a), Some(b)) if a.is_finite() && b.is_finite() => Self {
                left: a,
                slope: (b - a) / width as f64,
                height,
            },
            // A vertical horizon: treat the whole frame as below it, tilt decides per pixel.
            _ => Self {
                left: -1.0,
                slope: 0.0,
                height,
            },
        }
    }

    fn first_floor_row(&self, x: usize) -> usize {
        let row = self.left + self.slope * (x as f64 + 0.5);
        if row.is_nan() {
            return self.height;
        }
        (row.floor() + 1.0).clamp(0.0, self.height as f64) as usize
    }
}

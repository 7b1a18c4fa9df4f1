//! Stereo correspondence along the rows of a rectified pair by normalised cross-correlation
//! (NCC), with sub-pixel refinement and a left–right consistency check.
//!
//! Convention (Middlebury's, and seed 000's `d = xL − xR`): a point at column `x` of the left
//! image is at `x − d` in the right image, `d ≥ 0` pixels. Columns and rows are pixel indices
//! (the window centred on pixel `(x, y)`); disparities are continuous pixels.

use super::Plane;

/// A rectangle of pixel indices, inclusive on both ends: columns `x0..=x1`, rows `y0..=y1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rect {
    /// First column.
    pub x0: usize,
    /// First row.
    pub y0: usize,
    /// Last column (inclusive).
    pub x1: usize,
    /// Last row (inclusive).
    pub y1: usize,
}

impl Rect {
    /// The `(2r+1)²` window centred on pixel `(x, y)`, or `None` where it leaves the plane.
    #[must_use]
    pub fn window(plane: &Plane, x: usize, y: usize, r: usize) -> Option<Self> {
        let rect = Self {
            x0: x.checked_sub(r)?,
            y0: y.checked_sub(r)?,
            x1: x + r,
            y1: y + r,
        };
        rect.inside(plane).then_some(rect)
    }

    /// True when the rectangle is non-empty and lies inside `plane`.
    #[must_use]
    pub fn inside(&self, plane: &Plane) -> bool {
        self.x0 <= self.x1
            && self.y0 <= self.y1
            && self.x1 < plane.width()
            && self.y1 < plane.height()
    }

    /// Number of pixels.
    #[must_use]
    pub fn area(&self) -> usize {
        (self.x1 - self.x0 + 1) * (self.y1 - self.y0 + 1)
    }

    /// Its centre in continuous image coordinates (pixel `i` covers `[i, i+1)`), pixels.
    #[must_use]
    pub fn centre(&self) -> (f64, f64) {
        (
            (self.x0 + self.x1 + 1) as f64 / 2.0,
            (self.y0 + self.y1 + 1) as f64 / 2.0,
        )
    }
}

/// How correspondences are searched and accepted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MatchParams {
    /// Half size of the square matching window (pixels): the window is `(2r+1)²`.
    pub radius_px: usize,
    /// Smallest disparity searched (pixels).
    pub min_disparity_px: usize,
    /// Largest disparity searched (pixels).
    pub max_disparity_px: usize,
    /// Lowest NCC accepted for the best match (−1…1).
    pub min_ncc: f64,
    /// Lowest grey-level SD of the left window (levels): flat windows match anywhere.
    pub min_texture: f64,
    /// Largest difference between the left→right and right→left disparities (pixels).
    pub lr_tolerance_px: f64,
    /// Smallest lead of the best NCC over any other candidate two or more pixels away: an
    /// ambiguous match (repeated or faint texture) is refused.
    pub min_margin: f64,
}

impl Default for MatchParams {
    fn default() -> Self {
        Self {
            radius_px: 4,
            min_disparity_px: 0,
            max_disparity_px: 64,
            min_ncc: 0.6,
            min_texture: 1.0,
            lr_tolerance_px: 1.0,
            min_margin: 0.02,
        }
    }
}

/// One accepted correspondence.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Match {
    /// Sub-pixel disparity `xL − xR` (pixels).
    pub disparity_px: f64,
    /// NCC at the best integer disparity (−1…1).
    pub ncc: f64,
}

/// Most disparities searched for one window (a range wider than this is cut at its far end).
pub const MAX_CANDIDATES: usize = 512;

/// Which way a window moves from the source image to the other one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// Left image to right image: column `x` goes to `x − d`.
    LeftToRight,
    /// Right image to left image: column `x` goes to `x + d`.
    RightToLeft,
}

/// The row of `rect` at `y` in `plane`, shifted by `dx` columns (already checked to fit).
fn row_slice<'a>(plane: &'a Plane, rect: &Rect, y: usize, x0: usize) -> &'a [u8] {
    let start = y * plane.width() + x0;
    &plane.data()[start..=start + (rect.x1 - rect.x0)]
}

/// Mean and SD (grey levels) of `rect` in `plane`.
fn window_stats(plane: &Plane, rect: &Rect) -> (f64, f64) {
    let (mut sum, mut sum2) = (0u64, 0u64);
    for y in rect.y0..=rect.y1 {
        for &v in row_slice(plane, rect, y, rect.x0) {
            sum += u64::from(v);
            sum2 += u64::from(v) * u64::from(v);
        }
    }
    let n = rect.area() as f64;
    let mean = sum as f64 / n;
    (mean, (sum2 as f64 / n - mean * mean).max(0.0).sqrt())
}

/// NCC between `rect` of `src` and the same rectangle shifted by `dx` columns in `dst`, given
/// the source window's mean and SD; `None` when the shifted window leaves `dst` or is flat.
/// One pass of integer sums: `cov = ΣLR/n − μL·μR`, `var_R = ΣR²/n − μR²`.
fn ncc(src: &Plane, dst: &Plane, rect: &Rect, dx: isize, src_stats: (f64, f64)) -> Option<f64> {
    let x0 = rect.x0.checked_add_signed(dx)?;
    if rect.x1.checked_add_signed(dx)? >= dst.width() {
        return None;
    }
    let (mut sum, mut sum2, mut cross) = (0u64, 0u64, 0u64);
    for y in rect.y0..=rect.y1 {
        let (l, r) = (
            row_slice(src, rect, y, rect.x0),
            row_slice(dst, rect, y, x0),
        );
        for (&a, &b) in l.iter().zip(r) {
            let b = u64::from(b);
            sum += b;
            sum2 += b * b;
            cross += u64::from(a) * b;
        }
    }
    let n = rect.area() as f64;
    let mean = sum as f64 / n;
    let sd = (sum2 as f64 / n - mean * mean).max(0.0).sqrt();
    if sd <= 1e-9 {
        return None;
    }
    Some((cross as f64 / n - src_stats.0 * mean) / (src_stats.1 * sd))
}

/// The sub-pixel offset of a parabola's peak through `(−1, a)`, `(0, b)`, `(1, c)`, in `[−0.5, 0.5]`.
fn parabola_peak(a: f64, b: f64, c: f64) -> f64 {
    let denom = a - 2.0 * b + c;
    if denom >= -1e-12 {
        return 0.0;
    }
    (0.5 * (a - c) / denom).clamp(-0.5, 0.5)
}

/// The best shift of `rect` from `src` into `dst` along the row: the disparity (sub-pixel, by a
/// parabola through the NCC at the best integer disparity and its neighbours) and its NCC.
///
/// Returns `None` when the source window is flat (SD below `params.min_texture`), no shift in
/// the range stays inside `dst`, or the best NCC is below `params.min_ncc`. The rectangle must
/// lie inside `src` (see [`Rect::inside`]).
#[must_use]
pub fn best_shift(
    src: &Plane,
    dst: &Plane,
    rect: &Rect,
    params: &MatchParams,
    direction: Direction,
) -> Option<Match> {
    if !rect.inside(src) || !src.same_size(dst) {
        return None;
    }
    let stats = window_stats(src, rect);
    if stats.1 < params.min_texture {
        return None;
    }
    let shift = |d: usize| -> isize {
        let d = d as isize;
        match direction {
            Direction::LeftToRight => -d,
            Direction::RightToLeft => d,
        }
    };
    let score = |d: usize| ncc(src, dst, rect, shift(d), stats);
    // 1. Integer search over the range, keeping every score for the uniqueness test.
    let mut scores = [f64::NEG_INFINITY; MAX_CANDIDATES];
    let first = params.min_disparity_px;
    let last = params.max_disparity_px.min(first + MAX_CANDIDATES - 1);
    for (slot, d) in scores.iter_mut().zip(first..=last) {
        *slot = score(d).unwrap_or(f64::NEG_INFINITY);
    }
    let (best_i, best) = scores
        .iter()
        .copied()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1))?;
    if !best.is_finite() || best < params.min_ncc {
        return None;
    }
    // 2. Uniqueness: no other peak (two or more pixels away) nearly as good.
    let rival = scores
        .iter()
        .enumerate()
        .filter(|(i, _)| i.abs_diff(best_i) >= 2)
        .map(|(_, s)| *s)
        .fold(f64::NEG_INFINITY, f64::max);
    if best - rival < params.min_margin {
        return None;
    }
    // 3. Sub-pixel refinement where both neighbours exist.
    let best_d = first + best_i;
    let neighbour = |i: Option<usize>| {
        i.and_then(|i| scores.get(i))
            .copied()
            .filter(|s| s.is_finite())
    };
    let offset = match (
        neighbour(best_i.checked_sub(1)),
        neighbour(Some(best_i + 1)),
    ) {
        (Some(a), Some(c)) => parabola_peak(a, best, c),
        _ => 0.0,
    };
    Some(Match {
        disparity_px: best_d as f64 + offset,
        ncc: best,
    })
}

/// The disparity of the left-image pixel `(x, y)`, matched with a `(2r+1)²` window and kept
/// only when matching back from the right image lands within `params.lr_tolerance_px`.
#[must_use]
pub fn match_point(
    left: &Plane,
    right: &Plane,
    x: usize,
    y: usize,
    params: &MatchParams,
) -> Option<Match> {
    let window = Rect::window(left, x, y, params.radius_px)?;
    let forward = best_shift(left, right, &window, params, Direction::LeftToRight)?;
    let xr = (x as f64 - forward.disparity_px).round();
    if xr < 0.0 {
        return None;
    }
    let back_window = Rect::window(right, xr as usize, y, params.radius_px)?;
    let back = best_shift(right, left, &back_window, params, Direction::RightToLeft)?;
    ((back.disparity_px - forward.disparity_px).abs() <= params.lr_tolerance_px).then_some(forward)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A textured plane (a smooth pseudo-random pattern) and the same shifted left by `d`
    /// pixels, as a rectified pair of a fronto-parallel surface at disparity `d`.
    pub(crate) fn pair(w: usize, h: usize, d: f64) -> (Plane, Plane) {
        let texture = |x: f64, y: f64| {
            let v = 128.0
                + 60.0 * (0.37 * x + 0.11 * y).sin()
                + 40.0 * (0.13 * x - 0.29 * y).cos()
                + 20.0 * (0.71 * x * 0.5 + 0.05 * y * y).sin();
            v.clamp(0.0, 255.0).round() as u8
        };
        let mut left = Plane::new(w, h);
        let mut right = Plane::new(w, h);
        for y in 0..h {
            for x in 0..w {
                left.data_mut()[y * w + x] = texture(x as f64, y as f64);
                right.data_mut()[y * w + x] = texture(x as f64 + d, y as f64);
            }
        }
        (left, right)
    }

    #[test]
    fn recovers_integer_and_sub_pixel_disparities() {
        for d in [7.0, 12.25, 20.5, 31.75] {
            let (left, right) = pair(160, 40, d);
            let params = MatchParams::default();
            let m = match_point(&left, &right, 100, 20, &params).unwrap();
            assert!((m.disparity_px - d).abs() < 0.2, "{d}: {}", m.disparity_px);
            assert!(m.ncc > 0.95);
        }
    }

    #[test]
    fn a_whole_region_moves_as_one() {
        let (left, right) = pair(200, 60, 18.4);
        let rect = Rect {
            x0: 90,
            y0: 20,
            x1: 110,
            y1: 40,
        };
        let m = best_shift(
            &left,
            &right,
            &rect,
            &MatchParams::default(),
            Direction::LeftToRight,
        )
        .unwrap();
        assert!((m.disparity_px - 18.4).abs() < 0.15, "{}", m.disparity_px);
        assert_eq!(rect.area(), 441);
        assert_eq!(rect.centre(), (100.5, 30.5));
    }

    #[test]
    fn flat_windows_edges_and_inconsistent_matches_are_refused() {
        let flat = Plane::new(64, 32);
        assert!(match_point(&flat, &flat, 30, 16, &MatchParams::default()).is_none());
        let (left, right) = pair(64, 32, 5.0);
        // Too close to the border for the window.
        assert!(match_point(&left, &right, 2, 16, &MatchParams::default()).is_none());
        // The right image is unrelated noise: no consistent match.
        let mut noise = Plane::new(64, 32);
        for (i, v) in noise.data_mut().iter_mut().enumerate() {
            *v = ((i * 7919) % 251) as u8;
        }
        let strict = MatchParams {
            min_ncc: 0.5,
            ..MatchParams::default()
        };
        assert!(match_point(&left, &noise, 40, 16, &strict).is_none());
    }

    #[test]
    fn parabola_peak_is_bounded() {
        assert_eq!(parabola_peak(0.5, 1.0, 0.5), 0.0);
        assert!((parabola_peak(0.0, 1.0, 0.5) - 1.0 / 6.0).abs() < 1e-12);
        assert_eq!(parabola_peak(1.0, 1.0, 1.0), 0.0);
    }
}

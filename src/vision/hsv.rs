//! HSV colour threshold of an RGBA frame (seed 003's object finding), in OpenCV's 8-bit
//! convention: hue `0–179` (degrees / 2), saturation and value `0–255`.

use super::gray::{words_from_bytes, BLOCK};
use super::{check_len, Plane};
use crate::error::SightlineError;

/// An HSV box to keep. A hue range with `hue_lo > hue_hi` wraps through 0 (red: `170..=10`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HsvRange {
    /// Lowest hue kept (0–179).
    pub hue_lo: u8,
    /// Highest hue kept (0–179); below `hue_lo` for a range through red.
    pub hue_hi: u8,
    /// Lowest saturation kept (0–255).
    pub sat_lo: u8,
    /// Lowest value (brightness) kept (0–255).
    pub val_lo: u8,
}

impl HsvRange {
    /// Saturated red, wrapping through hue 0: hue `170..=10`, saturation ≥ 120, value ≥ 70.
    pub const RED: Self = Self {
        hue_lo: 170,
        hue_hi: 10,
        sat_lo: 120,
        val_lo: 70,
    };

    /// True when the colour `(h, s, v)` lies in the range.
    #[must_use]
    pub fn contains(&self, (h, s, v): (u8, u8, u8)) -> bool {
        // Non-short-circuit operators: no branches, so that loops over pixels vectorise.
        let (above, below) = (h >= self.hue_lo, h <= self.hue_hi);
        let hue = if self.hue_lo <= self.hue_hi {
            above & below
        } else {
            above | below
        };
        hue & (s >= self.sat_lo) & (v >= self.val_lo)
    }
}

/// Fixed-point shift of OpenCV's 8-bit HSV conversion (bits).
const HSV_SHIFT: u32 = 12;
/// OpenCV's 8-bit HSV of one RGB colour, bit-exact with `cvtColor(…, COLOR_RGB2HSV)`:
/// `V = max`, `S = 255·(V − min)/V`, `H` in degrees / 2 (0–179), in 12-bit fixed point.
#[must_use]
pub fn hsv_from_rgb(r: u8, g: u8, b: u8) -> (u8, u8, u8) {
    let [h, s, v] = hsv_i32(i32::from(r), i32::from(g), i32::from(b));
    (h as u8, s as u8, v as u8)
}

/// The fixed-point HSV of `(r, g, b)` (each 0–255) with no table: OpenCV's two quotients
/// `255·2¹²/v` and `180·2¹²/(6·d)` are divided in `f32` and rounded, which gives its tables'
/// integers for every operand (a test checks all 255), so that loops over pixels vectorise.
#[inline]
fn hsv_i32(r: i32, g: i32, b: i32) -> [i32; 3] {
    let round = 1 << (HSV_SHIFT - 1);
    let v = r.max(g).max(b);
    let diff = v - r.min(g).min(b);
    let s = (diff * quotient(SAT_NUM, v) + round) >> HSV_SHIFT;
    let h = if v == r {
        g - b
    } else if v == g {
        b - r + 2 * diff
    } else {
        r - g + 4 * diff
    };
    let h = (h * quotient(HUE_NUM, diff) + round) >> HSV_SHIFT;
    [h + if h < 0 { 180 } else { 0 }, s, v]
}

/// Writes the HSV of each RGBA pixel (alpha ignored) into `hsv`, three bytes a pixel (OpenCV's
/// `cvtColor(rgba, hsv, COLOR_RGB2HSV)` on 4-channel input).
///
/// # Errors
/// [`SightlineError::FrameSizeMismatch`] when `hsv` does not have 3 bytes per RGBA pixel.
pub fn hsv_from_rgba(rgba: &[u8], hsv: &mut [u8]) -> Result<(), SightlineError> {
    check_len(rgba.len(), rgba.len() / 4 * 4)?;
    check_len(hsv.len(), rgba.len() / 4 * 3)?;
    let mut blocks = rgba.chunks_exact(4 * BLOCK);
    let mut outs = hsv.chunks_exact_mut(3 * BLOCK);
    for (px, out) in blocks.by_ref().zip(outs.by_ref()) {
        let [h, s, v] = hsv_lanes(&words_from_bytes(px));
        for (i, o) in out.chunks_exact_mut(3).enumerate() {
            o.copy_from_slice(&[h[i] as u8, s[i] as u8, v[i] as u8]);
        }
    }
    let rest = blocks.remainder().chunks_exact(4);
    for (px, o) in rest.zip(outs.into_remainder().chunks_exact_mut(3)) {
        let (h, s, v) = hsv_from_rgb(px[0], px[1], px[2]);
        o.copy_from_slice(&[h, s, v]);
    }
    Ok(())
}

/// `hsv_from_rgb` of sixteen pixel words, lane by lane.
fn hsv_lanes(words: &[u32; BLOCK]) -> [[i32; BLOCK]; 3] {
    let mut out = [[0; BLOCK]; 3];
    for (i, &w) in words.iter().enumerate() {
        let [r, g, b] = [w & 0xff, (w >> 8) & 0xff, (w >> 16) & 0xff].map(|c| c as i32);
        let [h, s, v] = hsv_i32(r, g, b);
        out[0][i] = h;
        out[1][i] = s;
        out[2][i] = v;
    }
    out
}

/// Numerators of the two quotients (`255·2¹²` and `180·2¹²/6`).
const SAT_NUM: f32 = 1_044_480.0;
const HUE_NUM: f32 = 122_880.0;

/// `round(num / d)` in `f32` for `d` ≥ 1 (`d` = 0 is read as 1: its product is 0 anyway).
#[inline]
fn quotient(num: f32, d: i32) -> i32 {
    (num / d.max(1) as f32).round_ties_even() as i32
}

/// Writes 255 into `mask` where the HSV pixel (three bytes) lies in `range`, 0 elsewhere (both
/// `inRange`s of a range through red and their `bitwise_or`, in one pass).
///
/// # Errors
/// [`SightlineError::FrameSizeMismatch`] when `hsv` is not `3 × width × height` bytes of the mask.
pub fn mask_from_hsv(hsv: &[u8], range: &HsvRange, mask: &mut Plane) -> Result<(), SightlineError> {
    check_len(hsv.len(), mask.data().len() * 3)?;
    for (px, out) in hsv.chunks_exact(3).zip(mask.data_mut()) {
        *out = 0u8.wrapping_sub(u8::from(range.contains((px[0], px[1], px[2]))));
    }
    Ok(())
}

/// Writes 255 into `mask` where the RGBA pixel's colour lies in `range`, 0 elsewhere: the same
/// mask as [`hsv_from_rgba`] then [`mask_from_hsv`], without the HSV image.
///
/// # Errors
/// [`SightlineError::FrameSizeMismatch`] when `rgba` is not `4 × width × height` bytes of the mask.
pub fn mask_from_rgba(
    rgba: &[u8],
    range: &HsvRange,
    mask: &mut Plane,
) -> Result<(), SightlineError> {
    check_len(rgba.len(), mask.data().len() * 4)?;
    let mut blocks = rgba.chunks_exact(4 * BLOCK);
    let mut outs = mask.data_mut().chunks_exact_mut(BLOCK);
    for (px, out) in blocks.by_ref().zip(outs.by_ref()) {
        let [h, s, v] = hsv_lanes(&words_from_bytes(px));
        for (i, o) in out.iter_mut().enumerate() {
            let keep = range.contains((h[i] as u8, s[i] as u8, v[i] as u8));
            *o = 0u8.wrapping_sub(u8::from(keep));
        }
    }
    let rest = blocks.remainder().chunks_exact(4);
    for (px, o) in rest.zip(outs.into_remainder()) {
        let keep = range.contains(hsv_from_rgb(px[0], px[1], px[2]));
        *o = 0u8.wrapping_sub(u8::from(keep));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_opencv_conversions() {
        // OpenCV's COLOR_RGB2HSV formulas (H = 349.4° / 2 rounds to 175).
        assert_eq!(hsv_from_rgb(255, 0, 0), (0, 255, 255));
        assert_eq!(hsv_from_rgb(0, 255, 0), (60, 255, 255));
        assert_eq!(hsv_from_rgb(0, 0, 255), (120, 255, 255));
        assert_eq!(hsv_from_rgb(255, 255, 255), (0, 0, 255));
        assert_eq!(hsv_from_rgb(200, 30, 60), (175, 217, 200));
        assert_eq!(hsv_from_rgb(128, 64, 0), (15, 255, 128));
    }

    #[test]
    fn integer_hsv_matches_the_floating_point_formulas() {
        // OpenCV's definition in floating point; the fixed-point result is within one level.
        for r in (0..=255).step_by(5) {
            for g in (0..=255).step_by(7) {
                for b in (0..=255).step_by(3) {
                    let (h, s, v) = hsv_from_rgb(r, g, b);
                    let (rf, gf, bf) = (f64::from(r), f64::from(g), f64::from(b));
                    let (max, min) = (rf.max(gf).max(bf), rf.min(gf).min(bf));
                    assert_eq!(f64::from(v), max);
                    let sat = if max > 0.0 {
                        255.0 * (max - min) / max
                    } else {
                        0.0
                    };
                    assert!(
                        (f64::from(s) - sat).abs() <= 1.0,
                        "{r},{g},{b}: s {s} vs {sat}"
                    );
                    if max > min {
                        let deg = if max == rf {
                            60.0 * (gf - bf) / (max - min)
                        } else if max == gf {
                            120.0 + 60.0 * (bf - rf) / (max - min)
                        } else {
                            240.0 + 60.0 * (rf - gf) / (max - min)
                        };
                        let want = deg.rem_euclid(360.0) / 2.0;
                        let d = (f64::from(h) - want).abs();
                        assert!(d.min(180.0 - d) <= 1.0, "{r},{g},{b}: h {h} vs {want}");
                    }
                }
            }
        }
    }

    /// `round(255·2¹² / v)` and `round(180·2¹² / (6·d))` for 1–255 (0 at 0): OpenCV's
    /// `sdiv_table` and `hdiv_table180` (neither quotient is ever exactly half-way).
    const SAT_DIV: [i32; 256] = div_table(255 << HSV_SHIFT, 1);
    const HUE_DIV: [i32; 256] = div_table(180 << HSV_SHIFT, 6);

    /// `round(num / (den·i))` for `i` in 1–255, 0 at 0.
    const fn div_table(num: i32, den: i32) -> [i32; 256] {
        let mut t = [0; 256];
        let mut i = 1;
        while i < 256 {
            let d = den * i as i32;
            t[i] = (2 * num + d) / (2 * d);
            i += 1;
        }
        t
    }

    /// OpenCV's `RGB2HSV_b` as written there: integer tables, branches.
    fn reference(r: u8, g: u8, b: u8) -> (u8, u8, u8) {
        let (r, g, b) = (i32::from(r), i32::from(g), i32::from(b));
        let v = r.max(g).max(b);
        let diff = v - r.min(g).min(b);
        let s = (diff * SAT_DIV[v as usize] + 2048) >> 12;
        let vr = v == r;
        let vg = v == g;
        let h = if vr {
            g - b
        } else if vg {
            b - r + 2 * diff
        } else {
            r - g + 4 * diff
        };
        let mut h = (h * HUE_DIV[diff as usize] + 2048) >> 12;
        if h < 0 {
            h += 180;
        }
        (h as u8, s as u8, v as u8)
    }

    #[test]
    fn single_precision_quotients_are_the_tables() {
        for i in 1..256 {
            assert_eq!(quotient(SAT_NUM, i as i32), SAT_DIV[i], "sdiv {i}");
            assert_eq!(quotient(HUE_NUM, i as i32), HUE_DIV[i], "hdiv {i}");
        }
    }

    #[test]
    fn lanes_equal_opencvs_tables_for_every_colour() {
        for rg in 0..65536u32 {
            let words: [u32; BLOCK] = core::array::from_fn(|k| rg | ((k as u32 * 16) << 16));
            for b_hi in 0..16u32 {
                let words = words.map(|w| w + (b_hi << 16));
                let [h, s, v] = hsv_lanes(&words);
                for (k, w) in words.iter().enumerate() {
                    let (r, g, b) = ((w & 0xff) as u8, (w >> 8) as u8, (w >> 16) as u8);
                    assert_eq!((h[k] as u8, s[k] as u8, v[k] as u8), reference(r, g, b));
                }
            }
        }
    }

    #[test]
    fn the_fused_mask_equals_hsv_then_in_range() {
        let range = HsvRange {
            hue_lo: 170,
            hue_hi: 10,
            sat_lo: 100,
            val_lo: 80,
        };
        let rgba: Vec<u8> = (0..64 * 64 * 64u32)
            .flat_map(|i| {
                [
                    (i >> 12) as u8 * 4 + 3,
                    ((i >> 6) & 63) as u8 * 4,
                    (i & 63) as u8 * 4 + 1,
                    255,
                ]
            })
            .collect();
        let n = rgba.len() / 4;
        let mut hsv = vec![0; n * 3];
        hsv_from_rgba(&rgba, &mut hsv).unwrap();
        let (mut a, mut b) = (Plane::new(n, 1), Plane::new(n, 1));
        mask_from_hsv(&hsv, &range, &mut a).unwrap();
        mask_from_rgba(&rgba, &range, &mut b).unwrap();
        assert_eq!(a, b);
        assert!(a.data().contains(&255));
        assert!(hsv_from_rgba(&rgba, &mut hsv[3..]).is_err());
        assert!(mask_from_hsv(&hsv[3..], &range, &mut a).is_err());
    }

    #[test]
    fn red_wraps_through_zero() {
        let red = HsvRange::RED;
        assert!(red.contains(hsv_from_rgb(220, 20, 30)));
        assert!(red.contains(hsv_from_rgb(220, 30, 20)));
        assert!(!red.contains(hsv_from_rgb(20, 220, 30)));
        assert!(!red.contains(hsv_from_rgb(140, 110, 110)), "greyish red");
        let mut mask = Plane::new(2, 1);
        mask_from_rgba(&[220, 20, 30, 255, 0, 0, 255, 255], &red, &mut mask).unwrap();
        assert_eq!(mask.data(), &[255, 0]);
        assert!(mask_from_rgba(&[0; 4], &red, &mut mask).is_err());
    }
}

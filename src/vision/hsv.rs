//! HSV colour threshold of an RGBA frame (seed 003's object finding), in OpenCV's 8-bit
//! convention: hue `0–179` (degrees / 2), saturation and value `0–255`.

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
        let hue = if self.hue_lo <= self.hue_hi {
            (self.hue_lo..=self.hue_hi).contains(&h)
        } else {
            h >= self.hue_lo || h <= self.hue_hi
        };
        hue && s >= self.sat_lo && v >= self.val_lo
    }
}

/// OpenCV's 8-bit HSV of one RGB colour: `V = max`, `S = 255·(V − min)/V`, `H` in degrees / 2.
#[must_use]
pub fn hsv_from_rgb(r: u8, g: u8, b: u8) -> (u8, u8, u8) {
    let (rf, gf, bf) = (f32::from(r), f32::from(g), f32::from(b));
    let v = rf.max(gf).max(bf);
    let min = rf.min(gf).min(bf);
    let chroma = v - min;
    if chroma <= 0.0 {
        return (0, 0, v as u8);
    }
    let s = 255.0 * chroma / v;
    let h_deg = if v == rf {
        60.0 * (gf - bf) / chroma
    } else if v == gf {
        120.0 + 60.0 * (bf - rf) / chroma
    } else {
        240.0 + 60.0 * (rf - gf) / chroma
    };
    let h_deg = if h_deg < 0.0 { h_deg + 360.0 } else { h_deg };
    (
        ((h_deg / 2.0).round() as u32 % 180) as u8,
        s.round() as u8,
        v as u8,
    )
}

/// Writes 255 into `mask` where the RGBA pixel's colour lies in `range`, 0 elsewhere.
///
/// # Errors
/// [`SightlineError::FrameSizeMismatch`] when `rgba` is not `4 × width × height` bytes of the mask.
pub fn mask_from_rgba(
    rgba: &[u8],
    range: &HsvRange,
    mask: &mut Plane,
) -> Result<(), SightlineError> {
    check_len(rgba.len(), mask.data().len() * 4)?;
    for (px, out) in rgba.chunks_exact(4).zip(mask.data_mut()) {
        *out = if range.contains(hsv_from_rgb(px[0], px[1], px[2])) {
            255
        } else {
            0
        };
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

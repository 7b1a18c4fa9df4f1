//! Grey (luma) from RGBA, bit-exact with OpenCV's `cvtColor(…, COLOR_RGBA2GRAY)` on 8-bit
//! input: BT.601 weights in 14-bit fixed point, `Y = (4899 R + 9617 G + 1868 B + 2¹³) >> 14`.

use super::{check_len, Plane};
use crate::error::SightlineError;

/// Fixed-point weights of R, G and B (sum `1 << SHIFT`), and the shift (bits).
const R_WEIGHT: u32 = 4899;
const G_WEIGHT: u32 = 9617;
const B_WEIGHT: u32 = 1868;
const SHIFT: u32 = 14;

/// Writes the grey level (0–255) of each RGBA pixel of `rgba` into `gray`; alpha is ignored.
///
/// # Errors
/// [`SightlineError::FrameSizeMismatch`] when `rgba` is not `4 × width × height` bytes of `gray`.
pub fn gray_from_rgba(rgba: &[u8], gray: &mut Plane) -> Result<(), SightlineError> {
    check_len(rgba.len(), gray.data().len() * 4)?;
    // One pixel is one little-endian u32 word: plain u32 lanes that LLVM vectorises.
    for (px, out) in rgba.chunks_exact(4).zip(gray.data_mut()) {
        let word = u32::from_le_bytes([px[0], px[1], px[2], px[3]]);
        let (r, g, b) = (word & 0xff, (word >> 8) & 0xff, (word >> 16) & 0xff);
        *out = ((R_WEIGHT * r + G_WEIGHT * g + B_WEIGHT * b + (1 << (SHIFT - 1))) >> SHIFT) as u8;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn weights_sum_to_one_and_match_bt601() {
        assert_eq!(R_WEIGHT + G_WEIGHT + B_WEIGHT, 1 << SHIFT);
        let mut gray = Plane::new(4, 1);
        let rgba = [
            255, 255, 255, 0, 0, 0, 0, 255, 255, 0, 0, 255, 10, 200, 30, 255,
        ];
        gray_from_rgba(&rgba, &mut gray).unwrap();
        assert_eq!(gray.data(), &[255, 0, 76, 124]);
        assert!(gray_from_rgba(&rgba[..12], &mut gray).is_err());
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 256, rng_seed: proptest::test_runner::RngSeed::Fixed(11), ..ProptestConfig::default() })]
        #[test]
        fn matches_the_floating_point_formula(r in any::<u8>(), g in any::<u8>(), b in any::<u8>(), a in any::<u8>()) {
            let mut gray = Plane::new(1, 1);
            gray_from_rgba(&[r, g, b, a], &mut gray).unwrap();
            let want = 0.299 * f64::from(r) + 0.587 * f64::from(g) + 0.114 * f64::from(b);
            prop_assert!((f64::from(gray.get(0, 0)) - want).abs() <= 0.51, "{} vs {}", gray.get(0, 0), want);
        }
    }
}

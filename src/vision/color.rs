//! Colour conversions from RGBA frames.

use super::{check_len, Plane};
use crate::error::SightlineError;

/// Full-range BT.601 luma and chroma (`Y`, `Cb`, `Cr`, each 0–255) of an RGBA frame, written into
/// three planes of the frame's size. Alpha is ignored.
///
/// Integer weights ×256: `Y = (77R + 150G + 29B) / 256`, `Cb = 128 + (−43R − 85G + 128B) / 256`,
/// `Cr = 128 + (128R − 107G − 21B) / 256`, rounded.
///
/// # Errors
/// [`SightlineError::FrameSizeMismatch`] when `rgba` is not `4 × width × height` bytes or the
/// planes differ in size.
pub fn ycbcr_from_rgba(
    rgba: &[u8],
    y: &mut Plane,
    cb: &mut Plane,
    cr: &mut Plane,
) -> Result<(), SightlineError> {
    let pixels = y.width() * y.height();
    check_len(rgba.len(), pixels * 4)?;
    check_len(cb.data().len(), pixels)?;
    check_len(cr.data().len(), pixels)?;
    let planes = y
        .data_mut()
        .iter_mut()
        .zip(cb.data_mut().iter_mut().zip(cr.data_mut().iter_mut()));
    for (px, (yy, (cbb, crr))) in rgba.chunks_exact(4).zip(planes) {
        let (r, g, b) = (i32::from(px[0]), i32::from(px[1]), i32::from(px[2]));
        *yy = ((77 * r + 150 * g + 29 * b + 128) >> 8) as u8;
        *cbb = (128 + ((-43 * r - 85 * g + 128 * b + 128) >> 8)).clamp(0, 255) as u8;
        *crr = (128 + ((128 * r - 107 * g - 21 * b + 128) >> 8)).clamp(0, 255) as u8;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn convert(rgb: [u8; 3]) -> (u8, u8, u8) {
        let (mut y, mut cb, mut cr) = (Plane::new(1, 1), Plane::new(1, 1), Plane::new(1, 1));
        ycbcr_from_rgba(&[rgb[0], rgb[1], rgb[2], 255], &mut y, &mut cb, &mut cr).unwrap();
        (y.get(0, 0), cb.get(0, 0), cr.get(0, 0))
    }

    #[test]
    fn matches_the_bt601_formulas() {
        assert_eq!(convert([0, 0, 0]), (0, 128, 128));
        assert_eq!(convert([255, 255, 255]), (255, 128, 128));
        // Floating-point BT.601 full range, within one level.
        for rgb in [[200u8, 30, 90], [12, 240, 60], [90, 90, 250], [255, 0, 0]] {
            let (r, g, b) = (f64::from(rgb[0]), f64::from(rgb[1]), f64::from(rgb[2]));
            let want = [
                0.299 * r + 0.587 * g + 0.114 * b,
                128.0 - 0.168_736 * r - 0.331_264 * g + 0.5 * b,
                128.0 + 0.5 * r - 0.418_688 * g - 0.081_312 * b,
            ];
            let got = convert(rgb);
            for (g, w) in [got.0, got.1, got.2].into_iter().zip(want) {
                assert!(
                    (f64::from(g) - w).abs() <= 1.0,
                    "{rgb:?}: {got:?} vs {want:?}"
                );
            }
        }
    }

    #[test]
    fn wrong_lengths_are_errors() {
        let (mut y, mut cb, mut cr) = (Plane::new(2, 2), Plane::new(2, 2), Plane::new(2, 1));
        assert!(ycbcr_from_rgba(&[0; 15], &mut y, &mut cb, &mut cr.clone()).is_err());
        assert!(ycbcr_from_rgba(&[0; 16], &mut y, &mut cb, &mut cr).is_err());
    }
}

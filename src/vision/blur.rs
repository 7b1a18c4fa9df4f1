//! 5×5 Gaussian blur, the binomial kernel `[1 4 6 4 1] / 16` in each direction (σ ≈ 1.0 px; the
//! kernel OpenCV's `GaussianBlur` uses for a 5×5 window with σ = 0), rounded once at the end, so
//! that it is bit-exact with OpenCV's 8-bit fixed-point blur for the same border.

use super::Plane;
use crate::error::SightlineError;

/// How a filter reads pixels outside the image.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Border {
    /// The nearest edge pixel: `aaa|abcd|ddd` (OpenCV's `BORDER_REPLICATE`).
    Replicate,
    /// Mirrored without repeating the edge: `dcb|abcd|cba` (OpenCV's `BORDER_DEFAULT`,
    /// `BORDER_REFLECT_101`).
    Reflect101,
}

impl Border {
    /// The index inside `0..len` that stands for index `i` (which may lie outside); `len ≥ 1`.
    #[must_use]
    pub fn index(self, i: isize, len: usize) -> usize {
        let n = len as isize;
        if (0..n).contains(&i) || n <= 1 {
            return i.clamp(0, (n - 1).max(0)) as usize;
        }
        match self {
            Self::Replicate => i.clamp(0, n - 1) as usize,
            Self::Reflect101 => {
                // Reflect about the edge pixels until inside (OpenCV's borderInterpolate).
                let mut p = i;
                while !(0..n).contains(&p) {
                    p = if p < 0 { -p } else { 2 * n - 2 - p };
                }
                p as usize
            }
        }
    }
}

/// The kernel [`gaussian_blur5`] applies along each axis: binomial `[1, 4, 6, 4, 1] / 16`,
/// what OpenCV's `GaussianBlur` uses for a 5-tap kernel with σ = 0.
pub const BINOMIAL5: [f32; 5] = [1.0 / 16.0, 4.0 / 16.0, 6.0 / 16.0, 4.0 / 16.0, 1.0 / 16.0];

/// Blurs `src` into `dst` (same size) with replicated borders, using `scratch` (any length;
/// resized once to a row and reused, so repeated calls never allocate).
///
/// # Errors
/// [`SightlineError::FrameSizeMismatch`] when `dst` differs in size from `src`.
pub fn gaussian_blur5(
    src: &Plane,
    dst: &mut Plane,
    scratch: &mut Vec<u16>,
) -> Result<(), SightlineError> {
    gaussian_blur5_border(src, dst, scratch, Border::Replicate)
}

/// Blurs `src` into `dst` (same size) reading outside pixels as `border` says, using `scratch`
/// as [`gaussian_blur5`] does. With [`Border::Reflect101`] this is OpenCV's
/// `GaussianBlur(src, dst, (5, 5), 0)` to the bit.
///
/// # Errors
/// [`SightlineError::FrameSizeMismatch`] when `dst` differs in size from `src`.
pub fn gaussian_blur5_border(
    src: &Plane,
    dst: &mut Plane,
    scratch: &mut Vec<u16>,
    border: Border,
) -> Result<(), SightlineError> {
    if !src.same_size(dst) {
        return Err(SightlineError::FrameSizeMismatch {
            expected: src.data().len(),
            got: dst.data().len(),
        });
    }
    let (w, h) = (src.width(), src.height());
    if w == 0 || h == 0 {
        return Ok(());
    }
    scratch.resize(w + 4, 0);
    let data = src.data();
    for (y, out) in dst.data_mut().chunks_exact_mut(w).enumerate() {
        // 1. Vertical pass of the row's five source rows into the padded row (16× scale).
        let row = |k: isize| {
            let i = border.index(y as isize + k, h) * w;
            &data[i..i + w]
        };
        vertical_taps(
            [row(-2), row(-1), row(0), row(1), row(2)],
            &mut scratch[2..w + 2],
        );
        // 2. The four padding columns, read through the border.
        for (pad, from) in [
            (0, -2),
            (1, -1),
            (w + 2, w as isize),
            (w + 3, w as isize + 1),
        ] {
            scratch[pad] = scratch[2 + border.index(from, w)];
        }
        // 3. Horizontal pass, then divide by 256 with rounding.
        horizontal_taps(scratch, out);
    }
    Ok(())
}

/// `t = r0 + 4 r1 + 6 r2 + 4 r3 + r4`, element-wise (at most 4080: fits u16).
fn vertical_taps(rows: [&[u8]; 5], t: &mut [u16]) {
    let [r0, r1, r2, r3, r4] = rows;
    let n = t.len();
    let (r0, r1, r2, r3, r4) = (&r0[..n], &r1[..n], &r2[..n], &r3[..n], &r4[..n]);
    for i in 0..n {
        let (a, b, c) = (u16::from(r0[i]), u16::from(r1[i]), u16::from(r2[i]));
        let (d, e) = (u16::from(r3[i]), u16::from(r4[i]));
        t[i] = a + e + 4 * (b + d) + 6 * c;
    }
}

/// `out[x] = (t[x] + 4 t[x+1] + 6 t[x+2] + 4 t[x+3] + t[x+4] + 128) >> 8` (at most 65 408: fits
/// u16), for `t` padded by two on each side.
fn horizontal_taps(t: &[u16], out: &mut [u8]) {
    let n = out.len();
    let (a, b, c, d, e) = (
        &t[..n],
        &t[1..n + 1],
        &t[2..n + 2],
        &t[3..n + 3],
        &t[4..n + 4],
    );
    for i in 0..n {
        out[i] = ((a[i] + e[i] + 4 * (b[i] + d[i]) + 6 * c[i] + 128) >> 8) as u8;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The blur in exact arithmetic, rounded once.
    fn naive(src: &Plane, border: Border) -> Vec<u8> {
        let (w, h) = (src.width(), src.height());
        let k = [1.0, 4.0, 6.0, 4.0, 1.0];
        let at = |x: isize, y: isize| f64::from(src.get(border.index(x, w), border.index(y, h)));
        let mut out = Vec::new();
        for y in 0..h as isize {
            for x in 0..w as isize {
                let mut sum = 0.0;
                for (j, kj) in k.iter().enumerate() {
                    for (i, ki) in k.iter().enumerate() {
                        sum += kj * ki * at(x + i as isize - 2, y + j as isize - 2);
                    }
                }
                out.push((sum / 256.0 + 0.5).floor() as u8);
            }
        }
        out
    }

    /// imageproc's separable filter rounds to u8 after each pass, so it may differ by 2.
    fn imageproc_blur(src: &Plane) -> Vec<u8> {
        let img = image::GrayImage::from_raw(
            src.width() as u32,
            src.height() as u32,
            src.data().to_vec(),
        )
        .unwrap();
        imageproc::filter::separable_filter_equal(&img, &BINOMIAL5).into_raw()
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]
        #[test]
        fn matches_the_naive_reference_and_imageproc(w in 1usize..24, h in 1usize..24, seed in any::<u64>()) {
            let mut state = seed | 1;
            let data = (0..w * h).map(|_| { state ^= state << 13; state ^= state >> 7; state ^= state << 17; (state >> 24) as u8 }).collect();
            let src = Plane::from_vec(w, h, data).unwrap();
            let mut dst = Plane::new(w, h);
            gaussian_blur5(&src, &mut dst, &mut Vec::new()).unwrap();
            prop_assert_eq!(dst.data(), &naive(&src, Border::Replicate)[..]);
            for (a, b) in dst.data().iter().zip(imageproc_blur(&src)) {
                prop_assert!(a.abs_diff(b) <= 2, "{} vs {}", a, b);
            }
            gaussian_blur5_border(&src, &mut dst, &mut Vec::new(), Border::Reflect101).unwrap();
            prop_assert_eq!(dst.data(), &naive(&src, Border::Reflect101)[..]);
        }
    }

    #[test]
    fn border_indices_follow_opencv() {
        let reflect = |i| Border::Reflect101.index(i, 5);
        assert_eq!([-2, -1, 0, 4, 5, 6].map(reflect), [2, 1, 0, 4, 3, 2]);
        let replicate = |i| Border::Replicate.index(i, 5);
        assert_eq!([-2, -1, 5, 6].map(replicate), [0, 0, 4, 4]);
        assert_eq!(Border::Reflect101.index(-2, 1), 0);
        assert_eq!(Border::Reflect101.index(-2, 2), 0);
        assert_eq!(Border::Reflect101.index(3, 2), 1);
    }

    #[test]
    fn flat_stays_flat_and_sizes_are_checked() {
        let src = Plane::from_vec(7, 5, vec![200; 35]).unwrap();
        let mut dst = Plane::new(7, 5);
        gaussian_blur5(&src, &mut dst, &mut Vec::new()).unwrap();
        assert!(dst.data().iter().all(|&v| v == 200));
        assert!(gaussian_blur5(&src, &mut Plane::new(5, 7), &mut Vec::new()).is_err());
    }
}

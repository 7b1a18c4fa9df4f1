//! 5×5 Gaussian blur, the binomial kernel `[1 4 6 4 1] / 16` in each direction (σ ≈ 1.0 px),
//! borders replicated.

use super::Plane;
use crate::error::SightlineError;

const KERNEL: [u32; 5] = [1, 4, 6, 4, 1];

/// Blurs `src` into `dst` (same size), using `scratch` (any length; resized once to the plane's
/// size and reused, so repeated calls on one size never allocate).
///
/// # Errors
/// [`SightlineError::FrameSizeMismatch`] when `dst` differs in size from `src`.
pub fn gaussian_blur5(
    src: &Plane,
    dst: &mut Plane,
    scratch: &mut Vec<u16>,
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
    scratch.resize(w * h, 0);
    // 1. Horizontal pass into 16× scaled sums.
    for (row, out) in src.data().chunks_exact(w).zip(scratch.chunks_exact_mut(w)) {
        for (x, o) in out.iter_mut().enumerate() {
            *o = weighted_sum(|k| u32::from(row[clamp_index(x, k, w)])) as u16;
        }
    }
    // 2. Vertical pass, then divide by 256 with rounding.
    let sums: &[u16] = scratch;
    for (y, out) in dst.data_mut().chunks_exact_mut(w).enumerate() {
        let rows = [0, 1, 2, 3, 4].map(|k| clamp_index(y, k, h) * w);
        for (x, o) in out.iter_mut().enumerate() {
            *o = ((weighted_sum(|k| u32::from(sums[rows[k] + x])) + 128) >> 8) as u8;
        }
    }
    Ok(())
}

/// `Σ KERNEL[k] · value(k)` over the five taps.
#[inline]
fn weighted_sum(value: impl Fn(usize) -> u32) -> u32 {
    KERNEL.iter().enumerate().map(|(k, w)| w * value(k)).sum()
}

/// The index of tap `k` (0–4) around `i`, clamped into `0..len`.
#[inline]
fn clamp_index(i: usize, k: usize, len: usize) -> usize {
    (i + k).saturating_sub(2).min(len - 1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The blur in exact arithmetic, rounded once.
    fn naive(src: &Plane) -> Vec<u8> {
        let (w, h) = (src.width() as i64, src.height() as i64);
        let k = [1.0, 4.0, 6.0, 4.0, 1.0];
        let at = |x: i64, y: i64| {
            f64::from(src.get(x.clamp(0, w - 1) as usize, y.clamp(0, h - 1) as usize))
        };
        let mut out = Vec::new();
        for y in 0..h {
            for x in 0..w {
                let mut sum = 0.0;
                for (j, kj) in k.iter().enumerate() {
                    for (i, ki) in k.iter().enumerate() {
                        sum += kj * ki * at(x + i as i64 - 2, y + j as i64 - 2);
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
        let kernel = [
            1.0f32 / 16.0,
            4.0 / 16.0,
            6.0 / 16.0,
            4.0 / 16.0,
            1.0 / 16.0,
        ];
        imageproc::filter::separable_filter_equal(&img, &kernel).into_raw()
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
            prop_assert_eq!(dst.data(), &naive(&src)[..]);
            for (a, b) in dst.data().iter().zip(imageproc_blur(&src)) {
                prop_assert!(a.abs_diff(b) <= 2, "{} vs {}", a, b);
            }
        }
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

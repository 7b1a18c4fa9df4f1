//! Downscaling by whole factors with area averaging, bit-exact with OpenCV's
//! `resize(…, INTER_AREA)` for whole factors (its fast path): each output pixel is the mean of
//! its `kx × ky` source block, `sum · (1/area)` in `f32` rounded half to even.

use crate::error::SightlineError;

/// A validated whole-factor area downscale between two interleaved 8-bit image sizes, with its
/// rows of column and window sums (made once per pair of sizes).
#[derive(Debug, Clone)]
pub struct AreaResizer {
    src: (usize, usize),
    dst: (usize, usize),
    channels: usize,
    factor: (usize, usize),
    sums: Vec<u16>,
    window: Vec<u16>,
}

impl AreaResizer {
    /// A downscale from `src` to `dst` (`(width, height)` pixels) of images with `channels`
    /// interleaved bytes a pixel (1–4).
    ///
    /// # Errors
    /// [`SightlineError::InvalidConfig`] unless both sizes are non-empty, each source side is a
    /// whole multiple of the output side, and a block has at most 257 pixels (its sum fits u16).
    pub fn new(
        src: (usize, usize),
        dst: (usize, usize),
        channels: usize,
    ) -> Result<Self, SightlineError> {
        if !(1..=4).contains(&channels) {
            return Err(SightlineError::config("channels", channels, "1 to 4"));
        }
        let whole = |s: usize, d: usize| (d > 0 && s % d == 0).then(|| s / d).filter(|&k| k > 0);
        let (Some(kx), Some(ky)) = (whole(src.0, dst.0), whole(src.1, dst.1)) else {
            return Err(SightlineError::config(
                "resize",
                format!("{}x{} -> {}x{}", src.0, src.1, dst.0, dst.1),
                "an output size that divides the input size",
            ));
        };
        if kx * ky > 257 {
            return Err(SightlineError::config(
                "resize",
                kx * ky,
                "at most 257 pixels a block",
            ));
        }
        Ok(Self {
            src,
            dst,
            channels,
            factor: (kx, ky),
            sums: vec![0; src.0 * channels],
            window: vec![0; src.0 * channels],
        })
    }

    /// Writes the downscaled `src` into `dst` (both row-major, interleaved).
    ///
    /// # Errors
    /// [`SightlineError::FrameSizeMismatch`] when a buffer does not have its size's bytes.
    pub fn resize(&mut self, src: &[u8], dst: &mut [u8]) -> Result<(), SightlineError> {
        let ch = self.channels;
        super::check_len(src.len(), self.src.0 * self.src.1 * ch)?;
        super::check_len(dst.len(), self.dst.0 * self.dst.1 * ch)?;
        let ((kx, ky), row_len) = (self.factor, self.src.0 * ch);
        let scale = 1.0 / (kx * ky) as f32;
        for (y, out) in dst.chunks_exact_mut(self.dst.0 * ch).enumerate() {
            // 1. Sum the block's source rows, column by column.
            let rows = &src[y * ky * row_len..(y + 1) * ky * row_len];
            self.sums.fill(0);
            for row in rows.chunks_exact(row_len) {
                for (s, &v) in self.sums.iter_mut().zip(row) {
                    *s += u16::from(v);
                }
            }
            // 2. Window sums along the row: `window[i] = Σ_k sums[i + k·ch]`, kx shifted adds.
            let n = row_len - (kx - 1) * ch;
            let (sums, window) = (&self.sums, &mut self.window[..n]);
            window.copy_from_slice(&sums[..n]);
            for k in 1..kx {
                for (w, &v) in window.iter_mut().zip(&sums[k * ch..k * ch + n]) {
                    *w += v;
                }
            }
            // 3. Every kx-th pixel's window is a block: scale and round half to even.
            for (o, block) in out.chunks_exact_mut(ch).zip(window.chunks(kx * ch)) {
                for (v, &sum) in o.iter_mut().zip(block) {
                    *v = (f32::from(sum) * scale).round_ties_even() as u8;
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The block means in exact arithmetic, rounded half to even.
    fn naive(
        src: &[u8],
        (w, _h): (usize, usize),
        (dw, dh): (usize, usize),
        (kx, ky): (usize, usize),
        ch: usize,
    ) -> Vec<u8> {
        let mut out = Vec::new();
        for y in 0..dh {
            for x in 0..dw {
                for c in 0..ch {
                    let mut sum = 0u32;
                    for j in 0..ky {
                        for i in 0..kx {
                            sum += u32::from(src[((y * ky + j) * w + x * kx + i) * ch + c]);
                        }
                    }
                    out.push((f64::from(sum) / (kx * ky) as f64).round_ties_even() as u8);
                }
            }
        }
        out
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(17), ..ProptestConfig::default() })]
        #[test]
        fn matches_the_naive_block_means(dw in 1usize..12, dh in 1usize..8, kx in 1usize..6, ky in 1usize..6, ch in 1usize..5, seed in any::<u64>()) {
            let (w, h) = (dw * kx, dh * ky);
            let mut state = seed | 1;
            let src: Vec<u8> = (0..w * h * ch).map(|_| { state ^= state << 13; state ^= state >> 7; state ^= state << 17; (state >> 24) as u8 }).collect();
            let mut dst = vec![0; dw * dh * ch];
            AreaResizer::new((w, h), (dw, dh), ch).unwrap().resize(&src, &mut dst).unwrap();
            prop_assert_eq!(dst, naive(&src, (w, h), (dw, dh), (kx, ky), ch));
        }
    }

    #[test]
    fn halves_round_to_even_and_bad_sizes_are_errors() {
        let mut r = AreaResizer::new((2, 1), (1, 1), 1).unwrap();
        let mut out = [0];
        for (src, want) in [([0, 1], 0), ([1, 2], 2), ([2, 3], 2), ([254, 255], 254)] {
            r.resize(&src, &mut out).unwrap();
            assert_eq!(out[0], want, "{src:?}");
        }
        assert!(r.resize(&[0, 1, 2], &mut out).is_err());
        assert!(AreaResizer::new((10, 10), (3, 5), 4).is_err());
        assert!(AreaResizer::new((10, 10), (0, 5), 4).is_err());
        assert!(AreaResizer::new((10, 10), (5, 5), 5).is_err());
        assert!(AreaResizer::new((340, 10), (1, 1), 1).is_err());
    }
}

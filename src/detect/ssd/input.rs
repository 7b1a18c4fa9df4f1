//! A crop of the frame as the network's input: [`input_from_rgba`].

use super::{Tile, INPUT_LEN, INPUT_SIDE};
use crate::error::SightlineError;
use crate::vision::check_len;

/// How a runtime lays out the network's 300 × 300 × 3 input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputLayout {
    /// `1 × 3 × 300 × 300`: one plane per channel (the ONNX conversion, run by tract natively).
    ChannelsFirst,
    /// `1 × 300 × 300 × 3`: the channels of each pixel together (the original TFLite model,
    /// run by LiteRT.js in the browser).
    ChannelsLast,
}

impl InputLayout {
    /// Index in the input of channel `c` of output pixel (`ox`, `oy`).
    #[inline]
    fn index(self, c: usize, ox: usize, oy: usize) -> usize {
        match self {
            Self::ChannelsFirst => (c * INPUT_SIDE + oy) * INPUT_SIDE + ox,
            Self::ChannelsLast => (oy * INPUT_SIDE + ox) * 3 + c,
        }
    }
}

/// Resamples the square `tile` of an RGBA frame into the network input `dst`
/// (300 × 300 × 3 in `layout`, RGB, values in [−1, 1]) by bilinear interpolation.
///
/// # Errors
/// [`SightlineError::FrameSizeMismatch`] when `rgba` is not `4 × width × height` bytes or `dst`
/// is not [`INPUT_LEN`] long.
pub fn input_from_rgba(
    rgba: &[u8],
    width: usize,
    height: usize,
    tile: &Tile,
    layout: InputLayout,
    dst: &mut [f32],
) -> Result<(), SightlineError> {
    check_len(rgba.len(), width * height * 4)?;
    check_len(dst.len(), INPUT_LEN)?;
    if width == 0 || height == 0 {
        return Ok(());
    }
    let scale = tile.side / INPUT_SIDE as f64;
    for oy in 0..INPUT_SIDE {
        let (y0, y1, fy) = taps(tile.y0 + (oy as f64 + 0.5) * scale - 0.5, height);
        for ox in 0..INPUT_SIDE {
            let (x0, x1, fx) = taps(tile.x0 + (ox as f64 + 0.5) * scale - 0.5, width);
            let at = |x: usize, y: usize, c: usize| f32::from(rgba[(y * width + x) * 4 + c]);
            for c in 0..3 {
                let top = at(x0, y0, c) * (1.0 - fx) + at(x1, y0, c) * fx;
                let bottom = at(x0, y1, c) * (1.0 - fx) + at(x1, y1, c) * fx;
                let value = top * (1.0 - fy) + bottom * fy;
                dst[layout.index(c, ox, oy)] = value / 127.5 - 1.0;
            }
        }
    }
    Ok(())
}

/// The two source indices around continuous coordinate `pos` (clamped into `0..len`) and the
/// weight of the second.
#[inline]
fn taps(pos: f64, len: usize) -> (usize, usize, f32) {
    let clamped = pos.clamp(0.0, (len - 1) as f64);
    let i = clamped.floor() as usize;
    (i, (i + 1).min(len - 1), (clamped - i as f64) as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn input_is_rgb_in_minus_one_to_one_in_either_layout() {
        let (w, h) = (4, 4);
        // Every pixel differs, so that a transposed index would be caught.
        let rgba: Vec<u8> = (0..w * h)
            .flat_map(|i| [255u8, (i * 16) as u8, 51, 255])
            .collect();
        let tile = Tile::in_frame(0.0, 0.0, 4.0, 4.0, 4.0);
        let mut first = vec![0.0; INPUT_LEN];
        let mut last = vec![0.0; INPUT_LEN];
        input_from_rgba(&rgba, w, h, &tile, InputLayout::ChannelsFirst, &mut first).unwrap();
        input_from_rgba(&rgba, w, h, &tile, InputLayout::ChannelsLast, &mut last).unwrap();
        let plane = INPUT_SIDE * INPUT_SIDE;
        assert!((first[0] - 1.0).abs() < 1e-6 && (first[plane] + 1.0).abs() < 1e-6);
        assert!((first[2 * plane + 1234] - (51.0 / 127.5 - 1.0)).abs() < 1e-6);
        for (ox, oy) in [(0, 0), (299, 0), (17, 250), (299, 299)] {
            for c in 0..3 {
                let a = first[(c * INPUT_SIDE + oy) * INPUT_SIDE + ox];
                let b = last[(oy * INPUT_SIDE + ox) * 3 + c];
                assert_eq!(a, b, "channel {c} at ({ox}, {oy})");
            }
        }
        // The green ramp rises along the row in both.
        assert!(last[3 * 299 + 1] > last[1] && first[plane + 299] > first[plane]);
        assert!(input_from_rgba(
            &rgba[4..],
            w,
            h,
            &tile,
            InputLayout::ChannelsLast,
            &mut last
        )
        .is_err());
    }
}

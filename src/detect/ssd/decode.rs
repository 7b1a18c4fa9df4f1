//! The network's raw outputs as boxes in frame pixels: [`SsdDecoder`].

use super::{Class, Detection, Tile, INPUT_SIDE, NUM_ANCHORS, NUM_CLASSES};
use crate::box_px::BoxPx;
use crate::error::SightlineError;
use crate::vision::check_len;

/// An anchor box, normalised to the network input (centre and size in 0–1).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Anchor {
    x: f32,
    y: f32,
    w: f32,
    h: f32,
}

/// The decoder: the 1917 anchors, computed once.
#[derive(Debug, Clone)]
pub struct SsdDecoder {
    anchors: Vec<Anchor>,
}

impl Default for SsdDecoder {
    fn default() -> Self {
        Self::new()
    }
}

/// `SsdAnchorsCalculator` options of the OIDv4 model.
const STRIDES: [usize; 6] = [16, 32, 64, 128, 256, 512];
const ASPECT_RATIOS: [f32; 5] = [1.0, 2.0, 0.5, 3.0, 0.3333];
const MIN_SCALE: f32 = 0.2;
const MAX_SCALE: f32 = 0.95;
/// The smallest anchor's side (fraction of the network's input): the first layer's extra
/// square anchor. An object much smaller than this in a tile is below what the network was
/// built to find there ([`super::Tile::sees`]).
pub const SMALLEST_ANCHOR_SCALE: f32 = 0.1;
/// Box coding scales (`x_scale`, `y_scale`, `w_scale`, `h_scale`).
const XY_SCALE: f32 = 10.0;
const WH_SCALE: f32 = 5.0;

fn layer_scale(layer: usize) -> f32 {
    MIN_SCALE + (MAX_SCALE - MIN_SCALE) * layer as f32 / (STRIDES.len() - 1) as f32
}

impl SsdDecoder {
    /// Builds the anchors.
    #[must_use]
    pub fn new() -> Self {
        let mut anchors = Vec::with_capacity(NUM_ANCHORS);
        for (layer, &stride) in STRIDES.iter().enumerate() {
            let scale = layer_scale(layer);
            // (scale, aspect ratio) of each anchor at one feature-map cell.
            let shapes: Vec<(f32, f32)> = if layer == 0 {
                vec![(SMALLEST_ANCHOR_SCALE, 1.0), (scale, 2.0), (scale, 0.5)]
            } else {
                let next = if layer + 1 == STRIDES.len() {
                    1.0
                } else {
                    layer_scale(layer + 1)
                };
                let mut s: Vec<(f32, f32)> = ASPECT_RATIOS.iter().map(|&r| (scale, r)).collect();
                s.push(((scale * next).sqrt(), 1.0));
                s
            };
            let cells = INPUT_SIDE.div_ceil(stride);
            for y in 0..cells {
                for x in 0..cells {
                    for &(s, ratio) in &shapes {
                        anchors.push(Anchor {
                            x: (x as f32 + 0.5) / cells as f32,
                            y: (y as f32 + 0.5) / cells as f32,
                            w: s * ratio.sqrt(),
                            h: s / ratio.sqrt(),
                        });
                    }
                }
            }
        }
        Self { anchors }
    }

    /// Decodes one inference's raw outputs — `boxes` (1917 × 4: `ty, tx, th, tw`) and `logits`
    /// (1917 × 24) — for `tile`, appending every box whose best class scores at least
    /// `min_score` to `out`, in frame pixels.
    ///
    /// # Errors
    /// [`SightlineError::FrameSizeMismatch`] when the outputs have the wrong lengths.
    pub fn decode(
        &self,
        boxes: &[f32],
        logits: &[f32],
        tile: &Tile,
        min_score: f32,
        out: &mut Vec<Detection>,
    ) -> Result<(), SightlineError> {
        check_len(boxes.len(), NUM_ANCHORS * 4)?;
        check_len(logits.len(), NUM_ANCHORS * NUM_CLASSES)?;
        let min_logit = (min_score / (1.0 - min_score)).ln();
        let side = tile.side;
        for ((anchor, raw), scores) in self
            .anchors
            .iter()
            .zip(boxes.chunks_exact(4))
            .zip(logits.chunks_exact(NUM_CLASSES))
        {
            let (class, &logit) = scores
                .iter()
                .enumerate()
                .skip(1)
                .max_by(|a, b| a.1.total_cmp(b.1))
                .unwrap_or((0, &f32::NEG_INFINITY));
            let Some(class) = Class::from_index(class) else {
                continue;
            };
            if logit.is_nan() || logit < min_logit {
                continue;
            }
            let cy = raw[0] / XY_SCALE * anchor.h + anchor.y;
            let cx = raw[1] / XY_SCALE * anchor.w + anchor.x;
            let h = (raw[2] / WH_SCALE).exp() * anchor.h;
            let w = (raw[3] / WH_SCALE).exp() * anchor.w;
            let to_px = |v: f32, origin: f64| origin + f64::from(v) * side;
            let box_px = BoxPx::new(
                to_px(cx - w / 2.0, tile.x0),
                to_px(cy - h / 2.0, tile.y0),
                to_px(cx + w / 2.0, tile.x0),
                to_px(cy + h / 2.0, tile.y0),
            );
            out.push(Detection {
                class,
                score: 1.0 / (1.0 + (-logit).exp()),
                box_px,
                cut_edges: tile.cut_edges(&box_px),
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn there_are_1917_anchors_like_mediapipe() {
        let d = SsdDecoder::new();
        assert_eq!(d.anchors.len(), NUM_ANCHORS);
        // Lowest layer: 19×19 cells of 3 anchors; its first anchor is the small 0.1 square.
        let first = d.anchors[0];
        assert!((first.x - 0.5 / 19.0).abs() < 1e-6 && (first.w - 0.1).abs() < 1e-6);
        // The last anchor: 1×1 cell, interpolated scale √(0.95 · 1).
        let last = d.anchors[NUM_ANCHORS - 1];
        assert!((last.x - 0.5).abs() < 1e-6 && (last.w - 0.95f32.sqrt()).abs() < 1e-6);
    }

    /// Raw outputs with zero box offsets and one anchor scoring `logit` for `class`.
    fn raw_for(index: usize, class: usize, logit: f32) -> (Vec<f32>, Vec<f32>) {
        let boxes = vec![0.0; NUM_ANCHORS * 4];
        let mut logits = vec![-10.0; NUM_ANCHORS * NUM_CLASSES];
        logits[index * NUM_CLASSES + class] = logit;
        (boxes, logits)
    }

    #[test]
    fn decoding_a_zero_offset_gives_the_anchor_in_frame_pixels() {
        let d = SsdDecoder::new();
        let index = 1083 + 45 * 6; // layer 1, cell (5, 4), first aspect ratio
        let (boxes, logits) = raw_for(index, 4, 2.0);
        let tile = Tile::in_frame(100.0, 20.0, 600.0, 1000.0, 1000.0);
        let mut out = vec![];
        d.decode(&boxes, &logits, &tile, 0.5, &mut out).unwrap();
        assert_eq!(out.len(), 1);
        let det = out[0];
        assert_eq!(det.class, Class::Person);
        assert!((det.score - 0.880_797).abs() < 1e-5);
        let a = d.anchors[index];
        let cx = 100.0 + f64::from(a.x) * 600.0;
        assert!((det.box_px.centre_x() - cx).abs() < 1e-3);
        assert!((det.box_px.width() - f64::from(a.w) * 600.0).abs() < 1e-3);
        // Below the threshold, and the background class, give nothing.
        let (boxes, logits) = raw_for(index, 0, 5.0);
        out.clear();
        d.decode(&boxes, &logits, &tile, 0.5, &mut out).unwrap();
        assert!(out.is_empty());
        assert!(d
            .decode(&boxes[1..], &logits, &tile, 0.5, &mut out)
            .is_err());
    }
}

//! Decoding of MediaPipe's SSD-MobileNetV2 (OpenImages v4, 24 classes) — everything around the
//! network, which itself runs elsewhere: natively in the `sightline-ssd` crate (tract, on the
//! ONNX conversion), in the browser in LiteRT.js (on the original TFLite file, driven by
//! `sightline-web-ssd`):
//!
//! 1. [`TilePlan`]: which square crops of a frame to feed the 300×300 network. A wide frame
//!    (KITTI's 1242×375) squeezed to a square shrinks objects 3× horizontally; square tiles keep
//!    their shape, and extra half-height tiles along the horizon band magnify the far, small
//!    objects that sit there (the camera model says where the horizon is).
//! 2. [`input_from_rgba`]: bilinear resampling of a crop into the network's input, RGB in
//!    [−1, 1], channels first (the ONNX conversion) or last (the TFLite original).
//! 3. [`SsdDecoder::decode`]: anchors (MediaPipe's `SsdAnchorsCalculator`: 6 layers, scales
//!    0.2–0.95, strides 16…512, aspect ratios 1, 2, ½, 3, ⅓ plus one interpolated scale, a
//!    reduced lowest layer, offset 0.5 → 1917 anchors), box decoding (`x, y` scaled by 10,
//!    `h, w` by 5 and exponentiated), sigmoid class scores, class 0 ("???") ignored.
//! 4. [`non_max_suppression`]: greedy, per class, over all tiles of a frame. A box reaching a
//!    tile edge that lies inside the frame is the visible part of an object that may go on
//!    beyond the tile (a near person cut at the knees by a horizon-zoom tile): it yields to a
//!    box of the same class from another tile that holds most of it, however they score.
//!
//! The settings follow MediaPipe's `object_detection_oid_v4_cpu.pbtxt` (Apache-2.0).

use serde::Serialize;

use crate::error::SightlineError;
use crate::vision::check_len;

/// Side of the network's square input (pixels).
pub const INPUT_SIDE: usize = 300;
/// Values in one network input: 3 × 300 × 300.
pub const INPUT_LEN: usize = 3 * INPUT_SIDE * INPUT_SIDE;
/// Anchors, and so boxes, per inference.
pub const NUM_ANCHORS: usize = 1917;
/// Classes per box, including the background class 0.
pub const NUM_CLASSES: usize = 24;

/// The model's label map, in class-index order (class 0 is background).
pub const LABELS: [&str; NUM_CLASSES] = [
    "???",
    "Bicycle",
    "Boot",
    "Laptop",
    "Person",
    "Chair",
    "Cattle",
    "Desk",
    "Cat",
    "Computer mouse",
    "Computer monitor",
    "Box",
    "Mug",
    "Coffee cup",
    "Stationary bicycle",
    "Table",
    "Bottle",
    "High heels",
    "Vehicle",
    "Footwear",
    "Dog",
    "Book",
    "Camera",
    "Car",
];

/// One detected object.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Detection {
    /// Class label from [`LABELS`].
    pub label: &'static str,
    /// Class index into [`LABELS`].
    #[serde(skip)]
    pub class: usize,
    /// Confidence in 0–1 (sigmoid of the class logit).
    pub score: f32,
    /// Box `[x1, y1, x2, y2]` in pixels of the frame the tiles were cut from.
    #[serde(rename = "box")]
    pub box_px: [f64; 4],
    /// The sides (left, top, right, bottom) at which the box reaches an edge of its tile that
    /// lies inside the frame: there the object may go on beyond what the tile showed.
    #[serde(skip)]
    pub cut_edges: [bool; 4],
}

impl Detection {
    /// Values per detection in a flat array: class index, score, x1, y1, x2, y2.
    pub const FLAT_LEN: usize = 6;

    /// A detection of class index `class` (into [`LABELS`]), or `None` for the background class,
    /// an index out of range, or a score outside 0–1.
    #[must_use]
    pub fn from_class(class: usize, score: f32, box_px: [f64; 4]) -> Option<Self> {
        let valid = (1..NUM_CLASSES).contains(&class) && (0.0..=1.0).contains(&score);
        valid.then(|| Self {
            label: LABELS[class],
            class,
            score,
            box_px,
            cut_edges: [false; 4],
        })
    }

    /// Reads detections from a flat array of [`Detection::FLAT_LEN`] values each, scaling the
    /// boxes by `scale` (e.g. from the detector's frame to the working frame); invalid entries
    /// are skipped. Calls `each` per detection, so that nothing is allocated.
    pub fn each_from_flat(flat: &[f64], scale: f64, mut each: impl FnMut(Self)) {
        for chunk in flat.chunks_exact(Self::FLAT_LEN) {
            let class = chunk[0];
            if !(class.is_finite() && class >= 0.0 && class.fract() == 0.0) {
                continue;
            }
            let box_px = [
                chunk[2] * scale,
                chunk[3] * scale,
                chunk[4] * scale,
                chunk[5] * scale,
            ];
            if let Some(d) = Self::from_class(class as usize, chunk[1] as f32, box_px) {
                each(d);
            }
        }
    }

    /// This detection as [`Detection::FLAT_LEN`] values, appended to `out`.
    pub fn push_flat(&self, out: &mut Vec<f64>) {
        out.extend([self.class as f64, f64::from(self.score)]);
        out.extend(self.box_px);
    }
}

/// A square crop of the frame: origin and side (pixels).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Tile {
    /// Left column (pixels).
    pub x0: f64,
    /// Top row (pixels).
    pub y0: f64,
    /// Side (pixels).
    pub side: f64,
    /// Which edges (left, top, right, bottom) lie inside the frame, so that an object reaching
    /// them may continue beyond the tile.
    #[serde(skip)]
    pub inner_edges: [bool; 4],
}

/// How close to a tile's edge a box must come to count as reaching it (fraction of the side).
const EDGE_MARGIN: f64 = 0.03;
/// Fraction of a tile-cut box that a box of the same class must cover to stand for it.
const CUT_COVERAGE: f64 = 0.6;
/// How far past a cut side another box must reach to show the object going on (fraction of the
/// cut box's extent across that side).
const CUT_BEYOND: f64 = 0.1;

impl Tile {
    /// A tile of `side` at `(x0, y0)` in a `width × height` frame (pixels).
    #[must_use]
    pub fn in_frame(x0: f64, y0: f64, side: f64, width: f64, height: f64) -> Self {
        let inside = |edge: f64, len: f64| edge > 0.5 && edge < len - 0.5;
        Self {
            x0,
            y0,
            side,
            inner_edges: [
                inside(x0, width),
                inside(y0, height),
                inside(x0 + side, width),
                inside(y0 + side, height),
            ],
        }
    }

    /// The sides (left, top, right, bottom) at which box `b` (frame pixels) reaches one of the
    /// tile's inner edges.
    #[must_use]
    pub fn cut_edges(&self, b: &[f64; 4]) -> [bool; 4] {
        let margin = EDGE_MARGIN * self.side;
        let edges = [self.x0, self.y0, self.x0 + self.side, self.y0 + self.side];
        let reaches = [
            b[0] <= edges[0] + margin,
            b[1] <= edges[1] + margin,
            b[2] >= edges[2] - margin,
            b[3] >= edges[3] - margin,
        ];
        std::array::from_fn(|i| self.inner_edges[i] && reaches[i])
    }
}

/// The crops fed to the network for one frame size.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TilePlan {
    /// The crops, at most [`TilePlan::MAX_TILES`].
    pub tiles: Vec<Tile>,
}

impl TilePlan {
    /// Most crops per frame.
    pub const MAX_TILES: usize = 12;

    /// Square tiles covering a `width × height` frame: side = the short side, evenly spaced along
    /// the long side with overlap. With `horizon_row` (pixels, from the pose or the camera model),
    /// `zoom_rows` rows of tiles of half that side are added across the frame, centred on the
    /// horizon, where distant objects appear small — only when the horizon is in the frame: a
    /// camera pitched down far enough to put it above the top sees no distant objects, and
    /// magnified tiles of the near floor and walls only invite false detections (the e2e
    /// scene's wall, zoomed, scored 0.76 as a "Laptop").
    #[must_use]
    pub fn new(width: usize, height: usize, horizon_row: Option<f64>, zoom: bool) -> Self {
        let (w, h) = (width as f64, height as f64);
        let side = w.min(h);
        let mut tiles = Vec::with_capacity(Self::MAX_TILES);
        push_row_of_tiles(&mut tiles, w, h, side, 0.0, 0.2);
        let in_frame = |r: &f64| r.is_finite() && (0.0..h).contains(r);
        if let (true, Some(horizon)) = (zoom, horizon_row.filter(in_frame)) {
            let small = side / 2.0;
            let y0 = (horizon - small * 0.5).clamp(0.0, (h - small).max(0.0));
            push_row_of_tiles(&mut tiles, w, h, small, y0, 0.25);
        }
        Self { tiles }
    }
}

/// Adds a horizontal row of square tiles of `side` at `y0`, overlapping by at least `overlap`
/// of a side, spanning the full width (and, for a tall frame, a column spanning the height).
fn push_row_of_tiles(tiles: &mut Vec<Tile>, w: f64, h: f64, side: f64, y0: f64, overlap: f64) {
    let along = |length: f64| -> usize {
        if length <= side {
            1
        } else {
            ((length - side) / (side * (1.0 - overlap))).ceil() as usize + 1
        }
    };
    let (nx, ny) = (along(w), if side >= w.min(h) { along(h) } else { 1 });
    for j in 0..ny {
        for i in 0..nx {
            if tiles.len() == TilePlan::MAX_TILES {
                return;
            }
            let x0 = if nx == 1 {
                0.0
            } else {
                (w - side) * i as f64 / (nx - 1) as f64
            };
            let y = if ny == 1 {
                y0
            } else {
                (h - side) * j as f64 / (ny - 1) as f64
            };
            tiles.push(Tile::in_frame(x0, y, side, w, h));
        }
    }
}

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

/// Boxes of one class overlapping by more than this (IoU, 0–1) are one object.
pub const NMS_IOU: f64 = 0.45;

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
                vec![(0.1, 1.0), (scale, 2.0), (scale, 0.5)]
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
            if logit.is_nan() || logit < min_logit {
                continue;
            }
            let cy = raw[0] / XY_SCALE * anchor.h + anchor.y;
            let cx = raw[1] / XY_SCALE * anchor.w + anchor.x;
            let h = (raw[2] / WH_SCALE).exp() * anchor.h;
            let w = (raw[3] / WH_SCALE).exp() * anchor.w;
            let to_px = |v: f32, origin: f64| origin + f64::from(v) * side;
            let box_px = [
                to_px(cx - w / 2.0, tile.x0),
                to_px(cy - h / 2.0, tile.y0),
                to_px(cx + w / 2.0, tile.x0),
                to_px(cy + h / 2.0, tile.y0),
            ];
            out.push(Detection {
                label: LABELS[class],
                class,
                score: 1.0 / (1.0 + (-logit).exp()),
                box_px,
                cut_edges: tile.cut_edges(&box_px),
            });
        }
        Ok(())
    }
}

/// Intersection over union of two boxes `[x1, y1, x2, y2]`.
#[must_use]
pub fn iou(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    let inter = intersection(a, b);
    ratio(inter, area(a) + area(b) - inter)
}

/// Area of box `r` (pixels²), 0 for an empty box.
#[must_use]
pub fn area(r: &[f64; 4]) -> f64 {
    (r[2] - r[0]).max(0.0) * (r[3] - r[1]).max(0.0)
}

/// Area shared by boxes `a` and `b` (pixels²).
fn intersection(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    let iw = (a[2].min(b[2]) - a[0].max(b[0])).max(0.0);
    let ih = (a[3].min(b[3]) - a[1].max(b[1])).max(0.0);
    iw * ih
}

/// `part / whole`, or 0 when `whole` is not positive.
fn ratio(part: f64, whole: f64) -> f64 {
    if whole > 0.0 {
        part / whole
    } else {
        0.0
    }
}

/// The fraction of box `part`'s area that box `whole` covers (0–1).
#[must_use]
pub fn coverage(part: &[f64; 4], whole: &[f64; 4]) -> f64 {
    ratio(intersection(part, whole), area(part))
}

/// True when `whole` covers most of the tile-cut box `part` and reaches past one of its cut
/// sides: the object goes on where `part`'s tile stopped.
fn continues(part: &Detection, whole: &[f64; 4]) -> bool {
    let b = &part.box_px;
    let (w, h) = (b[2] - b[0], b[3] - b[1]);
    let beyond = [
        b[0] - whole[0] >= CUT_BEYOND * w,
        b[1] - whole[1] >= CUT_BEYOND * h,
        whole[2] - b[2] >= CUT_BEYOND * w,
        whole[3] - b[3] >= CUT_BEYOND * h,
    ];
    coverage(b, whole) >= CUT_COVERAGE && (0..4).any(|i| part.cut_edges[i] && beyond[i])
}

/// Greedy non-maximum suppression, per class, in place (no allocation). First every box cut by
/// its tile is dropped where another box of its class shows the object going on past the cut,
/// whatever the two score; then, best score first, each box is dropped when a kept box of its
/// class overlaps it by more than `iou_threshold`.
pub fn non_max_suppression(detections: &mut Vec<Detection>, iou_threshold: f64) {
    let mut i = 0;
    while i < detections.len() {
        let part = detections[i];
        let continued = part.cut_edges.contains(&true)
            && detections
                .iter()
                .enumerate()
                .any(|(j, d)| j != i && d.class == part.class && continues(&part, &d.box_px));
        if continued {
            detections.swap_remove(i);
        } else {
            i += 1;
        }
    }
    detections.sort_unstable_by(|a, b| b.score.total_cmp(&a.score));
    let mut kept = 0;
    for i in 0..detections.len() {
        let candidate = detections[i];
        let suppressed = detections[..kept].iter().any(|k| {
            k.class == candidate.class && iou(&k.box_px, &candidate.box_px) > iou_threshold
        });
        if !suppressed {
            detections[kept] = candidate;
            kept += 1;
        }
    }
    detections.truncate(kept);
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
        assert_eq!(det.label, "Person");
        assert!((det.score - 0.880_797).abs() < 1e-5);
        let a = d.anchors[index];
        let cx = 100.0 + f64::from(a.x) * 600.0;
        assert!(((det.box_px[0] + det.box_px[2]) / 2.0 - cx).abs() < 1e-3);
        assert!((det.box_px[2] - det.box_px[0] - f64::from(a.w) * 600.0).abs() < 1e-3);
        // Below the threshold, and the background class, give nothing.
        let (boxes, logits) = raw_for(index, 0, 5.0);
        out.clear();
        d.decode(&boxes, &logits, &tile, 0.5, &mut out).unwrap();
        assert!(out.is_empty());
        assert!(d
            .decode(&boxes[1..], &logits, &tile, 0.5, &mut out)
            .is_err());
    }

    #[test]
    fn nms_keeps_the_best_per_class() {
        let det = |class: usize, score: f32, x: f64| Detection {
            label: LABELS[class],
            class,
            score,
            box_px: [x, 0.0, x + 10.0, 10.0],
            cut_edges: [false; 4],
        };
        let mut d = vec![
            det(4, 0.6, 0.0),
            det(4, 0.9, 1.0),
            det(23, 0.7, 1.0),
            det(4, 0.8, 50.0),
        ];
        non_max_suppression(&mut d, 0.5);
        let kept: Vec<(usize, f32)> = d.iter().map(|d| (d.class, d.score)).collect();
        assert_eq!(kept, [(4, 0.9), (4, 0.8), (23, 0.7)]);
        assert!((iou(&[0.0, 0.0, 2.0, 2.0], &[1.0, 1.0, 3.0, 3.0]) - 1.0 / 7.0).abs() < 1e-12);
    }

    #[test]
    fn a_box_cut_by_its_tile_yields_to_the_whole_object_from_another() {
        // KITTI frame 000015: a person 133–317 px tall seen whole by a full-height tile, and
        // cut at the knees (row 274) by a horizon-zoom tile, where it scored higher.
        let (w, h) = (1242.0, 375.0);
        let full = Tile::in_frame(867.0, 0.0, 375.0, w, h);
        let zoom = Tile::in_frame(932.0, 87.0, 187.0, w, h);
        assert_eq!(full.inner_edges, [true, false, false, false]);
        assert_eq!(zoom.inner_edges, [true, true, true, true]);
        let whole = [1021.0, 133.0, 1101.0, 317.0];
        let knees = [1025.0, 135.0, 1098.0, 278.0];
        assert_eq!(full.cut_edges(&whole), [false; 4]);
        assert_eq!(zoom.cut_edges(&knees), [false, false, false, true]);
        let det = |score: f32, box_px: [f64; 4], tile: &Tile| Detection {
            cut_edges: tile.cut_edges(&box_px),
            ..Detection::from_class(4, score, box_px).unwrap()
        };
        let mut d = vec![det(0.9, knees, &zoom), det(0.7, whole, &full)];
        non_max_suppression(&mut d, 0.5);
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].box_px, whole);
        // Without a box standing for the whole object, the cut one is kept.
        let mut alone = vec![det(0.9, knees, &zoom)];
        non_max_suppression(&mut alone, 0.5);
        assert_eq!(alone.len(), 1);
        // Nor when the other box ends where it does: a small far car near a zoom tile's side,
        // whose sharper, better-scoring zoomed box wins the plain NMS.
        let near_side = [1108.0, 170.0, 1118.0, 180.0];
        let coarse = [1107.0, 169.0, 1118.5, 181.0];
        assert_eq!(zoom.cut_edges(&near_side), [false, false, true, false]);
        let mut far = vec![det(0.6, near_side, &zoom), det(0.5, coarse, &full)];
        non_max_suppression(&mut far, 0.5);
        assert_eq!((far.len(), far[0].box_px), (1, near_side));
        // A box at the frame's own edge is not cut by the tile.
        assert_eq!(full.cut_edges(&[1100.0, 200.0, 1242.0, 375.0]), [false; 4]);
    }

    #[test]
    fn flat_round_trip_skips_what_is_not_a_detection() {
        let d = Detection::from_class(4, 0.8, [1.0, 2.0, 3.0, 4.0]).unwrap();
        let mut flat = vec![];
        d.push_flat(&mut flat);
        flat.extend([0.0, 0.9, 0.0, 0.0, 1.0, 1.0]); // background
        flat.extend([99.0, 0.9, 0.0, 0.0, 1.0, 1.0]); // no such class
        flat.extend([2.5, 0.9, 0.0, 0.0, 1.0, 1.0]); // not an index
        flat.extend([f64::NAN, 0.9, 0.0, 0.0, 1.0, 1.0]);
        flat.extend([23.0, 7.0, 0.0, 0.0, 1.0, 1.0]); // not a score
        let mut back = vec![];
        Detection::each_from_flat(&flat, 2.0, |d| back.push(d));
        assert_eq!(back.len(), 1);
        assert_eq!(
            (back[0].label, back[0].box_px),
            ("Person", [2.0, 4.0, 6.0, 8.0])
        );
    }

    #[test]
    fn tiles_cover_wide_and_tall_frames() {
        let wide = TilePlan::new(1242, 375, Some(180.0), true);
        let full: Vec<&Tile> = wide.tiles.iter().filter(|t| t.side == 375.0).collect();
        assert_eq!(full.len(), 4);
        assert_eq!(full[0].x0, 0.0);
        assert!((full[3].x0 + 375.0 - 1242.0).abs() < 1e-9);
        let zoomed: Vec<&Tile> = wide.tiles.iter().filter(|t| t.side < 375.0).collect();
        assert!(
            !zoomed.is_empty()
                && zoomed
                    .iter()
                    .all(|t| t.y0 <= 180.0 && t.y0 + t.side >= 180.0)
        );
        assert!(wide.tiles.len() <= TilePlan::MAX_TILES);
        // A horizon above or below the frame adds no zoomed tiles.
        for outside in [-56.0, 375.0, 900.0] {
            let plan = TilePlan::new(1242, 375, Some(outside), true);
            assert!(plan.tiles.iter().all(|t| t.side == 375.0), "{outside}");
        }
        let tall = TilePlan::new(240, 320, None, false);
        assert_eq!(tall.tiles.len(), 2);
        assert!((tall.tiles[1].y0 - 80.0).abs() < 1e-9);
    }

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

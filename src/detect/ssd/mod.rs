//! Decoding of MediaPipe's SSD-MobileNetV2 (OpenImages v4, 24 classes) — everything around the
//! network, which itself runs elsewhere: natively in the `sightline-ssd` crate (tract, on the
//! ONNX conversion), in the browser in LiteRT.js (on the original TFLite file, driven by
//! `sightline-web-ssd`):
//!
//! 1. [`TilePlan`] (`tiles`): which square crops of a frame to feed the 300×300 network. A wide frame
//!    (KITTI's 1242×375) squeezed to a square shrinks objects 3× horizontally; square tiles keep
//!    their shape, and extra half-height tiles along the horizon band magnify the far, small
//!    objects that sit there (the camera model says where the horizon is).
//! 2. [`input_from_rgba`] (`input`): bilinear resampling of a crop into the network's input, RGB in
//!    [−1, 1], channels first (the ONNX conversion) or last (the TFLite original).
//! 3. [`SsdDecoder::decode`] (`decode`): anchors (MediaPipe's `SsdAnchorsCalculator`: 6 layers, scales
//!    0.2–0.95, strides 16…512, aspect ratios 1, 2, ½, 3, ⅓ plus one interpolated scale, a
//!    reduced lowest layer, offset 0.5 → 1917 anchors), box decoding (`x, y` scaled by 10,
//!    `h, w` by 5 and exponentiated), sigmoid class scores, class 0 ("???") ignored.
//! 4. [`non_max_suppression`] (`nms`): greedy, per class, over all tiles of a frame. A box reaching a
//!    tile edge that lies inside the frame is the visible part of an object that may go on
//!    beyond the tile (a near person cut at the knees by a horizon-zoom tile): it yields to a
//!    box of the same class from another tile that holds most of it, however they score.
//!
//! The settings follow MediaPipe's `object_detection_oid_v4_cpu.pbtxt` (Apache-2.0).

mod decode;
mod input;
mod nms;
mod tiles;

pub use decode::SsdDecoder;
pub use input::{input_from_rgba, InputLayout};
pub use nms::{continues, non_max_suppression, DUPLICATE_IOU, NMS_IOU};
pub use tiles::{
    full_frame_min_side_px, tiles_cover, tiles_see, Pace, Tile, TilePlan, TILES_PER_TURN,
    ZOOMED_ROUNDS,
};

use serde::Serialize;

use crate::box_px::BoxPx;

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

/// One of the model's classes; its discriminant is its class index (0, the background, is no
/// class).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Class {
    /// "Bicycle".
    Bicycle = 1,
    /// "Boot".
    Boot,
    /// "Laptop".
    Laptop,
    /// "Person".
    Person,
    /// "Chair".
    Chair,
    /// "Cattle".
    Cattle,
    /// "Desk".
    Desk,
    /// "Cat".
    Cat,
    /// "Computer mouse".
    ComputerMouse,
    /// "Computer monitor".
    ComputerMonitor,
    /// "Box".
    Box,
    /// "Mug".
    Mug,
    /// "Coffee cup".
    CoffeeCup,
    /// "Stationary bicycle".
    StationaryBicycle,
    /// "Table".
    Table,
    /// "Bottle".
    Bottle,
    /// "High heels".
    HighHeels,
    /// "Vehicle".
    Vehicle,
    /// "Footwear".
    Footwear,
    /// "Dog".
    Dog,
    /// "Book".
    Book,
    /// "Camera".
    Camera,
    /// "Car".
    Car,
}

impl Class {
    /// Every class, in class-index order (from 1).
    pub const ALL: [Class; NUM_CLASSES - 1] = [
        Class::Bicycle,
        Class::Boot,
        Class::Laptop,
        Class::Person,
        Class::Chair,
        Class::Cattle,
        Class::Desk,
        Class::Cat,
        Class::ComputerMouse,
        Class::ComputerMonitor,
        Class::Box,
        Class::Mug,
        Class::CoffeeCup,
        Class::StationaryBicycle,
        Class::Table,
        Class::Bottle,
        Class::HighHeels,
        Class::Vehicle,
        Class::Footwear,
        Class::Dog,
        Class::Book,
        Class::Camera,
        Class::Car,
    ];

    /// The class of index `index`, or `None` for the background (0) or an index out of range.
    #[must_use]
    pub fn from_index(index: usize) -> Option<Self> {
        Self::ALL.get(index.checked_sub(1)?).copied()
    }

    /// Its class index, as the network numbers it.
    #[must_use]
    pub fn index(self) -> usize {
        self as usize
    }

    /// Its label in the model's label map ("Person").
    #[must_use]
    pub fn label(self) -> &'static str {
        LABELS[self.index()]
    }
}

impl Serialize for Class {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.label())
    }
}

/// One detected object.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Detection {
    /// Its class, as its label in JSON.
    #[serde(rename = "label")]
    pub class: Class,
    /// Confidence in 0–1 (sigmoid of the class logit).
    pub score: f32,
    /// Its box, in pixels of the frame the tiles were cut from.
    #[serde(rename = "box")]
    pub box_px: BoxPx,
    /// The sides (left, top, right, bottom) at which the box reaches an edge of its tile that
    /// lies inside the frame: there the object may go on beyond what the tile showed.
    #[serde(skip)]
    pub cut_edges: [bool; 4],
}

impl Detection {
    /// Values per detection in a flat array: class index, score, x1, y1, x2, y2, and the sides
    /// its tile cut ([`Detection::cut_edges`] as bits: 1 left, 2 top, 4 right, 8 bottom).
    pub const FLAT_LEN: usize = 7;

    /// A detection of `class`, or `None` for a score outside 0–1.
    #[must_use]
    pub fn of(class: Class, score: f32, box_px: BoxPx) -> Option<Self> {
        (0.0..=1.0).contains(&score).then_some(Self {
            class,
            score,
            box_px,
            cut_edges: [false; 4],
        })
    }

    /// Its class's label ("Person").
    #[must_use]
    pub fn label(&self) -> &'static str {
        self.class.label()
    }

    /// Reads detections from a flat array of [`Detection::FLAT_LEN`] values each, scaling the
    /// boxes by `scale` (e.g. from the detector's frame to the working frame); invalid entries
    /// are skipped. Calls `each` per detection, so that nothing is allocated.
    pub fn each_from_flat(flat: &[f64], scale: f64, mut each: impl FnMut(Self)) {
        let whole =
            |v: f64, max: f64| v.is_finite() && (0.0..=max).contains(&v) && v.fract() == 0.0;
        for chunk in flat.chunks_exact(Self::FLAT_LEN) {
            let (class, cut) = (chunk[0], chunk[6]);
            if !(whole(class, f64::from(u16::MAX)) && whole(cut, 15.0)) {
                continue;
            }
            let box_px = BoxPx::new(chunk[2], chunk[3], chunk[4], chunk[5]).scaled(scale);
            let detection = Class::from_index(class as usize)
                .and_then(|c| Self::of(c, chunk[1] as f32, box_px));
            if let Some(mut d) = detection {
                d.cut_edges = std::array::from_fn(|i| (cut as u32) & (1 << i) != 0);
                each(d);
            }
        }
    }

    /// This detection as [`Detection::FLAT_LEN`] values, appended to `out`.
    pub fn push_flat(&self, out: &mut Vec<f64>) {
        out.extend([self.class.index() as f64, f64::from(self.score)]);
        out.extend(self.box_px.to_array());
        let cut = (0..4)
            .filter(|&i| self.cut_edges[i])
            .map(|i| 1 << i)
            .sum::<u32>();
        out.push(f64::from(cut));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_round_trip_skips_what_is_not_a_detection() {
        let mut d = Detection::of(Class::Person, 0.8, BoxPx::new(1.0, 2.0, 3.0, 4.0)).unwrap();
        d.cut_edges = [false, true, false, true];
        let mut flat = vec![];
        d.push_flat(&mut flat);
        assert_eq!(flat[6], 10.0, "top (2) and bottom (8) cut");
        flat.extend([0.0, 0.9, 0.0, 0.0, 1.0, 1.0, 0.0]); // background
        flat.extend([99.0, 0.9, 0.0, 0.0, 1.0, 1.0, 0.0]); // no such class
        flat.extend([2.5, 0.9, 0.0, 0.0, 1.0, 1.0, 0.0]); // not an index
        flat.extend([f64::NAN, 0.9, 0.0, 0.0, 1.0, 1.0, 0.0]);
        flat.extend([23.0, 7.0, 0.0, 0.0, 1.0, 1.0, 0.0]); // not a score
        flat.extend([1.0, 0.9, 0.0, 0.0, 1.0, 1.0, 16.0]); // no such sides
        let mut back = vec![];
        Detection::each_from_flat(&flat, 2.0, |d| back.push(d));
        assert_eq!(back.len(), 1);
        assert_eq!(
            (back[0].label(), back[0].box_px, back[0].cut_edges),
            ("Person", BoxPx::new(2.0, 4.0, 6.0, 8.0), d.cut_edges)
        );
    }
}

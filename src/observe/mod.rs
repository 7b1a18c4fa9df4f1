//! One frame's observations: what the detectors found, measured — the ground-plane detector's
//! runs of columns by the tilt of their feet, the learned detector's boxes by every distance
//! method that applies, fused — and merged.
//!
//! 1. Each fresh detection with a size prior gets tilt (from its foot), pinhole (from its
//!    height and the class height), DisNet where a model is loaded, and their fusion
//!    (`estimate`). A box touching the frame's
//!    bottom edge has its foot out of view: its height is cut, so pinhole does not apply, and the
//!    bottom row's floor distance is an upper bound — kept as the tilt estimate, as for the
//!    ground-plane detector. A box touching the top edge has its foot in view but its height cut:
//!    tilt alone gives its distance, and its name stands only if the visible part is not already
//!    too big for the class. A box touching both has neither a foot nor a height: it is not
//!    measured. The floor is not learnt under the boxes whose size fits their class.
//! 2. Whole objects go first: named detections (their class fits their size), largest first,
//!    then the others by score. A ground-plane obstacle overlapping a detection (most of the
//!    narrower one's columns, and a consistent distance) is the same object: its tilt and the
//!    detection's pinhole are fused, and it takes the detection's label. Two tilt estimates of
//!    one foot are not both fused: they are one measurement. A named detection also takes the
//!    other ground obstacles it consistently covers — the parts the ground detector sees apart
//!    (a person's two legs) — into one obstacle spanning them. A detection lying mostly inside
//!    one already taken, at a consistent distance, is a part of it (a shoe of a person) and adds
//!    nothing.
//! 3. Other detections become obstacles of their own (people and cars far away, beyond the
//!    ground-plane detector's reach) — unless their own methods contradict each other: a box
//!    whose class size and foot point disagree is not an object of that class standing on the
//!    floor (the SSD's whole-tile false boxes are such), and nothing else vouches for it; nor is
//!    a box cut off at the top, whose size cannot be checked.
//!
//! The parts: [`Detections`] holds the learned detector's boxes (each until its tile runs
//! again) and measures them (step 1, `detections`); [`GroundMeasure`] measures the
//! ground-plane detector's runs (`ground`); [`merge_detections`] merges the two (steps 2–3,
//! `merge`); [`merge_focus`] refines the obstacle under the focus point (`focus`).

mod detections;
mod focus;
mod ground;
mod merge;
#[cfg(test)]
mod tests;

pub use detections::{
    Detections, Held, DETECTIONS_STALE_MS, MAX_DETECTIONS, NAMING_MIN_SCORE, WALKER_SPEED_MPS,
    WORN_CLASSES, ZOOMED_STALE_MS,
};
pub use focus::{merge_focus, Focus, FOCUS_STALE_MS};
pub use ground::GroundMeasure;
pub use merge::merge_detections;

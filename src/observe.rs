//! One frame's observations: the ground-plane detector's obstacles merged with the learned
//! detector's boxes, each with every distance method that applies, fused.
//!
//! 1. Each fresh detection with a size prior gets tilt (from its foot), pinhole (from its
//!    height and the class height), DisNet where a model is loaded, and their fusion
//!    (`estimate`). A box touching the frame's
//!    bottom edge has its foot out of view: its height is cut, so pinhole does not apply, and the
//!    bottom row's floor distance is an upper bound — kept as the tilt estimate, as for the
//!    ground-plane detector. A box touching the top edge has its foot in view but its height cut:
//!    tilt alone gives its distance, and its name stands only if the visible part is not already
//!    too big for the class.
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

use serde::Serialize;

use crate::camera::CameraModel;
use crate::detect::ground::Scene;
use crate::detect::ssd::{area, coverage, Detection};
use crate::detect::{Obstacle, Sources, MAX_OBSTACLES};
use crate::estimate::{estimate_box, MonoSetup, SizeAxis};
use crate::fuse::{fuse, methods_disagree};
use crate::methods::disnet::DisNet;
use crate::methods::optical::{estimate_from_focus, FocusReading, Lens};
use crate::methods::Estimate;
use crate::priors::SizeTable;

/// Most detections kept from one run of the learned detector.
pub const MAX_DETECTIONS: usize = 64;
/// Detections older than this are not used for a frame (milliseconds). The detector runs slower
/// than the camera: a detector frame took 0.5 s in the page on the project's machines, and 2–4
/// times as long on a mid-range phone; its detections reach the engine that late and must
/// still serve the frames until the next ones arrive. Within this time the tracker, and the
/// distance and overlap checks of every merge, keep an old box from naming what has moved.
pub const DETECTIONS_STALE_MS: f64 = 1200.0;
/// SD of a detected box edge (pixels of the working frame).
const BOX_EDGE_SIGMA_PX: f64 = 2.0;
/// Share of the narrower box's columns two boxes must share to be one object.
const SAME_OBJECT_OVERLAP: f64 = 0.5;

/// The latest detections of the learned detector, in working-frame pixels. They are evidence
/// once: the first frame analysed after they arrive uses them, later frames do not (else one
/// false box, reused over frames, would confirm itself).
#[derive(Debug, Clone, Serialize)]
pub struct Detections {
    /// Time of the frame they were found in (ms).
    pub t_ms: f64,
    /// The detections (at most [`MAX_DETECTIONS`]).
    pub items: Vec<Detection>,
    /// True until a frame has used them.
    pub fresh: bool,
    /// The detections measured for one frame, in merge order (scratch, allocated once).
    #[serde(skip)]
    measured: Vec<Measured>,
}

impl Default for Detections {
    fn default() -> Self {
        Self {
            t_ms: f64::NEG_INFINITY,
            items: Vec::with_capacity(MAX_DETECTIONS),
            fresh: false,
            measured: Vec::with_capacity(MAX_DETECTIONS),
        }
    }
}

impl Detections {
    /// Replaces the detections with those of the frame at `t_ms`, keeping the best-scoring
    /// [`MAX_DETECTIONS`] and dropping boxes that are not finite or not inside `width × height`.
    pub fn set(&mut self, t_ms: f64, detections: &[Detection], width: f64, height: f64) {
        self.t_ms = t_ms;
        self.fresh = true;
        self.items.clear();
        let valid = |d: &&Detection| {
            let [x1, y1, x2, y2] = d.box_px;
            d.score.is_finite()
                && x1.is_finite()
                && y1.is_finite()
                && x2.is_finite()
                && y2.is_finite()
                && x1 < x2
                && y1 < y2
                && x2 > 0.0
                && y2 > 0.0
                && x1 < width
                && y1 < height
        };
        for d in detections.iter().filter(valid).take(MAX_DETECTIONS) {
            let [x1, y1, x2, y2] = d.box_px;
            self.items.push(Detection {
                box_px: [x1.max(0.0), y1.max(0.0), x2.min(width), y2.min(height)],
                ..*d
            });
        }
    }

    /// Step 1 for one frame at `t_ms`: measures each detection as an obstacle (none when they
    /// are stale), `disnet`, where given, joining the fusion of each. A measured size distance
    /// is made less certain by how far the walker may have moved since the detection's frame
    /// ([`WALKER_SPEED_MPS`]). Call before the ground detector, which is told
    /// [`Detections::believed_boxes`], and before [`merge_detections`].
    pub fn measure(&mut self, t_ms: f64, setup: &FrameSetup<'_>, mut disnet: Option<&mut DisNet>) {
        let Self {
            items, measured, ..
        } = self;
        measured.clear();
        if (t_ms - self.t_ms).abs() > DETECTIONS_STALE_MS {
            return;
        }
        let age_s = ((t_ms - self.t_ms) / 1000.0).max(0.0);
        for d in items.iter() {
            if let Some(mut m) = obstacle_of_detection(d, setup, disnet.as_deref_mut()) {
                if let Some(p) = m.pinhole.as_mut() {
                    p.sigma_m = p.sigma_m.hypot(WALKER_SPEED_MPS * age_s);
                }
                measured.push(m);
            }
        }
        // Named (whole, size-checked) objects first, largest first; then the rest by score.
        let rank = |m: &Measured| match m.obstacle.label {
            Some(_) => (0, -area(&m.obstacle.box_px)),
            None => (1, -f64::from(m.score)),
        };
        measured.sort_unstable_by(|a, b| {
            let (ra, rb) = (rank(a), rank(b));
            ra.0.cmp(&rb.0).then(ra.1.total_cmp(&rb.1))
        });
    }

    /// The boxes (working pixels) of the measured detections whose size does not contradict
    /// their class: where an object stands, so the floor is not learnt there. A box the engine
    /// itself judges wrong says nothing about the floor: the sample walk's wall and floor, boxed
    /// whole as a "Laptop" (0.42–0.66) by the full-frame tile, had kept the floor from being
    /// learnt over three quarters of the frame, and the floor tiles at its right edge were
    /// warned of as an obstacle 1.7 m away.
    pub fn believed_boxes(&self) -> impl Iterator<Item = [f64; 4]> + '_ {
        self.measured
            .iter()
            .filter(|m| !m.obstacle.methods_disagree)
            .map(|m| m.obstacle.box_px)
    }
}

/// The camera, pose and noise one frame's observations are made with, and the class sizes.
#[derive(Debug, Clone, Copy)]
pub struct FrameSetup<'a> {
    /// The camera, pose, camera height and tilt noise of the frame.
    pub scene: Scene<'a>,
    /// Class size priors (built in, with the user's changes).
    pub sizes: &'a SizeTable,
}

/// Distance within which a box edge counts as at the frame's edge (pixels): the detector's
/// boxes are clamped to the frame, so a box going on beyond it ends exactly there.
const FRAME_EDGE_MARGIN_PX: f64 = 1.0;

/// Which of a box's vertical extremes the frame cuts off.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct FrameCut {
    /// The box reaches the frame's top: the object may go on above it.
    top: bool,
    /// The box reaches the frame's bottom: the foot is out of view.
    bottom: bool,
}

impl FrameCut {
    /// The cut of `box_px` in a frame `height_px` tall.
    fn of(box_px: &[f64; 4], height_px: u32) -> Self {
        Self {
            top: box_px[1] <= FRAME_EDGE_MARGIN_PX,
            bottom: box_px[3] >= f64::from(height_px) - FRAME_EDGE_MARGIN_PX,
        }
    }
}

/// True when a box cut off at the top is already too tall for its class: pinhole from the
/// visible height can only over-read the distance (the whole object is taller), so a pinhole
/// distance more than three combined SDs nearer than the foot's says the class is wrong — a
/// wall filling the view is not a laptop.
fn too_big_for_its_class(pinhole: &Estimate, tilt: &Estimate) -> bool {
    let sigma = pinhole.sigma_m.hypot(tilt.sigma_m);
    pinhole.distance_m + 3.0 * sigma < tilt.distance_m
}

/// One detection, measured.
#[derive(Debug, Clone, Copy)]
struct Measured {
    /// The detector's score (0–1).
    score: f32,
    /// The obstacle it stands for.
    obstacle: Obstacle,
    /// Its pinhole estimate, to fuse into a ground obstacle of the same object.
    pinhole: Option<Estimate>,
    /// True when its own methods vouch for it, so that it may be an obstacle of its own.
    stands_alone: bool,
    /// True when its foot is below the frame: its distance is an upper bound.
    bound: bool,
}

/// Step 1: a detection as an obstacle with its methods fused, or `None` for a class without a
/// size prior or a box no method can measure.
///
/// A box cut off by both the frame's top and bottom has neither a foot nor a height, and is
/// `None`. The network's boxes of that kind are mostly its whole input tile, scored 0.4–0.66
/// as "Laptop" or "Table" over the e2e clips' wall and floor: taken as the bottom row's bound,
/// such a box pulled the box 3.7 m ahead in its columns to "Laptop, about 1 metre". What truly
/// fills the view that near, the ground detector sees from the frame's bottom row up.
///
/// A box cut off by the frame's top or bottom has lost part of its height, so only its foot's
/// tilt distance is used (for a cut bottom, the bottom row's floor distance, an upper bound).
/// It is named only when its size can be checked against its class and fits: a whole box whose
/// methods agree, or a box cut at the top that is not already too big for its class. A box cut
/// at the bottom keeps its name as scored: nothing in view can contradict it, and it stands
/// alone, since what is that near must be warned about. A box cut at the top can only be shown
/// too big, never too small, for its class (the SSD's false boxes over the floor's edge in the
/// e2e clip were such), so it needs a ground obstacle to vouch for it.
fn obstacle_of_detection(
    d: &Detection,
    setup: &FrameSetup<'_>,
    disnet: Option<&mut DisNet>,
) -> Option<Measured> {
    if WORN_CLASSES.contains(&d.label) {
        return None;
    }
    let prior = setup.sizes.get(d.label)?;
    let mono = MonoSetup {
        camera: *setup.scene.camera,
        pose: Some(*setup.scene.pose),
        camera_height_m: setup.scene.camera_height_m,
        tilt_noise: *setup.scene.noise,
        box_sigma_px: BOX_EDGE_SIGMA_PX,
        axis: SizeAxis::Height,
    };
    let cut = FrameCut::of(&d.box_px, setup.scene.camera.height_px);
    if cut.top && cut.bottom {
        return None;
    }
    // DisNet reads the box's full extent, so a cut box's answer would be thrown away unread.
    let disnet = disnet.filter(|_| !(cut.top || cut.bottom));
    let estimates = estimate_box(&mono, &d.box_px, Some(&prior), disnet);
    let (estimate, pinhole, disagree) = if cut.bottom {
        (estimates.tilt.ok()?, None, false)
    } else if cut.top {
        let tilt = estimates.tilt.ok()?;
        let too_big = estimates
            .pinhole
            .is_ok_and(|p| too_big_for_its_class(&p, &tilt));
        (tilt, None, too_big)
    } else {
        (estimates.fused?, estimates.pinhole.ok(), estimates.disagree)
    };
    let label = (d.score >= NAMING_MIN_SCORE && !disagree).then_some(d.label);
    let mut obstacle = Obstacle::from_box(
        estimate,
        d.box_px,
        setup.scene.camera,
        setup.scene.pose,
        label,
    )?;
    obstacle.methods_disagree = disagree;
    obstacle.sources = Sources::LEARNED;
    Some(Measured {
        score: d.score,
        obstacle,
        pinhole,
        stands_alone: !disagree && (cut.bottom || !cut.top),
        bound: cut.bottom,
    })
}

/// The detector's classes of what people wear. On a street they are on someone's feet: the
/// walker is warned of the person (and the ground detector still sees a shoe left on the
/// floor, unnamed). Named, they call a person's leg "Footwear" (the detector scored a KITTI
/// pedestrian's shoes 0.64–0.65 and the pedestrian 0.53).
pub const WORN_CLASSES: [&str; 3] = ["Footwear", "Boot", "High heels"];

/// Lowest detector score at which an obstacle is called by the detector's class ("Person, …"),
/// when its size fits the class too; below it the box still counts (as a distance), but it is
/// an "Obstacle". It is the page's own detection threshold (`detector-link.js` `MIN_SCORE`):
/// what keeps a wrong name unsaid is the size check ([`crate::fuse::methods_disagree`],
/// [`too_big_for_its_class`]) and the tracker's confirmation, not the score.
///
/// Measured on two kinds of scene:
/// - the 101 KITTI frames through the app (`eval kitti --through app`). This model scores
///   pedestrians low: at 0.5, 17 of 27 found pedestrians were named Person and 151 of 169 cars
///   Car; at 0.4, 26 of 27 and 169 of 169. Raw, its "Person" boxes of 0.4–0.5 were 15 people
///   and 52 not, but after the size check and confirmation the named obstacles within 15 m that
///   match no labelled object and no DontCare region went only from 8 to 14 (Bicycle 5 → 8, at
///   the frames' left edge where bicycles stand parked; Car 3 → 4; Person 0 → 2);
/// - the tests' synthetic box, which the model calls a "Laptop" at 0.40–0.53 from afar and up to
///   0.71 filling the view: the size check keeps that name unsaid whatever the score (the e2e
///   clips' phrases call it an "Obstacle" or, as it is, a "Box").
pub const NAMING_MIN_SCORE: f32 = 0.4;

/// Share of the narrower of two boxes' column ranges that they share (0–1).
#[must_use]
pub fn column_overlap(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    let shared = (a[2].min(b[2]) - a[0].max(b[0])).max(0.0);
    let narrower = (a[2] - a[0]).min(b[2] - b[0]);
    if narrower > 0.0 {
        shared / narrower
    } else {
        0.0
    }
}

/// The fastest a walker closes on an obstacle (m/s): how much less certain a detection's
/// distance grows each second after its frame.
pub const WALKER_SPEED_MPS: f64 = 1.5;

/// Share of a detection's box inside a box already taken that makes it a part of that object:
/// most of it. Lying mostly where a nearer-checked object is, at its distance, it adds no place
/// to warn of (a person's shoe, which the detector names "Footwear", reaches a little past the
/// person's box).
const PART_COVERAGE: f64 = 0.5;

/// True when `o`'s distance is consistent with `e`'s: within three combined SDs and 0.3 m.
fn consistent(o: &Estimate, e: &Estimate) -> bool {
    let sigma = o.sigma_m.hypot(e.sigma_m);
    (o.distance_m - e.distance_m).abs() <= 3.0 * sigma + 0.3
}

/// True when ground obstacle `o` is (part of) the object `m` stands for. An object whose foot is
/// below the frame is nearer than its bound, and nothing farther can be seen through it: in its
/// columns anything farther than the bound is a part of it (the ground detector, misled, finds a
/// "foot" on its body).
fn same_object(o: &Obstacle, m: &Measured) -> bool {
    let seen = &m.obstacle;
    column_overlap(&o.box_px, &seen.box_px) >= SAME_OBJECT_OVERLAP
        && (consistent(&o.estimate, &seen.estimate)
            || (m.bound && o.estimate.distance_m > seen.estimate.distance_m))
}

/// Steps 2–3: merges the detections [`Detections::measure`] measured for this frame into
/// `observations` (the ground-plane obstacles), keeping at most [`MAX_OBSTACLES`].
/// Returns true when the detections were fresh: the learned detector looked at this frame.
///
/// Fresh detections are evidence: those standing alone become obstacles (and count as the
/// learned detector having looked). Until they are stale, later frames (the detector runs
/// slower than the camera) still use them to name the ground obstacles they cover, keep an
/// object's parts together and fuse their size's distance into the ground's, but never make an
/// obstacle of them again.
pub fn merge_detections(
    observations: &mut Vec<Obstacle>,
    detections: &mut Detections,
    t_ms: f64,
    setup: &FrameSetup<'_>,
) -> bool {
    let fresh = std::mem::replace(&mut detections.fresh, false);
    if (t_ms - detections.t_ms).abs() > DETECTIONS_STALE_MS {
        return false;
    }
    let measured = &detections.measured;
    // The ground-plane obstacles come first; each merges with at most one detection.
    let ground = observations.len().min(MAX_OBSTACLES);
    let mut merged = [false; MAX_OBSTACLES];
    let mut absorbed = [false; MAX_OBSTACLES];
    let mut taken = [[0.0; 4]; MAX_OBSTACLES];
    let mut taken_estimates = [None; MAX_OBSTACLES];
    let mut n_taken = 0;
    for m in measured.iter() {
        let seen = &m.obstacle;
        let part_of_taken = taken[..n_taken]
            .iter()
            .zip(&taken_estimates)
            .any(|(whole, e)| {
                coverage(&seen.box_px, whole) >= PART_COVERAGE
                    && e.is_some_and(|e| consistent(&seen.estimate, &e))
            });
        if part_of_taken {
            continue;
        }
        let same = (0..ground).find(|&i| !merged[i] && same_object(&observations[i], m));
        let stands_for = match same {
            Some(i) => {
                merged[i] = true;
                merge_into(&mut observations[i], m);
                if seen.label.is_some() {
                    absorb_parts(
                        observations,
                        i,
                        ground,
                        &mut merged,
                        &mut absorbed,
                        m,
                        setup,
                    );
                }
                Some(observations[i])
            }
            None if fresh && observations.len() < MAX_OBSTACLES && m.stands_alone => {
                observations.push(*seen);
                Some(*seen)
            }
            None => None,
        };
        // Only a named object, whose size fits its class, is known well enough to own its parts.
        if let (Some(o), true) = (stands_for, seen.label.is_some() && n_taken < MAX_OBSTACLES) {
            taken[n_taken] = seen.box_px;
            taken_estimates[n_taken] = Some(o.estimate);
            n_taken += 1;
        }
    }
    let mut i = 0;
    observations.retain(|_| {
        i += 1;
        !absorbed.get(i - 1).copied().unwrap_or(false)
    });
    fresh
}

/// Fuses detection `m` into the ground obstacle `ground` of the same object: the tilt of its
/// foot with the detection's pinhole, and the detection's name; for an object whose foot is
/// below the frame, the nearer of the two distances.
fn merge_into(ground: &mut Obstacle, m: &Measured) {
    if m.bound && m.obstacle.estimate.distance_m < ground.estimate.distance_m {
        ground.estimate = m.obstacle.estimate;
    }
    ground.label = m.obstacle.label;
    let both = m.pinhole.map(|p| [ground.estimate, p]);
    let merged = both.map_or(Some(ground.estimate), |b| fuse(&b));
    ground.methods_disagree = both.is_some_and(|b| methods_disagree(&b));
    ground.estimate = merged.unwrap_or(ground.estimate);
    ground.sources = ground.sources.union(Sources::LEARNED);
}

/// The other ground obstacles after `i` (up to `ground`) that the named detection `m`
/// covers consistently are parts of the same object: marked absorbed, and obstacle `i` spans
/// them all, at its (the nearest part's) distance.
fn absorb_parts(
    observations: &mut [Obstacle],
    i: usize,
    ground: usize,
    merged: &mut [bool; MAX_OBSTACLES],
    absorbed: &mut [bool; MAX_OBSTACLES],
    m: &Measured,
    setup: &FrameSetup<'_>,
) {
    let mut span = observations[i].box_px;
    for j in i + 1..ground {
        if !merged[j] && same_object(&observations[j], m) {
            merged[j] = true;
            absorbed[j] = true;
            let b = observations[j].box_px;
            span = [
                span[0].min(b[0]),
                span[1].min(b[1]),
                span[2].max(b[2]),
                span[3].max(b[3]),
            ];
        }
    }
    if span != observations[i].box_px {
        let o = observations[i];
        if let Some(mut whole) = Obstacle::from_box(
            o.estimate,
            span,
            setup.scene.camera,
            setup.scene.pose,
            o.label,
        ) {
            whole.methods_disagree = o.methods_disagree;
            whole.sources = o.sources;
            observations[i] = whole;
        }
    }
}

/// Focus readings older than this are not used for a frame (milliseconds).
pub const FOCUS_STALE_MS: f64 = 1000.0;

/// The camera's latest focus reading (the optical cue, seed 002 §3.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Focus {
    /// When it was read (ms).
    pub t_ms: f64,
    /// The reading.
    pub reading: FocusReading,
}

/// The optical cue for the obstacle under the autofocus point (the image centre): its focus
/// distance, with the depth of field's uncertainty, fused into that obstacle's estimate when the
/// two agree (within three combined SDs); a focus at infinity or a stale reading changes nothing
/// — its uncertainty, not a special case, keeps it from mattering far away.
pub fn merge_focus(
    observations: &mut [Obstacle],
    focus: Option<&Focus>,
    t_ms: f64,
    camera: &CameraModel,
) {
    let Some(focus) = focus.filter(|f| (t_ms - f.t_ms).abs() <= FOCUS_STALE_MS) else {
        return;
    };
    let Ok(optical) = estimate_from_focus(&focus.reading, &Lens::PHONE) else {
        return;
    };
    let (cx, cy) = (camera.cx_px, camera.cy_px);
    let under_focus = observations
        .iter_mut()
        .filter(|o| {
            o.box_px[0] <= cx && cx <= o.box_px[2] && o.box_px[1] <= cy && cy <= o.box_px[3]
        })
        .min_by(|a, b| a.estimate.distance_m.total_cmp(&b.estimate.distance_m));
    if let Some(o) = under_focus {
        let both = [o.estimate, optical];
        if !methods_disagree(&both) {
            o.estimate = fuse(&both).unwrap_or(o.estimate);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Steps 1–3 on `detections` for a frame at `t_ms`, as the engine takes them.
    fn measure_and_merge(
        observations: &mut Vec<Obstacle>,
        detections: &mut Detections,
        t_ms: f64,
        setup: &FrameSetup<'_>,
        disnet: Option<&mut DisNet>,
    ) -> bool {
        detections.measure(t_ms, setup, disnet);
        merge_detections(observations, detections, t_ms, setup)
    }
    use crate::camera::CameraIntrinsics;
    use crate::methods::tilt::{estimate_at_pixel, TiltNoise};
    use crate::pose::Pose;

    const NOISE: TiltNoise = TiltNoise {
        pitch_sigma_rad: 0.017,
        height_sigma_m: 0.05,
        row_sigma_px: 1.5,
    };

    fn camera() -> CameraModel {
        CameraModel::new(
            &CameraIntrinsics::from_focal_px(300.0, 320, 240, true).unwrap(),
            320,
            240,
        )
        .unwrap()
    }

    /// The tests' camera, a level pose and the built-in size table.
    fn scene() -> (CameraModel, Pose, SizeTable) {
        (
            camera(),
            Pose::from_pitch_roll(0.0, 0.0),
            SizeTable::default(),
        )
    }

    /// A frame set-up over `scene()`'s parts: camera 1.4 m high, the tests' noise.
    fn setup_of<'a>(cam: &'a CameraModel, pose: &'a Pose, sizes: &'a SizeTable) -> FrameSetup<'a> {
        FrameSetup {
            scene: Scene {
                camera: cam,
                pose,
                camera_height_m: 1.4,
                noise: &NOISE,
            },
            sizes,
        }
    }

    /// The box of a 1.70 m person standing `d` m straight ahead, seen level from 1.4 m.
    fn person_box(cam: &CameraModel, d: f64) -> [f64; 4] {
        let foot = cam.cy_px + cam.focal_px * 1.4 / d;
        let head = cam.cy_px - cam.focal_px * 0.3 / d;
        let half = cam.focal_px * 0.25 / d;
        [cam.cx_px - half, head, cam.cx_px + half, foot]
    }

    fn ground_obstacle(cam: &CameraModel, pose: &Pose, b: [f64; 4]) -> Obstacle {
        let e = estimate_at_pixel(cam, pose, 1.4, &NOISE, (b[0] + b[2]) / 2.0, b[3]).unwrap();
        Obstacle::from_box(e, b, cam, pose, None).unwrap()
    }

    fn detections(b: [f64; 4], t_ms: f64) -> Detections {
        scored_detections(b, t_ms, 0.9)
    }

    /// A person detection scoring `score`.
    fn scored_detections(b: [f64; 4], t_ms: f64, score: f32) -> Detections {
        class_detections(4, score, b, t_ms)
    }

    /// A detection of class `class` (an index into the detector's labels).
    fn class_detections(class: usize, score: f32, b: [f64; 4], t_ms: f64) -> Detections {
        let mut d = Detections::default();
        let one = Detection::from_class(class, score, b).unwrap();
        d.set(t_ms, &[one], 320.0, 240.0);
        d
    }

    /// What `detections` give at 0 ms with no ground obstacle to merge into.
    fn alone(detections: &Detections, setup: &FrameSetup<'_>) -> Vec<Obstacle> {
        let mut seen = vec![];
        measure_and_merge(&mut seen, &mut detections.clone(), 0.0, setup, None);
        seen
    }

    #[test]
    fn a_detection_over_a_ground_obstacle_names_it_and_fuses_its_distance() {
        let (cam, pose, sizes) = scene();
        let setup = setup_of(&cam, &pose, &sizes);
        let b = person_box(&cam, 4.0);
        let mut seen = vec![ground_obstacle(&cam, &pose, b)];
        measure_and_merge(&mut seen, &mut detections(b, 0.0), 100.0, &setup, None);
        assert_eq!(seen.len(), 1);
        let o = seen[0];
        assert_eq!(
            (o.label, o.estimate.method),
            (Some("Person"), crate::methods::Method::Fused)
        );
        assert!(
            (o.estimate.distance_m - 4.0).abs() < 0.1,
            "{}",
            o.estimate.distance_m
        );
        assert!(!o.methods_disagree);
    }

    #[test]
    fn an_unsure_detection_gives_its_distance_but_not_its_name_and_merges_once() {
        let (cam, pose, sizes) = scene();
        let setup = setup_of(&cam, &pose, &sizes);
        let b = person_box(&cam, 4.0);
        let mut seen = vec![ground_obstacle(&cam, &pose, b)];
        let mut unsure = scored_detections(b, 0.0, NAMING_MIN_SCORE - 0.1);
        measure_and_merge(&mut seen, &mut unsure, 100.0, &setup, None);
        assert_eq!(seen.len(), 1);
        assert_eq!(
            (seen[0].label, seen[0].estimate.method),
            (None, crate::methods::Method::Fused)
        );
        // Two boxes of one object in one frame: the second does not fuse its pinhole in again.
        let mut seen = vec![ground_obstacle(&cam, &pose, b)];
        let mut two = Detections::default();
        let box_of = |score| Detection::from_class(4, score, b).unwrap();
        let (unsure, less) = (NAMING_MIN_SCORE - 0.05, NAMING_MIN_SCORE - 0.1);
        two.set(0.0, &[box_of(unsure), box_of(less)], 320.0, 240.0);
        measure_and_merge(&mut seen, &mut two, 100.0, &setup, None);
        assert_eq!(seen.len(), 2, "{seen:?}");
        assert!(seen.iter().all(|o| o.label.is_none()));
        // Named, the second box is a part of the first: one obstacle.
        let mut seen = vec![ground_obstacle(&cam, &pose, b)];
        two.set(0.0, &[box_of(0.9), box_of(0.8)], 320.0, 240.0);
        measure_and_merge(&mut seen, &mut two, 100.0, &setup, None);
        assert_eq!(seen.len(), 1, "{seen:?}");
        assert_eq!(seen[0].label, Some("Person"));
    }

    #[test]
    fn a_detection_alone_becomes_an_obstacle_and_stale_ones_are_ignored() {
        let (cam, pose, sizes) = scene();
        let setup = setup_of(&cam, &pose, &sizes);
        let b = person_box(&cam, 6.0);
        let mut seen = vec![];
        measure_and_merge(&mut seen, &mut detections(b, 0.0), 100.0, &setup, None);
        assert_eq!(seen.len(), 1);
        assert!(
            (seen[0].estimate.distance_m - 6.0).abs() < 0.3,
            "{}",
            seen[0].estimate.distance_m
        );
        let mut none = vec![];
        measure_and_merge(
            &mut none,
            &mut detections(b, 0.0),
            DETECTIONS_STALE_MS + 1.0,
            &setup,
            None,
        );
        assert!(none.is_empty());
    }

    #[test]
    fn disnet_joins_the_fusion_of_a_detection_of_its_own() {
        let (cam, pose, sizes) = scene();
        let setup = setup_of(&cam, &pose, &sizes);
        let b = person_box(&cam, 6.0);
        let mut without = vec![];
        measure_and_merge(&mut without, &mut detections(b, 0.0), 0.0, &setup, None);
        let mut net = DisNet::new(crate::methods::disnet::DisNetModel::shipped().unwrap()).unwrap();
        let mut with = vec![];
        measure_and_merge(
            &mut with,
            &mut detections(b, 0.0),
            0.0,
            &setup,
            Some(&mut net),
        );
        let (a, b) = (without[0].estimate, with[0].estimate);
        assert_ne!(a, b, "DisNet changes the fused estimate");
        // DisNet assumes the person's mean height as pinhole does: that part of its error is
        // pinhole's too, so joining does not narrow the fused SD as an independent method would.
        assert!(b.size_prior_share > a.size_prior_share, "{a:?} vs {b:?}");
        assert!(b.sigma_m > 0.95 * a.sigma_m, "{a:?} vs {b:?}");
        assert!((b.distance_m - 6.0).abs() < 0.6, "{b:?}");
    }

    #[test]
    fn a_contradicting_detection_alone_is_not_an_obstacle() {
        // A "person" box whose foot says 5 m and whose height says 2.5 m. Nothing on the floor
        // vouches for it, so it is dropped.
        let (cam, pose, sizes) = scene();
        let setup = setup_of(&cam, &pose, &sizes);
        let mut b = person_box(&cam, 5.0);
        b[1] = b[3] - cam.focal_px * 1.7 / 2.5;
        let seen = alone(&detections(b, 0.0), &setup);
        assert!(seen.is_empty(), "{seen:?}");
    }

    #[test]
    fn contradicting_methods_are_flagged() {
        // A person box whose foot says 4 m but whose height says 2.5 m (a poster, or a giant).
        let (cam, pose, sizes) = scene();
        let setup = setup_of(&cam, &pose, &sizes);
        let mut b = person_box(&cam, 4.0);
        b[1] = b[3] - cam.focal_px * 1.7 / 2.5;
        let mut seen = vec![ground_obstacle(&cam, &pose, b)];
        measure_and_merge(&mut seen, &mut detections(b, 0.0), 0.0, &setup, None);
        assert!(seen.iter().any(|o| o.methods_disagree), "{seen:?}");
    }

    #[test]
    fn the_focus_distance_refines_the_obstacle_under_the_focus_point() {
        let (cam, pose) = (camera(), Pose::from_pitch_roll(0.0, 0.0));
        let b = person_box(&cam, 1.5);
        let mut seen = vec![ground_obstacle(&cam, &pose, b)];
        let before = seen[0].estimate;
        let focus = |d: f64| Focus {
            t_ms: 0.0,
            reading: FocusReading {
                focus_distance_m: Some(d),
                ..FocusReading::default()
            },
        };
        merge_focus(&mut seen, Some(&focus(1.5)), 100.0, &cam);
        assert_eq!(seen[0].estimate.method, crate::methods::Method::Fused);
        assert!(seen[0].estimate.sigma_m < before.sigma_m);
        // Stale, contradicting or absent readings leave it alone.
        let mut again = vec![ground_obstacle(&cam, &pose, b)];
        merge_focus(&mut again, Some(&focus(1.5)), 5000.0, &cam);
        merge_focus(&mut again, Some(&focus(0.3)), 100.0, &cam);
        merge_focus(&mut again, None, 100.0, &cam);
        assert_eq!(again[0].estimate, before);
    }

    #[test]
    fn a_person_cut_at_the_top_is_named_and_measured_from_the_foot() {
        // 2 m away, the camera pitched 35° down onto the foot: the head is above the frame,
        // and the visible height would put pinhole farther than the person is, so the
        // distance is the foot's alone.
        let (cam, _, sizes) = scene();
        let pose = Pose::from_pitch_roll(35f64.to_radians(), 0.0);
        let setup = setup_of(&cam, &pose, &sizes);
        // World: x east, y north, z up; the camera 1.4 m above the floor, looking north.
        let pixel = |north: f64, up: f64| {
            let world = glam::DVec3::new(0.0, north, up);
            let axes = [glam::DVec3::X, glam::DVec3::Y, glam::DVec3::Z].map(|a| pose.to_world(a));
            cam.project(glam::DVec3::new(
                world.dot(axes[0]),
                world.dot(axes[1]),
                world.dot(axes[2]),
            ))
            .unwrap()
        };
        let (foot, head) = (pixel(2.0, -1.4), pixel(2.0, 0.3));
        assert!(head.1 < 0.0 && foot.1 < 230.0, "{head:?} {foot:?}");
        let half = cam.focal_px * 0.25 / 2.0;
        let b = [foot.0 - half, 0.0, foot.0 + half, foot.1];
        let mut seen = vec![ground_obstacle(&cam, &pose, b)];
        measure_and_merge(&mut seen, &mut detections(b, 0.0), 0.0, &setup, None);
        assert_eq!(seen.len(), 1, "{seen:?}");
        let o = seen[0];
        assert_eq!(
            (o.label, o.estimate.method),
            (Some("Person"), crate::methods::Method::Tilt)
        );
        assert!((o.estimate.distance_m - 2.0).abs() < 0.05, "{o:?}");
        // Alone, nothing vouches for it: its size could be shown too big, never too small.
        let unvouched = alone(&detections(b, 0.0), &setup);
        assert!(unvouched.is_empty(), "{unvouched:?}");
    }

    #[test]
    fn a_box_filling_the_view_is_not_named_by_a_class_too_small_for_it() {
        // A "Laptop" (0.24 m tall) whose visible part, cut by the frame's top, would be 3 m
        // tall at its foot's 4 m: a wall or a large box, not a laptop. Over a ground obstacle
        // it is an unnamed obstacle at the foot's distance; alone, nothing vouches for it.
        let (cam, pose, sizes) = scene();
        let setup = setup_of(&cam, &pose, &sizes);
        let foot = cam.cy_px + cam.focal_px * 1.4 / 4.0;
        let b = [10.0, 0.0, 310.0, foot];
        let laptop = crate::detect::ssd::LABELS
            .iter()
            .position(|l| *l == "Laptop")
            .unwrap();
        let laptop_at = |b| class_detections(laptop, 0.9, b, 0.0);
        let mut seen = vec![ground_obstacle(&cam, &pose, b)];
        let before = seen[0].estimate;
        measure_and_merge(&mut seen, &mut laptop_at(b), 0.0, &setup, None);
        assert_eq!(seen.len(), 1, "{seen:?}");
        assert_eq!((seen[0].label, seen[0].estimate), (None, before));
        let unvouched = alone(&laptop_at(b), &setup);
        assert!(unvouched.is_empty(), "{unvouched:?}");
        // The same box uncut, 1.2 m tall in full: still too big, and named neither.
        let whole = [10.0, foot - cam.focal_px * 1.2 / 4.0, 310.0, foot];
        let mut seen = vec![ground_obstacle(&cam, &pose, whole)];
        measure_and_merge(&mut seen, &mut laptop_at(whole), 0.0, &setup, None);
        assert_eq!(seen[0].label, None, "{seen:?}");
        // Nor does it keep the floor from being learnt under it; a person whose size fits does.
        let mut wall = laptop_at(b);
        wall.measure(0.0, &setup, None);
        assert_eq!(wall.believed_boxes().count(), 0);
        let person = person_box(&cam, 5.0);
        let mut d = detections(person, 0.0);
        d.measure(0.0, &setup, None);
        assert_eq!(d.believed_boxes().collect::<Vec<_>>(), [person]);
        // Stale detections are measured as none.
        d.measure(DETECTIONS_STALE_MS + 1.0, &setup, None);
        assert_eq!(d.believed_boxes().count(), 0);
    }

    #[test]
    fn a_box_cut_off_by_the_frame_keeps_only_the_bottom_row_bound() {
        let (cam, pose, sizes) = scene();
        let setup = setup_of(&cam, &pose, &sizes);
        let mut b = person_box(&cam, 1.5);
        b[3] = 240.0;
        let seen = alone(&detections(b, 0.0), &setup);
        assert_eq!(seen[0].estimate.method, crate::methods::Method::Tilt);
        // The bottom row's floor distance, an upper bound of the truth.
        let bottom = 1.4 * cam.focal_px / (240.0 - cam.cy_px);
        assert!(
            (seen[0].estimate.distance_m - bottom).abs() < 0.05,
            "{}",
            seen[0].estimate.distance_m
        );
        // Cut at the top as well, it has neither a foot nor a height: the sample walk's whole
        // tile boxed as a "Laptop" over the box 3.7 m ahead neither bounds nor names it.
        let far = person_box(&cam, 3.7);
        let mut seen = vec![ground_obstacle(&cam, &pose, far)];
        let before = seen[0].estimate;
        let mut tile = class_detections(3, 0.6, [1.0, 0.5, 239.5, 239.5], 0.0);
        measure_and_merge(&mut seen, &mut tile, 0.0, &setup, None);
        assert_eq!(
            (seen.len(), seen[0].label, seen[0].estimate),
            (1, None, before)
        );
        assert_eq!(tile.believed_boxes().count(), 0);
    }

    /// The box of a 0.25 m wide leg of `person_box`'s person, at `x0`.
    fn leg_box(cam: &CameraModel, d: f64, x0: f64) -> [f64; 4] {
        let b = person_box(cam, d);
        [
            x0,
            cam.cy_px + cam.focal_px * 0.5 / d,
            x0 + cam.focal_px * 0.12 / d,
            b[3],
        ]
    }

    #[test]
    fn a_named_person_takes_the_legs_the_ground_detector_sees_apart() {
        // A person 5 m ahead; the floor shows between the legs, so the ground detector sees two
        // obstacles. The detection makes them one "Person" spanning both.
        let (cam, pose, sizes) = scene();
        let setup = setup_of(&cam, &pose, &sizes);
        let b = person_box(&cam, 5.0);
        let mut seen = vec![
            ground_obstacle(&cam, &pose, leg_box(&cam, 5.0, b[0] + 2.0)),
            ground_obstacle(
                &cam,
                &pose,
                leg_box(&cam, 5.0, b[2] - 2.0 - cam.focal_px * 0.12 / 5.0),
            ),
        ];
        assert!(measure_and_merge(
            &mut seen,
            &mut detections(b, 0.0),
            0.0,
            &setup,
            None
        ));
        assert_eq!(seen.len(), 1, "{seen:?}");
        assert_eq!(seen[0].label, Some("Person"));
        assert!(
            seen[0].box_px[0] <= b[0] + 2.0 && seen[0].box_px[2] >= b[2] - 2.0,
            "{seen:?}"
        );
        assert!((seen[0].estimate.distance_m - 5.0).abs() < 0.25, "{seen:?}");
        assert!(seen[0].sources.learned && seen[0].sources.ground);
    }

    #[test]
    fn later_frames_name_join_and_weigh_an_old_detection_less_but_never_count_it_again() {
        let (cam, pose, sizes) = scene();
        let setup = setup_of(&cam, &pose, &sizes);
        let b = person_box(&cam, 5.0);
        let legs = || {
            vec![
                ground_obstacle(&cam, &pose, leg_box(&cam, 5.3, b[0] + 2.0)),
                ground_obstacle(
                    &cam,
                    &pose,
                    leg_box(&cam, 5.3, b[2] - 2.0 - cam.focal_px * 0.12 / 5.0),
                ),
            ]
        };
        let mut d = detections(b, 0.0);
        let mut first = legs();
        assert!(measure_and_merge(&mut first, &mut d, 0.0, &setup, None));
        // The legs' feet read 5.3 m, the person's size 5 m: fused, the size pulls the distance.
        // 1.2 s later, the same detections: still one Person, its pinhole fused less certainly
        // (the walker may have moved 1.8 m since), and nothing says the detector looked.
        let mut later = legs();
        let tilt_alone = later[0].estimate;
        assert!(!measure_and_merge(
            &mut later,
            &mut d,
            DETECTIONS_STALE_MS,
            &setup,
            None
        ));
        assert_eq!(later.len(), 1, "{later:?}");
        assert_eq!(later[0].label, Some("Person"));
        let pull = |o: &Obstacle| (o.estimate.distance_m - tilt_alone.distance_m).abs();
        let (fresh_pull, later_pull) = (pull(&first[0]), pull(&later[0]));
        assert!(fresh_pull > 0.05, "{first:?}");
        assert!(later_pull < 0.5 * fresh_pull, "{first:?} {later:?}");
        // Alone, a reused detection is no obstacle.
        let mut nothing = vec![];
        let mut again = detections(b, 0.0);
        measure_and_merge(&mut vec![], &mut again, 0.0, &setup, None);
        assert!(!measure_and_merge(
            &mut nothing,
            &mut again,
            300.0,
            &setup,
            None
        ));
        assert!(nothing.is_empty());
    }

    #[test]
    fn what_people_wear_is_not_an_obstacle_of_its_own() {
        let (cam, pose, sizes) = scene();
        let setup = setup_of(&cam, &pose, &sizes);
        let foot = cam.cy_px + cam.focal_px * 1.4 / 5.0;
        let shoe = [150.0, foot - 8.0, 165.0, foot];
        for worn in WORN_CLASSES {
            let class = crate::detect::ssd::LABELS
                .iter()
                .position(|l| *l == worn)
                .unwrap();
            let mut seen = vec![ground_obstacle(&cam, &pose, shoe)];
            measure_and_merge(
                &mut seen,
                &mut class_detections(class, 0.9, shoe, 0.0),
                0.0,
                &setup,
                None,
            );
            assert_eq!(seen[0].label, None, "{worn}");
            assert!(
                alone(&class_detections(class, 0.9, shoe, 0.0), &setup).is_empty(),
                "{worn}"
            );
        }
    }

    #[test]
    fn a_box_inside_a_named_one_at_its_distance_is_a_part() {
        // A "Bicycle" box lying mostly inside a person's box at the same distance (a person
        // wheeling it): one obstacle, not two.
        let (cam, pose, sizes) = scene();
        let setup = setup_of(&cam, &pose, &sizes);
        let b = person_box(&cam, 6.0);
        let bike_class = crate::detect::ssd::LABELS
            .iter()
            .position(|l| *l == "Bicycle")
            .unwrap();
        let bike_h = cam.focal_px * 1.05 / 6.0;
        let bike = [b[0] + 5.0, b[3] - bike_h, b[2] + 5.0, b[3]];
        let mut d = Detections::default();
        let items = [
            Detection::from_class(bike_class, 0.9, bike).unwrap(),
            Detection::from_class(4, 0.9, b).unwrap(),
        ];
        d.set(0.0, &items, 320.0, 240.0);
        let mut seen = vec![];
        measure_and_merge(&mut seen, &mut d, 0.0, &setup, None);
        assert_eq!(seen.len(), 1, "{seen:?}");
        assert_eq!(seen[0].label, Some("Person"));
    }

    #[test]
    fn nothing_farther_shows_through_an_object_whose_foot_is_below_the_frame() {
        // A car cut by the frame's bottom, its bound 3.5 m; the ground detector, misled by the
        // car's own body, puts a "foot" on it at 9 m. The car is no farther than its bound.
        let (cam, pose, sizes) = scene();
        let setup = setup_of(&cam, &pose, &sizes);
        let car = crate::detect::ssd::LABELS
            .iter()
            .position(|l| *l == "Car")
            .unwrap();
        let b = [40.0, 100.0, 200.0, 240.0];
        let body = [60.0, 125.0, 120.0, cam.cy_px + cam.focal_px * 1.4 / 9.0];
        let mut seen = vec![ground_obstacle(&cam, &pose, body)];
        measure_and_merge(
            &mut seen,
            &mut class_detections(car, 0.9, b, 0.0),
            0.0,
            &setup,
            None,
        );
        let bound = 1.4 * cam.focal_px / (240.0 - cam.cy_px);
        assert_eq!(seen.len(), 1, "{seen:?}");
        assert!(
            seen[0].estimate.distance_m <= bound + 0.05,
            "{seen:?} vs {bound}"
        );
    }
}

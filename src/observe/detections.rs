//! The learned detector's detections, each held until its tile runs again, and step 1: each
//! measured as an obstacle.

use crate::box_px::BoxPx;
use crate::context::FrameContext;
use crate::detect::ssd::{continues, tiles_see, Class, Detection, Tile, TilePlan, ZOOMED_ROUNDS};
use crate::detect::{Obstacle, Sources};
use crate::estimate::{estimate_box, BoxReading, SizeAxis};
use crate::heapsort::sort_by;
use crate::methods::disnet::DisNet;
use crate::methods::Estimate;
use crate::pose::{angle_below_horizontal, Pose};
use crate::priors::SizePrior;
use crate::track::{Motion, MIN_DISTANCE_M};

/// Most detections held at once.
pub const MAX_DETECTIONS: usize = 64;
/// Detections older than this are not used for a frame (milliseconds). The detector runs slower
/// than the camera, and one detector frame runs only some tiles of its plan
/// ([`crate::detect::ssd::TilePlan::keep_turn`]): a tile's detections reach the engine a
/// detector frame late and must still serve the frames until that tile runs again, a round of
/// the plan later. While nothing is near or new, the page runs each full-frame tile only as
/// often as its answers stay in use (`web/js/pace.js`), and each zoomed tile half as often
/// ([`ZOOMED_STALE_MS`]): this time is the detector's budget then, and most of the app's CPU.
/// At 2.4 s a level phone's full-frame tiles run every 2 s and its horizon tiles every 4 s on
/// the test machine (1.0 detector frames a second; 0.33–0.34 cores for the whole walk, against
/// 0.39–0.50 with every tile every 1.8 s, interleaved in one session), and something new
/// still makes the detector run at its fastest, every tile in turn, until it is confirmed
/// ([`crate::engine::FrameReport::pending`]). Within this time the tracker, and the distance
/// and overlap checks of every merge, keep an old box from naming what has moved, and an old
/// box's size distance is brought to the frame by its track's motion, less certain the older
/// it is ([`Detections::measure`]).
pub const DETECTIONS_STALE_MS: f64 = 2400.0;
/// How long the answers of a detector frame that ran only zoomed tiles are used (ms): those
/// tiles run once in [`ZOOMED_ROUNDS`] rounds of the full-frame ones
/// ([`crate::detect::ssd::TilePlan::keep_turn`]), so [`DETECTIONS_STALE_MS`] that many times.
pub const ZOOMED_STALE_MS: f64 = DETECTIONS_STALE_MS * ZOOMED_ROUNDS as f64;
/// How a detected box is read: its height against the class's, its edges with an SD of 2 pixels
/// of the working frame.
const READING: BoxReading = BoxReading {
    axis: SizeAxis::Height,
    edge_sigma_px: 2.0,
};

/// One detection held, with the time of the frame it was found in.
#[derive(Debug, Clone, Copy)]
pub struct Held {
    /// The detection (working-frame pixels).
    pub detection: Detection,
    /// Time of the frame it was found in (ms).
    pub t_ms: f64,
    /// How long after `t_ms` it is used (ms): [`ZOOMED_STALE_MS`] when its frame ran zoomed
    /// tiles only, else [`DETECTIONS_STALE_MS`].
    pub stale_ms: f64,
    /// True until a frame has used it: it is evidence once.
    pub fresh: bool,
}

/// The learned detector's detections, in working-frame pixels, each until the tile that found
/// it runs again, a newer box of its class takes its place, or it is stale. They are evidence
/// once: the first frame analysed after they arrive uses them, later frames do not (else one
/// false box, reused over frames, would confirm itself).
#[derive(Debug, Clone)]
pub struct Detections {
    /// The detections held (at most [`MAX_DETECTIONS`]).
    pub items: Vec<Held>,
    /// The tiles (working-frame pixels) the latest detections were looked for in, until a frame
    /// has used them: where the learned detector looked for that frame.
    pub looked: Vec<Tile>,
    /// The detections measured for one frame, in merge order (scratch, allocated once).
    pub(super) measured: Vec<Measured>,
}

impl Default for Detections {
    fn default() -> Self {
        Self {
            items: Vec::with_capacity(MAX_DETECTIONS),
            looked: Vec::with_capacity(TilePlan::MAX_TILES),
            measured: Vec::with_capacity(MAX_DETECTIONS),
        }
    }
}

/// True when `d` is a usable box in a `width × height` frame: finite, not empty, not outside.
fn valid(d: &Detection, width: f64, height: f64) -> bool {
    let [x1, y1, x2, y2] = d.box_px.to_array();
    d.score.is_finite()
        && [x1, y1, x2, y2].iter().all(|v| v.is_finite())
        && x1 < x2
        && y1 < y2
        && x2 > 0.0
        && y2 > 0.0
        && x1 < width
        && y1 < height
}

impl Detections {
    /// Takes the detections found at `t_ms` in `tiles` (working-frame pixels), in a
    /// `width × height` frame. A held detection gives way where these tiles saw the place it was
    /// in ([`tiles_see`]: looked at again, it is there now or not), where it is a tile-cut part
    /// of an object a new box shows going on past the cut ([`continues`]), or once it is stale.
    /// A new tile-cut box that a held box continues the same way is not taken: as within one
    /// frame's tiles ([`crate::detect::ssd::non_max_suppression`]), the part yields to the whole
    /// object, whichever tile found it first. The new ones are held clamped to the frame,
    /// dropping boxes that are not finite or not inside it, best first up to [`MAX_DETECTIONS`].
    pub fn set(
        &mut self,
        t_ms: f64,
        tiles: &[Tile],
        detections: &[Detection],
        width: f64,
        height: f64,
    ) {
        self.looked.clear();
        self.looked
            .extend(tiles.iter().take(TilePlan::MAX_TILES).copied());
        let new = || detections.iter().filter(|d| valid(d, width, height));
        let stale_ms = if !tiles.is_empty() && tiles.iter().all(|t| t.zoomed) {
            ZOOMED_STALE_MS
        } else {
            DETECTIONS_STALE_MS
        };
        self.items.retain(|h| {
            let d = &h.detection;
            (t_ms - h.t_ms).abs() <= h.stale_ms
                && !tiles_see(tiles, &d.box_px)
                && !new().any(|n| n.class == d.class && continues(d, &n.box_px))
        });
        let held = self.items.len();
        for d in new() {
            if self.items.len() == MAX_DETECTIONS {
                break;
            }
            let b = d.box_px;
            let d = Detection {
                box_px: BoxPx::new(
                    b.left.max(0.0),
                    b.top.max(0.0),
                    b.right.min(width),
                    b.bottom.min(height),
                ),
                ..*d
            };
            let part_of_held = self.items[..held]
                .iter()
                .any(|h| h.detection.class == d.class && continues(&d, &h.detection.box_px));
            if !part_of_held {
                self.items.push(Held {
                    detection: d,
                    t_ms,
                    stale_ms,
                    fresh: true,
                });
            }
        }
    }

    /// Step 1 for one frame at `t_ms`: measures each detection held that is not stale as an
    /// obstacle, `disnet`, where given, joining the fusion of each. A measured size distance
    /// is brought from the detection's frame to this one by the `motion` of the tracked
    /// obstacle its box is of, if any: moved by its closing speed, less certain by that speed's
    /// SD times its age (with no track, by [`WALKER_SPEED_MPS`] times its age). Call before the ground detector, which is told
    /// [`Detections::believed_boxes`], and before [`super::merge_detections`].
    pub fn measure(
        &mut self,
        t_ms: f64,
        ctx: &FrameContext<'_>,
        mut disnet: Option<&mut DisNet>,
        motion: impl Fn(&BoxPx) -> Option<Motion>,
    ) {
        let Self {
            items, measured, ..
        } = self;
        measured.clear();
        for h in items.iter() {
            if (t_ms - h.t_ms).abs() > h.stale_ms {
                continue;
            }
            let age_s = ((t_ms - h.t_ms) / 1000.0).max(0.0);
            if let Some(mut m) = obstacle_of_detection(&h.detection, ctx, disnet.as_deref_mut()) {
                if let Some(p) = m.pinhole.as_mut() {
                    aged(p, age_s, motion(&h.detection.box_px));
                }
                m.fresh = h.fresh;
                measured.push(m);
            }
        }
        // Named (whole, size-checked) objects first, largest first; then the rest by score.
        let rank = |m: &Measured| match m.obstacle.label {
            Some(_) => (0, -m.obstacle.box_px.area()),
            None => (1, -f64::from(m.score)),
        };
        sort_by(measured, |a, b| {
            let (ra, rb) = (rank(a), rank(b));
            ra.0.cmp(&rb.0).then(ra.1.total_cmp(&rb.1)).is_lt()
        });
    }

    /// Marks every detection held as used, and the tiles looked at as past: call once a frame
    /// has merged them ([`super::merge_detections`]) and its tracks are updated.
    pub fn used(&mut self) {
        for h in &mut self.items {
            h.fresh = false;
        }
        self.looked.clear();
    }

    /// The boxes (working pixels) of the measured detections whose size does not contradict
    /// their class: where an object stands, so the floor is not learnt there. A box the engine
    /// itself judges wrong says nothing about the floor: the sample walk's wall and floor, boxed
    /// whole as a "Laptop" (0.42–0.66) by the full-frame tile, had kept the floor from being
    /// learnt over three quarters of the frame, and the floor tiles at its right edge were
    /// warned of as an obstacle 1.7 m away.
    pub fn believed_boxes(&self) -> impl Iterator<Item = BoxPx> + '_ {
        self.measured
            .iter()
            .filter(|m| !m.obstacle.methods_disagree)
            .map(|m| m.obstacle.box_px)
    }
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
    fn of(box_px: &BoxPx, height_px: u32) -> Self {
        Self {
            top: box_px.top <= FRAME_EDGE_MARGIN_PX,
            bottom: box_px.bottom >= f64::from(height_px) - FRAME_EDGE_MARGIN_PX,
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

/// True when a box cut off at the bottom reaches higher than its class can: its object is
/// nearer than the bottom row's floor distance `bound`, and at that distance (nearer, higher
/// still) the ray of the box's top row is further above the floor than the class's height, by
/// more than three combined SDs (the class's height; the camera's height and pitch at the
/// bound). The network's box of its whole input tile as a "Laptop" (0.24 m tall) over the
/// sample walk's floor and wall reaches 1.1 m up at its 0.8 m bound; a person or a car cut by
/// the frame's bottom, whose top lies near or above the camera's height, never is.
fn too_tall_for_its_class(
    box_px: &BoxPx,
    bound: &Estimate,
    prior: &SizePrior,
    ctx: &FrameContext<'_>,
    pose: &Pose,
) -> bool {
    let top = ctx.camera.ray(box_px.centre_x(), box_px.top);
    let below = angle_below_horizontal(pose.to_world(top));
    if !(below.is_finite() && below > 0.0) {
        // Level or rising: the top is at least the camera's height above the floor.
        return ctx.camera_height_m > prior.height_m + 3.0 * prior.height_sigma_m;
    }
    let d = bound.distance_m;
    let top_height_m = ctx.camera_height_m - d * below.tan();
    let slope_sigma = d * ctx.tilt_noise.pitch_sigma_rad / below.cos().powi(2);
    let sigma = prior
        .height_sigma_m
        .hypot(ctx.tilt_noise.height_sigma_m)
        .hypot(slope_sigma);
    top_height_m > prior.height_m + 3.0 * sigma
}

/// One detection, measured.
#[derive(Debug, Clone, Copy)]
pub(super) struct Measured {
    /// The detector's score (0–1).
    pub(super) score: f32,
    /// The obstacle it stands for.
    pub(super) obstacle: Obstacle,
    /// Its pinhole estimate, to fuse into a ground obstacle of the same object.
    pub(super) pinhole: Option<Estimate>,
    /// True when its own methods vouch for it, so that it may be an obstacle of its own.
    pub(super) stands_alone: bool,
    /// True when its foot is below the frame: its distance is an upper bound.
    pub(super) bound: bool,
    /// True when its detection is new: it may become an obstacle of its own.
    pub(super) fresh: bool,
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
/// at the bottom keeps its name as scored, and stands alone, since what is that near must be
/// warned about — unless its top reaches higher than its class can, when it is `None`
/// ([`too_tall_for_its_class`]). A box cut at the top can only be shown
/// too big, never too small, for its class (the SSD's false boxes over the floor's edge in the
/// e2e clip were such), so it needs a ground obstacle to vouch for it.
fn obstacle_of_detection(
    d: &Detection,
    ctx: &FrameContext<'_>,
    disnet: Option<&mut DisNet>,
) -> Option<Measured> {
    if WORN_CLASSES.contains(&d.class) {
        return None;
    }
    let pose = ctx.pose.as_ref()?;
    let prior = ctx.sizes.get(d.label())?;
    let cut = FrameCut::of(&d.box_px, ctx.camera.height_px);
    if cut.top && cut.bottom {
        return None;
    }
    // DisNet reads the box's full extent, so a cut box's answer would be thrown away unread.
    let disnet = disnet.filter(|_| !(cut.top || cut.bottom));
    let estimates = estimate_box(ctx, &READING, &d.box_px, Some(&prior), disnet);
    let (estimate, pinhole, disagree) = if cut.bottom {
        let bound = estimates.tilt.ok()?;
        if too_tall_for_its_class(&d.box_px, &bound, &prior, ctx, pose) {
            return None;
        }
        (bound, None, false)
    } else if cut.top {
        let tilt = estimates.tilt.ok()?;
        let too_big = estimates
            .pinhole
            .is_ok_and(|p| too_big_for_its_class(&p, &tilt));
        (tilt, None, too_big)
    } else {
        (estimates.fused?, estimates.pinhole.ok(), estimates.disagree)
    };
    let label = (d.score >= NAMING_MIN_SCORE && !disagree).then_some(d.label());
    let mut obstacle = Obstacle::from_box(estimate, d.box_px, &ctx.camera, pose, label)?;
    obstacle.methods_disagree = disagree;
    obstacle.sources = Sources::LEARNED;
    Some(Measured {
        score: d.score,
        obstacle,
        pinhole,
        stands_alone: !disagree && (cut.bottom || !cut.top),
        bound: cut.bottom,
        fresh: false,
    })
}

/// The detector's classes of what people wear. On a street they are on someone's feet: the
/// walker is warned of the person (and the ground detector still sees a shoe left on the
/// floor, unnamed). Named, they call a person's leg "Footwear" (the detector scored a KITTI
/// pedestrian's shoes 0.64–0.65 and the pedestrian 0.53).
pub const WORN_CLASSES: [Class; 3] = [Class::Footwear, Class::Boot, Class::HighHeels];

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

/// The fastest a walker closes on an obstacle (m/s): how much less certain a detection's
/// distance grows each second after its frame when nothing tracked tells how it moves.
pub const WALKER_SPEED_MPS: f64 = 1.5;

/// A size distance measured `age_s` seconds ago, brought to now: moved by the closing speed of
/// the tracked obstacle it is of (the tracker's prediction), and less certain by that speed's
/// SD times its age; with no track, not moved and less certain by [`WALKER_SPEED_MPS`] times
/// its age. A held detection thus keeps its weight while the tracker sees the object still, and
/// follows it while the walker closes on it. While something is near the detector runs as fast
/// as it can, so its answers are young and a wrong speed moves them little.
pub(super) fn aged(p: &mut Estimate, age_s: f64, motion: Option<Motion>) {
    let Motion {
        closing_mps,
        sigma_mps,
    } = motion.unwrap_or(Motion {
        closing_mps: 0.0,
        sigma_mps: WALKER_SPEED_MPS,
    });
    p.distance_m = (p.distance_m - closing_mps * age_s).max(MIN_DISTANCE_M);
    p.sigma_m = p.sigma_m.hypot(sigma_mps * age_s);
}

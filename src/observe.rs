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
//! 2. A ground-plane obstacle overlapping a detection (most of the narrower one's columns, and a
//!    consistent distance) is the same object: its tilt and the detection's pinhole are fused, and
//!    it takes the detection's label and box. Two tilt estimates of one foot are not both fused:
//!    they are one measurement.
//! 3. Other detections become obstacles of their own (people and cars far away, beyond the
//!    ground-plane detector's reach) — unless their own methods contradict each other: a box
//!    whose class size and foot point disagree is not an object of that class standing on the
//!    floor (the SSD's whole-tile false boxes are such), and nothing else vouches for it; nor is
//!    a box cut off at the top, whose size cannot be checked.

use serde::Serialize;

use crate::camera::CameraModel;
use crate::detect::ground::Scene;
use crate::detect::ssd::Detection;
use crate::detect::{Obstacle, MAX_OBSTACLES};
use crate::estimate::{estimate_box, MonoSetup, SizeAxis};
use crate::fuse::{fuse, methods_disagree};
use crate::methods::disnet::DisNet;
use crate::methods::optical::{estimate_from_focus, FocusReading, Lens};
use crate::methods::Estimate;
use crate::priors::SizeTable;

/// Most detections kept from one run of the learned detector.
pub const MAX_DETECTIONS: usize = 64;
/// Detections older than this are not used for a frame (milliseconds): the detector runs slower
/// than the camera, and the tracker bridges the gaps.
pub const DETECTIONS_STALE_MS: f64 = 600.0;
/// SD of a detected box edge (pixels of the working frame).
const BOX_EDGE_SIGMA_PX: f64 = 2.0;
/// Share of the narrower box's columns two boxes must share to be one object.
const SAME_OBJECT_OVERLAP: f64 = 0.5;

/// The latest detections of the learned detector, in working-frame pixels.
#[derive(Debug, Clone, Serialize)]
pub struct Detections {
    /// Time of the frame they were found in (ms).
    pub t_ms: f64,
    /// The detections (at most [`MAX_DETECTIONS`]).
    pub items: Vec<Detection>,
}

impl Default for Detections {
    fn default() -> Self {
        Self {
            t_ms: f64::NEG_INFINITY,
            items: Vec::with_capacity(MAX_DETECTIONS),
        }
    }
}

impl Detections {
    /// Replaces the detections with those of the frame at `t_ms`, keeping the best-scoring
    /// [`MAX_DETECTIONS`] and dropping boxes that are not finite or not inside `width × height`.
    pub fn set(&mut self, t_ms: f64, detections: &[Detection], width: f64, height: f64) {
        self.t_ms = t_ms;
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
struct Measured {
    /// The obstacle it stands for.
    obstacle: Obstacle,
    /// Its pinhole estimate, to fuse into a ground obstacle of the same object.
    pinhole: Option<Estimate>,
    /// True when its own methods vouch for it, so that it may be an obstacle of its own.
    stands_alone: bool,
}

/// Step 1: a detection as an obstacle with its methods fused, or `None` for a class without a
/// size prior or a box no method can measure.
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
    Some(Measured {
        obstacle,
        pinhole,
        stands_alone: !disagree && (cut.bottom || !cut.top),
    })
}

/// Lowest detector score at which an obstacle is called by the detector's class ("Person, …");
/// below it the box still counts (as a distance), but it is an "Obstacle": a wrong name costs
/// more trust than a plain one. The tests' synthetic box scores 0.40–0.53 as a "Laptop" from
/// afar, and up to 0.71 as a "Laptop" filling the view when near ([`too_big_for_its_class`]).
pub const NAMING_MIN_SCORE: f32 = 0.6;

/// Share of the narrower of two boxes' column ranges that they share.
fn column_overlap(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    let shared = (a[2].min(b[2]) - a[0].max(b[0])).max(0.0);
    let narrower = (a[2] - a[0]).min(b[2] - b[0]);
    if narrower > 0.0 {
        shared / narrower
    } else {
        0.0
    }
}

/// Steps 2–3: merges `detections` into `observations` (the ground-plane obstacles), keeping at
/// most [`MAX_OBSTACLES`]; `disnet`, where given, joins the fusion of detections of their own.
pub fn merge_detections(
    observations: &mut Vec<Obstacle>,
    detections: &Detections,
    t_ms: f64,
    setup: &FrameSetup<'_>,
    mut disnet: Option<&mut DisNet>,
) {
    if (t_ms - detections.t_ms).abs() > DETECTIONS_STALE_MS {
        return;
    }
    // The ground-plane obstacles come first; each merges with at most one detection.
    let ground = observations.len().min(MAX_OBSTACLES);
    let mut merged = [false; MAX_OBSTACLES];
    for d in &detections.items {
        let Some(Measured {
            obstacle: seen,
            pinhole,
            stands_alone,
        }) = obstacle_of_detection(d, setup, disnet.as_deref_mut())
        else {
            continue;
        };
        let same = observations[..ground]
            .iter()
            .enumerate()
            .position(|(i, o)| {
                let sigma = o.estimate.sigma_m.hypot(seen.estimate.sigma_m);
                !merged[i]
                    && column_overlap(&o.box_px, &seen.box_px) >= SAME_OBJECT_OVERLAP
                    && (o.estimate.distance_m - seen.estimate.distance_m).abs() <= 3.0 * sigma + 0.3
            });
        match same {
            Some(i) => {
                merged[i] = true;
                let ground = &mut observations[i];
                let both = pinhole.map(|p| [ground.estimate, p]);
                let merged = both.map_or(Some(ground.estimate), |b| fuse(&b));
                ground.methods_disagree = both.is_some_and(|b| methods_disagree(&b));
                ground.estimate = merged.unwrap_or(ground.estimate);
                ground.label = seen.label;
            }
            None if observations.len() < MAX_OBSTACLES && stands_alone => {
                observations.push(seen);
            }
            None => {}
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
        merge_detections(&mut seen, detections, 0.0, setup, None);
        seen
    }

    #[test]
    fn a_detection_over_a_ground_obstacle_names_it_and_fuses_its_distance() {
        let (cam, pose, sizes) = scene();
        let setup = setup_of(&cam, &pose, &sizes);
        let b = person_box(&cam, 4.0);
        let mut seen = vec![ground_obstacle(&cam, &pose, b)];
        merge_detections(&mut seen, &detections(b, 0.0), 100.0, &setup, None);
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
        let unsure = scored_detections(b, 0.0, NAMING_MIN_SCORE - 0.1);
        merge_detections(&mut seen, &unsure, 100.0, &setup, None);
        assert_eq!(seen.len(), 1);
        assert_eq!(
            (seen[0].label, seen[0].estimate.method),
            (None, crate::methods::Method::Fused)
        );
        // Two boxes of one object in one frame: the second does not fuse its pinhole in again.
        let mut seen = vec![ground_obstacle(&cam, &pose, b)];
        let mut two = Detections::default();
        let box_of = |score| Detection::from_class(4, score, b).unwrap();
        two.set(0.0, &[box_of(0.5), box_of(0.45)], 320.0, 240.0);
        merge_detections(&mut seen, &two, 100.0, &setup, None);
        assert_eq!(seen.len(), 2, "{seen:?}");
        assert!(seen.iter().all(|o| o.label.is_none()));
    }

    #[test]
    fn a_detection_alone_becomes_an_obstacle_and_stale_ones_are_ignored() {
        let (cam, pose, sizes) = scene();
        let setup = setup_of(&cam, &pose, &sizes);
        let b = person_box(&cam, 6.0);
        let mut seen = vec![];
        merge_detections(&mut seen, &detections(b, 0.0), 100.0, &setup, None);
        assert_eq!(seen.len(), 1);
        assert!(
            (seen[0].estimate.distance_m - 6.0).abs() < 0.3,
            "{}",
            seen[0].estimate.distance_m
        );
        let mut none = vec![];
        merge_detections(
            &mut none,
            &detections(b, 0.0),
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
        merge_detections(&mut without, &detections(b, 0.0), 0.0, &setup, None);
        let mut net = DisNet::new(crate::methods::disnet::DisNetModel::shipped().unwrap()).unwrap();
        let mut with = vec![];
        merge_detections(&mut with, &detections(b, 0.0), 0.0, &setup, Some(&mut net));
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
        merge_detections(&mut seen, &detections(b, 0.0), 0.0, &setup, None);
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
        merge_detections(&mut seen, &detections(b, 0.0), 0.0, &setup, None);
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
        merge_detections(&mut seen, &laptop_at(b), 0.0, &setup, None);
        assert_eq!(seen.len(), 1, "{seen:?}");
        assert_eq!((seen[0].label, seen[0].estimate), (None, before));
        let unvouched = alone(&laptop_at(b), &setup);
        assert!(unvouched.is_empty(), "{unvouched:?}");
        // The same box uncut, 1.2 m tall in full: still too big, and named neither.
        let whole = [10.0, foot - cam.focal_px * 1.2 / 4.0, 310.0, foot];
        let mut seen = vec![ground_obstacle(&cam, &pose, whole)];
        merge_detections(&mut seen, &laptop_at(whole), 0.0, &setup, None);
        assert_eq!(seen[0].label, None, "{seen:?}");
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
    }
}

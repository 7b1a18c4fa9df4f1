//! The observation steps' tests.

use super::*;
use crate::box_px::BoxPx;
use crate::camera::CameraIntrinsics;
use crate::camera::CameraModel;
use crate::context::FrameContext;
use crate::detect::ssd::{Class, Detection, Tile, TilePlan};
use crate::detect::Obstacle;
use crate::methods::disnet::DisNet;
use crate::methods::optical::FocusReading;
use crate::methods::tilt::{estimate_at_pixel, TiltNoise};
use crate::pose::Pose;
use crate::priors::SizeTable;

/// Steps 1–3 on `detections` for a frame at `t_ms`, as the engine takes them.
fn measure_and_merge(
    observations: &mut Vec<Obstacle>,
    detections: &mut Detections,
    t_ms: f64,
    setup: &FrameContext<'_>,
    disnet: Option<&mut DisNet>,
) -> bool {
    detections.measure(t_ms, setup, disnet, |_| None);
    merge_detections(observations, detections, setup);
    let looked = !detections.looked.is_empty();
    detections.used();
    looked
}

/// The tiles of a whole 320×240 working frame: its two full-frame squares.
fn whole_frame() -> Vec<Tile> {
    TilePlan::new(320, 240, None, false).tiles
}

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
fn setup_of<'a>(cam: &CameraModel, pose: &Pose, sizes: &'a SizeTable) -> FrameContext<'a> {
    FrameContext {
        camera: *cam,
        pose: Some(*pose),
        camera_height_m: 1.4,
        tilt_noise: NOISE,
        sizes,
    }
}

/// The box of a 1.70 m person standing `d` m straight ahead, seen level from 1.4 m.
fn person_box(cam: &CameraModel, d: f64) -> BoxPx {
    let foot = cam.cy_px + cam.focal_px * 1.4 / d;
    let head = cam.cy_px - cam.focal_px * 0.3 / d;
    let half = cam.focal_px * 0.25 / d;
    BoxPx::new(cam.cx_px - half, head, cam.cx_px + half, foot)
}

fn ground_obstacle(cam: &CameraModel, pose: &Pose, b: BoxPx) -> Obstacle {
    let e = estimate_at_pixel(cam, pose, 1.4, &NOISE, b.centre_x(), b.bottom).unwrap();
    Obstacle::from_box(e, b, cam, pose, None).unwrap()
}

fn detections(b: BoxPx, t_ms: f64) -> Detections {
    scored_detections(b, t_ms, 0.9)
}

/// A person detection scoring `score`.
fn scored_detections(b: BoxPx, t_ms: f64, score: f32) -> Detections {
    class_detections(Class::Person, score, b, t_ms)
}

/// A detection of `class`.
fn class_detections(class: Class, score: f32, b: BoxPx, t_ms: f64) -> Detections {
    let mut d = Detections::default();
    let one = Detection::of(class, score, b).unwrap();
    d.set(t_ms, &whole_frame(), &[one], 320.0, 240.0);
    d
}

/// What `detections` give at 0 ms with no ground obstacle to merge into.
fn alone(detections: &Detections, setup: &FrameContext<'_>) -> Vec<Obstacle> {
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
    let box_of = |score| Detection::of(Class::Person, score, b).unwrap();
    let (unsure, less) = (NAMING_MIN_SCORE - 0.05, NAMING_MIN_SCORE - 0.1);
    two.set(
        0.0,
        &whole_frame(),
        &[box_of(unsure), box_of(less)],
        320.0,
        240.0,
    );
    measure_and_merge(&mut seen, &mut two, 100.0, &setup, None);
    assert_eq!(seen.len(), 2, "{seen:?}");
    assert!(seen.iter().all(|o| o.label.is_none()));
    // Named, the second box is a part of the first: one obstacle.
    let mut seen = vec![ground_obstacle(&cam, &pose, b)];
    two.set(
        0.0,
        &whole_frame(),
        &[box_of(0.9), box_of(0.8)],
        320.0,
        240.0,
    );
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
    b.top = b.bottom - cam.focal_px * 1.7 / 2.5;
    let seen = alone(&detections(b, 0.0), &setup);
    assert!(seen.is_empty(), "{seen:?}");
}

#[test]
fn contradicting_methods_are_flagged() {
    // A person box whose foot says 4 m but whose height says 2.5 m (a poster, or a giant).
    let (cam, pose, sizes) = scene();
    let setup = setup_of(&cam, &pose, &sizes);
    let mut b = person_box(&cam, 4.0);
    b.top = b.bottom - cam.focal_px * 1.7 / 2.5;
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
    let b = BoxPx::new(foot.0 - half, 0.0, foot.0 + half, foot.1);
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
    let b = BoxPx::new(10.0, 0.0, 310.0, foot);
    let laptop = Class::Laptop;
    let laptop_at = |b| class_detections(laptop, 0.9, b, 0.0);
    let mut seen = vec![ground_obstacle(&cam, &pose, b)];
    let before = seen[0].estimate;
    measure_and_merge(&mut seen, &mut laptop_at(b), 0.0, &setup, None);
    assert_eq!(seen.len(), 1, "{seen:?}");
    assert_eq!((seen[0].label, seen[0].estimate), (None, before));
    let unvouched = alone(&laptop_at(b), &setup);
    assert!(unvouched.is_empty(), "{unvouched:?}");
    // The same box uncut, 1.2 m tall in full: still too big, and named neither.
    let whole = BoxPx::new(10.0, foot - cam.focal_px * 1.2 / 4.0, 310.0, foot);
    let mut seen = vec![ground_obstacle(&cam, &pose, whole)];
    measure_and_merge(&mut seen, &mut laptop_at(whole), 0.0, &setup, None);
    assert_eq!(seen[0].label, None, "{seen:?}");
    // Nor does it keep the floor from being learnt under it; a person whose size fits does.
    let mut wall = laptop_at(b);
    wall.measure(0.0, &setup, None, |_| None);
    assert_eq!(wall.believed_boxes().count(), 0);
    let person = person_box(&cam, 5.0);
    let mut d = detections(person, 0.0);
    d.measure(0.0, &setup, None, |_| None);
    assert_eq!(d.believed_boxes().collect::<Vec<_>>(), [person]);
    // Stale detections are measured as none.
    d.measure(DETECTIONS_STALE_MS + 1.0, &setup, None, |_| None);
    assert_eq!(d.believed_boxes().count(), 0);
}

#[test]
fn a_box_cut_off_by_the_frame_keeps_only_the_bottom_row_bound() {
    let (cam, pose, sizes) = scene();
    let setup = setup_of(&cam, &pose, &sizes);
    let mut b = person_box(&cam, 1.5);
    b.bottom = 240.0;
    let seen = alone(&detections(b, 0.0), &setup);
    assert_eq!(seen[0].estimate.method, crate::methods::Method::Tilt);
    // The bottom row's floor distance, an upper bound of the truth.
    let bottom = 1.4 * cam.focal_px / (240.0 - cam.cy_px);
    assert!(
        (seen[0].estimate.distance_m - bottom).abs() < 0.05,
        "{}",
        seen[0].estimate.distance_m
    );
    // A "Laptop" cut at the bottom whose top, 10 rows below the horizon, would be 1.3 m above
    // the floor at its 3.5 m bound (the class is 0.24 m tall): not measured, believed nor bound.
    let tall = BoxPx::new(100.0, cam.cy_px + 10.0, 220.0, 240.0);
    let mut laptop = class_detections(Class::Laptop, 0.6, tall, 0.0);
    assert!(alone(&laptop, &setup).is_empty());
    let far = person_box(&cam, 5.0);
    let mut seen = vec![ground_obstacle(&cam, &pose, far)];
    let before = seen[0].estimate;
    measure_and_merge(&mut seen, &mut laptop, 0.0, &setup, None);
    assert_eq!((seen[0].label, seen[0].estimate), (None, before));
    // Cut at the top as well, it has neither a foot nor a height: the sample walk's whole
    // tile boxed as a "Laptop" over the box 3.7 m ahead neither bounds nor names it.
    let far = person_box(&cam, 3.7);
    let mut seen = vec![ground_obstacle(&cam, &pose, far)];
    let before = seen[0].estimate;
    let mut tile = class_detections(Class::Laptop, 0.6, BoxPx::new(1.0, 0.5, 239.5, 239.5), 0.0);
    measure_and_merge(&mut seen, &mut tile, 0.0, &setup, None);
    assert_eq!(
        (seen.len(), seen[0].label, seen[0].estimate),
        (1, None, before)
    );
    assert_eq!(tile.believed_boxes().count(), 0);
}

/// The box of a 0.25 m wide leg of `person_box`'s person, at `x0`.
fn leg_box(cam: &CameraModel, d: f64, x0: f64) -> BoxPx {
    let b = person_box(cam, d);
    BoxPx::new(
        x0,
        cam.cy_px + cam.focal_px * 0.5 / d,
        x0 + cam.focal_px * 0.12 / d,
        b.bottom,
    )
}

#[test]
fn a_named_person_takes_the_legs_the_ground_detector_sees_apart() {
    // A person 5 m ahead; the floor shows between the legs, so the ground detector sees two
    // obstacles. The detection makes them one "Person" spanning both.
    let (cam, pose, sizes) = scene();
    let setup = setup_of(&cam, &pose, &sizes);
    let b = person_box(&cam, 5.0);
    let mut seen = vec![
        ground_obstacle(&cam, &pose, leg_box(&cam, 5.0, b.left + 2.0)),
        ground_obstacle(
            &cam,
            &pose,
            leg_box(&cam, 5.0, b.right - 2.0 - cam.focal_px * 0.12 / 5.0),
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
        seen[0].box_px.left <= b.left + 2.0 && seen[0].box_px.right >= b.right - 2.0,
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
            ground_obstacle(&cam, &pose, leg_box(&cam, 5.3, b.left + 2.0)),
            ground_obstacle(
                &cam,
                &pose,
                leg_box(&cam, 5.3, b.right - 2.0 - cam.focal_px * 0.12 / 5.0),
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
    let shoe = BoxPx::new(150.0, foot - 8.0, 165.0, foot);
    for worn in WORN_CLASSES {
        let mut seen = vec![ground_obstacle(&cam, &pose, shoe)];
        measure_and_merge(
            &mut seen,
            &mut class_detections(worn, 0.9, shoe, 0.0),
            0.0,
            &setup,
            None,
        );
        assert_eq!(seen[0].label, None, "{worn:?}");
        assert!(
            alone(&class_detections(worn, 0.9, shoe, 0.0), &setup).is_empty(),
            "{worn:?}"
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
    let bike_class = Class::Bicycle;
    let bike_h = cam.focal_px * 1.05 / 6.0;
    let bike = BoxPx::new(b.left + 5.0, b.bottom - bike_h, b.right + 5.0, b.bottom);
    let mut d = Detections::default();
    let items = [
        Detection::of(bike_class, 0.9, bike).unwrap(),
        Detection::of(Class::Person, 0.9, b).unwrap(),
    ];
    d.set(0.0, &whole_frame(), &items, 320.0, 240.0);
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
    let car = Class::Car;
    let b = BoxPx::new(40.0, 100.0, 200.0, 240.0);
    let body = BoxPx::new(60.0, 125.0, 120.0, cam.cy_px + cam.focal_px * 1.4 / 9.0);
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

#[test]
fn a_tiles_detections_are_held_until_that_tile_looks_again() {
    // A pedestrian 25 m ahead, 20 px tall: found by a horizon tile (side 120 px, smallest
    // anchor 12 px); the full-frame tiles (smallest anchor 24 px) cannot see it.
    let (cam, pose, sizes) = scene();
    let setup = setup_of(&cam, &pose, &sizes);
    let b = person_box(&cam, 25.0);
    let horizon = [Tile::in_frame(100.0, 60.0, 120.0, 320.0, 240.0)];
    let elsewhere = [Tile::in_frame(200.0, 60.0, 120.0, 320.0, 240.0)];
    let person = |b| Detection::of(Class::Person, 0.9, b).unwrap();
    let mut d = Detections::default();
    d.set(0.0, &horizon, &[person(b)], 320.0, 240.0);
    let mut seen = vec![];
    assert!(measure_and_merge(&mut seen, &mut d, 0.0, &setup, None));
    assert_eq!(seen.len(), 1, "new: an obstacle of its own");
    // The next detector frame runs the full-frame tiles: the pedestrian's detection is held,
    // and names the ground obstacle at its place, but is no new evidence of its own.
    d.set(100.0, &whole_frame(), &[], 320.0, 240.0);
    assert_eq!(d.items.len(), 1);
    let mut alone = vec![];
    assert!(measure_and_merge(&mut alone, &mut d, 150.0, &setup, None));
    assert!(alone.is_empty(), "{alone:?}");
    let mut named = vec![ground_obstacle(&cam, &pose, b)];
    measure_and_merge(&mut named, &mut d, 200.0, &setup, None);
    assert_eq!(named[0].label, Some("Person"));
    // A tile beside it: still held. Its own tile, finding nothing there: gone.
    d.set(250.0, &elsewhere, &[], 320.0, 240.0);
    assert_eq!(d.items.len(), 1);
    d.set(300.0, &horizon, &[], 320.0, 240.0);
    assert!(d.items.is_empty());
    // Beside a new box of its class from another tile, it is held too (the tracker keeps them
    // one object).
    d.set(0.0, &horizon, &[person(b)], 320.0, 240.0);
    let moved = BoxPx::new(b.left + 1.0, b.top, b.right + 1.0, b.bottom);
    d.set(100.0, &elsewhere, &[person(moved)], 320.0, 240.0);
    assert_eq!(d.items.len(), 2);
    // Found by horizon tiles, which run once in two rounds of the full-frame ones, they are
    // held twice as long as a full-frame tile's; once stale they go, whoever looks.
    d.set(DETECTIONS_STALE_MS + 101.0, &[], &[], 320.0, 240.0);
    assert_eq!(d.items.len(), 2);
    d.set(ZOOMED_STALE_MS + 101.0, &[], &[], 320.0, 240.0);
    assert!(d.items.is_empty());
}

#[test]
fn a_part_cut_by_its_tile_yields_to_the_whole_object_from_another_frame() {
    // A car 6 m ahead, boxed whole by a full-frame tile; a frame later a horizon tile, whose
    // bottom edge crosses the car, boxes its upper part, cut there: the whole car stays, the
    // part is not taken (its "foot" is the tile's edge, not the car's). The other way round,
    // the part held gives way to the whole.
    let car = BoxPx::new(100.0, 100.0, 220.0, 190.0);
    let horizon = [Tile::in_frame(90.0, 60.0, 120.0, 320.0, 240.0)];
    let mut part = Detection::of(Class::Car, 0.8, BoxPx::new(100.0, 100.0, 208.0, 180.0)).unwrap();
    part.cut_edges = [false, false, true, true];
    let whole = Detection::of(Class::Car, 0.9, car).unwrap();
    let mut d = Detections::default();
    d.set(0.0, &whole_frame(), &[whole], 320.0, 240.0);
    d.set(100.0, &horizon, &[part], 320.0, 240.0);
    assert_eq!(d.items.len(), 1);
    assert_eq!(d.items[0].detection.box_px, car);
    let mut d = Detections::default();
    d.set(0.0, &horizon, &[part], 320.0, 240.0);
    d.set(100.0, &whole_frame(), &[whole], 320.0, 240.0);
    assert_eq!(d.items.len(), 1);
    assert_eq!(d.items[0].detection.box_px, car);
}

#[test]
fn a_held_size_distance_follows_its_track_and_without_one_grows_uncertain_by_a_walkers_speed() {
    use crate::methods::{estimate, Method};
    use crate::track::Motion;
    let fresh = estimate(8.0, 0.5, Method::Pinhole).unwrap();
    let after = |motion| {
        let mut p = fresh;
        detections::aged(&mut p, 2.0, motion);
        (p.distance_m, p.sigma_m)
    };
    // Seen still (closing 0 ± 0.3 m/s): it keeps its distance and most of its weight.
    let (d, s) = after(Some(Motion {
        closing_mps: 0.0,
        sigma_mps: 0.3,
    }));
    assert_eq!(d, 8.0);
    assert!((s - 0.5f64.hypot(0.6)).abs() < 1e-12);
    // Closed on at 1.4 m/s: 2.8 m nearer now.
    let (d, _) = after(Some(Motion {
        closing_mps: 1.4,
        sigma_mps: 0.3,
    }));
    assert!((d - 5.2).abs() < 1e-12);
    // No track: where it was, uncertain by a walker's 1.5 m/s over 2 s.
    let (d, s) = after(None);
    assert_eq!(d, 8.0);
    assert!((s - 0.5f64.hypot(2.0 * WALKER_SPEED_MPS)).abs() < 1e-12);
    // Receding at 1 m/s: 2 m farther.
    let (d, _) = after(Some(Motion {
        closing_mps: -1.0,
        sigma_mps: 0.3,
    }));
    assert!((d - 10.0).abs() < 1e-12);
    // Never through the camera.
    let (d, _) = after(Some(Motion {
        closing_mps: 10.0,
        sigma_mps: 0.3,
    }));
    assert_eq!(d, crate::track::MIN_DISTANCE_M);
}

//! One box per object: [`non_max_suppression`] over all tiles of a frame.

use super::Detection;
use crate::box_px::BoxPx;
use crate::heapsort::sort_by_key_f64;

/// Boxes of one class overlapping by more than this (IoU, 0–1) are one object.
pub const NMS_IOU: f64 = 0.45;

/// Fraction of a tile-cut box that a box of the same class must cover to stand for it.
const CUT_COVERAGE: f64 = 0.6;
/// How far past a cut side another box must reach to show the object going on (fraction of the
/// cut box's extent across that side).
const CUT_BEYOND: f64 = 0.1;

/// True when `whole` covers most of the tile-cut box `part` and reaches past one of its cut
/// sides: the object goes on where `part`'s tile stopped.
pub fn continues(part: &Detection, whole: &BoxPx) -> bool {
    let b = &part.box_px;
    let (w, h) = (b.width(), b.height());
    let beyond = [
        b.left - whole.left >= CUT_BEYOND * w,
        b.top - whole.top >= CUT_BEYOND * h,
        whole.right - b.right >= CUT_BEYOND * w,
        whole.bottom - b.bottom >= CUT_BEYOND * h,
    ];
    b.coverage_by(whole) >= CUT_COVERAGE && (0..4).any(|i| part.cut_edges[i] && beyond[i])
}

/// Greedy non-maximum suppression, per class, in place (no allocation). First every box cut by
/// its tile is dropped where another box of its class shows the object going on past the cut,
/// whatever the two score; then, best score first, each box is dropped when a kept box of its
/// class overlaps it by more than `iou_threshold`; last, each kept box becomes the score-weighted
/// mean of itself and the dropped near-duplicates it suppressed ([`DUPLICATE_IOU`]).
pub fn non_max_suppression(detections: &mut Vec<Detection>, iou_threshold: f64) {
    drop_continued_cuts(detections);
    sort_by_key_f64(detections, |d| -f64::from(d.score));
    let suppresses = |k: &Detection, d: &Detection| {
        k.class == d.class && k.box_px.iou(&d.box_px) > iou_threshold
    };
    // Kept boxes move to the front, in score order; the suppressed ones stay behind them.
    let mut kept = 0;
    for i in 0..detections.len() {
        let candidate = detections[i];
        if !detections[..kept].iter().any(|k| suppresses(k, &candidate)) {
            detections.swap(kept, i);
            kept += 1;
        }
    }
    // From the lowest-scoring kept box up, so that the ones above still have their own boxes
    // when deciding which kept box suppressed a dropped one (the first that overlaps it).
    for k in (0..kept).rev() {
        let keeper = detections[k];
        let (above, rest) = detections.split_at(k);
        let duplicates = rest[kept - k..].iter().filter(|d| {
            suppresses(&keeper, d)
                && keeper.box_px.iou(&d.box_px) >= DUPLICATE_IOU
                && !above.iter().any(|a| suppresses(a, d))
        });
        detections[k].box_px = score_weighted_box(&keeper, duplicates);
    }
    detections.truncate(kept);
}

/// Boxes of one class overlapping at least this much (IoU, 0–1) are one object seen twice —
/// by two overlapping tiles at different scales, or by neighbouring anchors — and are averaged
/// by score rather than one chosen: two such boxes of a car often score within a few hundredths
/// of each other and differ by 5–10 % in size, so picking the better one let the camera's noise
/// flip the box, and the distance measured from it, from frame to frame (KITTI 000031's car at
/// 11.6 m read 10.6–11.6 m in the page, held still). Below it, two overlapping boxes may be two
/// objects, and the weaker is only dropped.
pub const DUPLICATE_IOU: f64 = 0.6;

/// Drops every box cut by its tile where another box of its class shows the object going on
/// past the cut, whatever the two score.
fn drop_continued_cuts(detections: &mut Vec<Detection>) {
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
}

/// The score-weighted mean box of `keeper` and its `duplicates` (pixels).
fn score_weighted_box<'a>(
    keeper: &Detection,
    duplicates: impl Iterator<Item = &'a Detection>,
) -> BoxPx {
    let mut weight = f64::from(keeper.score);
    let mut sum = keeper.box_px.to_array().map(|v| v * weight);
    for d in duplicates {
        let w = f64::from(d.score);
        weight += w;
        for (s, v) in sum.iter_mut().zip(d.box_px.to_array()) {
            *s += v * w;
        }
    }
    if weight > 0.0 {
        BoxPx::from_array(sum.map(|s| s / weight))
    } else {
        keeper.box_px
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Class, Tile};
    use super::*;

    #[test]
    fn nms_keeps_the_best_per_class() {
        let det = |class, score, x: f64| {
            Detection::of(class, score, [x, 0.0, x + 10.0, 10.0].into()).unwrap()
        };
        let (person, car) = (Class::Person, Class::Car);
        let mut d = vec![
            det(person, 0.6, 0.0),
            det(person, 0.9, 1.0),
            det(car, 0.7, 1.0),
            det(person, 0.8, 50.0),
        ];
        non_max_suppression(&mut d, 0.5);
        let kept: Vec<(Class, f32)> = d.iter().map(|d| (d.class, d.score)).collect();
        assert_eq!(kept, [(person, 0.9), (person, 0.8), (car, 0.7)]);
    }

    #[test]
    fn near_duplicates_are_averaged_by_score_so_a_near_tie_cannot_flip_the_box() {
        // KITTI 000031's car at 11.6 m, as two tiles of the page's 640 × 480 frame boxed it,
        // scoring 0.50 and 0.53 by turns as the camera's noise changed.
        let small = [92.4, 195.6, 218.3, 324.4];
        let large = [85.2, 190.8, 223.0, 329.4];
        let car = |score: f32, b: [f64; 4]| Detection::of(Class::Car, score, b.into()).unwrap();
        let kept = |a: f32, b: f32| {
            let mut d = vec![
                car(a, small),
                car(b, large),
                car(0.9, [400.0, 250.0, 465.0, 308.0]),
            ];
            non_max_suppression(&mut d, NMS_IOU);
            assert_eq!(d.len(), 2, "the far car stays apart");
            d.into_iter().find(|d| d.box_px.left < 300.0).unwrap()
        };
        let (one, other) = (kept(0.53, 0.50), kept(0.50, 0.53));
        let height = |d: &Detection| d.box_px.height();
        // Plain NMS gave 128.8 or 138.6 px (7.6 %); the mean moves by 0.3 px between the two.
        assert!(
            (height(&one) - height(&other)).abs() < 0.5,
            "{one:?} / {other:?}"
        );
        assert!(height(&one) > 128.8 + 4.0 && height(&one) < 138.6 - 4.0);
        assert_eq!(
            (one.score, other.score),
            (0.53, 0.53),
            "the better score is kept"
        );
        // Two overlapping cars that are not one (IoU 0.5): the weaker is dropped, not averaged.
        let (a, b) = ([0.0, 0.0, 100.0, 100.0], [0.0, 0.0, 100.0, 50.0]);
        assert!((BoxPx::from(a).iou(&b.into()) - 0.5).abs() < 1e-12);
        let mut two = vec![car(0.5, b), car(0.6, a)];
        non_max_suppression(&mut two, NMS_IOU);
        assert_eq!((two.len(), two[0].box_px), (1, a.into()));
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
        assert_eq!(full.cut_edges(&whole.into()), [false; 4]);
        assert_eq!(zoom.cut_edges(&knees.into()), [false, false, false, true]);
        let det = |score: f32, box_px: [f64; 4], tile: &Tile| Detection {
            cut_edges: tile.cut_edges(&box_px.into()),
            ..Detection::of(Class::Person, score, box_px.into()).unwrap()
        };
        let mut d = vec![det(0.9, knees, &zoom), det(0.7, whole, &full)];
        non_max_suppression(&mut d, 0.5);
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].box_px, whole.into());
        // Without a box standing for the whole object, the cut one is kept.
        let mut alone = vec![det(0.9, knees, &zoom)];
        non_max_suppression(&mut alone, 0.5);
        assert_eq!(alone.len(), 1);
        // Nor when the other box ends where it does: a small far car near a zoom tile's side,
        // whose sharper, better-scoring zoomed box wins the plain NMS.
        let near_side = [1108.0, 170.0, 1118.0, 180.0];
        let coarse = [1107.0, 169.0, 1118.5, 181.0];
        assert_eq!(
            zoom.cut_edges(&near_side.into()),
            [false, false, true, false]
        );
        let mut far = vec![det(0.6, near_side, &zoom), det(0.5, coarse, &full)];
        non_max_suppression(&mut far, 0.5);
        assert_eq!((far.len(), far[0].score), (1, 0.6));
        // The two are one object seen twice (IoU 0.79): the kept box is their score-weighted mean.
        let mean = |i: usize| (0.6 * near_side[i] + 0.5 * coarse[i]) / 1.1;
        assert!(
            (0..4).all(|i| (far[0].box_px.to_array()[i] - mean(i)).abs() < 1e-6),
            "{:?}",
            far[0]
        );
        // A box at the frame's own edge is not cut by the tile.
        assert_eq!(
            full.cut_edges(&[1100.0, 200.0, 1242.0, 375.0].into()),
            [false; 4]
        );
    }
}

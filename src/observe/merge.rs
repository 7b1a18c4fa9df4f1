//! Steps 2–3: the measured detections merged with the ground-plane obstacles.

use super::detections::Measured;
use super::Detections;
use crate::box_px::BoxPx;
use crate::context::FrameContext;
use crate::detect::{Obstacle, Sources, MAX_OBSTACLES};
use crate::fuse::{fuse, methods_disagree};
use crate::methods::Estimate;

/// Share of the narrower box's columns two boxes must share to be one object.
const SAME_OBJECT_OVERLAP: f64 = 0.5;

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
    o.box_px.column_overlap(&seen.box_px) >= SAME_OBJECT_OVERLAP
        && (consistent(&o.estimate, &seen.estimate)
            || (m.bound && o.estimate.distance_m > seen.estimate.distance_m))
}

/// Steps 2–3: merges the detections [`Detections::measure`] measured for this frame into
/// `observations` (the ground-plane obstacles), keeping at most [`MAX_OBSTACLES`].
///
/// New detections are evidence: those standing alone become obstacles. Until they are stale,
/// later frames (the detector runs slower than the camera, and each of its frames runs only
/// some tiles) still use them to name the ground obstacles they cover, keep an object's parts
/// together and fuse their size's distance into the ground's, but never make an obstacle of
/// them again. Call [`Detections::used`] once the frame is done with them.
pub fn merge_detections(
    observations: &mut Vec<Obstacle>,
    detections: &Detections,
    ctx: &FrameContext<'_>,
) {
    let measured = &detections.measured;
    // The ground-plane obstacles come first; each merges with at most one detection.
    let ground = observations.len().min(MAX_OBSTACLES);
    let mut merged = [false; MAX_OBSTACLES];
    let mut absorbed = [false; MAX_OBSTACLES];
    let mut taken = [BoxPx::default(); MAX_OBSTACLES];
    let mut taken_estimates = [None; MAX_OBSTACLES];
    let mut n_taken = 0;
    for m in measured.iter() {
        let seen = &m.obstacle;
        let part_of_taken = taken[..n_taken]
            .iter()
            .zip(&taken_estimates)
            .any(|(whole, e)| {
                seen.box_px.coverage_by(whole) >= PART_COVERAGE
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
                    absorb_parts(observations, i, ground, &mut merged, &mut absorbed, m, ctx);
                }
                Some(observations[i])
            }
            None if m.fresh && observations.len() < MAX_OBSTACLES && m.stands_alone => {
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
    ctx: &FrameContext<'_>,
) {
    let mut span = observations[i].box_px;
    for j in i + 1..ground {
        if !merged[j] && same_object(&observations[j], m) {
            merged[j] = true;
            absorbed[j] = true;
            span = span.union_span(&observations[j].box_px);
        }
    }
    let Some(pose) = ctx.pose.as_ref() else {
        return;
    };
    if span != observations[i].box_px {
        let o = observations[i];
        if let Some(mut whole) = Obstacle::from_box(o.estimate, span, &ctx.camera, pose, o.label) {
            whole.methods_disagree = o.methods_disagree;
            whole.sources = o.sources;
            observations[i] = whole;
        }
    }
}

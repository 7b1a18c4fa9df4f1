//! Multi-object tracking over frames: each obstacle keeps an identity, a smoothed distance, a
//! closing speed and a time to contact; a track speaks only once confirmed, so a single false
//! detection never does.
//!
//! 1. Predict every track to the frame's time (constant velocity on the distance).
//! 2. Associate observations to tracks, greedily by cost, inside a gate on distance (its
//!    predicted uncertainty) and on image overlap or bearing.
//! 3. Update matched tracks with a Kalman filter on `[distance, rate]`; start tentative tracks
//!    for unmatched observations; count misses of unmatched tracks — only in frames where every
//!    detector that has seen the track looked where it is ([`Looked`]): the learned detector
//!    runs slower than the camera and only some of its tiles each time, and a frame or a tile it
//!    did not look at is no evidence that its object has gone.
//! 4. Confirm tracks after [`TrackParams::confirm_hits`] hits; drop them after
//!    [`TrackParams::max_misses`] misses in a row (tentative ones after one), or once unseen for
//!    [`TrackParams::max_coast_ms`].
//!
//! Everything lives in fixed-capacity vectors: an update allocates nothing.

use serde::Serialize;

use crate::box_px::BoxPx;
use crate::detect::{Looked, Obstacle, Sources};
use crate::heapsort::sort_by_key_f64;
use crate::methods::Method;
use crate::warn::Hazard;

/// Most tracks kept at once.
pub const MAX_TRACKS: usize = 32;

/// Times in a row the learned detector must look where a named track is without naming it
/// before the name goes ([`Track::label`]): two, so that a single detector frame in which the
/// network scored the object under its threshold does not unname it.
pub const UNNAMED_LOOKS: u32 = 2;

/// Nearest a smoothed distance may be (metres): a fast closing rate can carry the filter's
/// estimate through zero, and a horizontal distance is never negative.
pub const MIN_DISTANCE_M: f64 = 0.1;

/// Tuning of the tracker.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackParams {
    /// Hits before a track is confirmed (and may be warned about).
    pub confirm_hits: u32,
    /// Misses in a row before a confirmed track is dropped.
    pub max_misses: u32,
    /// SD of the distance's acceleration (m/s²): how fast a walker or an obstacle changes speed.
    pub accel_sigma_mps2: f64,
    /// Smallest distance gate (metres), added to three predicted SDs.
    pub min_gate_m: f64,
    /// Largest bearing difference (degrees) for a match without box overlap.
    pub max_bearing_gap_deg: f64,
    /// Closing speeds below this (m/s) give no time to contact.
    pub min_closing_mps: f64,
    /// Longest time a track lives unseen (ms), whoever looked: bounds how long a track of a
    /// detector that stopped looking is kept, and how long an object gone from view is still
    /// reported while the learned detector's looks count its misses. At least as long as a
    /// full-frame tile's detection is held ([`crate::observe::DETECTIONS_STALE_MS`]): an object
    /// only the learned detector sees is seen again only when its tile runs again.
    pub max_coast_ms: f64,
    /// The same for a track whose box only the zoomed tiles can see (its longer side under
    /// [`TrackParams::far_side_px`]): as long as such a tile's detection is held
    /// ([`crate::observe::ZOOMED_STALE_MS`]), since, calm, those tiles run half as often.
    pub far_coast_ms: f64,
    /// Longer box side (pixels) under which only the zoomed tiles see an object (the
    /// full-frame tiles' smallest anchor, [`crate::detect::ssd::full_frame_min_side_px`]); 0:
    /// no track coasts longer.
    pub far_side_px: f64,
}

impl Default for TrackParams {
    fn default() -> Self {
        Self {
            confirm_hits: 3,
            max_misses: 5,
            accel_sigma_mps2: 1.5,
            min_gate_m: 0.3,
            max_bearing_gap_deg: 8.0,
            min_closing_mps: 0.1,
            max_coast_ms: crate::observe::DETECTIONS_STALE_MS,
            far_coast_ms: crate::observe::ZOOMED_STALE_MS,
            far_side_px: 0.0,
        }
    }
}

/// How fast a tracked obstacle's distance is closing, and how well that is known.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// Speed at which the distance shrinks (m/s; negative when it grows).
    pub closing_mps: f64,
    /// SD of that speed (m/s).
    pub sigma_mps: f64,
}

/// Overlap (intersection over union) above which an observation's box counts as on a track's
/// last box ([`Track::cost`]).
const OVERLAP_IOU: f64 = 0.1;

/// Least overlap (intersection over union) of a box with a track's last box for the box to be
/// taken as that track's object ([`Tracker::motion_at`]).
const MOTION_MIN_IOU: f64 = 0.3;

/// One tracked obstacle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Track {
    /// Identity, stable while the track lives.
    pub id: u32,
    /// Smoothed distance (metres).
    pub distance_m: f64,
    /// SD of the smoothed distance (metres).
    pub sigma_m: f64,
    /// Speed at which the distance shrinks (m/s; negative when it grows).
    pub closing_speed_mps: f64,
    /// Seconds until contact at the current closing speed, when it closes.
    pub time_to_contact_s: Option<f64>,
    /// Bearing of its last observation (degrees, positive right).
    pub bearing_deg: f64,
    /// Its last box (pixels).
    #[serde(rename = "box")]
    pub box_px: BoxPx,
    /// The method of its last observation.
    pub method: Method,
    /// Sideways offsets of its edges from the walker's heading at its last observation (metres).
    pub lateral_m: [f64; 2],
    /// The detector's class label: the last one an observation had, until the learned
    /// detector has looked where that observation was [`UNNAMED_LOOKS`] times in a row without
    /// naming it.
    pub label: Option<&'static str>,
    /// True when the methods of its last observation contradicted each other.
    pub methods_disagree: bool,
    /// True once it has been seen often enough to warn about.
    pub confirmed: bool,
    /// Which detectors have seen it.
    #[serde(skip)]
    sources: Sources,
    #[serde(skip)]
    hits: u32,
    #[serde(skip)]
    misses: u32,
    /// The box of the last observation that had its name (pixels).
    #[serde(skip)]
    named_box: BoxPx,
    /// Times in a row the learned detector looked at `named_box` and the observation had no
    /// name.
    #[serde(skip)]
    unnamed_looks: u32,
    #[serde(skip)]
    t_ms: f64,
    /// Covariance of `[distance, rate]` (m², m²/s, m²/s²).
    #[serde(skip)]
    cov: [[f64; 2]; 2],
}

impl Track {
    /// What the warning policy needs of it.
    #[must_use]
    pub fn hazard(&self) -> Hazard {
        Hazard {
            track: self.id,
            distance_m: self.distance_m,
            bearing_deg: self.bearing_deg,
            lateral_m: self.lateral_m,
            time_to_contact_s: self.time_to_contact_s,
            method: self.method,
            label: self.label,
        }
    }

    fn new(id: u32, o: &Obstacle, t_ms: f64) -> Self {
        let var = o.estimate.sigma_m.powi(2).max(1e-4);
        Self {
            id,
            distance_m: o.estimate.distance_m,
            sigma_m: var.sqrt(),
            closing_speed_mps: 0.0,
            time_to_contact_s: None,
            bearing_deg: o.bearing_deg,
            box_px: o.box_px,
            method: o.estimate.method,
            lateral_m: o.lateral_m,
            label: o.label,
            methods_disagree: o.methods_disagree,
            confirmed: false,
            sources: o.sources,
            hits: 1,
            misses: 0,
            named_box: o.box_px,
            unnamed_looks: 0,
            t_ms,
            // Unknown rate: a walker's 1.5 m/s as one SD.
            cov: [[var, 0.0], [0.0, 2.25]],
        }
    }

    /// Step 1: the state predicted `t_ms` (distance, its variance), without changing the track.
    fn predicted(&self, t_ms: f64, q: f64) -> (f64, [[f64; 2]; 2]) {
        let dt = ((t_ms - self.t_ms) / 1000.0).max(0.0);
        let rate = -self.closing_speed_mps;
        let [[p00, p01], [p10, p11]] = self.cov;
        // F = [[1, dt], [0, 1]]; Q from white acceleration noise of variance q.
        let cov = [
            [
                p00 + dt * (p10 + p01) + dt * dt * p11 + q * dt.powi(4) / 4.0,
                p01 + dt * p11 + q * dt.powi(3) / 2.0,
            ],
            [p10 + dt * p11 + q * dt.powi(3) / 2.0, p11 + q * dt * dt],
        ];
        (self.distance_m + rate * dt, cov)
    }

    /// Step 3: a Kalman update with observation `o` at `t_ms`, made where the detectors
    /// `looked`.
    fn update(&mut self, o: &Obstacle, t_ms: f64, params: &TrackParams, looked: Looked<'_>) {
        let q = params.accel_sigma_mps2.powi(2);
        let (d, cov) = self.predicted(t_ms, q);
        let r = o.estimate.sigma_m.powi(2).max(1e-4);
        let s = cov[0][0] + r;
        let (k0, k1) = (cov[0][0] / s, cov[1][0] / s);
        let innovation = o.estimate.distance_m - d;
        self.distance_m = (d + k0 * innovation).max(MIN_DISTANCE_M);
        let rate = -self.closing_speed_mps + k1 * innovation;
        self.cov = [
            [(1.0 - k0) * cov[0][0], (1.0 - k0) * cov[0][1]],
            [cov[1][0] - k1 * cov[0][0], cov[1][1] - k1 * cov[0][1]],
        ];
        self.sigma_m = self.cov[0][0].max(0.0).sqrt();
        self.closing_speed_mps = -rate;
        self.time_to_contact_s = (self.closing_speed_mps >= params.min_closing_mps)
            .then(|| self.distance_m / self.closing_speed_mps);
        self.bearing_deg = o.bearing_deg;
        self.box_px = o.box_px;
        self.method = o.estimate.method;
        self.lateral_m = o.lateral_m;
        self.rename(o, looked);
        self.methods_disagree = o.methods_disagree;
        self.sources = self.sources.union(o.sources);
        self.t_ms = t_ms;
        self.hits += 1;
        self.misses = 0;
        self.confirmed |= self.hits >= params.confirm_hits;
    }

    /// Takes observation `o`'s name. A name stays through frames whose observation has none
    /// (the learned detector runs slower than the camera, and not over the whole frame each
    /// time) until the learned detector has looked where the named object was
    /// [`UNNAMED_LOOKS`] times in a row without naming it: else a name, once given, stayed with
    /// whatever the track matched next — a pedestrian gone from view, the track took a small
    /// mark on the road behind at the same distance and was called a "Person" for as long as
    /// that was seen (`scripts/slow-detector.mjs`). Looking at the place counts at any scale:
    /// the name came from a detection whose box may be larger than the observation it named
    /// (a ground obstacle's foot), and while that detection is held it names the observation
    /// anyway, so a look without a name means no detection there is held any more.
    fn rename(&mut self, o: &Obstacle, looked: Looked<'_>) {
        if o.label.is_some() {
            self.label = o.label;
            self.named_box = o.box_px;
            self.unnamed_looks = 0;
        } else if self.label.is_some() && looked.learned_covered(&self.named_box) {
            self.unnamed_looks += 1;
            if self.unnamed_looks >= UNNAMED_LOOKS {
                self.label = None;
                self.unnamed_looks = 0;
            }
        }
    }

    /// Step 2's cost of matching `o` at `t_ms`, or `None` outside the gate. The gate is three
    /// combined SDs of the distance (and [`TrackParams::min_gate_m`]), for an observation whose
    /// box overlaps the track's or lies within [`TrackParams::max_bearing_gap_deg`] of it. Only
    /// an overlapping box may use how far the track could have moved since it was last seen (its
    /// predicted SD): one beside it has nothing but its distance to say it is the same object,
    /// and a track unseen for a second would otherwise take whatever stands near its bearing
    /// within metres (KITTI 000046: a far car's track, 1 s after the calm detector's last answer,
    /// took a ground obstacle 4 m nearer beside it, and kept it).
    fn cost(&self, o: &Obstacle, t_ms: f64, params: &TrackParams) -> Option<f64> {
        let (d, cov) = self.predicted(t_ms, params.accel_sigma_mps2.powi(2));
        let overlap = self.box_px.iou(&o.box_px);
        let track_var = if overlap > OVERLAP_IOU {
            cov[0][0]
        } else {
            self.sigma_m.powi(2)
        };
        let sigma = (track_var + o.estimate.sigma_m.powi(2)).sqrt();
        let gap = (o.estimate.distance_m - d).abs();
        let bearing_gap = (o.bearing_deg - self.bearing_deg).abs();
        let near = overlap > OVERLAP_IOU || bearing_gap <= params.max_bearing_gap_deg;
        (gap <= 3.0 * sigma + params.min_gate_m && near)
            .then(|| gap / (sigma + params.min_gate_m) + (1.0 - overlap))
    }
}

/// The tracker: live tracks, and scratch space for association.
#[derive(Debug, Clone)]
pub struct Tracker {
    params: TrackParams,
    tracks: Vec<Track>,
    next_id: u32,
    /// Candidate (cost, track index, observation index) triples of one update.
    pairs: Vec<(f64, usize, usize)>,
    /// Which observations of the current update are taken.
    taken: Vec<bool>,
    /// Which tracks were updated this frame.
    updated: Vec<bool>,
}

impl Tracker {
    /// A tracker with `params`, its buffers allocated for `max_observations` per frame.
    #[must_use]
    pub fn new(params: TrackParams, max_observations: usize) -> Self {
        Self {
            params,
            tracks: Vec::with_capacity(MAX_TRACKS),
            next_id: 1,
            pairs: Vec::with_capacity(MAX_TRACKS * max_observations),
            taken: Vec::with_capacity(max_observations),
            updated: Vec::with_capacity(MAX_TRACKS),
        }
    }

    /// The live tracks, confirmed or not.
    #[must_use]
    pub fn tracks(&self) -> &[Track] {
        &self.tracks
    }

    /// The confirmed tracks.
    pub fn confirmed(&self) -> impl Iterator<Item = &Track> {
        self.tracks.iter().filter(|t| t.confirmed)
    }

    /// The motion of the track whose last box overlaps `b` (pixels) most, by at least
    /// [`MOTION_MIN_IOU`]; none when no track does.
    #[must_use]
    pub fn motion_at(&self, b: &BoxPx) -> Option<Motion> {
        self.tracks
            .iter()
            .map(|t| (t.box_px.iou(b), t))
            .filter(|(iou, _)| *iou >= MOTION_MIN_IOU)
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, t)| Motion {
                closing_mps: t.closing_speed_mps,
                sigma_mps: t.cov[1][1].max(0.0).sqrt(),
            })
    }

    /// Forgets every track (e.g. when the pose was lost for long).
    pub fn clear(&mut self) {
        self.tracks.clear();
    }

    /// Steps 1–4 for the observations of the frame at `t_ms` (at most the capacity given to
    /// [`Tracker::new`]; extra ones are ignored), made by the detectors where they `looked`.
    pub fn update(&mut self, t_ms: f64, observations: &[Obstacle], looked: Looked<'_>) {
        let observations = &observations[..observations.len().min(self.taken.capacity())];
        self.pairs.clear();
        for (ti, track) in self.tracks.iter().enumerate() {
            for (oi, o) in observations.iter().enumerate() {
                if let Some(cost) = track.cost(o, t_ms, &self.params) {
                    self.pairs.push((cost, ti, oi));
                }
            }
        }
        sort_by_key_f64(&mut self.pairs, |pair| pair.0);
        self.taken.clear();
        self.taken.resize(observations.len(), false);
        self.updated.clear();
        self.updated.resize(self.tracks.len(), false);
        for &(_, ti, oi) in &self.pairs {
            if !self.updated[ti] && !self.taken[oi] {
                self.tracks[ti].update(&observations[oi], t_ms, &self.params, looked);
                self.updated[ti] = true;
                self.taken[oi] = true;
            }
        }
        self.age_unmatched(t_ms, looked);
        for (o, taken) in observations.iter().zip(&self.taken) {
            if !taken && self.tracks.len() < MAX_TRACKS {
                self.tracks.push(Track::new(self.next_id, o, t_ms));
                self.next_id = self.next_id.wrapping_add(1);
            }
        }
    }

    /// Step 4: counts a miss for every track not updated whose detectors all looked where it
    /// is, dropping the spent ones and those unseen for too long.
    fn age_unmatched(&mut self, t_ms: f64, looked: Looked<'_>) {
        let params = self.params;
        let mut i = 0;
        self.tracks.retain_mut(|t| {
            let updated = self.updated.get(i).copied().unwrap_or(true);
            i += 1;
            if !updated && looked.all_saw(t.sources, &t.box_px) {
                t.misses += 1;
            }
            let limit = if t.confirmed { params.max_misses } else { 1 };
            let far = t.box_px.width().max(t.box_px.height()) < params.far_side_px;
            let coast_ms = if far {
                params.far_coast_ms
            } else {
                params.max_coast_ms
            };
            t.misses <= limit && t_ms - t.t_ms <= coast_ms
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::ssd::Tile;
    use crate::methods::Estimate;

    /// The ground-plane detector looked; no detections arrived.
    const GROUND: Looked<'static> = Looked {
        ground: true,
        learned: &[],
    };
    /// The two full-frame tiles of a 320×240 working frame.
    const FULL: [Tile; 2] = [
        Tile {
            x0: 0.0,
            y0: 0.0,
            side: 240.0,
            inner_edges: [false, false, true, false],
            zoomed: false,
        },
        Tile {
            x0: 80.0,
            y0: 0.0,
            side: 240.0,
            inner_edges: [true, false, false, false],
            zoomed: false,
        },
    ];

    fn obs(distance_m: f64, bearing_deg: f64, x: f64) -> Obstacle {
        Obstacle {
            estimate: Estimate {
                distance_m,
                sigma_m: 0.05 * distance_m,
                method: Method::Tilt,
                size_prior_share: 0.0,
            },
            bearing_deg,
            lateral_m: [0.0; 2],
            box_px: BoxPx::new(x, 100.0, x + 40.0, 200.0),
            label: None,
            methods_disagree: false,
            sources: Sources::GROUND,
        }
    }

    #[test]
    fn a_single_false_detection_never_confirms() {
        let mut t = Tracker::new(TrackParams::default(), 8);
        t.update(0.0, &[obs(2.0, 0.0, 100.0)], GROUND);
        for i in 1..10 {
            t.update(f64::from(i) * 100.0, &[], GROUND);
        }
        assert_eq!(t.confirmed().count(), 0);
        assert!(t.tracks().is_empty());
    }

    #[test]
    fn an_approach_gives_closing_speed_and_time_to_contact() {
        let mut t = Tracker::new(TrackParams::default(), 8);
        // Walking at 1 m/s towards an obstacle 4 m away, 10 frames a second.
        for i in 0..20 {
            let s = f64::from(i) * 0.1;
            t.update(s * 1000.0, &[obs(4.0 - s, 0.0, 100.0 + s * 10.0)], GROUND);
        }
        let track = t.confirmed().next().unwrap();
        assert_eq!(track.id, 1);
        assert!(
            (track.distance_m - 2.1).abs() < 0.05,
            "{}",
            track.distance_m
        );
        assert!(
            (track.closing_speed_mps - 1.0).abs() < 0.15,
            "{}",
            track.closing_speed_mps
        );
        assert!((track.time_to_contact_s.unwrap() - 2.1).abs() < 0.4);
    }

    #[test]
    fn an_unseen_track_is_not_taken_over_by_an_observation_beside_it_that_only_its_motion_allows() {
        // A still car 15 m ahead, seen five times, then not for 1 s (the calm detector's gap
        // between answers): the motion model's prediction has grown by then. An observation
        // beside its box (no overlap, 2° off) 3.5 m nearer is another object: the track's own
        // SD does not reach it, and it starts its own track. One on the car's box does take it.
        let far = |x: f64| Obstacle {
            box_px: BoxPx::new(x, 100.0, x + 40.0, 130.0),
            ..obs(15.0, 0.0, x)
        };
        let mut t = Tracker::new(TrackParams::default(), 8);
        for i in 0..5 {
            t.update(f64::from(i) * 200.0, &[far(100.0)], GROUND);
        }
        let track = t.confirmed().next().copied().unwrap();
        let beside = Obstacle {
            bearing_deg: 2.0,
            box_px: BoxPx::new(150.0, 120.0, 170.0, 160.0),
            ..obs(11.5, 2.0, 150.0)
        };
        let mut apart = t.clone();
        apart.update(1800.0, &[beside], GROUND);
        let kept = apart.tracks().iter().find(|k| k.id == track.id).unwrap();
        assert!(
            (kept.distance_m - track.distance_m).abs() < 1e-9,
            "{kept:?}"
        );
        assert_eq!(apart.tracks().len(), 2, "a track of its own");
        let on_it = Obstacle {
            box_px: BoxPx::new(105.0, 105.0, 145.0, 135.0),
            ..beside
        };
        t.update(1800.0, &[on_it], GROUND);
        let moved = t.tracks().iter().find(|k| k.id == track.id).unwrap();
        assert!(moved.distance_m < track.distance_m - 1.0, "{moved:?}");
        assert_eq!(t.tracks().len(), 1);
    }

    #[test]
    fn two_obstacles_keep_their_identities() {
        let mut t = Tracker::new(TrackParams::default(), 8);
        for i in 0..6 {
            let s = f64::from(i) * 0.1;
            // Observations come in either order.
            let (a, b) = (obs(3.0 - s, -20.0, 10.0), obs(5.0 - s, 15.0, 250.0));
            let frame = if i % 2 == 0 { [a, b] } else { [b, a] };
            t.update(s * 1000.0, &frame, GROUND);
        }
        let mut ids: Vec<(u32, f64)> = t.confirmed().map(|t| (t.id, t.bearing_deg)).collect();
        ids.sort_by_key(|p| p.0);
        assert_eq!(ids, [(1, -20.0), (2, 15.0)]);
    }

    #[test]
    fn a_confirmed_track_survives_a_few_misses_then_goes() {
        let mut t = Tracker::new(TrackParams::default(), 8);
        for i in 0..4 {
            t.update(f64::from(i) * 100.0, &[obs(2.0, 0.0, 100.0)], GROUND);
        }
        for i in 4..9 {
            t.update(f64::from(i) * 100.0, &[], GROUND);
            assert_eq!(t.confirmed().count(), 1, "miss {}", i - 3);
        }
        t.update(900.0, &[], GROUND);
        assert_eq!(t.tracks().len(), 0);
    }

    /// An observation by the learned detector alone.
    fn learned(distance_m: f64) -> Obstacle {
        Obstacle {
            sources: Sources::LEARNED,
            ..obs(distance_m, 0.0, 100.0)
        }
    }

    /// Frames every 200 ms; the learned detector's answers reach every third frame (its
    /// cadence in the page, ~0.5 s a detector frame), from `tiles`, seeing the object if `sees`.
    fn learned_every_third(
        t: &mut Tracker,
        frames: u32,
        tiles: &[Tile],
        sees: impl Fn(u32) -> bool,
    ) {
        for i in 0..frames {
            let looked = i % 3 == 0;
            let seen = if looked && sees(i) {
                vec![learned(12.0)]
            } else {
                vec![]
            };
            let learned = if looked { tiles } else { &[] };
            t.update(
                f64::from(i) * 200.0,
                &seen,
                Looked {
                    ground: true,
                    learned,
                },
            );
        }
    }

    #[test]
    fn an_object_only_the_learned_detector_sees_is_confirmed_at_its_pace() {
        // The frames between its runs are no evidence that the object has gone.
        let mut t = Tracker::new(TrackParams::default(), 8);
        learned_every_third(&mut t, 7, &FULL, |_| true);
        let track = t
            .confirmed()
            .next()
            .expect("confirmed after three detector runs");
        assert!((track.distance_m - 12.0).abs() < 0.1, "{track:?}");
    }

    #[test]
    fn a_learned_detection_once_never_confirms_and_is_dropped_when_its_detector_looks_again() {
        let mut t = Tracker::new(TrackParams::default(), 8);
        learned_every_third(&mut t, 12, &FULL, |i| i == 0);
        assert_eq!(t.confirmed().count(), 0);
        assert!(t.tracks().is_empty());
    }

    #[test]
    fn a_name_goes_once_the_detector_has_looked_twice_without_it() {
        // A person, named; then the ground detector alone sees a small mark on the road at its
        // place and distance (the person has gone). The name stays through frames the learned
        // detector did not look at, and through one look without it; the second look where the
        // person stood unnames it — though the mark itself is too small for the network.
        let named = Obstacle {
            label: Some("Person"),
            ..obs(7.0, 0.0, 100.0)
        };
        let mark = Obstacle {
            box_px: BoxPx::new(112.0, 190.0, 122.0, 200.0),
            ..obs(7.0, 0.0, 100.0)
        };
        let looked = Looked {
            ground: true,
            learned: &FULL,
        };
        assert!(
            !looked.learned_saw(&mark.box_px) && looked.learned_covered(&mark.box_px),
            "under the smallest anchor, but looked at"
        );
        let mut t = Tracker::new(TrackParams::default(), 8);
        for i in 0..3 {
            t.update(f64::from(i) * 200.0, &[named], looked);
        }
        let label = |t: &Tracker| t.tracks()[0].label;
        t.update(600.0, &[mark], GROUND);
        t.update(800.0, &[mark], GROUND);
        assert_eq!(label(&t), Some("Person"), "the detector did not look");
        t.update(1000.0, &[mark], looked);
        assert_eq!(label(&t), Some("Person"), "one look without it");
        t.update(1200.0, &[named], looked);
        t.update(1400.0, &[mark], looked);
        assert_eq!(
            label(&t),
            Some("Person"),
            "named again in between: counted afresh"
        );
        t.update(1600.0, &[mark], looked);
        assert_eq!(label(&t), None, "two looks in a row without it");
        assert_eq!(t.tracks().len(), 1, "the obstacle itself is still there");
    }

    #[test]
    fn tiles_that_do_not_hold_a_track_do_not_miss_it() {
        // The learned detector's runs take the frame's tiles in turn: the object's tile, then a
        // horizon tile elsewhere (which does not hold it), and so on. Only its own tile's runs
        // count: seen by every one of them, it is confirmed and kept.
        let elsewhere = [Tile {
            x0: 200.0,
            y0: 60.0,
            side: 120.0,
            inner_edges: [true; 4],
            zoomed: true,
        }];
        let mut t = Tracker::new(TrackParams::default(), 8);
        for i in 0..12 {
            let (seen, tiles): (Vec<Obstacle>, &[Tile]) = if i % 2 == 0 {
                (vec![learned(12.0)], &FULL)
            } else {
                (vec![], &elsewhere)
            };
            let looked = Looked {
                ground: true,
                learned: tiles,
            };
            t.update(f64::from(i) * 200.0, &seen, looked);
        }
        assert_eq!(t.confirmed().count(), 1, "{:?}", t.tracks());
        // Its own tile looking and not finding it counts: once is enough for a tentative one.
        let mut t = Tracker::new(TrackParams::default(), 8);
        t.update(
            0.0,
            &[learned(12.0)],
            Looked {
                ground: true,
                learned: &FULL,
            },
        );
        t.update(
            200.0,
            &[],
            Looked {
                ground: true,
                learned: &FULL,
            },
        );
        t.update(
            400.0,
            &[],
            Looked {
                ground: true,
                learned: &FULL,
            },
        );
        assert!(t.tracks().is_empty());
    }

    #[test]
    fn a_track_whose_detector_stopped_looking_goes_after_the_coast_time() {
        let mut t = Tracker::new(TrackParams::default(), 8);
        learned_every_third(&mut t, 7, &FULL, |_| true);
        assert_eq!(t.confirmed().count(), 1);
        // The learned detector never reports again (it failed): only the ground detector looks.
        let last_seen = 1200.0;
        let mut now = last_seen;
        while now - last_seen <= TrackParams::default().max_coast_ms {
            assert_eq!(t.tracks().len(), 1, "at {now} ms");
            now += 200.0;
            t.update(now, &[], GROUND);
        }
        assert!(t.tracks().is_empty());
    }

    #[test]
    fn a_track_only_the_zoomed_tiles_see_coasts_as_long_as_their_answers_are_held() {
        // The same object, its box's 100 px under the full-frame tiles' smallest anchor: only
        // the zoomed tiles see it, which run half as often while the detector is calm, and it
        // lives unseen twice as long; no longer.
        let params = TrackParams {
            far_side_px: 101.0,
            ..TrackParams::default()
        };
        assert!(params.far_coast_ms > params.max_coast_ms);
        let mut t = Tracker::new(params, 8);
        learned_every_third(&mut t, 7, &FULL, |_| true);
        let last_seen = 1200.0;
        let mut now = last_seen;
        while now - last_seen <= params.far_coast_ms {
            assert_eq!(t.tracks().len(), 1, "at {now} ms");
            now += 200.0;
            t.update(now, &[], GROUND);
        }
        assert!(t.tracks().is_empty());
    }

    #[test]
    fn a_jump_in_distance_is_another_object() {
        let mut t = Tracker::new(TrackParams::default(), 8);
        for i in 0..4 {
            t.update(f64::from(i) * 100.0, &[obs(2.0, 0.0, 100.0)], GROUND);
        }
        t.update(400.0, &[obs(6.0, 0.0, 100.0)], GROUND);
        assert_eq!(t.tracks().len(), 2);
        assert!((t.tracks()[0].distance_m - 2.0).abs() < 0.05);
    }
}

//! Property tests of the tracker on random frames: nothing insane comes out, identities are
//! unique and bounded, a single false detection never confirms, a steady obstacle is confirmed
//! in `confirm_hits` frames with one identity and its distance, and a vanished one is dropped
//! after `max_misses` frames.
#![allow(clippy::unwrap_used, reason = "integration tests fail loudly")]

use std::collections::HashSet;

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use sightline::box_px::BoxPx;
use sightline::detect::{Looked, Obstacle, Sources};
use sightline::methods::{Estimate, Method};
use sightline::track::{TrackParams, Tracker, MAX_TRACKS};

/// The ground-plane detector looked; no learned detections arrived.
const GROUND: Looked<'static> = Looked {
    ground: true,
    learned: &[],
};

/// An observation at `distance_m` and `bearing_deg`, its box placed by the bearing.
fn observation(distance_m: f64, bearing_deg: f64, rel_sigma: f64) -> Obstacle {
    let x = 160.0 + bearing_deg * 5.0;
    let half = 60.0 / distance_m.max(0.3);
    let lateral = distance_m * bearing_deg.to_radians().sin();
    Obstacle {
        estimate: Estimate {
            distance_m,
            sigma_m: rel_sigma * distance_m,
            method: Method::Tilt,
            size_prior_share: 0.0,
        },
        bearing_deg,
        lateral_m: [lateral - 0.3, lateral + 0.3],
        box_px: BoxPx::new(x - half, 120.0 - half, x + half, 120.0 + half),
        label: None,
        methods_disagree: false,
        sources: Sources::GROUND,
    }
}

fn frame() -> impl Strategy<Value = (f64, Vec<Obstacle>)> {
    (
        prop_oneof![4 => 20.0f64..300.0, 1 => -50.0f64..0.0, 1 => Just(0.0)],
        proptest::collection::vec(
            (0.1f64..40.0, -60.0f64..60.0, 0.001f64..1.0)
                .prop_map(|(d, b, s)| observation(d, b, s)),
            0..12,
        ),
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, rng_seed: RngSeed::Fixed(15), failure_persistence: None, ..ProptestConfig::default() })]

    /// Any sequence of frames (times going back included): every track is finite and sane,
    /// identities are unique, there are never more than `MAX_TRACKS`.
    #[test]
    fn tracks_stay_sane(frames in proptest::collection::vec(frame(), 1..60)) {
        let mut tracker = Tracker::new(TrackParams::default(), 8);
        let mut t_ms = 0.0;
        for (dt, observations) in &frames {
            t_ms += dt;
            tracker.update(t_ms, observations, GROUND);
            let tracks = tracker.tracks();
            prop_assert!(tracks.len() <= MAX_TRACKS);
            let ids: HashSet<u32> = tracks.iter().map(|t| t.id).collect();
            prop_assert_eq!(ids.len(), tracks.len(), "identities are unique");
            for t in tracks {
                prop_assert!(t.distance_m.is_finite() && t.distance_m > 0.0, "{t:?}");
                prop_assert!(t.sigma_m.is_finite() && t.sigma_m >= 0.0, "{t:?}");
                prop_assert!(t.closing_speed_mps.is_finite(), "{t:?}");
                prop_assert!(t.time_to_contact_s.is_none_or(|s| s.is_finite() && s >= 0.0), "{t:?}");
                prop_assert!(t.bearing_deg.is_finite());
            }
        }
    }

    /// Detections that never repeat (each somewhere else, far apart) never confirm a track.
    #[test]
    fn one_off_detections_never_confirm(spots in proptest::collection::vec((2.0f64..30.0, any::<bool>()), 1..40)) {
        let mut tracker = Tracker::new(TrackParams::default(), 8);
        for (i, (distance_m, seen_now)) in spots.iter().enumerate() {
            // Each detection 35° (mod 120°) from the one before, its box far from the last.
            let bearing = -60.0 + 5.0 * ((i * 7) % 24) as f64;
            let seen = if *seen_now { vec![observation(*distance_m, bearing, 0.05)] } else { Vec::new() };
            tracker.update(i as f64 * 100.0, &seen, GROUND);
            prop_assert_eq!(tracker.confirmed().count(), 0);
        }
    }

    /// A steady obstacle seen every frame (noise within its SD) is confirmed after
    /// `confirm_hits` frames, keeps one identity, and its distance stays within 3 SD of the truth
    /// plus the noise; when it vanishes it is dropped after `max_misses` more frames.
    #[test]
    fn a_steady_obstacle_is_confirmed_kept_and_dropped(
        distance_m in 0.5f64..20.0,
        bearing_deg in -40.0f64..40.0,
        noise in proptest::collection::vec(-1.0f64..1.0, 20),
        period_ms in 50.0f64..250.0,
    ) {
        let params = TrackParams::default();
        let mut tracker = Tracker::new(params, 8);
        let rel_sigma = 0.05;
        let mut id = None;
        for (i, n) in noise.iter().enumerate() {
            let seen = observation(distance_m * (1.0 + rel_sigma * n), bearing_deg, rel_sigma);
            tracker.update(i as f64 * period_ms, &[seen], GROUND);
            let confirmed: Vec<_> = tracker.confirmed().copied().collect();
            if i + 1 < params.confirm_hits as usize {
                prop_assert!(confirmed.is_empty());
                continue;
            }
            prop_assert_eq!(confirmed.len(), 1, "frame {}", i);
            let track = confirmed[0];
            prop_assert_eq!(*id.get_or_insert(track.id), track.id, "one identity");
            prop_assert!((track.distance_m - distance_m).abs() <= 3.0 * track.sigma_m + rel_sigma * distance_m, "{track:?}");
        }
        let end = noise.len() as f64 * period_ms;
        for k in 0..=params.max_misses {
            tracker.update(end + f64::from(k) * period_ms, &[], GROUND);
        }
        prop_assert!(tracker.tracks().is_empty());
    }
}

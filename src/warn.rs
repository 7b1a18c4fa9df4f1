//! Warning policy: from the tracked obstacles of a frame to at most one warning, and its words.
//!
//! Rules, in order:
//! 1. Only obstacles within the warning distance are worth a warning; of those, the most urgent
//!    ([`most_urgent`]): in the walker's path first, then the soonest time to contact, then the
//!    nearest.
//! 2. The first one is said at once.
//! 3. Per obstacle (track): within the repeat interval after its warning, it is said again only
//!    when it is closer — a higher urgency, or a spoken distance (as the user's units say it,
//!    [`crate::phrase::spoken`]) at least 0.5 m shorter — and then it interrupts whatever is
//!    being said. After the repeat interval it is said again.
//! 4. An obstacle not yet announced is said as soon as it is the most urgent one, interrupting
//!    only when it is more urgent than the last warning — or when it is in the walker's path or
//!    within the close-warning distance: then it cuts off whatever is being said.
//! 5. Two warnings are at least [`MIN_INTERRUPT_GAP_MS`] apart, so that each can be heard —
//!    except that a Close warning (an obstacle coming within the close-warning distance, or
//!    repeated there after the interval) and a new obstacle in the path are never held back.
//! 6. The same words are not said again within the repeat interval, whichever obstacle they are
//!    about (a track lost and found again, two obstacles alike), unless more urgent now; and a
//!    warning in the words of the one just before it is marked a [`Warning::repeat`]: no news,
//!    so the page lets it wait for a message being said. This is the only repeat rule: the
//!    page's speech queue only queues, cuts in and resumes.
//!
//! The engine never says "clear": with no pose, or nothing detected, it stays silent.

use serde::{Deserialize, Serialize};

use crate::error::{check_range, SightlineError};
use crate::methods::Method;
use crate::phrase::{spoken, Direction, DirectionStyle, Locale, Units, Wording};

/// Shortest time between two warnings even when the second is closer (ms): long enough for the
/// first phrase to be heard.
pub const MIN_INTERRUPT_GAP_MS: f64 = 1500.0;

/// How much shorter a spoken distance must be (metres, as said in the user's units) for an
/// obstacle to be said again as closer within the repeat interval (rule 3).
pub const CLOSER_BY_M: f64 = 0.5;

/// The user's step length for distances in steps (metres): its range.
pub const STEP_LENGTH_M: [f64; 2] = [0.3, 1.5];

/// What the user set about warnings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WarnSettings {
    /// Obstacles nearer than this are warned of (metres, 0.5–8).
    pub warn_distance_m: f64,
    /// Obstacles nearer than this are urgent (metres, 0.5–8, at most `warn_distance_m`).
    pub close_distance_m: f64,
    /// An identical warning is not repeated sooner than this (milliseconds, 1000–60000).
    pub repeat_interval_ms: f64,
    /// Width of the walker's path: obstacles overlapping it come first (metres, 0.3–3).
    pub path_width_m: f64,
    /// Directions as sides or clock hours.
    pub directions: DirectionStyle,
    /// The unit distances are said in.
    pub units: Units,
    /// The user's step, for distances in steps (metres, 0.3–1.5).
    pub step_length_m: f64,
}

impl Default for WarnSettings {
    fn default() -> Self {
        Self {
            warn_distance_m: 2.5,
            close_distance_m: 1.0,
            repeat_interval_ms: 4000.0,
            path_width_m: 1.0,
            directions: DirectionStyle::Sides,
            units: Units::Metres,
            step_length_m: 0.7,
        }
    }
}

impl WarnSettings {
    /// The wording of phrases these settings ask for, in `locale`.
    #[must_use]
    pub fn wording(&self, locale: Locale) -> Wording {
        Wording {
            locale,
            units: self.units,
            directions: self.directions,
            step_m: self.step_length_m,
        }
    }

    /// Checks the ranges.
    ///
    /// # Errors
    /// [`SightlineError::InvalidConfig`] naming the first bad field.
    pub fn validate(&self) -> Result<(), SightlineError> {
        check_range(
            "warn.warn_distance_m",
            self.warn_distance_m,
            0.5,
            8.0,
            "0.5–8 metres",
        )?;
        check_range(
            "warn.close_distance_m",
            self.close_distance_m,
            0.5,
            self.warn_distance_m,
            "0.5 m up to the warning distance",
        )?;
        check_range(
            "warn.path_width_m",
            self.path_width_m,
            0.3,
            3.0,
            "0.3–3 metres",
        )?;
        check_range(
            "warn.repeat_interval_ms",
            self.repeat_interval_ms,
            1000.0,
            60_000.0,
            "1000–60000 ms",
        )?;
        check_range(
            "warn.step_length_m",
            self.step_length_m,
            STEP_LENGTH_M[0],
            STEP_LENGTH_M[1],
            "0.3–1.5 metres",
        )?;
        Ok(())
    }
}

/// What the policy needs to know of one tracked obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hazard {
    /// The obstacle's track identity: warnings are rate-limited per obstacle.
    pub track: u32,
    /// Distance (metres).
    pub distance_m: f64,
    /// Bearing (degrees, positive right).
    pub bearing_deg: f64,
    /// Sideways offsets of its left and right edges from the walker's heading (metres).
    pub lateral_m: [f64; 2],
    /// Seconds to contact at the current closing speed, when closing.
    pub time_to_contact_s: Option<f64>,
    /// The method behind the distance.
    pub method: Method,
    /// The detector's class label, if known.
    pub label: Option<&'static str>,
}

impl Hazard {
    /// True when it overlaps the walker's path of `path_width_m` (metres) centred on the heading.
    #[must_use]
    pub fn in_path(&self, path_width_m: f64) -> bool {
        let half = path_width_m / 2.0;
        self.lateral_m[0].min(self.lateral_m[1]) <= half
            && self.lateral_m[0].max(self.lateral_m[1]) >= -half
    }
}

/// The most urgent hazard within the warning distance: in the path before beside it, then the
/// soonest contact (hazards not closing count as never), then the nearest.
#[must_use]
pub fn most_urgent(
    hazards: impl IntoIterator<Item = Hazard>,
    settings: &WarnSettings,
) -> Option<Hazard> {
    let key = |h: &Hazard| {
        (
            !h.in_path(settings.path_width_m),
            h.time_to_contact_s.unwrap_or(f64::INFINITY),
            h.distance_m,
        )
    };
    hazards
        .into_iter()
        .filter(|h| h.distance_m <= settings.warn_distance_m)
        .min_by(|a, b| {
            let (ka, kb) = (key(a), key(b));
            ka.0.cmp(&kb.0)
                .then(ka.1.total_cmp(&kb.1))
                .then(ka.2.total_cmp(&kb.2))
        })
}

/// How urgent a warning is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Urgency {
    /// Within the warning distance.
    Warning,
    /// Within the close-warning distance.
    Close,
}

/// A warning to give now.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Warning {
    /// The words to say, from the locale table.
    pub phrase: String,
    /// The same with the distance band in place of the number ("Obstacle, near, ahead"), for
    /// the `bands` verbosity.
    pub band_phrase: String,
    /// The obstacle's estimated distance (metres).
    pub distance_m: f64,
    /// The obstacle's bearing (degrees, positive right).
    pub bearing_deg: f64,
    /// Its direction in words.
    pub direction: Direction,
    /// How urgent it is.
    pub urgency: Urgency,
    /// The method behind the distance.
    pub method: Method,
    /// True when it is closer than the last warning and should cut it off.
    pub interrupt: bool,
    /// True when its words are those of the warning just before it (rule 6): no news.
    pub repeat: bool,
}

impl Default for Warning {
    fn default() -> Self {
        Self {
            phrase: String::with_capacity(PHRASE_CAPACITY),
            band_phrase: String::with_capacity(PHRASE_CAPACITY),
            distance_m: 0.0,
            bearing_deg: 0.0,
            direction: Direction::Ahead,
            urgency: Urgency::Warning,
            method: Method::Tilt,
            interrupt: false,
            repeat: false,
        }
    }
}

/// Bytes reserved for a phrase, so that writing one never allocates.
const PHRASE_CAPACITY: usize = 128;

/// What was last said about one tracked obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Said {
    track: u32,
    t_ms: f64,
    spoken_m: f64,
    urgency: Urgency,
    /// A hash of the words said (rule 6).
    words: u64,
}

/// A hash of a phrase, to compare the words of two warnings without keeping their text.
fn words_hash(phrase: &str) -> u64 {
    use std::hash::{DefaultHasher, Hash, Hasher};
    let mut hasher = DefaultHasher::new();
    phrase.hash(&mut hasher);
    hasher.finish()
}

/// Obstacles whose last warning is remembered; the oldest is forgotten first.
const REMEMBERED: usize = 16;

/// The warning policy's state: what was last said, when, and about which obstacle.
#[derive(Debug, Clone)]
pub struct WarnPolicy {
    settings: WarnSettings,
    wording: Wording,
    /// The last warning of any obstacle (for the gap between two warnings).
    last: Option<Said>,
    /// The last warning of each recently warned obstacle (fixed capacity, no allocation).
    said: Vec<Said>,
}

impl WarnPolicy {
    /// A policy with validated settings.
    ///
    /// # Errors
    /// [`SightlineError::InvalidConfig`] for settings out of range.
    pub fn new(settings: WarnSettings, locale: Locale) -> Result<Self, SightlineError> {
        settings.validate()?;
        Ok(Self {
            settings,
            wording: settings.wording(locale),
            last: None,
            said: Vec::with_capacity(REMEMBERED),
        })
    }

    /// Rules 2–5 for `hazard` at `t_ms`: `None` to stay silent, else whether to interrupt.
    fn may_say(&self, t_ms: f64, hazard: &Hazard, spoken: f64, urgency: Urgency) -> Option<bool> {
        let Some(last) = self.last else {
            return Some(false);
        };
        let since_any = t_ms - last.t_ms;
        if since_any < 0.0 {
            return Some(false);
        }
        let gap_passed = since_any >= MIN_INTERRUPT_GAP_MS;
        let close = urgency == Urgency::Close;
        let Some(mine) = self.said.iter().find(|s| s.track == hazard.track) else {
            // Rule 4: an obstacle not yet announced.
            if close || hazard.in_path(self.settings.path_width_m) {
                return Some(true);
            }
            return gap_passed.then_some(urgency > last.urgency);
        };
        let elapsed = t_ms - mine.t_ms;
        let escalated = urgency > mine.urgency;
        let closer = escalated || spoken <= mine.spoken_m - CLOSER_BY_M;
        if escalated {
            Some(true)
        } else if elapsed >= self.settings.repeat_interval_ms && (gap_passed || close) {
            Some(false)
        } else if closer && gap_passed {
            Some(true)
        } else {
            None
        }
    }

    /// Notes a warning as said, forgetting the oldest remembered obstacle when full.
    fn remember(&mut self, said: Said) {
        self.last = Some(said);
        if let Some(slot) = self.said.iter_mut().find(|s| s.track == said.track) {
            *slot = said;
        } else if self.said.len() < REMEMBERED {
            self.said.push(said);
        } else if let Some(oldest) = self
            .said
            .iter_mut()
            .min_by(|a, b| a.t_ms.total_cmp(&b.t_ms))
        {
            *oldest = said;
        }
    }

    /// Rule 6: whether `words` were said within the repeat interval before `t_ms`, about any
    /// obstacle, at `urgency` or higher.
    fn said_lately(&self, t_ms: f64, words: u64, urgency: Urgency) -> bool {
        self.said.iter().any(|s| {
            s.words == words
                && s.urgency >= urgency
                && t_ms - s.t_ms < self.settings.repeat_interval_ms
        })
    }

    /// Decides whether to warn at `t_ms` about `hazard` (the most urgent one, from
    /// [`most_urgent`]); when it does, fills `out` and returns true. When it does not, `out`
    /// may hold words not to be said.
    pub fn decide(&mut self, t_ms: f64, hazard: Option<&Hazard>, out: &mut Warning) -> bool {
        let Some(obstacle) = hazard.filter(|h| h.distance_m <= self.settings.warn_distance_m)
        else {
            return false;
        };
        let distance = obstacle.distance_m;
        let spoken = spoken(distance, self.wording.units, self.wording.step_m)
            .said_m(self.wording.units, self.wording.step_m);
        let urgency = if distance <= self.settings.close_distance_m {
            Urgency::Close
        } else {
            Urgency::Warning
        };
        let Some(interrupt) = self.may_say(t_ms, obstacle, spoken, urgency) else {
            return false;
        };
        self.wording.write_phrase(
            &mut out.phrase,
            obstacle.label,
            distance,
            obstacle.bearing_deg,
        );
        let words = words_hash(&out.phrase);
        if self.said_lately(t_ms, words, urgency) {
            return false;
        }
        self.wording.write_band_phrase(
            &mut out.band_phrase,
            obstacle.label,
            urgency == Urgency::Close,
            obstacle.bearing_deg,
        );
        out.distance_m = distance;
        out.bearing_deg = obstacle.bearing_deg;
        out.direction = Direction::from_bearing_deg(obstacle.bearing_deg);
        out.urgency = urgency;
        out.method = obstacle.method;
        out.interrupt = interrupt;
        out.repeat = self.last.is_some_and(|last| last.words == words);
        self.remember(Said {
            track: obstacle.track,
            t_ms,
            spoken_m: spoken,
            urgency,
            words,
        });
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::phrase::EN;

    fn obstacle(distance_m: f64, bearing_deg: f64) -> Hazard {
        let lateral = distance_m * bearing_deg.to_radians().sin();
        Hazard {
            track: 1,
            distance_m,
            bearing_deg,
            lateral_m: [lateral - 0.2, lateral + 0.2],
            time_to_contact_s: None,
            method: Method::Tilt,
            label: None,
        }
    }

    fn said(policy: &mut WarnPolicy, t_ms: f64, o: Option<Hazard>) -> Option<(String, bool)> {
        let mut w = Warning::default();
        policy
            .decide(t_ms, o.as_ref(), &mut w)
            .then(|| (w.phrase.clone(), w.interrupt))
    }

    fn policy() -> WarnPolicy {
        WarnPolicy::new(WarnSettings::default(), EN).unwrap()
    }

    #[test]
    fn closer_is_judged_by_the_words_said_in_the_users_units() {
        // Within the repeat interval, a nearer obstacle is said again only when the words say
        // it at least 0.5 m nearer. Each case: units and step length; a distance said first and
        // its words; a nearer one said in the same words; one said nearer, and its words.
        let cases = [
            // 0.6 m nearer, in metres "about 2 and a half" after "about 3", but in steps of
            // 0.9 m both "about 3 steps".
            (
                (Units::Steps, 0.9),
                (3.1, "Obstacle, about 3 steps, ahead"),
                2.5,
                (2.0, "Obstacle, about 2 steps, ahead"),
            ),
            (
                (Units::Metres, 0.7),
                (3.0, "Obstacle, about 3 metres, ahead"),
                2.8,
                (2.6, "Obstacle, about 2 and a half metres, ahead"),
            ),
        ];
        for ((units, step_length_m), first, same, nearer) in cases {
            let s = WarnSettings {
                units,
                step_length_m,
                warn_distance_m: 8.0,
                ..WarnSettings::default()
            };
            let mut p = WarnPolicy::new(s, EN).unwrap();
            assert_eq!(
                said(&mut p, 0.0, Some(obstacle(first.0, 0.0))),
                Some((first.1.into(), false))
            );
            let again = said(&mut p, 1600.0, Some(obstacle(same, 0.0)));
            assert_eq!(again, None, "{units:?}");
            assert_eq!(
                said(&mut p, 3200.0, Some(obstacle(nearer.0, 0.0))),
                Some((nearer.1.into(), true))
            );
        }
    }

    #[test]
    fn the_phrase_follows_the_settings() {
        let s = WarnSettings {
            directions: DirectionStyle::Clock,
            units: Units::Feet,
            ..WarnSettings::default()
        };
        let mut p = WarnPolicy::new(s, EN).unwrap();
        assert_eq!(
            said(&mut p, 0.0, Some(obstacle(2.0, -20.0))),
            Some(("Obstacle, about 7 feet, 11 o'clock".into(), false))
        );
    }

    #[test]
    fn the_band_phrase_says_near_or_very_close_in_the_locale() {
        let band = |locale, d: f64| {
            let mut p = WarnPolicy::new(WarnSettings::default(), locale).unwrap();
            let mut w = Warning::default();
            assert!(p.decide(0.0, Some(&obstacle(d, 0.0)), &mut w));
            w.band_phrase
        };
        assert_eq!(band(EN, 2.0), "Obstacle, near, ahead");
        assert_eq!(band(EN, 0.8), "Obstacle, very close, ahead");
        assert_eq!(
            band(crate::phrase::DE, 0.8),
            "Hindernis, sehr nah, geradeaus"
        );
    }

    #[test]
    fn directions_from_bearing() {
        assert_eq!(Direction::from_bearing_deg(-14.0), Direction::Left);
        assert_eq!(Direction::from_bearing_deg(3.0), Direction::Ahead);
        assert_eq!(Direction::from_bearing_deg(25.0), Direction::Right);
    }

    #[test]
    fn far_obstacles_and_nothing_are_silent() {
        let mut p = policy();
        assert_eq!(said(&mut p, 0.0, None), None);
        assert_eq!(said(&mut p, 0.0, Some(obstacle(3.0, 0.0))), None);
    }

    #[test]
    fn identical_warning_waits_for_the_repeat_interval() {
        let mut p = policy();
        assert_eq!(
            said(&mut p, 0.0, Some(obstacle(2.0, 0.0))),
            Some(("Obstacle, about 2 metres, ahead".into(), false))
        );
        for t in [100.0, 1000.0, 2000.0, 3999.0] {
            assert_eq!(said(&mut p, t, Some(obstacle(2.05, 0.0))), None, "{t}");
        }
        // Jitter across a rounding boundary is not "closer" and not a new warning.
        assert_eq!(said(&mut p, 3000.0, Some(obstacle(2.3, 0.0))), None);
        // Another direction at the same distance waits too: at most one every few seconds.
        assert_eq!(said(&mut p, 3000.0, Some(obstacle(2.0, 30.0))), None);
        assert_eq!(
            said(&mut p, 4000.0, Some(obstacle(2.0, 0.0))),
            Some(("Obstacle, about 2 metres, ahead".into(), false))
        );
    }

    #[test]
    fn the_same_words_wait_for_the_interval_whichever_obstacle_they_are_about() {
        let mut p = policy();
        let mut w = Warning::default();
        let track = |id, d, bearing| Hazard {
            track: id,
            ..obstacle(d, bearing)
        };
        assert!(p.decide(0.0, Some(&track(1, 2.0, 0.0)), &mut w));
        assert!(!w.repeat, "the first warning is news");
        // The track lost and found again, under a new number, in the same words: not again.
        assert!(!p.decide(2000.0, Some(&track(2, 2.05, 0.0)), &mut w));
        assert!(!p.decide(3999.0, Some(&track(2, 2.05, 0.0)), &mut w));
        // In other words (another side) it is news.
        assert!(p.decide(2000.0, Some(&track(3, 2.0, 30.0)), &mut w));
        assert_eq!(
            (w.phrase.as_str(), w.repeat),
            ("Obstacle, about 2 metres, right", false)
        );
        // After the interval since the words, they are said, and not a repeat of the last warning.
        assert!(p.decide(4000.0, Some(&track(2, 2.05, 0.0)), &mut w));
        assert_eq!(
            (w.phrase.as_str(), w.repeat),
            ("Obstacle, about 2 metres, ahead", false)
        );
        // The same again after the interval: a repeat of the warning just before it (no news).
        assert!(p.decide(8000.0, Some(&track(2, 2.0, 0.0)), &mut w));
        assert!(w.repeat);
        // The same words, but now within the close distance: more urgent, so said at once.
        let s = WarnSettings {
            close_distance_m: 2.2,
            ..WarnSettings::default()
        };
        let mut p = WarnPolicy::new(s, EN).unwrap();
        assert!(p.decide(0.0, Some(&track(1, 2.3, 0.0)), &mut w));
        assert_eq!(
            (w.phrase.as_str(), w.urgency),
            (
                "Obstacle, about 2 and a half metres, ahead",
                Urgency::Warning
            )
        );
        assert!(p.decide(100.0, Some(&track(2, 2.2, 0.0)), &mut w));
        assert_eq!(
            (w.phrase.as_str(), w.urgency),
            ("Obstacle, about 2 metres, ahead", Urgency::Close)
        );
    }

    #[test]
    fn closer_interrupts_after_the_gap_and_close_at_once() {
        let mut p = policy();
        assert!(said(&mut p, 0.0, Some(obstacle(2.5, 0.0))).is_some());
        assert_eq!(
            said(&mut p, 1000.0, Some(obstacle(2.0, 0.0))),
            None,
            "a step closer, still a warning: too soon after the last"
        );
        assert_eq!(
            said(&mut p, 1500.0, Some(obstacle(2.0, 0.0))),
            Some(("Obstacle, about 2 metres, ahead".into(), true))
        );
        // Close urgency (within 1 m) is never held back by the gap: 100 ms after the last.
        let mut w = Warning::default();
        assert!(p.decide(1600.0, Some(&obstacle(0.9, -20.0)), &mut w));
        assert_eq!(
            (w.phrase.as_str(), w.urgency, w.interrupt),
            ("Obstacle, about 1 metre, left", Urgency::Close, true)
        );
        // Still close: repeated after the repeat interval, whatever else was said since.
        assert_eq!(said(&mut p, 5000.0, Some(obstacle(0.9, -20.0))), None);
        let other = Hazard {
            track: 2,
            ..obstacle(2.4, 30.0)
        };
        assert!(said(&mut p, 5500.0, Some(other)).is_some());
        assert_eq!(
            said(&mut p, 5600.0, Some(obstacle(0.9, -20.0))),
            Some(("Obstacle, about 1 metre, left".into(), false))
        );
    }

    #[test]
    fn the_path_comes_first_then_time_to_contact_then_distance() {
        let s = WarnSettings {
            warn_distance_m: 5.0,
            ..WarnSettings::default()
        };
        let beside = obstacle(1.5, -40.0);
        let in_path = obstacle(3.0, 2.0);
        assert_eq!(most_urgent([beside, in_path], &s), Some(in_path));
        let soon = Hazard {
            time_to_contact_s: Some(2.0),
            ..obstacle(3.5, 0.0)
        };
        assert_eq!(most_urgent([in_path, soon], &s), Some(soon));
        assert_eq!(
            most_urgent([obstacle(2.0, 40.0), obstacle(1.8, -40.0)], &s).map(|h| h.distance_m),
            Some(1.8)
        );
        assert_eq!(most_urgent([obstacle(6.0, 0.0)], &s), None);
        // A wide obstacle whose centre is off the path but whose edge is in it counts as in it.
        let wall = Hazard {
            lateral_m: [-0.3, 4.0],
            ..obstacle(2.5, 30.0)
        };
        assert!(wall.in_path(1.0));
        assert_eq!(most_urgent([obstacle(2.0, 40.0), wall], &s), Some(wall));
    }

    #[test]
    fn a_new_obstacle_is_announced_after_the_gap_without_waiting_for_the_repeat() {
        let mut p = policy();
        assert!(said(&mut p, 0.0, Some(obstacle(1.5, 0.0))).is_some());
        let other = Hazard {
            track: 2,
            ..obstacle(2.5, 20.0)
        };
        assert_eq!(
            said(&mut p, 1000.0, Some(other)),
            None,
            "too soon after the last"
        );
        assert_eq!(
            said(&mut p, 1500.0, Some(other)),
            Some(("Obstacle, about 2 and a half metres, right".into(), false))
        );
        // Then it follows its own repeat interval.
        assert_eq!(said(&mut p, 4000.0, Some(other)), None);
        assert!(said(&mut p, 5500.0, Some(other)).is_some());
        // A new obstacle within the close distance cuts off what is being said, at once.
        let close = Hazard {
            track: 3,
            ..obstacle(0.9, 0.0)
        };
        assert_eq!(
            said(&mut p, 5600.0, Some(close)),
            Some(("Obstacle, about 1 metre, ahead".into(), true))
        );
        // So does a new obstacle in the path, inside the warning distance.
        let in_path = Hazard {
            track: 4,
            ..obstacle(2.0, 5.0)
        };
        assert!(in_path.in_path(1.0));
        assert_eq!(
            said(&mut p, 5700.0, Some(in_path)),
            Some(("Obstacle, about 2 metres, ahead".into(), true))
        );
    }

    #[test]
    fn settings_are_validated() {
        let bad = |s: WarnSettings| WarnPolicy::new(s, EN).is_err();
        let d = WarnSettings::default();
        assert!(bad(WarnSettings {
            warn_distance_m: f64::NAN,
            ..d
        }));
        assert!(bad(WarnSettings {
            warn_distance_m: 9.0,
            ..d
        }));
        assert!(bad(WarnSettings {
            close_distance_m: 3.0,
            ..d
        }));
        assert!(bad(WarnSettings {
            repeat_interval_ms: 10.0,
            ..d
        }));
        assert!(bad(WarnSettings {
            path_width_m: 0.0,
            ..d
        }));
        // A step of 0 would divide every distance by zero.
        for step_length_m in [0.0, 0.29, 1.6, f64::NAN] {
            assert!(bad(WarnSettings { step_length_m, ..d }), "{step_length_m}");
        }
        assert!(!bad(d));
    }

    /// Property tests of the policy as the engine runs it: `most_urgent` then `decide` on
    /// random frames of random obstacles under random valid settings.
    mod props {
        use super::*;
        use proptest::prelude::*;
        use proptest::test_runner::RngSeed;

        /// One frame: the time since the last (ms) and the obstacles seen.
        type Frame = (f64, Vec<Hazard>);

        fn hazard() -> impl Strategy<Value = Hazard> {
            (
                1u32..6,
                0.2f64..9.0,
                -45.0f64..45.0,
                0.1f64..1.5,
                proptest::option::of(0.2f64..20.0),
            )
                .prop_map(|(track, distance_m, bearing_deg, width_m, ttc)| {
                    let centre = distance_m * bearing_deg.to_radians().sin();
                    Hazard {
                        track,
                        distance_m,
                        bearing_deg,
                        lateral_m: [centre - width_m / 2.0, centre + width_m / 2.0],
                        time_to_contact_s: ttc,
                        method: Method::Tilt,
                        label: None,
                    }
                })
        }

        fn settings() -> impl Strategy<Value = WarnSettings> {
            (0.5f64..8.0, 0.0f64..1.0, 2000.0f64..30_000.0, 0.3f64..3.0).prop_map(
                |(warn, close_share, repeat, path)| WarnSettings {
                    warn_distance_m: warn,
                    close_distance_m: 0.5 + close_share * (warn - 0.5),
                    repeat_interval_ms: repeat,
                    path_width_m: path,
                    ..WarnSettings::default()
                },
            )
        }

        fn frames() -> impl Strategy<Value = Vec<Frame>> {
            proptest::collection::vec(
                (20.0f64..250.0, proptest::collection::vec(hazard(), 0..4)),
                1..200,
            )
        }

        /// What was said: `(t_ms, track, urgency, interrupt, words)` per warning, and per frame
        /// the most urgent hazard.
        struct Run {
            said: Vec<(f64, u32, Urgency, bool, String)>,
            urgent: Vec<(f64, Option<Hazard>)>,
            wording: Wording,
        }

        impl Run {
            /// The words a warning of `h` would say.
            fn words_of(&self, h: &Hazard) -> String {
                let mut words = String::new();
                self.wording
                    .write_phrase(&mut words, h.label, h.distance_m, h.bearing_deg);
                words
            }

            /// Rule 6: whether `h`'s words were said at `urgency` or higher within the repeat
            /// interval before `t_ms`.
            fn said_lately(
                &self,
                s: &WarnSettings,
                t_ms: f64,
                h: &Hazard,
                urgency: Urgency,
            ) -> bool {
                let words = self.words_of(h);
                self.said.iter().any(|w| {
                    w.4 == words
                        && w.2 >= urgency
                        && w.0 < t_ms
                        && t_ms - w.0 < s.repeat_interval_ms
                })
            }
        }

        fn run(settings: &WarnSettings, frames: &[Frame]) -> Run {
            let mut policy = WarnPolicy::new(*settings, EN).unwrap();
            let mut out = Warning::default();
            let mut t_ms = 0.0;
            let mut run = Run {
                said: Vec::new(),
                urgent: Vec::new(),
                wording: policy.wording,
            };
            for (dt, hazards) in frames {
                t_ms += dt;
                let urgent = most_urgent(hazards.iter().copied(), settings);
                if policy.decide(t_ms, urgent.as_ref(), &mut out) {
                    let track = urgent.map_or(0, |h| h.track);
                    run.said
                        .push((t_ms, track, out.urgency, out.interrupt, out.phrase.clone()));
                    assert!(out.distance_m.is_finite() && !out.phrase.is_empty());
                }
                run.urgent.push((t_ms, urgent));
            }
            run
        }

        proptest! {
            #![proptest_config(ProptestConfig { cases: 512, rng_seed: RngSeed::Fixed(13), failure_persistence: None, ..ProptestConfig::default() })]

            /// No obstacle inside the close distance goes unwarned for more than 1 s: while
            /// it is the most urgent one there, its last Close warning (or the last Close
            /// warning in its words, rule 6) is never older than the repeat interval plus 1 s,
            /// and on the frame it becomes the most urgent one inside the close distance it is
            /// warned of at once unless such a warning is still within the repeat interval.
            #[test]
            fn no_close_obstacle_goes_unwarned(s in settings(), f in frames()) {
                let run = run(&s, &f);
                let last_close = |h: &Hazard, t_ms: f64| {
                    let words = run.words_of(h);
                    run.said
                        .iter()
                        .filter(|w| (w.1 == h.track || w.4 == words) && w.2 == Urgency::Close && w.0 <= t_ms)
                        .map(|w| w.0)
                        .fold(f64::NEG_INFINITY, f64::max)
                };
                let mut stretch: Option<(u32, f64)> = None;
                for &(t_ms, urgent) in &run.urgent {
                    let close = urgent.filter(|h| h.distance_m <= s.close_distance_m);
                    let Some(h) = close else {
                        stretch = None;
                        continue;
                    };
                    let fresh = stretch.is_none_or(|(track, _)| track != h.track);
                    if fresh {
                        stretch = Some((h.track, t_ms));
                        let before = last_close(&h, t_ms - 1e-9);
                        prop_assert!(
                            last_close(&h, t_ms) == t_ms || t_ms - before < s.repeat_interval_ms,
                            "track {} close at {t_ms} ms, not warned", h.track
                        );
                    }
                    let age = t_ms - last_close(&h, t_ms);
                    prop_assert!(age <= s.repeat_interval_ms + 1000.0, "track {} unwarned for {age} ms", h.track);
                }
            }

            /// A new obstacle in the path inside the warning distance is warned of on the
            /// first frame it is the most urgent one, and cuts off what is being said — unless
            /// its words were just said (rule 6).
            #[test]
            fn a_new_obstacle_in_the_path_is_said_at_once(s in settings(), f in frames()) {
                let run = run(&s, &f);
                let mut warned = std::collections::HashSet::new();
                for &(t_ms, urgent) in &run.urgent {
                    let Some(h) = urgent else { continue };
                    let now = run.said.iter().find(|w| w.0 == t_ms);
                    let urgency = if h.distance_m <= s.close_distance_m { Urgency::Close } else { Urgency::Warning };
                    if !warned.contains(&h.track) && h.in_path(s.path_width_m) && !run.said_lately(&s, t_ms, &h, urgency) {
                        prop_assert!(now.is_some_and(|w| w.1 == h.track), "new track {} in path at {t_ms} ms not said", h.track);
                        prop_assert!(run.said.len() == 1 || now.is_some_and(|w| w.3 || w.0 == run.said[0].0));
                    }
                    if now.is_some() {
                        warned.insert(h.track);
                    }
                }
            }

            /// Chatter is bounded: two warnings less than the gap apart only when the second
            /// is Close or about an obstacle in the path not said before.
            #[test]
            fn warnings_keep_the_gap_unless_urgent(s in settings(), f in frames()) {
                let run = run(&s, &f);
                let mut warned = std::collections::HashSet::new();
                let mut previous: Option<f64> = None;
                for &(t_ms, track, urgency, _, _) in &run.said {
                    let h = run.urgent.iter().find(|u| u.0 == t_ms).and_then(|u| u.1).unwrap();
                    if let Some(p) = previous {
                        let new_in_path = !warned.contains(&track) && h.in_path(s.path_width_m);
                        prop_assert!(
                            t_ms - p >= MIN_INTERRUPT_GAP_MS || urgency == Urgency::Close || new_in_path,
                            "{} ms after the last, track {track}", t_ms - p
                        );
                    }
                    warned.insert(track);
                    previous = Some(t_ms);
                }
            }
        }
    }
}

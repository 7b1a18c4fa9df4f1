//! The two-shot stereo mode with one phone: capture, slide the phone sideways by a measured
//! baseline, capture again. The pair is only a rectified pair if the phone did not rotate in
//! between; this is the check the app speaks the outcome of.
//!
//! Why it must be strict: a turn of `θ` about the vertical shifts every disparity by about
//! `f·tan θ` pixels ([`disparity_shift_px`]) — 26 px for 1° at `f` = 1500 px, as much as the
//! whole disparity of an object 6 m away at a 10 cm baseline. A tilt moves the object off its
//! row, and the row search finds nothing. Orientation from gravity alone (no `alpha`) cannot see a
//! turn about the vertical: pass poses built from readings that include `alpha`.

use crate::pose::Pose;

/// Default largest rotation between the two shots (degrees).
pub const DEFAULT_MAX_ROTATION_DEG: f64 = 1.0;

/// The outcome of the check, each with the words the app says.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TwoShotOutcome {
    /// The phone kept its orientation: the pair can be matched as rectified.
    Steady {
        /// Rotation between the shots (degrees).
        rotation_deg: f64,
    },
    /// The phone turned more than allowed: the user must take the second shot again.
    RotatedTooMuch {
        /// Rotation between the shots (degrees).
        rotation_deg: f64,
    },
    /// No orientation at one of the shots: the check cannot be made.
    NoOrientation,
}

impl TwoShotOutcome {
    /// A stable key for locale tables and reports.
    #[must_use]
    pub fn key(&self) -> &'static str {
        match self {
            Self::Steady { .. } => "steady",
            Self::RotatedTooMuch { .. } => "rotated_too_much",
            Self::NoOrientation => "no_orientation",
        }
    }

    /// The key of the words to say, in [`crate::messages::MESSAGES`].
    #[must_use]
    pub fn message_key(&self) -> &'static str {
        match self {
            Self::Steady { .. } => "twoShotSteady",
            Self::RotatedTooMuch { .. } => "twoShotTurned",
            Self::NoOrientation => "twoShotNoOrientation",
        }
    }
}

/// The rotation between two camera poses (degrees, 0–180): the angle of `before⁻¹ · after`.
#[must_use]
pub fn rotation_between_deg(before: &Pose, after: &Pose) -> f64 {
    let dot = before
        .camera_to_world
        .dot(after.camera_to_world)
        .abs()
        .min(1.0);
    (2.0 * dot.acos()).to_degrees()
}

/// About how far a turn of `rotation_deg` about the vertical shifts every disparity (pixels).
#[must_use]
pub fn disparity_shift_px(focal_px: f64, rotation_deg: f64) -> f64 {
    focal_px * rotation_deg.to_radians().tan()
}

/// Checks the orientation before and after the slide against `max_rotation_deg` (degrees).
#[must_use]
pub fn check_two_shot(
    before: Option<&Pose>,
    after: Option<&Pose>,
    max_rotation_deg: f64,
) -> TwoShotOutcome {
    let (Some(before), Some(after)) = (before, after) else {
        return TwoShotOutcome::NoOrientation;
    };
    let rotation_deg = rotation_between_deg(before, after);
    if rotation_deg.is_finite() && rotation_deg <= max_rotation_deg {
        TwoShotOutcome::Steady { rotation_deg }
    } else {
        TwoShotOutcome::RotatedTooMuch { rotation_deg }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pose::{OrientationSample, Reading};

    fn pose(alpha: f64, beta: f64, gamma: f64) -> Pose {
        Pose::from_sample(&OrientationSample {
            t_ms: 0.0,
            screen_angle_deg: 0.0,
            reading: Reading::Euler {
                alpha_deg: Some(alpha),
                beta_deg: Some(beta),
                gamma_deg: Some(gamma),
            },
        })
        .unwrap()
    }

    #[test]
    fn a_pure_slide_is_steady_and_turns_are_caught() {
        let upright = pose(30.0, 85.0, 0.0);
        let max = DEFAULT_MAX_ROTATION_DEG;
        let same = check_two_shot(Some(&upright), Some(&upright), max);
        assert!(matches!(same, TwoShotOutcome::Steady { rotation_deg } if rotation_deg < 1e-6));
        // Half a degree of heading: still steady.
        let small = check_two_shot(Some(&upright), Some(&pose(30.5, 85.0, 0.0)), max);
        assert!(
            matches!(small, TwoShotOutcome::Steady { rotation_deg } if (rotation_deg - 0.5).abs() < 1e-6)
        );
        // Turning 3° about the vertical, tilting 2° or rolling 2°: too much.
        for after in [
            pose(33.0, 85.0, 0.0),
            pose(30.0, 87.0, 0.0),
            pose(30.0, 85.0, 2.0),
        ] {
            let outcome = check_two_shot(Some(&upright), Some(&after), max);
            assert_eq!(outcome.key(), "rotated_too_much");
            assert!(
                matches!(outcome, TwoShotOutcome::RotatedTooMuch { rotation_deg } if rotation_deg > 1.9)
            );
        }
        assert_eq!(
            check_two_shot(None, Some(&upright), max),
            TwoShotOutcome::NoOrientation
        );
        let words = crate::messages::text(TwoShotOutcome::NoOrientation.message_key(), "en");
        assert!(words.is_some_and(|w| w.contains("Cannot tell")));
    }

    #[test]
    fn one_degree_shifts_disparity_by_f_tan() {
        assert!((disparity_shift_px(1500.0, 1.0) - 26.18).abs() < 0.01);
    }
}

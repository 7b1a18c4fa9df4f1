//! The distance methods. Each returns an [`Estimate`] with its uncertainty, or says why it does
//! not apply ([`NotApplicable`]) instead of guessing.

use serde::Serialize;

pub mod anchor;
pub mod disnet;
pub mod optical;
pub mod pinhole;
pub mod rule57;
pub mod stereo;
pub mod tilt;

/// Which method produced an estimate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Tilt angle / ground plane: `d = h·tan a` (seed 002 §3.2).
    Tilt,
    /// Rule of 57: `D = S / (2·tan(θ/2))` (seed 002 §3.4).
    Rule57,
    /// Pinhole known width or height: `D = W·f/w` (seed 001).
    Pinhole,
    /// Stereo disparity: `D = B·f/d` (seeds 000, 003).
    Stereo,
    /// DisNet: a small network from box shape and class size to distance (seed 002 §3.5).
    Disnet,
    /// Optical: the camera's focus distance (seed 002 §3.1).
    Optical,
    /// AR anchor: camera-to-anchor distance from WebXR poses (seed 002 §3.3).
    Anchor,
    /// Inverse-variance fusion of the methods that applied.
    Fused,
}

impl Method {
    /// The method's name as used in reports and the command-line tool's JSON.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Tilt => "tilt",
            Self::Rule57 => "rule57",
            Self::Pinhole => "pinhole",
            Self::Stereo => "stereo",
            Self::Disnet => "disnet",
            Self::Optical => "optical",
            Self::Anchor => "anchor",
            Self::Fused => "fused",
        }
    }
}

/// One distance estimate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Estimate {
    /// Horizontal distance from the camera (metres), finite and positive.
    pub distance_m: f64,
    /// One standard deviation of `distance_m` from the method's error model (metres).
    pub sigma_m: f64,
    /// The method that produced it.
    pub method: Method,
    /// The part of the relative SD (`sigma_m / distance_m`, a fraction) that comes from a class
    /// size prior; 0 when none was used. Estimates from the same prior (pinhole, DisNet) err
    /// together when the object is larger or smaller than its class's mean, so the fusion
    /// counts this part once instead of averaging it away.
    #[serde(skip)]
    pub size_prior_share: f64,
}

impl Estimate {
    /// This estimate, with `share` (a fraction of the distance) of its SD owed to a class size
    /// prior — at most its whole relative SD; 0 when either is not a finite, non-negative number
    /// (never a panic or a NaN carried into the fusion).
    #[must_use]
    pub fn sharing_size_prior(self, share: f64) -> Self {
        let relative = self.sigma_m / self.distance_m;
        let valid = |v: f64| v.is_finite() && v >= 0.0;
        let share = if valid(share) && valid(relative) {
            share.min(relative)
        } else {
            0.0
        };
        Self {
            size_prior_share: share,
            ..self
        }
    }
}

/// Why a method gives no estimate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NotApplicable {
    /// No fresh orientation sample: the pitch is unknown.
    NoPose,
    /// The point is at or above the horizon: a floor distance does not exist.
    AtOrAboveHorizon,
    /// The distance would exceed what the method can resolve.
    BeyondRange,
    /// The real size of the object is not known.
    NoKnownSize,
    /// A zero, negative or non-finite size, extent or angle was given.
    InvalidInput,
    /// This device or browser does not provide what the method needs (focus distance, WebXR).
    Unsupported,
    /// No reliable correspondence (stereo) or reading was found.
    NoMatch,
}

/// A method's answer: an estimate, or the reason there is none.
pub type MethodResult = Result<Estimate, NotApplicable>;

/// Farthest distance any method reports (metres); beyond it every method's error dominates.
/// It lies well beyond the 50 m a walker could need, so that an object at 45 m estimated at
/// 55 m still counts as an estimate with its error (and still informs the fusion), not as
/// missing.
pub const MAX_RANGE_M: f64 = 75.0;

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(value: f64) -> Result<f64, NotApplicable> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(NotApplicable::InvalidInput)
    }
}

/// Builds an estimate after checking it is finite, positive and in range.
pub(crate) fn estimate(distance_m: f64, sigma_m: f64, method: Method) -> MethodResult {
    if !distance_m.is_finite() || distance_m <= 0.0 || !sigma_m.is_finite() || sigma_m < 0.0 {
        return Err(NotApplicable::InvalidInput);
    }
    if distance_m > MAX_RANGE_M {
        return Err(NotApplicable::BeyondRange);
    }
    Ok(Estimate {
        distance_m,
        sigma_m,
        method,
        size_prior_share: 0.0,
    })
}

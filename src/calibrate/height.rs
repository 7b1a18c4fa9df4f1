//! Camera height above the floor (metres), which the tilt method needs: typed in, derived from the
//! user's body height and how they hold the phone, or measured by aiming at a floor mark.

use serde::{Deserialize, Serialize};

use super::robust::{inliers, keep, mean_sd};
use super::{check, CalibrationError};
use crate::camera::CameraModel;
use crate::pose::{angle_below_horizontal, OrientationSample, Pose};

/// Accepted camera heights (metres): a phone on a wheelchair's armrest is higher than 0.2 m.
pub const CAMERA_HEIGHT_M: [f64; 2] = [0.2, 2.5];
/// Accepted body heights (metres), for the camera height from the body.
pub const BODY_HEIGHT_M: [f64; 2] = [0.5, 2.6];
/// Accepted distances of a floor mark aimed at (metres), for the camera height from aims.
pub const FLOOR_MARK_M: [f64; 2] = [0.3, 10.0];
/// SD assumed for a height the user typed (metres): a tape measure to the lens, held by hand.
pub const ENTERED_SIGMA_M: f64 = 0.02;

/// Where a camera height came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HeightSource {
    /// Typed in by the user.
    Entered,
    /// Body height times a hold position's fraction.
    BodyHeight,
    /// Aims at a floor mark at a known distance.
    FloorAims,
}

/// A camera height with its uncertainty.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CameraHeight {
    /// Height of the camera above the floor (metres), within 0.2–2.5.
    pub height_m: f64,
    /// One standard deviation of `height_m` (metres).
    pub sigma_m: f64,
    /// How it was obtained.
    pub source: HeightSource,
}

fn check_height(height_m: f64) -> Result<f64, CalibrationError> {
    check(
        "height_m",
        height_m,
        CAMERA_HEIGHT_M[0],
        CAMERA_HEIGHT_M[1],
        "a camera height of 0.2–2.5 m",
    )
}

/// A height the user typed in (metres).
///
/// # Errors
/// [`CalibrationError::InvalidInput`] unless `0.2 ≤ height_m ≤ 2.5`.
pub fn height_entered(height_m: f64) -> Result<CameraHeight, CalibrationError> {
    Ok(CameraHeight {
        height_m: check_height(height_m)?,
        sigma_m: ENTERED_SIGMA_M,
        source: HeightSource::Entered,
    })
}

/// How the user holds the phone while walking.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HoldPosition {
    /// In front of the eyes.
    Eye,
    /// In front of the chest (the usual hold with a lanyard or chest mount).
    Chest,
    /// At the waist, forearm level.
    Waist,
}

impl HoldPosition {
    /// The camera's height as a fraction of body height (dimensionless).
    ///
    /// Source: the segment proportions of Drillis & Contini (1966, *Body segment parameters*,
    /// NYU Technical Report 1166.03), as tabulated in D. A. Winter, *Biomechanics and Motor Control
    /// of Human Movement* (4th ed., 2009, ch. 4): chest (nipple line) 0.720 H, elbow 0.630 H
    /// (a phone held at the waist with the forearm level sits at elbow height), eye 0.936 H
    /// (NASA-STD-3000 Vol. I §3 anthropometry agrees: standing eye height ≈ 0.93 × stature at the
    /// 50th percentile).
    #[must_use]
    pub fn fraction_of_body_height(self) -> f64 {
        match self {
            Self::Eye => 0.936,
            Self::Chest => 0.720,
            Self::Waist => 0.630,
        }
    }

    /// SD of the fraction (dimensionless): people's proportions (about 1.5 % of stature) plus how
    /// far from the nominal level they hold the phone, larger the lower the hold.
    #[must_use]
    pub fn fraction_sigma(self) -> f64 {
        match self {
            Self::Eye => 0.02,
            Self::Chest => 0.03,
            Self::Waist => 0.04,
        }
    }
}

/// The camera height of a user `body_height_m` tall (metres) holding the phone at `hold`.
///
/// # Errors
/// [`CalibrationError::InvalidInput`] unless `0.5 ≤ body_height_m ≤ 2.6`.
pub fn height_from_body(
    body_height_m: f64,
    hold: HoldPosition,
) -> Result<CameraHeight, CalibrationError> {
    let body = check(
        "body_height_m",
        body_height_m,
        BODY_HEIGHT_M[0],
        BODY_HEIGHT_M[1],
        "a body height of 0.5–2.6 m",
    )?;
    Ok(CameraHeight {
        height_m: check_height(body * hold.fraction_of_body_height())?,
        sigma_m: body * hold.fraction_sigma(),
        source: HeightSource::BodyHeight,
    })
}

/// One aim: the user points the centre of the view at a floor mark `distance_m` away
/// (horizontally, from the phone) and holds still while `samples` are recorded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloorAim<'a> {
    /// Horizontal distance from the camera to the floor mark (metres).
    pub distance_m: f64,
    /// The orientation samples recorded during the aim.
    pub samples: &'a [OrientationSample],
}

/// The result of [`height_from_floor_aims`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FloorAimHeight {
    /// The height (mean over the inlier aims) and its uncertainty.
    pub height: CameraHeight,
    /// Height from each aim (metres), in the order given.
    pub per_aim_height_m: Vec<f64>,
    /// Whether each aim was used (false: rejected as an outlier).
    pub used: Vec<bool>,
    /// The orientation sensor's noise: the pooled SD of the aim angle within aims (degrees).
    pub pitch_noise_deg: f64,
}

/// Fewest valid samples per aim: a quarter of a second at 60 Hz.
pub const MIN_SAMPLES_PER_AIM: usize = 15;
/// Aims steeper than this or flatter than the floor's 5° are rejected (degrees below horizontal):
/// near the horizon `∂h/∂α = d·sec²α` explodes.
const AIM_RANGE_DEG: (f64, f64) = (5.0, 85.0);

/// One aim's angle below the horizontal (radians): its mean and SD, and the sample count.
fn aim_angle(
    camera: &CameraModel,
    aim: &FloorAim<'_>,
) -> Result<(f64, f64, usize), CalibrationError> {
    // The view centre's ray, which differs from the optical axis when the principal point does.
    let centre = camera.ray(
        f64::from(camera.width_px) / 2.0,
        f64::from(camera.height_px) / 2.0,
    );
    let angles: Vec<f64> = aim
        .samples
        .iter()
        .filter(|s| s.t_ms.is_finite())
        .filter_map(Pose::from_sample)
        .map(|pose| angle_below_horizontal(pose.to_world(centre)))
        .collect();
    if angles.len() < MIN_SAMPLES_PER_AIM {
        return Err(CalibrationError::TooFewMeasurements {
            what: "orientation samples in an aim",
            got: angles.len(),
            needed: MIN_SAMPLES_PER_AIM,
        });
    }
    let (mean, sd) = mean_sd(&angles).ok_or(CalibrationError::Degenerate {
        reason: "no orientation sample",
    })?;
    let (lo, hi) = AIM_RANGE_DEG;
    check(
        "aim_angle_deg",
        mean.to_degrees(),
        lo,
        hi,
        "an aim 5–85° below the horizon",
    )?;
    Ok((mean, sd, angles.len()))
}

/// Camera height from aims at a floor mark: `h = d · tan α` per aim, `α` the view centre's
/// angle below the horizontal (averaged over the aim's samples), then the mean over the aims
/// after median / MAD outlier rejection. The tilt method inverted (`d = h / tan α`).
///
/// `sigma_m` is the larger of the aims' spread (`SD / √n`) and the sensor noise propagated,
/// `d · sec²α · σ_α / √samples` per aim. A bias of the sensor (a tilted mount, a miscalibrated
/// accelerometer) does not average out: aims at several distances expose it as a spread.
///
/// # Errors
/// [`CalibrationError::TooFewMeasurements`] without an aim or with an aim of fewer than
/// [`MIN_SAMPLES_PER_AIM`] valid samples; [`CalibrationError::InvalidInput`] for a distance
/// outside 0.3–10 m, an aim outside 5–85° below the horizon, or a height outside 0.2–2.5 m.
pub fn height_from_floor_aims(
    aims: &[FloorAim<'_>],
    camera: &CameraModel,
) -> Result<FloorAimHeight, CalibrationError> {
    if aims.is_empty() {
        return Err(CalibrationError::TooFewMeasurements {
            what: "floor aims",
            got: 0,
            needed: 1,
        });
    }
    // 1. Per aim: mean angle, sensor noise, height and its propagated SD.
    let mut per_aim = Vec::with_capacity(aims.len());
    for aim in aims {
        let d = check(
            "distance_m",
            aim.distance_m,
            FLOOR_MARK_M[0],
            FLOOR_MARK_M[1],
            "a floor mark 0.3–10 m away",
        )?;
        let (alpha, sd, n) = aim_angle(camera, aim)?;
        let sec = 1.0 / alpha.cos();
        per_aim.push((d * alpha.tan(), d * sec * sec * sd / (n as f64).sqrt(), sd));
    }
    // 2. Combine the aims robustly.
    let heights: Vec<f64> = per_aim.iter().map(|a| a.0).collect();
    let used = inliers(&heights, 0.01);
    let kept = keep(&per_aim, &used);
    let kept_heights: Vec<f64> = kept.iter().map(|a| a.0).collect();
    let (height_m, spread) = mean_sd(&kept_heights).ok_or(CalibrationError::Degenerate {
        reason: "every aim was rejected",
    })?;
    // 3. Uncertainty: spread of the aims or the propagated sensor noise, whichever is larger.
    let n = kept.len() as f64;
    let propagated = kept.iter().map(|a| a.1 * a.1).sum::<f64>().sqrt() / n;
    let pooled_noise =
        (per_aim.iter().map(|a| a.2 * a.2).sum::<f64>() / per_aim.len() as f64).sqrt();
    Ok(FloorAimHeight {
        height: CameraHeight {
            height_m: check_height(height_m)?,
            sigma_m: (spread / n.sqrt()).max(propagated),
            source: HeightSource::FloorAims,
        },
        per_aim_height_m: heights,
        used,
        pitch_noise_deg: pooled_noise.to_degrees(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::CameraIntrinsics;

    #[test]
    fn entered_and_body_heights_are_validated() {
        assert_eq!(height_entered(1.3).unwrap().height_m, 1.3);
        for bad in [0.1, 2.6, f64::NAN] {
            assert!(height_entered(bad).is_err(), "{bad}");
        }
        let chest = height_from_body(1.75, HoldPosition::Chest).unwrap();
        assert!((chest.height_m - 1.26).abs() < 1e-9, "{chest:?}");
        assert_eq!(chest.source, HeightSource::BodyHeight);
        let eye = height_from_body(1.75, HoldPosition::Eye).unwrap();
        let waist = height_from_body(1.75, HoldPosition::Waist).unwrap();
        assert!(eye.height_m > chest.height_m && chest.height_m > waist.height_m);
        assert!(height_from_body(3.0, HoldPosition::Chest).is_err());
    }

    /// Portrait samples at `pitch_deg` below the horizontal (beta = 90 − pitch).
    fn aim_samples(pitch_deg: f64, n: usize) -> Vec<OrientationSample> {
        (0..n)
            .map(|i| OrientationSample::portrait_pitched(i as f64 * 16.7, pitch_deg))
            .collect()
    }

    fn camera() -> CameraModel {
        CameraModel::new(&CameraIntrinsics::phone_default(), 640, 480).unwrap()
    }

    #[test]
    fn exact_aims_give_the_height_back() {
        let h = 1.3_f64;
        let traces: Vec<(f64, Vec<OrientationSample>)> = [1.5, 2.0, 3.0]
            .iter()
            .map(|&d: &f64| (d, aim_samples((h / d).atan().to_degrees(), 30)))
            .collect();
        let aims: Vec<FloorAim<'_>> = traces
            .iter()
            .map(|(d, s)| FloorAim {
                distance_m: *d,
                samples: s,
            })
            .collect();
        let r = height_from_floor_aims(&aims, &camera()).unwrap();
        assert!((r.height.height_m - h).abs() < 1e-9, "{r:?}");
        assert!(r.pitch_noise_deg < 1e-6);
        assert_eq!(r.used, [true; 3]);
    }

    #[test]
    fn bad_aims_are_errors() {
        let cam = camera();
        assert!(height_from_floor_aims(&[], &cam).is_err());
        let few = aim_samples(30.0, 5);
        let aim = FloorAim {
            distance_m: 2.0,
            samples: &few,
        };
        assert!(matches!(
            height_from_floor_aims(&[aim], &cam),
            Err(CalibrationError::TooFewMeasurements { .. })
        ));
        let level = aim_samples(0.0, 30);
        let aim = FloorAim {
            distance_m: 2.0,
            samples: &level,
        };
        assert!(height_from_floor_aims(&[aim], &cam).is_err());
        let steep = aim_samples(60.0, 30);
        // 2 m · tan 60° = 3.46 m: not a camera height.
        let aim = FloorAim {
            distance_m: 2.0,
            samples: &steep,
        };
        assert!(height_from_floor_aims(&[aim], &cam).is_err());
        let aim = FloorAim {
            distance_m: f64::NAN,
            samples: &steep,
        };
        assert!(height_from_floor_aims(&[aim], &cam).is_err());
    }
}

//! Optical (seed 002 §3.1, REFERENCE.md §6): the camera's focus distance as a distance cue.
//!
//! The lens equation `1/f = 1/d_o + 1/d_i` ties the lens position `d_i` to the distance `d_o`
//! in focus; a browser reports that distance as `MediaTrackSettings.focusDistance` (metres) on
//! devices that expose it (Chrome on many Android phones; not iOS, rarely desktops), with the
//! range in `MediaTrackCapabilities.focusDistance` (`{min, max, step}`).
//!
//! Uncertainty: the lens renders sharp everything within its depth of field, so autofocus may
//! settle anywhere in it. In diopters (1/m) the depth of field is a constant `±1/H` around
//! `1/d` (`H = f²/(N·c)` the hyperfocal distance: `1/D_near = 1/d + 1/H`, `1/D_far = 1/d − 1/H`),
//! so with the focus uniform in it `σ(1/d) = 1/(H·√3)` and, to first order,
//! `σ_d = d² · σ(1/d)` — it grows as `d²`. A phone lens (f ≈ 4 mm, f/1.8, c ≈ 3 µm) has
//! `H ≈ 3 m`: at 1 m the cue is good to ±0.2 m, at `H` to ±1.7 m, and towards infinity its σ
//! grows without bound, so the fusion weighs it down by its uncertainty alone.
//!
//! The seed's own formula (eq. 2) is kept as [`seed_eq2_inches`], as published, to show that it
//! is no distance (see its doc and tests).

use crate::methods::{estimate, positive, Method, MethodResult, NotApplicable};

/// What the browser reports about the camera's focus (all metres), as read from the video
/// track: `getSettings().focusDistance` and `getCapabilities().focusDistance`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FocusReading {
    /// `getSettings().focusDistance` (metres), `None` when the device does not report it.
    pub focus_distance_m: Option<f64>,
    /// `getCapabilities().focusDistance.min` (metres), the nearest focus, if reported.
    pub min_m: Option<f64>,
    /// `getCapabilities().focusDistance.max` (metres), the farthest, if reported.
    pub max_m: Option<f64>,
    /// `getCapabilities().focusDistance.step` (metres), the reporting resolution, if reported.
    pub step_m: Option<f64>,
}

/// The optics that set the depth of field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lens {
    /// True focal length (millimetres; a phone main camera ≈ 4 mm).
    pub focal_length_mm: f64,
    /// Aperture as an f-number (a phone main camera ≈ 1.8).
    pub f_number: f64,
    /// Circle of confusion (millimetres; about two pixels of a phone sensor, ≈ 0.003 mm).
    pub circle_of_confusion_mm: f64,
}

impl Lens {
    /// A typical phone main camera: 4 mm, f/1.8, 3 µm circle of confusion (`H ≈ 2.97 m`).
    pub const PHONE: Self = Self {
        focal_length_mm: 4.0,
        f_number: 1.8,
        circle_of_confusion_mm: 0.003,
    };

    /// The hyperfocal distance `H = f²/(N·c) + f` (metres).
    #[must_use]
    pub fn hyperfocal_m(&self) -> f64 {
        let f = self.focal_length_mm;
        (f * f / (self.f_number * self.circle_of_confusion_mm) + f) / 1000.0
    }

    /// The lens-to-sensor distance `d_i = f·d_o/(d_o − f)` that focuses at `distance_m`
    /// (millimetres), from the lens equation; `None` at or inside the focal length.
    #[must_use]
    pub fn image_distance_mm(&self, distance_m: f64) -> Option<f64> {
        let (f, d) = (self.focal_length_mm, distance_m * 1000.0);
        (d > f).then(|| f * d / (d - f))
    }
}

/// The focus distance as an estimate, with the depth of field's uncertainty
/// `σ_d = √((d²/(H·√3))² + (step/√12)²)`.
///
/// # Errors
/// [`NotApplicable::Unsupported`] when the device reports no focus distance;
/// [`NotApplicable::InvalidInput`] for a value that is not finite and positive or lies outside
/// the reported range; [`NotApplicable::BeyondRange`] beyond the methods' range.
pub fn estimate_from_focus(reading: &FocusReading, lens: &Lens) -> MethodResult {
    let d = positive(reading.focus_distance_m.ok_or(NotApplicable::Unsupported)?)?;
    let below = reading.min_m.is_some_and(|min| d < min * (1.0 - 1e-9));
    let above = reading.max_m.is_some_and(|max| d > max * (1.0 + 1e-9));
    if below || above {
        return Err(NotApplicable::InvalidInput);
    }
    let inverse_sigma = 1.0 / (positive(lens.hyperfocal_m())? * 3f64.sqrt());
    let from_depth_of_field = d * d * inverse_sigma;
    let from_step = reading
        .step_m
        .filter(|s| s.is_finite())
        .map_or(0.0, |s| s.abs() / 12f64.sqrt());
    estimate(d, from_depth_of_field.hypot(from_step), Method::Optical)
}

/// Seed 002's eq. 2 as published: `distance (in) = (2·π·180) / ((w + h·360)·1000 + 3)`, for a
/// box `w × h` pixels.
///
/// It is no distance: it holds no focal length and no real size, so it cannot scale with either,
/// and it mixes pixels with degrees (`h·360`) and a bare constant (`+3`). For any box of a pixel
/// or more it gives at most 0.0031 in (80 µm); a person 98 × 165 px at 8.6 m gets 1.9·10⁻⁵ in.
#[must_use]
pub fn seed_eq2_inches(width_px: f64, height_px: f64) -> f64 {
    (2.0 * std::f64::consts::PI * 180.0) / ((width_px + height_px * 360.0) * 1000.0 + 3.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reading(d: f64) -> FocusReading {
        FocusReading {
            focus_distance_m: Some(d),
            min_m: Some(0.1),
            max_m: Some(1000.0),
            step_m: Some(0.01),
        }
    }

    #[test]
    fn seed_eq2_gives_no_meaningful_distance_for_real_boxes() {
        // Real boxes: a KITTI pedestrian at 8.6 m (98 × 165 px), a car at 69 m (30 × 33 px), the
        // exit sign at 2 m (256 × 169 px), a person filling a phone frame at 1 m (600 × 1400 px).
        for (w, h, true_m) in [
            (98.3, 164.9, 8.6),
            (30.3, 32.9, 69.4),
            (256.2, 168.5, 2.0),
            (600.0, 1400.0, 1.0),
        ] {
            let inches = seed_eq2_inches(w, h);
            let metres = inches * 0.0254;
            assert!(inches < 2e-4, "{inches} in");
            // Off by a factor of 10⁵ or more, in either unit.
            assert!(true_m / metres > 1e5, "{w}×{h}: {metres} m vs {true_m} m");
        }
        // Even a one-pixel box reads 0.0031 in.
        assert!((seed_eq2_inches(1.0, 1.0) - 0.003_13).abs() < 1e-5);
        // And it does not scale with the camera: the same object at twice the resolution (twice
        // the pixels) reads about half the "distance", though nothing moved.
        let ratio = seed_eq2_inches(98.3, 164.9) / seed_eq2_inches(196.6, 329.8);
        assert!((ratio - 2.0).abs() < 0.01);
    }

    #[test]
    fn lens_equation_and_hyperfocal_distance() {
        let lens = Lens::PHONE;
        assert!(
            (lens.hyperfocal_m() - 2.967).abs() < 1e-3,
            "{}",
            lens.hyperfocal_m()
        );
        // From 5 m to 2 m the lens moves 4.8 µm; from 20 cm to 10 cm, 85 µm: why far focus says little.
        let at = |d| lens.image_distance_mm(d).unwrap();
        assert!(((at(2.0) - at(5.0)) * 1000.0 - 4.8).abs() < 0.1);
        assert!(((at(0.1) - at(0.2)) * 1000.0 - 85.5).abs() < 1.0);
        assert!(lens.image_distance_mm(0.004).is_none());
    }

    #[test]
    fn uncertainty_grows_as_the_square_of_the_distance() {
        let lens = Lens::PHONE;
        let near = estimate_from_focus(&reading(1.0), &lens).unwrap();
        assert_eq!((near.distance_m, near.method), (1.0, Method::Optical));
        assert!((near.sigma_m - 1.0 / (lens.hyperfocal_m() * 3f64.sqrt())).abs() < 1e-3);
        let far = estimate_from_focus(&reading(4.0), &lens).unwrap();
        assert!((far.sigma_m / near.sigma_m - 16.0).abs() < 0.1);
        // At the hyperfocal distance the cue is worth little, towards infinity nothing.
        let h = estimate_from_focus(&reading(lens.hyperfocal_m()), &lens).unwrap();
        assert!(h.sigma_m / h.distance_m > 0.5);
        let fused = crate::fuse::fuse(&[
            h,
            crate::methods::Estimate {
                distance_m: 2.0,
                sigma_m: 0.1,
                method: Method::Pinhole,
                size_prior_share: 0.0,
            },
        ])
        .unwrap();
        assert!(
            (fused.distance_m - 2.0).abs() < 0.01,
            "{}",
            fused.distance_m
        );
    }

    #[test]
    fn unsupported_and_bad_readings() {
        let lens = Lens::PHONE;
        let none = FocusReading::default();
        assert_eq!(
            estimate_from_focus(&none, &lens),
            Err(NotApplicable::Unsupported)
        );
        for bad in [0.0, -1.0, f64::NAN, 0.05, 2000.0] {
            assert_eq!(
                estimate_from_focus(&reading(bad), &lens),
                Err(NotApplicable::InvalidInput),
                "{bad}"
            );
        }
        assert_eq!(
            estimate_from_focus(&reading(100.0), &lens),
            Err(NotApplicable::BeyondRange)
        );
        // No capabilities: the value alone is used.
        let bare = FocusReading {
            focus_distance_m: Some(0.5),
            ..FocusReading::default()
        };
        assert!(estimate_from_focus(&bare, &lens).is_ok());
    }
}

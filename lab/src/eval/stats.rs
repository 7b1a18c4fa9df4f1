//! Accuracy statistics per distance band, as the seeds report them: for each band, how many
//! estimates, the mean and SD of the signed error (% of the truth), the median absolute error
//! (%) with its 95 % bootstrap interval, and the mean and SD of the estimates themselves (metres,
//! seed 002's Table 1).

use serde::Serialize;

use crate::eval::resample::median_ci95;

/// A half-open distance band `[lo_m, hi_m)` (metres).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Band {
    /// Lower bound, included (metres).
    pub lo_m: f64,
    /// Upper bound, excluded (metres).
    pub hi_m: f64,
}

impl Band {
    /// The band `[lo_m, hi_m)` (metres).
    #[must_use]
    pub const fn new(lo_m: f64, hi_m: f64) -> Self {
        Self { lo_m, hi_m }
    }

    /// True when `distance_m` lies in the band.
    #[must_use]
    pub fn contains(&self, distance_m: f64) -> bool {
        (self.lo_m..self.hi_m).contains(&distance_m)
    }

    /// Its label, `"lo–hi m"` in whole metres.
    #[must_use]
    pub fn label(&self) -> String {
        format!("{}-{} m", self.lo_m, self.hi_m)
    }
}

/// The bands of issue 4's KITTI baselines (metres).
pub const KITTI_BANDS: [Band; 4] = [
    Band::new(0.0, 10.0),
    Band::new(10.0, 20.0),
    Band::new(20.0, 30.0),
    Band::new(30.0, 50.0),
];

/// One estimate against its truth (metres); `estimate_m` is `None` when the method gave none.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// The true distance (metres).
    pub truth_m: f64,
    /// The estimate (metres), if any.
    pub estimate_m: Option<f64>,
    /// The SD the method gave its estimate (metres), if any.
    pub sigma_m: Option<f64>,
}

/// The statistics of one band.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BandStats {
    /// The band's label.
    pub band: String,
    /// Samples whose truth lies in the band.
    pub objects: usize,
    /// Of those, how many had an estimate.
    pub n: usize,
    /// Mean estimate (metres).
    pub mean_m: Option<f64>,
    /// SD of the estimates (metres).
    pub sd_m: Option<f64>,
    /// Mean signed error (% of the truth).
    pub mean_pct: Option<f64>,
    /// SD of the signed error (% of the truth).
    pub sd_pct: Option<f64>,
    /// Median absolute error (% of the truth).
    pub median_abs_pct: Option<f64>,
    /// 95 % bootstrap interval of that median, `[lo, hi]` (% of the truth).
    pub median_abs_pct_ci95: Option<[f64; 2]>,
    /// Share of the estimates with an SD whose truth lies within 2 SD of them (0–1): 0.95 for
    /// an honest, normal uncertainty; less when the method claims to know better than it does.
    pub within_2_sigma: Option<f64>,
}

/// Mean and population SD of `values`, or `None` for none.
fn mean_sd(values: &[f64]) -> Option<(f64, f64)> {
    if values.is_empty() {
        return None;
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    Some((mean, var.sqrt()))
}

/// The median of `values` (sorted in place), or `None` for none.
#[must_use]
pub fn median(values: &mut [f64]) -> Option<f64> {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(values[n / 2]),
        _ => Some((values[n / 2 - 1] + values[n / 2]) / 2.0),
    }
}

/// The statistics of the samples whose truth lies in `band`.
#[must_use]
pub fn band_stats(samples: &[Sample], band: &Band) -> BandStats {
    let inside: Vec<&Sample> = samples
        .iter()
        .filter(|s| band.contains(s.truth_m))
        .collect();
    let pairs: Vec<(f64, f64)> = inside
        .iter()
        .filter_map(|s| s.estimate_m.map(|e| (s.truth_m, e)))
        .collect();
    let estimates: Vec<f64> = pairs.iter().map(|(_, e)| *e).collect();
    let errors: Vec<f64> = pairs.iter().map(|(t, e)| 100.0 * (e - t) / t).collect();
    let mut abs: Vec<f64> = errors.iter().map(|e| e.abs()).collect();
    let (mut with_sigma, mut covered) = (0, 0);
    for s in &inside {
        if let (Some(e), Some(sigma)) = (s.estimate_m, s.sigma_m) {
            with_sigma += 1;
            covered += usize::from((e - s.truth_m).abs() <= 2.0 * sigma);
        }
    }
    let by_estimate = mean_sd(&estimates);
    let by_error = mean_sd(&errors);
    BandStats {
        band: band.label(),
        objects: inside.len(),
        n: pairs.len(),
        mean_m: by_estimate.map(|m| m.0),
        sd_m: by_estimate.map(|m| m.1),
        mean_pct: by_error.map(|m| m.0),
        sd_pct: by_error.map(|m| m.1),
        median_abs_pct_ci95: median_ci95(&abs),
        median_abs_pct: median(&mut abs),
        within_2_sigma: (with_sigma > 0).then(|| covered as f64 / with_sigma as f64),
    }
}

/// [`band_stats`] for each band.
#[must_use]
pub fn band_table(samples: &[Sample], bands: &[Band]) -> Vec<BandStats> {
    bands.iter().map(|b| band_stats(samples, b)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_of_a_band() {
        let s = |truth_m, estimate_m, sigma_m| Sample {
            truth_m,
            estimate_m,
            sigma_m,
        };
        let samples = [
            s(5.0, Some(5.5), Some(0.2)),
            s(8.0, Some(7.6), Some(0.3)),
            s(9.0, None, None),
            s(12.0, Some(12.0), None),
        ];
        let near = band_stats(&samples, &KITTI_BANDS[0]);
        assert_eq!((near.objects, near.n), (3, 2));
        // Errors +10 % and −5 %: mean 2.5, SD 7.5, median |e| 7.5.
        assert!((near.mean_pct.unwrap() - 2.5).abs() < 1e-9);
        assert!((near.sd_pct.unwrap() - 7.5).abs() < 1e-9);
        assert!((near.median_abs_pct.unwrap() - 7.5).abs() < 1e-9);
        let ci = near.median_abs_pct_ci95.unwrap();
        assert!(
            ci[0] >= 5.0 - 1e-9 && ci[1] <= 10.0 + 1e-9 && ci[0] < ci[1],
            "{ci:?}"
        );
        assert!((near.mean_m.unwrap() - 6.55).abs() < 1e-9);
        // 0.5 m off at σ 0.2 is outside 2σ; 0.4 m off at σ 0.3 inside.
        assert_eq!(near.within_2_sigma, Some(0.5));
        assert_eq!(band_stats(&samples, &KITTI_BANDS[1]).within_2_sigma, None);
        let far = band_table(&samples, &KITTI_BANDS)[3].clone();
        assert_eq!((far.objects, far.n, far.median_abs_pct), (0, 0, None));
        assert_eq!(KITTI_BANDS[1].label(), "10-20 m");
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), Some(2.0));
    }
}

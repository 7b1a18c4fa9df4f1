//! Robust statistics shared by the calibration flows: median / MAD outlier rejection, mean and
//! standard deviation of what remains.

use crate::heapsort::sort_by_key_f64;

/// Scale from the median absolute deviation to the SD of a normal distribution.
const MAD_TO_SD: f64 = 1.4826;
/// Values farther than this many robust SDs from the median are outliers.
const OUTLIER_SDS: f64 = 3.0;

/// The median of `values` (`None` when empty). NaNs must have been rejected by the caller.
pub fn median(values: &[f64]) -> Option<f64> {
    let mut sorted = values.to_vec();
    sort_by_key_f64(&mut sorted, |&v| v);
    let n = sorted.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(sorted[n / 2]),
        _ => Some(0.5 * (sorted[n / 2 - 1] + sorted[n / 2])),
    }
}

/// Which of `values` are inliers: within 3 robust SDs (`1.4826 × MAD`) of the median, the SD
/// floored at `min_sd` so that identical values are not all rejected over rounding. With fewer
/// than three values nothing can be called an outlier and all are kept.
pub fn inliers(values: &[f64], min_sd: f64) -> Vec<bool> {
    if values.len() < 3 {
        return vec![true; values.len()];
    }
    let Some(mid) = median(values) else {
        return Vec::new();
    };
    let deviations: Vec<f64> = values.iter().map(|v| (v - mid).abs()).collect();
    let sd = median(&deviations).map_or(min_sd, |mad| (MAD_TO_SD * mad).max(min_sd));
    values
        .iter()
        .map(|v| (v - mid).abs() <= OUTLIER_SDS * sd)
        .collect()
}

/// Mean and sample standard deviation (`n − 1`; 0 for a single value) of `values`.
pub fn mean_sd(values: &[f64]) -> Option<(f64, f64)> {
    let n = values.len();
    if n == 0 {
        return None;
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    if n == 1 {
        return Some((mean, 0.0));
    }
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    Some((mean, var.sqrt()))
}

/// The items of `values` whose flag in `used` is set.
pub fn keep<T: Copy>(values: &[T], used: &[bool]) -> Vec<T> {
    values
        .iter()
        .zip(used)
        .filter_map(|(v, &u)| u.then_some(*v))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_mad_rejects_the_odd_one_out() {
        assert_eq!(median(&[]), None);
        assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), Some(2.5));
        let values = [1000.0, 1010.0, 990.0, 1005.0, 1300.0];
        assert_eq!(inliers(&values, 1.0), [true, true, true, true, false]);
        // Identical values: the floor keeps them all.
        assert_eq!(inliers(&[5.0; 4], 1e-9), [true; 4]);
        assert_eq!(inliers(&[1.0, 100.0], 1e-9), [true, true]);
        let (m, sd) = mean_sd(&[1.0, 2.0, 3.0]).unwrap();
        assert!((m - 2.0).abs() < 1e-12 && (sd - 1.0).abs() < 1e-12);
        assert_eq!(mean_sd(&[7.0]), Some((7.0, 0.0)));
        assert_eq!(mean_sd(&[]), None);
    }
}

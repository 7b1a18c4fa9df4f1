//! Fusion of the estimates of one obstacle: inverse-variance weighting, with the uncertainty
//! widened when the methods disagree more than their uncertainties allow, and not narrowed by
//! what the methods have in common: the error of a shared class size prior (pinhole and DisNet
//! both assume the class's mean size) is counted once.
//!
//! On the KITTI truth boxes the fused SD without that shared term was too small — the median
//! |error|/σ was 0.77 where a calibrated SD gives 0.67, and only 87 % of the errors were within
//! 2σ (0.95 expected); on the detector's boxes 0.95 and 78 %.

use crate::methods::{Estimate, Method};

/// Smallest SD used as a weight (metres): keeps a method claiming zero uncertainty from
/// silencing every other.
const MIN_SIGMA_M: f64 = 0.01;

/// The inverse-variance weighted mean of `estimates` (metres), or `None` for none.
///
/// With weights `wᵢ = 1/σᵢ²` and `W = Σwᵢ`, the mean is `Σwᵢdᵢ/W` and its variance
/// `[Σwᵢ²(σᵢ² − pᵢ²) + (Σwᵢpᵢ)²]/W²`, where `pᵢ = dᵢ·sᵢ` is the part of `σᵢ` owed to a class size
/// prior (`sᵢ` = [`Estimate::size_prior_share`]): those parts are one error, fully correlated,
/// and without them this is the textbook `1/W`. The SD is then multiplied by `√χ²ᵣ` (the
/// reduced chi-square of the estimates about the mean) when that exceeds 1, so that two
/// confident but contradicting methods give a wide, honest uncertainty instead of a narrow
/// wrong one. The result's own share is `Σwᵢpᵢ/(W·d)`. A single estimate comes back unchanged
/// except for its method, which is always [`Method::Fused`].
#[must_use]
pub fn fuse(estimates: &[Estimate]) -> Option<Estimate> {
    let usable = || {
        estimates
            .iter()
            .filter(|e| e.distance_m.is_finite() && e.distance_m > 0.0 && e.sigma_m.is_finite())
    };
    if let (Some(only), None) = (usable().next(), usable().nth(1)) {
        return Some(Estimate {
            method: Method::Fused,
            ..*only
        });
    }
    let weight = |e: &Estimate| 1.0 / e.sigma_m.max(MIN_SIGMA_M).powi(2);
    let total: f64 = usable().map(weight).sum();
    if total <= 0.0 {
        return None;
    }
    let mean = usable().map(|e| weight(e) * e.distance_m).sum::<f64>() / total;
    let n = usable().count();
    let chi2 = usable()
        .map(|e| weight(e) * (e.distance_m - mean).powi(2))
        .sum::<f64>();
    let prior_part = |e: &Estimate| e.distance_m * e.size_prior_share;
    let independent: f64 = usable()
        .map(|e| weight(e).powi(2) * (e.sigma_m.powi(2) - prior_part(e).powi(2)).max(0.0))
        .sum();
    let shared = usable().map(|e| weight(e) * prior_part(e)).sum::<f64>();
    let variance = (independent + shared.powi(2)) / total.powi(2);
    let sigma = variance.sqrt() * (chi2 / (n - 1) as f64).sqrt().max(1.0);
    Some(Estimate {
        distance_m: mean,
        sigma_m: sigma,
        method: Method::Fused,
        size_prior_share: (shared / (total * mean)).max(0.0),
    })
}

/// True when two of `estimates` differ by more than three of their combined SDs: the methods
/// contradict each other, and the fused value (whose SD is widened) deserves caution.
#[must_use]
pub fn methods_disagree(estimates: &[Estimate]) -> bool {
    estimates.iter().enumerate().any(|(i, a)| {
        estimates[i + 1..].iter().any(|b| {
            let sigma = a.sigma_m.hypot(b.sigma_m).max(MIN_SIGMA_M);
            (a.distance_m - b.distance_m).abs() > 3.0 * sigma
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn e(distance_m: f64, sigma_m: f64, method: Method) -> Estimate {
        Estimate {
            distance_m,
            sigma_m,
            method,
            size_prior_share: 0.0,
        }
    }

    #[test]
    fn a_shared_size_prior_is_counted_once() {
        // Pinhole and DisNet each ±10 %, all of it from the class's size spread: the same error
        // twice, so together they know no more than either; an independent tilt estimate does
        // narrow the fusion.
        let prior = |method| e(10.0, 1.0, method).sharing_size_prior(0.1);
        let both = fuse(&[prior(Method::Pinhole), prior(Method::Disnet)]).unwrap();
        assert!((both.sigma_m - 1.0).abs() < 1e-12, "{}", both.sigma_m);
        assert!((both.size_prior_share - 0.1).abs() < 1e-12);
        let three = fuse(&[
            prior(Method::Pinhole),
            prior(Method::Disnet),
            e(10.0, 1.0, Method::Tilt),
        ])
        .unwrap();
        // Weights 1, 1, 1: variance (1 + 2²)/3² = 5/9, against 1/3 if all were independent.
        assert!((three.sigma_m - (5.0f64 / 9.0).sqrt()).abs() < 1e-12);
        // Half of each SD's variance from the prior: σ² = (2·0.5 + 2²·0.5)/4 = 0.75.
        let half = |method| e(10.0, 1.0, method).sharing_size_prior(0.5f64.sqrt() / 10.0);
        let partly = fuse(&[half(Method::Pinhole), half(Method::Disnet)]).unwrap();
        assert!((partly.sigma_m - 0.75f64.sqrt()).abs() < 1e-12);
        // Nonsense in gives no share, not a panic.
        for bad in [f64::NAN, -0.1, f64::INFINITY] {
            assert_eq!(
                e(10.0, 1.0, Method::Pinhole)
                    .sharing_size_prior(bad)
                    .size_prior_share,
                0.0
            );
        }
        assert_eq!(
            e(0.0, 1.0, Method::Pinhole)
                .sharing_size_prior(0.1)
                .size_prior_share,
            0.0
        );
        // A share is at most the whole relative SD.
        assert!(
            (e(10.0, 1.0, Method::Pinhole)
                .sharing_size_prior(0.5)
                .size_prior_share
                - 0.1)
                .abs()
                < 1e-12
        );
    }

    #[test]
    fn weights_by_inverse_variance() {
        let f = fuse(&[e(2.0, 0.1, Method::Tilt), e(2.2, 0.2, Method::Pinhole)]).unwrap();
        // Weights 100 and 25: (200 + 55) / 125 = 2.04; σ = 1/√125 ≈ 0.0894.
        assert!((f.distance_m - 2.04).abs() < 1e-12);
        assert!((f.sigma_m - 125f64.sqrt().recip()).abs() < 1e-12);
        assert_eq!(f.method, Method::Fused);
    }

    #[test]
    fn an_unreliable_method_barely_moves_the_result() {
        // Tilt at 8 m from 1.4 m: σ ≈ 0.8 m; pinhole σ 0.2 m.
        let f = fuse(&[e(9.0, 0.8, Method::Tilt), e(8.0, 0.2, Method::Pinhole)]).unwrap();
        assert!((f.distance_m - 8.0).abs() < 0.1, "{}", f.distance_m);
    }

    #[test]
    fn disagreement_widens_the_uncertainty() {
        let f = fuse(&[e(2.0, 0.05, Method::Tilt), e(4.0, 0.05, Method::Pinhole)]).unwrap();
        assert!((f.distance_m - 3.0).abs() < 1e-12);
        assert!(f.sigma_m > 0.9, "{}", f.sigma_m);
    }

    #[test]
    fn contradicting_methods_are_flagged() {
        let agree = [e(2.0, 0.1, Method::Tilt), e(2.2, 0.1, Method::Pinhole)];
        assert!(!methods_disagree(&agree));
        let contradict = [e(2.0, 0.1, Method::Tilt), e(3.0, 0.1, Method::Pinhole)];
        assert!(methods_disagree(&contradict));
        assert!(!methods_disagree(&contradict[..1]));
    }

    #[test]
    fn empty_and_bad_inputs() {
        assert!(fuse(&[]).is_none());
        assert!(fuse(&[e(f64::NAN, 0.1, Method::Tilt)]).is_none());
        let one = fuse(&[
            e(3.0, 0.0, Method::Rule57),
            e(f64::INFINITY, 0.1, Method::Tilt),
        ])
        .unwrap();
        assert_eq!((one.distance_m, one.sigma_m), (3.0, 0.0));
    }
}

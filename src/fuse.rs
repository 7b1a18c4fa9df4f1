//! Fusion of the estimates of one obstacle: inverse-variance weighting, with the uncertainty
//! widened when the methods disagree more than their uncertainties allow.

use crate::methods::{Estimate, Method};

/// Smallest SD used as a weight (metres): keeps a method claiming zero uncertainty from
/// silencing every other.
const MIN_SIGMA_M: f64 = 0.01;

/// The inverse-variance weighted mean of `estimates` (metres), or `None` for none.
///
/// `σ = 1/√(Σ 1/σᵢ²)`, multiplied by `√χ²ᵣ` (the reduced chi-square of the estimates about
/// the mean) when that exceeds 1, so that two confident but contradicting methods give a wide,
/// honest uncertainty instead of a narrow wrong one. A single estimate comes back unchanged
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
    let sigma = total.sqrt().recip() * (chi2 / (n - 1) as f64).sqrt().max(1.0);
    Some(Estimate {
        distance_m: mean,
        sigma_m: sigma,
        method: Method::Fused,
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
        }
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

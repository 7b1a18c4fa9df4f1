//! Class size priors: the real height, width and breadth of each object class with their spread,
//! for the methods that need a known size (pinhole, Rule of 57, DisNet's `Ch, Cw, Cb`).
//!
//! Keys are the class labels of the data sets and the detector: KITTI's (`Car`, `Van`, `Truck`,
//! `Pedestrian`, `Person_sitting`, `Cyclist`, `Tram`) and the 23 classes of MediaPipe's
//! OpenImages-v4 SSD (`Person`, `Bicycle`, `Chair`, `Table`, `Dog`, …), plus the exit sign of
//! `exit_sign_iphone8/`. Look-ups ignore case and treat `_`, `-` and spaces alike.
//!
//! Axes: **height** is vertical; **width** is the object's side-to-side extent as usually seen
//! (a car's or a person's shoulder width, a sign's long side); **breadth** is its front-to-back
//! extent (a car's length).
//!
//! Sources — none of them the KITTI labels the evaluations score (issue 12: a prior fitted to
//! the objects it is scored on flatters it):
//! - **Cars**: the average passenger car built in Europe measured 1.48 m high, 1.71 m wide and
//!   4.16 m long in 2000, and 1.55 × 1.81 × 4.36 m in 2022 (Inovev, reported by Die Welt /
//!   SP-X, April 2023, "Jedes Jahr ein Zentimeter mehr"). The cars on a street are about 12
//!   years old on average (ACEA, EU fleet), so the prior is the average of those built
//!   2000–2022: 1.52 × 1.76 × 4.26 m; its spread covers small hatchbacks (1.40 m) to SUVs
//!   (1.70 m high).
//! - **Vans, trucks, trams**: Directive 96/53/EC's limits on EU roads (4.0 m high, 2.55 m wide;
//!   trucks 12 m long) and typical vehicles under them: a panel van (VW Transporter, Mercedes
//!   Sprinter: 1.9–2.7 m high, about 2 m wide, 5–6 m long); a city tram 3.4–3.6 m high,
//!   2.3–2.65 m wide.
//! - **People**: 1.70 ± 0.10 m (issue 4; seed 002 used 175 × 55 × 30 cm), the mean of European
//!   adult men and women (NCD-RisC, "A century of trends in adult human height", eLife 2016:
//!   about 1.78 and 1.65 m for those born since 1970) with shoes, and the spread of the two
//!   together, children and the elderly. A KITTI `Pedestrian` is a person; a `Cyclist` a person
//!   on a bicycle (a saddle about 0.1 m higher than a standing person's hips: 1.75 m); a
//!   `Person_sitting` a seated adult (sitting height about 0.90 m over a 0.45 m seat).
//! - Furniture follows the usual standards (a table top at 0.72–0.76 m); the rest are typical
//!   sizes with a generous spread.

use serde::{Deserialize, Serialize};

/// One class's real size (metres) with one standard deviation of each side (metres).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SizePrior {
    /// Mean height (metres).
    pub height_m: f64,
    /// SD of the height over the class (metres).
    pub height_sigma_m: f64,
    /// Mean width, side to side (metres).
    pub width_m: f64,
    /// SD of the width (metres).
    pub width_sigma_m: f64,
    /// Mean breadth, front to back (metres).
    pub breadth_m: f64,
    /// SD of the breadth (metres).
    pub breadth_sigma_m: f64,
}

/// Shorthand for the table: `(height, σ), (width, σ), (breadth, σ)` in metres.
const fn prior(h: (f64, f64), w: (f64, f64), b: (f64, f64)) -> SizePrior {
    SizePrior {
        height_m: h.0,
        height_sigma_m: h.1,
        width_m: w.0,
        width_sigma_m: w.1,
        breadth_m: b.0,
        breadth_sigma_m: b.1,
    }
}

/// The built-in table: class label → size prior (metres).
pub const BUILT_IN: &[(&str, SizePrior)] = &[
    // KITTI's classes, from the sources above (not from KITTI's labels).
    ("Car", prior((1.52, 0.12), (1.76, 0.10), (4.26, 0.45))),
    ("Van", prior((2.20, 0.30), (1.95, 0.12), (5.30, 0.60))),
    ("Truck", prior((3.30, 0.50), (2.50, 0.10), (9.00, 3.00))),
    ("Tram", prior((3.50, 0.15), (2.50, 0.15), (30.0, 10.0))),
    (
        "Pedestrian",
        prior((1.70, 0.10), (0.55, 0.08), (0.30, 0.06)),
    ),
    (
        "Person_sitting",
        prior((1.35, 0.10), (0.55, 0.08), (0.80, 0.20)),
    ),
    ("Cyclist", prior((1.75, 0.10), (0.60, 0.10), (1.75, 0.12))),
    // MediaPipe OpenImages-v4 SSD classes.
    ("Person", prior((1.70, 0.10), (0.55, 0.08), (0.30, 0.06))),
    ("Bicycle", prior((1.05, 0.10), (0.60, 0.10), (1.75, 0.12))),
    (
        "Stationary bicycle",
        prior((1.20, 0.15), (0.60, 0.10), (1.20, 0.20)),
    ),
    ("Vehicle", prior((1.80, 0.60), (1.90, 0.40), (5.00, 2.50))),
    ("Chair", prior((0.90, 0.10), (0.50, 0.08), (0.55, 0.08))),
    ("Table", prior((0.74, 0.04), (1.20, 0.40), (0.80, 0.20))),
    ("Desk", prior((0.74, 0.03), (1.40, 0.30), (0.70, 0.10))),
    ("Dog", prior((0.55, 0.20), (0.30, 0.10), (0.80, 0.25))),
    ("Cat", prior((0.30, 0.05), (0.15, 0.04), (0.45, 0.08))),
    ("Cattle", prior((1.45, 0.15), (0.70, 0.15), (2.40, 0.30))),
    ("Box", prior((0.40, 0.25), (0.45, 0.25), (0.40, 0.25))),
    ("Bottle", prior((0.25, 0.07), (0.07, 0.02), (0.07, 0.02))),
    ("Mug", prior((0.095, 0.01), (0.11, 0.02), (0.08, 0.01))),
    (
        "Coffee cup",
        prior((0.11, 0.03), (0.08, 0.01), (0.08, 0.01)),
    ),
    ("Laptop", prior((0.24, 0.03), (0.34, 0.04), (0.24, 0.03))),
    (
        "Computer monitor",
        prior((0.40, 0.08), (0.55, 0.12), (0.20, 0.05)),
    ),
    (
        "Computer mouse",
        prior((0.04, 0.01), (0.06, 0.01), (0.11, 0.01)),
    ),
    ("Book", prior((0.24, 0.04), (0.17, 0.03), (0.03, 0.015))),
    ("Camera", prior((0.08, 0.02), (0.12, 0.03), (0.07, 0.03))),
    ("Boot", prior((0.30, 0.08), (0.11, 0.02), (0.28, 0.03))),
    (
        "High heels",
        prior((0.12, 0.03), (0.08, 0.01), (0.24, 0.02)),
    ),
    ("Footwear", prior((0.12, 0.04), (0.10, 0.02), (0.27, 0.03))),
    // The exit sign of exit_sign_iphone8/ (0.335 × 0.195 m as given with the set).
    (
        "Exit sign",
        prior((0.195, 0.005), (0.335, 0.005), (0.06, 0.03)),
    ),
];

/// True when two labels name the same class: case-insensitive, `_`, `-` and space alike.
fn same_label(a: &str, b: &str) -> bool {
    let norm = |c: char| match c {
        '_' | '-' => ' ',
        c => c.to_ascii_lowercase(),
    };
    a.chars().map(norm).eq(b.chars().map(norm))
}

/// The built-in prior of class `label`, or `None` for a class without one (KITTI's `Misc`,
/// the detector's `???`).
#[must_use]
pub fn built_in(label: &str) -> Option<SizePrior> {
    BUILT_IN
        .iter()
        .find(|(name, _)| same_label(name, label))
        .map(|(_, p)| *p)
}

/// An editable table of size priors (settings): the built-in one, with user entries taking
/// precedence.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SizeTable {
    /// User entries: class label → prior, searched before the built-in table.
    pub overrides: Vec<(String, SizePrior)>,
}

/// The built-in class sizes with no user changes, for what has no settings (the data sets'
/// evaluations).
pub static BUILT_IN_SIZES: SizeTable = SizeTable {
    overrides: Vec::new(),
};

impl SizeTable {
    /// The prior of class `label`: a user entry if there is one, else the built-in one.
    #[must_use]
    pub fn get(&self, label: &str) -> Option<SizePrior> {
        self.overrides
            .iter()
            .find(|(name, _)| same_label(name, label))
            .map(|(_, p)| *p)
            .or_else(|| built_in(label))
    }

    /// Checks every user entry: sizes finite and in 0.01–30 m, SDs finite, non-negative and
    /// below the size.
    ///
    /// # Errors
    /// [`crate::SightlineError::InvalidConfig`] naming the first bad entry.
    pub fn validate(&self) -> Result<(), crate::SightlineError> {
        for (label, p) in &self.overrides {
            let sides = [
                (p.height_m, p.height_sigma_m),
                (p.width_m, p.width_sigma_m),
                (p.breadth_m, p.breadth_sigma_m),
            ];
            let ok = sides.iter().all(|&(size, sigma)| {
                size.is_finite()
                    && (0.01..=30.0).contains(&size)
                    && sigma.is_finite()
                    && (0.0..size).contains(&sigma)
            });
            if !ok {
                return Err(crate::SightlineError::config(
                    "size_priors",
                    label,
                    "sizes of 0.01–30 m with SDs from 0 up to the size",
                ));
            }
        }
        Ok(())
    }

    /// Sets the prior of class `label`, replacing an earlier user entry for it.
    pub fn set(&mut self, label: &str, prior: SizePrior) {
        self.overrides.retain(|(name, _)| !same_label(name, label));
        self.overrides.push((label.to_string(), prior));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn user_entries_are_validated() {
        let mut t = SizeTable::default();
        assert!(t.validate().is_ok());
        t.set("Person", prior((1.2, 0.1), (0.4, 0.1), (0.3, 0.1)));
        assert!(t.validate().is_ok());
        assert_eq!(t.get("person").map(|p| p.height_m), Some(1.2));
        t.set("Chair", prior((f64::NAN, 0.1), (0.4, 0.1), (0.3, 0.1)));
        assert!(t.validate().is_err());
        t.set("Chair", prior((0.9, 2.0), (0.4, 0.1), (0.3, 0.1)));
        assert!(t.validate().is_err());
    }

    #[test]
    fn every_dataset_and_detector_class_has_a_prior() {
        let kitti = [
            "Car",
            "Van",
            "Truck",
            "Pedestrian",
            "Person_sitting",
            "Cyclist",
            "Tram",
        ];
        // MediaPipe's OpenImages-v4 label map, less its "???" background.
        let ssd = &crate::detect::ssd::LABELS[1..];
        for label in kitti.iter().chain(ssd) {
            let p = built_in(label).unwrap_or_else(|| panic!("{label}"));
            for (v, s) in [
                (p.height_m, p.height_sigma_m),
                (p.width_m, p.width_sigma_m),
                (p.breadth_m, p.breadth_sigma_m),
            ] {
                assert!(v > 0.0 && s > 0.0 && s < v, "{label}");
            }
        }
        assert!(built_in("Misc").is_none() && built_in("???").is_none());
    }

    #[test]
    fn person_is_1_70_m_and_labels_match_loosely() {
        let p = built_in("person").unwrap();
        assert_eq!((p.height_m, p.height_sigma_m), (1.70, 0.10));
        assert_eq!(built_in("PERSON SITTING"), built_in("Person_sitting"));
        assert_eq!(built_in("computer-monitor"), built_in("Computer monitor"));
    }

    #[test]
    fn user_entries_take_precedence() {
        let mut table = SizeTable::default();
        assert_eq!(table.get("Chair"), built_in("Chair"));
        let tall = prior((1.10, 0.05), (0.5, 0.05), (0.5, 0.05));
        table.set("chair", tall);
        table.set("Chair", tall);
        assert_eq!(table.overrides.len(), 1);
        assert_eq!(table.get("CHAIR"), Some(tall));
        assert_eq!(table.get("Door"), None);
    }
}

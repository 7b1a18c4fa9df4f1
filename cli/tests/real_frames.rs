//! Real KITTI frames through the app's own pipeline (`sightline eval kitti --through app`), one
//! per cause of issue 12's failures: each assertion failed before its fix (the figures before
//! are in the comments) and compares the distance with the truth, the nearest face.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "integration tests fail loudly"
)]

mod run_cli;
#[path = "../../tests/shared_data/mod.rs"]
mod shared_data;

use run_cli::sightline;

/// What the app reported for one labelled object.
struct Reported {
    truth_m: f64,
    distance_m: Option<f64>,
    label: Option<String>,
}

impl Reported {
    /// The signed error (fraction of the truth), failing when nothing was reported.
    fn error(&self, what: &str) -> f64 {
        let d = self
            .distance_m
            .unwrap_or_else(|| panic!("{what}: nothing reported at its bearing"));
        (d - self.truth_m) / self.truth_m
    }
}

/// Runs the frames through the app once; returns a look-up of (frame, object index).
fn through_app(frames: &[&str]) -> impl Fn(&str, u64) -> Reported {
    let dir = std::env::temp_dir().join(format!("sightline-real-frames-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("app.csv");
    let data = shared_data::data_dir();
    let (ok, stdout, stderr) = sightline(&[
        "eval",
        "kitti",
        data.to_str().unwrap(),
        "--through",
        "app",
        "--frames",
        &frames.join(","),
        "--per-object",
        csv.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    let json: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let objects = json["objects"].as_array().unwrap().clone();
    move |frame: &str, index: u64| {
        let o = objects
            .iter()
            .find(|o| o["frame"] == frame && o["obj_index"] == index)
            .unwrap_or_else(|| panic!("{frame}/{index} is not a usable object in view"));
        Reported {
            truth_m: o["truth_m"].as_f64().unwrap(),
            distance_m: o["distance_m"].as_f64(),
            label: o["label"].as_str().map(str::to_owned),
        }
    }
}

#[test]
fn real_frames_through_the_app() {
    let at = through_app(&["000000", "000008", "000015", "000048", "000076", "000079"]);

    // A car standing in the band the floor is learnt from, its foot below the frame (6.0 m to
    // its nearest point, out of view): its colours were learnt as floor and a "foot" found on
    // its body, 10.2 m (+71 %). The learned detector's box keeps the floor model off it, and
    // nothing farther than its bottom row's bound can show through it.
    let car = at("000008", 1);
    let e = car.error("the car in the floor band");
    assert!((-0.05..0.25).contains(&e), "{e:+.2} of {}", car.truth_m);

    // A car 9.0 m ahead: 11.5 m (+27 %) before; the learned detector's tracks were dropped
    // between its runs and its boxes never fused.
    let e = at("000079", 3).error("the car ahead");
    assert!(e.abs() < 0.10, "{e:+.2}");

    // Pedestrians: this model never scores a KITTI pedestrian 0.6 or more, so none was ever
    // named; one at 16.7 m read 9.0 m (−46 %), one at 24 m was never reported.
    let walker = at("000048", 1);
    let e = walker.error("the pedestrian at 16.7 m");
    assert!(e.abs() < 0.15, "{e:+.2}");
    assert_eq!(walker.label.as_deref(), Some("Person"));
    let far = at("000015", 3);
    assert!(far.error("the pedestrian at 24 m").abs() < 0.15);
    assert_eq!(far.label.as_deref(), Some("Person"));
    // Pedestrians the detector scores 0.45-0.50, whose size fits a person: reported but not
    // named while a name took a score of 0.5; named from the detector's own threshold, 0.4.
    for (frame, index, what) in [("000048", 2, "at 16.0 m"), ("000076", 5, "at 17.3 m")] {
        let walker = at(frame, index);
        let e = walker.error(&format!("the pedestrian {what}"));
        assert!(e.abs() < 0.25, "{frame}/{index}: {e:+.2}");
        assert_eq!(walker.label.as_deref(), Some("Person"), "{frame}/{index}");
    }

    // A pedestrian whose two legs the ground detector sees apart, and whose shoes the detector
    // scores higher (0.65, "Footwear") than the person (0.53): the legs were called
    // "Footwear", and the person was reported nowhere across the middle of its box.
    let legs = at("000000", 0);
    assert_eq!(legs.label.as_deref(), Some("Person"));
    // On a kerb 0.18 m above the road under the camera, so the foot's distance reads long.
    let e = legs.error("the pedestrian at 8.3 m");
    assert!(e.abs() < 0.25, "{e:+.2}");
}

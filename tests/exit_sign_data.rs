//! The exit-sign photos (`exit_sign_iphone8/`): pinhole known width reproduces the data set's own
//! sanity figures, and the shipped DisNet stays accurate on the places it was not trained on.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "integration tests fail loudly"
)]

mod shared_data;

use sightline::methods::disnet::DisNet;
use sightline_lab::eval::exit_sign::{parse_photos, summarise, SignPhoto, NOMINAL_M};
use sightline_lab::eval::stats::median;

fn photos() -> Vec<SignPhoto> {
    let path = shared_data::data_dir().join("exit_sign_iphone8/exit_sign_830_gt.csv");
    parse_photos(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn pinhole_reproduces_the_data_readme_medians() {
    // The data README: 0.335·1602/long_side has medians 2.06, 2.95, … 8.59 m for the bins 2…9 m.
    let readme = [2.06, 2.95, 3.82, 4.86, 5.77, 6.67, 7.56, 8.59];
    let photos = photos();
    assert_eq!(photos.len(), 830);
    for (bin, want) in NOMINAL_M.iter().zip(readme) {
        let mut d: Vec<f64> = photos
            .iter()
            .filter(|p| p.nominal_m == *bin)
            .map(|p| p.estimate(None).unwrap().pinhole.unwrap().distance_m)
            .collect();
        let got = median(&mut d).unwrap();
        assert!((got - want).abs() < 0.01, "{bin} m: {got:.3} vs {want}");
    }
}

#[test]
fn shipped_disnet_on_held_out_places() {
    let json =
        std::fs::read_to_string(shared_data::workspace_root().join("models/disnet.json")).unwrap();
    let mut net = DisNet::from_json(&json).unwrap();
    let photos = photos();
    let estimates: Vec<_> = photos
        .iter()
        .map(|p| p.estimate(Some(&mut net)).unwrap())
        .collect();
    let table = summarise(&photos, &estimates, SignPhoto::held_out);
    let disnet = table.iter().find(|t| t.method == "disnet").unwrap();
    for band in &disnet.bands {
        let m = band.median_abs_pct.unwrap();
        eprintln!(
            "{:>4}: n {:>2}, mean {:.2} m, median abs error {m:.1} %",
            band.band,
            band.n,
            band.mean_m.unwrap()
        );
        // Reached 2.0–4.2 % at 2–8 m and 8.7 % at 9 m when the weights were trained on the
        // folds that keep one object's frames together, with the app's class sizes (issue 12;
        // 2.3–5.1 % with the KITTI-fitted sizes and leaking folds). At 9 m the sign is 60 px
        // wide and the new weights read 8 % short.
        let bound = if band.band.starts_with("9") { 9.5 } else { 6.0 };
        assert!(m <= bound, "{}: {m:.1} %", band.band);
    }
    assert_eq!(disnet.bands.iter().map(|b| b.n).sum::<usize>(), 201);
}

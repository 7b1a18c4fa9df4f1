//! The learned detector's model, as `cargo xtask model` unpacked it from its registry package:
//! its label map is the core's `LABELS`, class for class (the page and the tool name each
//! detection by its index in that list).
#![allow(clippy::expect_used, reason = "tests fail loudly")]

use sightline::detect::ssd::LABELS;

#[test]
fn the_models_label_map_is_the_cores_labels() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../web/models/ssd_mobilenetv2_oidv4_labels.txt"
    );
    let text = std::fs::read_to_string(path)
        .expect("the label map (run `cargo xtask model`, as `cargo xtask test` does)");
    let labels: Vec<&str> = text.lines().collect();
    assert_eq!(labels, LABELS);
}

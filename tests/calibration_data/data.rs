//! The real-data folder and its CSV files, shared by the core's and the command-line tool's
//! calibration tests (`#[path]`-included by `cli/tests/calibrate_data.rs`).
//!
//! The folder is `../shared/data` beside the workspace root, or `$SIGHTLINE_DATA`. When it is
//! missing the tests fail with that message: they never skip silently.
#![allow(dead_code, reason = "each including test crate uses a part")]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The real-data folder; panics with a clear message when it is missing.
pub fn data_dir() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let root = manifest
        .ancestors()
        .find(|dir| dir.join("Cargo.lock").is_file())
        .unwrap_or(manifest);
    let dir = std::env::var_os("SIGHTLINE_DATA")
        .map_or_else(|| root.join("../shared/data"), PathBuf::from);
    assert!(
        dir.join("README.md").is_file(),
        "the real-data folder {} is missing: put shared/data beside the repository or set SIGHTLINE_DATA",
        dir.display()
    );
    dir
}

/// The rows of a CSV file as maps from column name to text (no quoted commas in these files).
pub fn csv(relative: &str) -> Vec<BTreeMap<String, String>> {
    let path = data_dir().join(relative);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            header
                .iter()
                .cloned()
                .zip(l.split(',').map(String::from))
                .collect()
        })
        .collect()
}

pub fn num(row: &BTreeMap<String, String>, column: &str) -> f64 {
    row[column]
        .parse()
        .unwrap_or_else(|_| panic!("{column} = {:?}", row[column]))
}

/// The `q`-quantile (0–1) of `values` by the nearest rank.
pub fn quantile(values: &mut [f64], q: f64) -> f64 {
    values.sort_by(f64::total_cmp);
    let rank = ((q * values.len() as f64).ceil() as usize).clamp(1, values.len());
    values[rank - 1]
}

//! The scenario folders, `tests/scenarios/<name>/`: each a recording (frames, orientation
//! samples, settings and the truth of every frame), an `expected.json` with the tolerances of
//! its checks and why, and — where the pipeline is known to fail it — a `known_failure` file
//! holding the diagnosis. Every one runs through the `sightline` binary (`sightline replay DIR
//! --per-frame true`), the path of the CLI, and is checked against its truth (see `check.rs`);
//! the table of scenario → pass / known failure / FAIL with the measured figures is printed.
//!
//! A known failure that passes fails the test too: delete its `known_failure` file.
//!
//! `REGENERATE=1 cargo test -p sightline-cli --test scenarios` rewrites the synthetic folders
//! from their definitions (`scenarios/synthetic.rs`); without it, their expected.json must be
//! what the definitions give (tolerances are derived, never edited by hand).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "integration tests fail loudly"
)]

#[path = "../../tests/common/mod.rs"]
mod common;

#[path = "../../tests/shared_data/mod.rs"]
mod shared_data;

#[path = "scenarios/check.rs"]
mod check;
#[path = "scenarios/kitti.rs"]
mod kitti;
#[path = "scenarios/synthetic.rs"]
mod synthetic;

use std::path::{Path, PathBuf};
use std::process::Command;

use check::{check, Expected, Outcome, Replay, Scenario};
use sightline::record::Recording;

/// The committed scenario folders.
fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/scenarios")
}

/// Runs `sightline replay DIR --per-frame true` (with the learned detector when asked).
fn replay(dir: &Path, detector: bool) -> Result<Replay, String> {
    let mut command = Command::new(env!("CARGO_BIN_EXE_sightline"));
    command.args(["replay", dir.to_str().unwrap(), "--per-frame", "true"]);
    if detector {
        command.args(["--detector", "true"]);
    }
    let out = command.output().unwrap();
    if !out.status.success() {
        return Err(String::from_utf8_lossy(&out.stderr).trim().to_owned());
    }
    serde_json::from_slice(&out.stdout).map_err(|e| e.to_string())
}

/// One row of the table.
struct Row {
    name: String,
    known_failure: Option<String>,
    outcome: Outcome,
}

impl Row {
    fn verdict(&self) -> &'static str {
        match (&self.known_failure, self.outcome.failures.is_empty()) {
            (None, true) => "pass",
            (Some(_), false) => "known_failure",
            (None, false) => "FAIL",
            (Some(_), true) => "FAIL (known failure passes)",
        }
    }

    /// Why it has its verdict, in a line: a known failure's summary (its text up to the first
    /// colon, bracket or full stop) and the first source file it names, or what a pass checked.
    fn reason(&self) -> String {
        match &self.known_failure {
            Some(text) => {
                let end = [": ", " (", ". "]
                    .iter()
                    .filter_map(|stop| text.find(stop))
                    .min()
                    .unwrap_or(text.len());
                let summary = text[..end].trim_end_matches('.');
                // Where the cause lies: the first source file the diagnosis names.
                let file = text.split_whitespace().find(|w| w.starts_with("src/"));
                match file {
                    Some(f) => format!("{summary} ({})", f.trim_end_matches([':', ',', '.'])),
                    None => summary.to_owned(),
                }
            }
            None => {
                let f = &self.outcome.figures;
                format!("{}, worst error {:.2} of allowed", f.checked, f.worst_share)
            }
        }
    }

    fn line(&self) -> String {
        let f = &self.outcome.figures;
        format!(
            "| {} | {} | {} | {:.2} | {:+.1} % | {} | {} | {} |",
            self.name,
            self.verdict(),
            f.checked,
            f.worst_share,
            100.0 * f.median_rel,
            f.first_delay_ms
                .map_or("—".to_owned(), |d| format!("{d:.0} ms")),
            f.phantoms,
            f.wrong_clears.map_or("—".to_owned(), |n| n.to_string())
        )
    }
}

/// A folder's `known_failure`, if it has one.
fn known_failure(dir: &Path) -> Option<String> {
    std::fs::read_to_string(dir.join("known_failure"))
        .ok()
        .map(|s| s.trim().to_owned())
}

fn name_of(dir: &Path) -> String {
    dir.file_name().unwrap().to_string_lossy().into_owned()
}

/// Runs one walk folder.
fn run_walk(dir: &Path, expected: &Expected) -> Row {
    let json = std::fs::read_to_string(dir.join("recording.json")).unwrap();
    let recording = Recording::from_json(&json).unwrap();
    let outcome = match replay(dir, expected.detector) {
        Ok(output) => check(&recording, expected, &output),
        Err(reason) => Outcome {
            failures: vec![format!("replay failed: {reason}")],
            ..Outcome::default()
        },
    };
    Row {
        name: name_of(dir),
        known_failure: known_failure(dir),
        outcome,
    }
}

/// Runs the KITTI folders, all frames in one run of the CLI's app path.
fn run_kitti(kitti_dir: &Path, folders: &[(PathBuf, kitti::KittiExpected)]) -> Vec<Row> {
    if folders.is_empty() {
        return vec![];
    }
    let frames: Vec<String> = folders.iter().map(|(_, e)| e.frame.clone()).collect();
    let csv = std::env::temp_dir().join(format!("sightline-scenarios-{}.csv", std::process::id()));
    let run = kitti::through_app(kitti_dir, &frames, &csv);
    std::fs::remove_file(&csv).ok();
    folders
        .iter()
        .map(|(dir, expected)| Row {
            name: name_of(dir),
            known_failure: known_failure(dir),
            outcome: match &run {
                Ok(run) => kitti::check(expected, run),
                Err(reason) => Outcome {
                    failures: vec![format!("eval kitti --through app failed: {reason}")],
                    ..Outcome::default()
                },
            },
        })
        .collect()
}

/// Rewrites (with `REGENERATE`) or checks every definition's `expected.json`: tolerances are
/// derived from the definitions, never edited by hand.
fn regenerate_or_check(root: &Path, kitti_dir: &Path) {
    let regenerate = std::env::var_os("REGENERATE").is_some();
    let mut defined: Vec<(PathBuf, String)> = vec![];
    for s in synthetic::all() {
        let dir = root.join(s.name);
        if regenerate {
            s.write(&dir);
        }
        defined.push((dir, s.expected_json()));
    }
    for frame in kitti::FRAMES {
        let dir = root.join(format!("kitti_{frame}"));
        let json = kitti::expected_json(kitti_dir, frame);
        if regenerate {
            std::fs::create_dir_all(&dir).unwrap();
            std::fs::write(dir.join("expected.json"), &json).unwrap();
            std::fs::write(dir.join("README.md"), kitti::readme(frame)).unwrap();
        }
        defined.push((dir, json));
    }
    for (dir, json) in defined {
        let committed = std::fs::read_to_string(dir.join("expected.json")).unwrap_or_default();
        assert_eq!(
            committed,
            json,
            "{}: expected.json is not what its definition gives: run REGENERATE=1",
            dir.display()
        );
    }
}

#[test]
fn every_scenario_against_its_truth() {
    let root = scenarios_dir();
    let kitti_dir = shared_data::data_dir().join("kitti_object_tiny");
    regenerate_or_check(&root, &kitti_dir);
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(&root)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.join("expected.json").is_file())
        .collect();
    dirs.sort();
    let (mut rows, mut kitti_folders) = (vec![], vec![]);
    for dir in dirs {
        let json = std::fs::read_to_string(dir.join("expected.json")).unwrap();
        match serde_json::from_str(&json).unwrap() {
            Scenario::Walk(expected) => rows.push(run_walk(&dir, &expected)),
            Scenario::Kitti(expected) => kitti_folders.push((dir, expected)),
        }
    }
    rows.extend(run_kitti(&kitti_dir, &kitti_folders));
    let mut table = String::from(
        "| scenario | result | checked | worst error / allowed | median error | first warning after due | phantoms | wrong clears |\n|---|---|---|---|---|---|---|---|\n",
    );
    for row in &rows {
        table += &row.line();
        table.push('\n');
    }
    eprintln!("{table}");
    let mut verdicts = String::from("| scenario | result | reason |\n|---|---|---|\n");
    for row in &rows {
        verdicts += &format!("| {} | {} | {} |\n", row.name, row.verdict(), row.reason());
    }
    eprintln!("{verdicts}");
    for row in &rows {
        for failure in &row.outcome.failures {
            eprintln!("{}: {failure}", row.name);
        }
        if let Some(reason) = &row.known_failure {
            eprintln!("{}: known failure: {reason}", row.name);
        }
    }
    let bad: Vec<&str> = rows
        .iter()
        .filter(|r| r.verdict().starts_with("FAIL"))
        .map(|r| r.name.as_str())
        .collect();
    assert!(bad.is_empty(), "failing scenarios: {bad:?}\n{table}");
}

//! How many tests passed in each test binary (cargo's libtest and wasm-bindgen-test-runner
//! output) and in each test file (`node --test` with [`NODE_REPORTER`]): a test file (a
//! `tests/*.rs` binary or a node test file) that ran nothing fails the run, so that a runner that
//! found no browser, a `#[test]` the wasm runner skips, or a file whose tests were all filtered
//! away cannot look green. A crate's unit-test binary (`unittests src/…`) and its doc tests may
//! run none: a crate without unit tests is not a runner that failed.

use crate::steps::{failure, Failure};

/// The `node --test` reporter that prints `# xtask: N passed in FILE` for every test file.
pub const NODE_REPORTER: &str = "./xtask/node-counts.mjs";

/// Passed tests of one test binary or file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Count {
    /// The binary (as cargo's `Running …` line names it) or the file.
    pub name: String,
    /// Tests that passed (ignored and filtered tests do not count).
    pub passed: u64,
    /// Whether passing none fails the run (every test file; not a crate's unit tests).
    pub required: bool,
}

/// The passed tests of every binary in `cargo test` output (stdout and stderr merged): a binary
/// starts at cargo's `Running …` or `Doc-tests …` status line (right-aligned in 12 columns,
/// unlike the wasm-bindgen runner's own "Running headless tests …") and ends at libtest's
/// `test result:`. A binary without a result line counts 0.
#[must_use]
pub fn cargo_counts(output: &str) -> Vec<Count> {
    let mut counts: Vec<Count> = Vec::new();
    for line in output.lines() {
        if let Some(name) = line
            .strip_prefix("     Running ")
            .or_else(|| line.strip_prefix("   Doc-tests "))
        {
            counts.push(Count {
                name: name.to_owned(),
                passed: 0,
                required: !line.contains("Doc-tests") && !name.starts_with("unittests "),
            });
        } else if let Some(rest) = line.trim().strip_prefix("test result: ok.") {
            let passed = rest
                .split_whitespace()
                .next()
                .and_then(|n| n.parse::<u64>().ok())
                .unwrap_or(0);
            if let Some(last) = counts.last_mut() {
                last.passed += passed;
            }
        }
    }
    counts
}

/// The passed tests of every file in `node --test` output made with [`NODE_REPORTER`].
#[must_use]
pub fn node_counts(output: &str) -> Vec<Count> {
    output
        .lines()
        .filter_map(|line| line.trim().strip_prefix("# xtask: "))
        .filter_map(|rest| {
            let (passed, name) = rest.split_once(" passed in ")?;
            Some(Count {
                name: name.to_owned(),
                passed: passed.parse().ok()?,
                required: true,
            })
        })
        .collect()
}

/// Prints the counts of `step` and fails it when there are none or a required one is zero.
///
/// # Errors
/// The [`Failure`] of `step`, naming every binary or file that ran nothing.
pub fn check(step: &str, counts: &[Count]) -> Result<u64, Failure> {
    for count in counts {
        eprintln!("  {:>5} passed  {}", count.passed, count.name);
    }
    let empty: Vec<&str> = counts
        .iter()
        .filter(|c| c.passed == 0 && c.required)
        .map(|c| c.name.as_str())
        .collect();
    let total: u64 = counts.iter().map(|c| c.passed).sum();
    if total == 0 {
        return Err(failure(step, "no test ran"));
    }
    if !empty.is_empty() {
        return Err(failure(
            step,
            format!("ran 0 tests in: {}", empty.join("; ")),
        ));
    }
    eprintln!(
        "{step}: {total} passed in {} binaries or files",
        counts.len()
    );
    Ok(total)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_each_binary_and_finds_the_empty_one() {
        let output = "   Compiling sightline v0.1.0\n\
             \x20    Running unittests src/lib.rs (target/debug/deps/sightline-1a2b)\n\
             running 6 tests\n\
             test result: ok. 6 passed; 0 failed; 2 ignored; 0 measured; 0 filtered out\n\
             \x20    Running tests/scenes.rs (target/debug/deps/scenes-3c4d)\n\
             running 0 tests\n\
             test result: ok. 0 passed; 0 failed; 0 ignored; 0 measured; 3 filtered out\n\
             \x20  Doc-tests sightline\n\
             running 1 test\n\
             test result: ok. 1 passed; 0 failed; 0 ignored; 0 measured; 0 filtered out\n";
        let counts = cargo_counts(output);
        let passed: Vec<u64> = counts.iter().map(|c| c.passed).collect();
        assert_eq!(passed, [6, 0, 1]);
        let required: Vec<bool> = counts.iter().map(|c| c.required).collect();
        assert_eq!(required, [false, true, false]);
        assert_eq!(
            counts[1].name,
            "tests/scenes.rs (target/debug/deps/scenes-3c4d)"
        );
        let err = check("t", &counts).err().map(|f| f.reason);
        assert_eq!(
            err.as_deref(),
            Some("ran 0 tests in: tests/scenes.rs (target/debug/deps/scenes-3c4d)")
        );
        assert!(check("t", &counts[..1]).is_ok());
        assert!(check("t", &[]).is_err());
        assert!(cargo_counts("no tests here").is_empty());
    }

    #[test]
    fn the_wasm_runners_own_running_line_is_not_a_binary() {
        let output =
            "     Running tests/anchor.rs (target/wasm32-unknown-unknown/ci/deps/anchor-7b.wasm)\n\
                      Running headless tests in Chrome on `http://127.0.0.1:39305/`\n\
                      running 5 tests\n\
                      test result: ok. 5 passed; 0 failed; 0 ignored; 0 filtered out\n";
        let counts = cargo_counts(output);
        assert_eq!(counts.len(), 1);
        assert_eq!(counts[0].passed, 5);
    }

    #[test]
    fn a_crate_without_unit_tests_passes() {
        let output = "     Running unittests src/lib.rs (target/debug/deps/common-5e)\n\
                      running 0 tests\n\
                      test result: ok. 0 passed; 0 failed; 0 ignored; 0 filtered out\n\
                      \x20    Running tests/anchor.rs (target/debug/deps/anchor-7b)\n\
                      running 2 tests\n\
                      test result: ok. 2 passed; 0 failed; 0 ignored; 0 filtered out\n";
        assert_eq!(check("t", &cargo_counts(output)).ok(), Some(2));
    }

    #[test]
    fn a_binary_that_never_reported_counts_zero() {
        let counts = cargo_counts("     Running tests/boundary.rs (boundary-9f.wasm)\nerror\n");
        assert_eq!(counts[0].passed, 0);
    }

    #[test]
    fn reads_the_node_reporter_lines() {
        let output = "✔ speaks (3ms)\n# xtask: 4 passed in /r/web/tests/a.test.mjs\n\
                      # xtask: 0 passed in /r/web/tests/b.test.mjs\n";
        let counts = node_counts(output);
        assert_eq!(counts.len(), 2);
        assert_eq!(counts[0].passed, 4);
        assert_eq!(counts[1].name, "/r/web/tests/b.test.mjs");
        assert!(check("t", &counts).is_err());
    }
}

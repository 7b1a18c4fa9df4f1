//! Runs the `sightline` binary of this build for the command-line tests.

use std::process::Command;

/// Runs `sightline args…`: whether it succeeded, its stdout and its stderr.
///
/// # Panics
/// When the binary cannot be started or prints text that is not UTF-8.
pub fn sightline<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_sightline"))
        .args(args)
        .output()
        .expect("the sightline binary runs");
    (
        out.status.success(),
        String::from_utf8(out.stdout).expect("UTF-8 stdout"),
        String::from_utf8(out.stderr).expect("UTF-8 stderr"),
    )
}

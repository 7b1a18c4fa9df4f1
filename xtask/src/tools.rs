//! The wasm-bindgen CLI (`wasm-bindgen`, `wasm-bindgen-test-runner`) at exactly the version of
//! the `wasm-bindgen` crate in `Cargo.lock` (they must be equal), installed with `cargo install`
//! when missing or different. Installing it is the WASM lane's first step, so that on a fresh
//! machine it compiles beside the host lane instead of before both.

use std::fs;
use std::process::Command;

use crate::steps::{banner, failure, run, Outcome};

/// The version of the package `name` in the text of a `Cargo.lock` (its first entry).
fn locked_version<'a>(lock: &'a str, name: &str) -> Option<&'a str> {
    let entry = format!("name = \"{name}\"");
    let mut lines = lock.lines();
    lines.find(|line| line.trim() == entry)?;
    lines
        .next()?
        .trim()
        .strip_prefix("version = \"")?
        .strip_suffix('"')
}

/// The version `wasm-bindgen --version` reports (`wasm-bindgen 0.2.130` → `0.2.130`), if it runs.
fn installed_version() -> Option<String> {
    let output = Command::new("wasm-bindgen")
        .arg("--version")
        .output()
        .ok()?;
    let text = String::from_utf8(output.stdout).ok()?;
    Some(text.split_whitespace().nth(1)?.to_owned())
}

/// Installs wasm-bindgen-cli at `Cargo.lock`'s version of `wasm-bindgen` unless it is there.
///
/// # Errors
/// When `Cargo.lock` names no wasm-bindgen, or `cargo install` fails.
pub fn wasm_bindgen_cli() -> Outcome {
    let step = "wasm-bindgen-cli";
    let lock = fs::read_to_string(crate::root().join("Cargo.lock"))
        .map_err(|err| failure(step, format!("cannot read Cargo.lock: {err}")))?;
    let want = locked_version(&lock, "wasm-bindgen")
        .ok_or_else(|| failure(step, "Cargo.lock has no wasm-bindgen"))?;
    let have = installed_version();
    if have.as_deref() == Some(want) {
        banner(&format!("wasm-bindgen-cli {want}: installed"));
        return Ok(());
    }
    let mut install = crate::cargo();
    // Clippy's wrapper lints the workspace's crates (see `linted`): not the tool installed.
    install
        .env_remove("RUSTC_WORKSPACE_WRAPPER")
        .env_remove("CLIPPY_ARGS")
        // No `--locked`: its lockfile wants a webpki-roots version the registry here does not
        // serve.
        .args([
            "install",
            "wasm-bindgen-cli",
            "--no-default-features",
            "--version",
            want,
        ]);
    run(
        &format!(
            "cargo install wasm-bindgen-cli {want} (found: {})",
            have.as_deref().unwrap_or("none")
        ),
        &mut install,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_exact_package_not_its_kin() {
        let lock = "[[package]]\nname = \"wasm-bindgen-shared\"\nversion = \"0.2.9\"\n\n\
                    [[package]]\nname = \"wasm-bindgen\"\nversion = \"0.2.130\"\n\
                    source = \"registry\"\n";
        assert_eq!(locked_version(lock, "wasm-bindgen"), Some("0.2.130"));
        assert_eq!(locked_version(lock, "wasm-bindgen-shared"), Some("0.2.9"));
        assert_eq!(locked_version(lock, "js-sys"), None);
    }
}

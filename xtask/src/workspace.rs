//! The workspace's crates that exist for wasm32 only, read from `cargo metadata`: every member
//! with a normal dependency on `wasm-bindgen` (the page's modules, the kernels' benchmark, and
//! whatever the web crates share). They are built, linted and tested on wasm32 alone: a host
//! build of them would test nothing. A crate added to the workspace lands on the right side
//! without an edit here.

use serde_json::Value;

use crate::steps::{failure, Failure};

/// The dependency that makes a crate wasm32-only.
const WASM_MARKER: &str = "wasm-bindgen";

/// The workspace's wasm32-only crates, by package name, sorted.
///
/// # Errors
/// When `cargo metadata` cannot run or its output cannot be read.
pub fn wasm_only() -> Result<Vec<String>, Failure> {
    let step = "cargo metadata";
    let output = crate::cargo()
        .args(["metadata", "--no-deps", "--format-version", "1"])
        .output()
        .map_err(|err| failure(step, err.to_string()))?;
    if !output.status.success() {
        return Err(failure(
            step,
            String::from_utf8_lossy(&output.stderr).into_owned(),
        ));
    }
    let metadata: Value =
        serde_json::from_slice(&output.stdout).map_err(|err| failure(step, err.to_string()))?;
    Ok(wasm_only_in(&metadata))
}

/// The wasm32-only members in `cargo metadata --no-deps` output.
fn wasm_only_in(metadata: &Value) -> Vec<String> {
    let packages = metadata["packages"]
        .as_array()
        .map_or(&[][..], Vec::as_slice);
    let mut names: Vec<String> = packages
        .iter()
        .filter(|package| {
            let deps = package["dependencies"]
                .as_array()
                .map_or(&[][..], Vec::as_slice);
            deps.iter()
                .any(|dep| dep["name"] == WASM_MARKER && dep["kind"].is_null())
        })
        .filter_map(|package| Some(package["name"].as_str()?.to_owned()))
        .collect();
    names.sort();
    names
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_normal_wasm_bindgen_dependency_makes_a_crate_wasm_only() {
        let metadata = serde_json::json!({ "packages": [
            { "name": "web", "dependencies": [
                { "name": "sightline", "kind": null },
                { "name": "wasm-bindgen", "kind": null } ] },
            { "name": "core", "dependencies": [ { "name": "serde", "kind": null } ] },
            { "name": "tested-in-wasm", "dependencies": [
                { "name": "wasm-bindgen", "kind": "dev" } ] },
            { "name": "bench", "dependencies": [
                { "name": "wasm-bindgen-test", "kind": "dev" },
                { "name": "wasm-bindgen", "kind": null } ] }
        ] });
        assert_eq!(wasm_only_in(&metadata), ["bench", "web"]);
        assert!(wasm_only_in(&serde_json::json!({})).is_empty());
    }

    #[test]
    fn this_workspace_s_page_module_is_wasm_only_and_its_core_is_not() {
        let wasm_only = wasm_only().map_err(|f| f.reason).unwrap_or_default();
        assert!(wasm_only.iter().any(|name| name == "sightline-web"));
        assert!(!wasm_only
            .iter()
            .any(|name| name == "sightline" || name == "xtask"));
    }
}

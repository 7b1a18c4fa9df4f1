//! The page's copy of LiteRT.js (`@litertjs/core`, Apache-2.0, pinned in package.json), which
//! runs the learned detector's network in the browser: copied from `node_modules/` into
//! `web/vendor/litert/` (git-ignored), where the detector's worker loads it and the service
//! worker caches it on first use.
//!
//! The page has no bundler, so the one bare import of LiteRT's ES module (`@litertjs/wasm-utils`,
//! its loader helper) is pointed at the copy beside it. Of LiteRT's four WASM builds the page
//! uses two: the default one (relaxed SIMD) and `compat` (plain SIMD, for browsers without
//! relaxed SIMD); LiteRT picks between them. The threaded and JSPI builds need cross-origin
//! isolation and JS promise integration, which the page does not ask for.

use std::fs;

use super::{banner, failure, root, Outcome};

/// Where the copy goes, relative to the workspace root.
pub const VENDOR_DIR: &str = "web/vendor/litert";
/// LiteRT's ES module and its loader helper, as named in the copy; both builds need them.
pub const SHARED: [&str; 2] = ["litert.js", "wasm-utils.js"];
/// LiteRT's WASM builds the page may load: its emscripten loader and its module. The browser
/// loads one of them.
pub const BUILDS: [[&str; 2]; 2] = [
    ["litert_wasm_internal.js", "litert_wasm_internal.wasm"],
    [
        "litert_wasm_compat_internal.js",
        "litert_wasm_compat_internal.wasm",
    ],
];
/// The import LiteRT's module makes, and what it becomes in the copy.
const BARE_IMPORT: &str = "from \"@litertjs/wasm-utils\"";
const LOCAL_IMPORT: &str = "from \"./wasm-utils.js\"";

/// Copies LiteRT into [`VENDOR_DIR`].
pub fn vendor() -> Outcome {
    banner(&format!("LiteRT.js → {VENDOR_DIR}"));
    let root = root();
    let fail = |reason: String| failure("LiteRT.js", reason);
    let read = |path: &str| {
        fs::read(root.join(path)).map_err(|err| fail(format!("{path} ({err}): run `npm ci` first")))
    };
    let dir = root.join(VENDOR_DIR);
    fs::create_dir_all(&dir).map_err(|err| fail(err.to_string()))?;
    let write = |name: &str, bytes: &[u8]| {
        fs::write(dir.join(name), bytes).map_err(|err| fail(format!("{name}: {err}")))
    };
    let module = String::from_utf8(read("node_modules/@litertjs/core/dist/index.js")?)
        .map_err(|err| fail(format!("LiteRT's module is not text: {err}")))?;
    if module.matches(BARE_IMPORT).count() != 1 {
        return Err(fail(format!(
            "LiteRT's module no longer imports `{BARE_IMPORT}` exactly once: check the pinned version"
        )));
    }
    write(
        SHARED[0],
        module.replace(BARE_IMPORT, LOCAL_IMPORT).as_bytes(),
    )?;
    write(
        SHARED[1],
        &read("node_modules/@litertjs/wasm-utils/dist/index.js")?,
    )?;
    for name in BUILDS.iter().flatten() {
        write(
            name,
            &read(&format!("node_modules/@litertjs/core/wasm/{name}"))?,
        )?;
    }
    Ok(())
}

/// Every file of the copy, relative to the workspace root: the shared ones, then each build's.
pub fn files() -> (Vec<String>, Vec<Vec<String>>) {
    let path = |name: &&str| format!("{VENDOR_DIR}/{name}");
    (
        SHARED.iter().map(path).collect(),
        BUILDS
            .iter()
            .map(|b| b.iter().map(path).collect())
            .collect(),
    )
}

//! Where the real-data tests find `../shared/data`: beside the workspace root, or wherever the
//! environment variable `SIGHTLINE_DATA` points. A missing folder fails the test loudly.

use std::path::{Path, PathBuf};

/// The data directory, checked to exist.
///
/// # Panics
/// When it does not exist: real-data tests never skip silently.
pub fn data_dir() -> PathBuf {
    let dir = match std::env::var_os("SIGHTLINE_DATA") {
        Some(dir) => PathBuf::from(dir),
        None => workspace_root().join("../shared/data"),
    };
    assert!(
        dir.join("MANIFEST.csv").is_file(),
        "the shared data directory is missing: expected {} (set SIGHTLINE_DATA to its path)",
        dir.display()
    );
    dir
}

/// The workspace root: the nearest folder above this crate holding `Cargo.lock`.
pub fn workspace_root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest
        .ancestors()
        .find(|p| p.join("Cargo.lock").is_file())
        .unwrap_or(manifest)
        .to_path_buf()
}

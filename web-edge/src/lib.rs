//! # sightline-web-edge: what the page's WASM modules share at the JS boundary
//!
//! The engine's module (`sightline-web`), the learned detector's (`sightline-web-ssd`) and the
//! tools' (`sightline-web-tools`: calibration, stereo, AR) each cross into JS the same way:
//! - [`copy_rgba`]: a camera frame into a buffer in WASM memory in one copy;
//! - [`named_error`], [`core_error`]: every failure as a JS `Error` with a stable `name`.

mod error;
mod frame;

/// The allocator of every module that links this crate, in place of Rust's default for wasm32,
/// dlmalloc: Talc is a smaller drop-in (about 11 KB less code in the engine's module, whose
/// walking path has a size budget) and no slower. The modules are single-threaded (no
/// `atomics`), which the dynamic allocator requires.
#[cfg(all(not(target_feature = "atomics"), target_family = "wasm"))]
#[global_allocator]
static ALLOCATOR: talc::wasm::WasmDynamicTalc = talc::wasm::new_wasm_dynamic_allocator();

pub use error::{core_error, named_error};
pub use frame::{copy_rgba, CopyError};

//! `cargo xtask model`: produces the learned detector's model file from the registry package,
//! never from a download at run time.
//!
//! 1. `@mediapipe/objectron` (npm, Apache-2.0, pinned in package.json) ships
//!    `objectron_solution_packed_assets.data`: bytes [0, 184) are the label map, bytes
//!    [184, 9 987 912) are `object_detection_ssd_mobilenetv2_oidv4_fp16.tflite`.
//! 2. The model's sha256 must be the one below. The label map goes beside the model
//!    (`LABELS_OUT`), where `cli/tests/model.rs` checks that it is the core's `LABELS` (xtask
//!    itself does not build the core: it would be compiled for nothing before every CI step).
//! 3. The TFLite file itself goes to `web/models/` (git-ignored): the page runs it in LiteRT.js,
//!    and the service worker caches it when the page first loads it.
//! 4. Natively, tract cannot load the fp16 TFLite file (no DEQUANTIZE), so PyPI's `tflite2onnx`
//!    0.4.1 (pinned with its dependencies in `xtask/model-requirements.txt`, in a venv under
//!    `target/`) converts it to ONNX with f32 weights, for the CLI and the native tests.
//!
//! Both are skipped when their output is newer than the package (and the requirements).

use std::fs;
use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

use super::{root, run, tool, Failure, Outcome};

/// The packed assets file inside the npm package.
const PACKED: &str = "node_modules/@mediapipe/objectron/objectron_solution_packed_assets.data";
/// Where the label map and the model lie in it (bytes).
const LABELS_END: usize = 184;
const MODEL_END: usize = 9_987_912;
/// sha256 of `object_detection_ssd_mobilenetv2_oidv4_fp16.tflite`.
const MODEL_SHA256: &str = "d0a5255bf8c4f5a0bc4240741a76c41d5e939f7655078f945f50ab53a9375da6";
/// The converted model, relative to the workspace root (the CLI reads it there).
pub const MODEL_OUT: &str = "web/models/ssd_mobilenetv2_oidv4.onnx";
/// The original model, relative to the workspace root (the page loads it there).
pub const TFLITE_OUT: &str = "web/models/ssd_mobilenetv2_oidv4_fp16.tflite";
/// The model's label map, a class name a line in class-index order, relative to the root.
pub const LABELS_OUT: &str = "web/models/ssd_mobilenetv2_oidv4_labels.txt";

fn fail(reason: impl Into<String>) -> Failure {
    Failure {
        step: "model".into(),
        reason: reason.into(),
    }
}

/// Builds the model file unless it is up to date.
pub fn model() -> Outcome {
    let root = root();
    let packed = root.join(PACKED);
    let out = root.join(MODEL_OUT);
    let tflite_path = root.join(TFLITE_OUT);
    let labels_path = root.join(LABELS_OUT);
    let requirements = root.join("xtask/model-requirements.txt");
    if is_newer(&out, &[&packed, &requirements])
        && is_newer(&tflite_path, &[&packed])
        && is_newer(&labels_path, &[&packed])
    {
        eprintln!("\n==> model: {TFLITE_OUT} and {MODEL_OUT} are up to date");
        return Ok(());
    }
    let bytes = fs::read(&packed)
        .map_err(|e| fail(format!("{} ({e}): run `npm ci` first", packed.display())))?;
    let (labels, tflite) = extract(&bytes)?;
    if let Some(dir) = out.parent() {
        fs::create_dir_all(dir).map_err(|e| fail(e.to_string()))?;
    }
    fs::write(&labels_path, labels).map_err(|e| fail(e.to_string()))?;
    fs::write(&tflite_path, tflite).map_err(|e| fail(e.to_string()))?;
    let converter = converter(&root, &requirements)?;
    run(
        "model: tflite2onnx",
        tool(&converter.to_string_lossy())
            .arg(&tflite_path)
            .arg(&out),
    )?;
    let size = fs::metadata(&out).map_err(|e| fail(e.to_string()))?.len();
    eprintln!("model: {MODEL_OUT} ({size} bytes)");
    Ok(())
}

/// Checks the model's hash; returns the label map's text and the model's bytes.
fn extract(packed: &[u8]) -> Result<(&str, &[u8]), Failure> {
    if packed.len() < MODEL_END {
        return Err(fail(format!(
            "{PACKED} has {} bytes, expected at least {MODEL_END}",
            packed.len()
        )));
    }
    let labels = std::str::from_utf8(&packed[..LABELS_END])
        .map_err(|e| fail(format!("label map is not text: {e}")))?;
    let model = &packed[LABELS_END..MODEL_END];
    let digest: String = Sha256::digest(model)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    if digest != MODEL_SHA256 {
        return Err(fail(format!(
            "model sha256 {digest}, expected {MODEL_SHA256}"
        )));
    }
    Ok((labels, model))
}

/// The `tflite2onnx` executable of a venv under `target/`, created and filled from the pinned
/// requirements when missing.
fn converter(root: &Path, requirements: &Path) -> Result<PathBuf, Failure> {
    let venv = root.join("target/model-venv");
    let exe = venv.join("bin/tflite2onnx");
    if !is_newer(&exe, &[requirements]) {
        run(
            "model: python3 -m venv",
            tool("python3").args(["-m", "venv", "--clear"]).arg(&venv),
        )?;
        let pip = venv.join("bin/pip");
        run(
            "model: pip install the pinned converter",
            tool(&pip.to_string_lossy())
                .args(["install", "--quiet", "--no-input", "-r"])
                .arg(requirements),
        )?;
    }
    Ok(exe)
}

/// True when `path` exists and is newer than every input.
fn is_newer(path: &Path, inputs: &[&Path]) -> bool {
    let modified = |p: &Path| fs::metadata(p).and_then(|m| m.modified()).ok();
    let Some(out) = modified(path) else {
        return false;
    };
    inputs.iter().all(|i| modified(i).is_some_and(|t| t <= out))
}

/**
 * The only importer of `web/pkg-tools/`: the calibration, stereo and AR-anchor bindings, a WASM
 * module of their own that a walk never loads. Loaded once, on this thread, the first time one of
 * those screens needs it; each binding throws a named `Error` when it cannot answer.
 */
import init, {
  Calibrator,
  anchor_distance,
  anchor_from_depth,
  camera_from_35mm_equivalent,
  camera_in_force,
  length_words,
  measurement_words,
  camera_height_entered,
  camera_height_from_body,
  camera_height_from_floor_aims,
  stereo_colour_blob,
  two_shot_check,
} from '../pkg-tools/sightline_web_tools.js';

/** The module's loading, once started. */
let loading = null;

/**
 * Loads the tools' module (once) and returns its bindings.
 * @returns {Promise<{Calibrator: Function, cameraHeightEntered: Function, cameraHeightFromBody: Function, cameraHeightFromFloorAims: Function, anchorDistance: Function, anchorFromDepth: Function, cameraFrom35mm: Function, cameraInForce: Function, stereoColourBlob: Function, twoShotCheck: Function, measurementWords: Function, lengthWords: Function}>}
 */
export async function loadTools() {
  loading ??= init({ module_or_path: new URL('../pkg-tools/sightline_web_tools_bg.wasm', import.meta.url) });
  await loading;
  return {
    Calibrator,
    cameraHeightEntered: camera_height_entered,
    cameraHeightFromBody: camera_height_from_body,
    cameraHeightFromFloorAims: camera_height_from_floor_aims,
    anchorDistance: anchor_distance,
    anchorFromDepth: anchor_from_depth,
    cameraFrom35mm: camera_from_35mm_equivalent,
    cameraInForce: camera_in_force,
    stereoColourBlob: stereo_colour_blob,
    twoShotCheck: two_shot_check,
    measurementWords: measurement_words,
    lengthWords: length_words,
  };
}

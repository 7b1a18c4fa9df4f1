/**
 * The only importer of `web/pkg/` (the wasm-bindgen output). Loads the WASM module once per
 * worker and wraps one core engine, owning every view of WASM memory: a fresh `Uint8Array`
 * over `memory.buffer` is made right before each write, because any allocation inside WASM
 * may grow the memory and detach an older view (STYLE.md #9).
 */
import init, { Engine } from '../pkg/sightline_web.js';
import { DISNET_WEIGHTS } from './disnet-weights.js';

/** The instantiated module's exports (memory), once loaded. */
let wasm = null;

/** Loads and instantiates the WASM module (once). */
export async function loadWasm() {
  if (!wasm) {
    wasm = await init({ module_or_path: new URL('../pkg/sightline_web_bg.wasm', import.meta.url) });
  }
  return wasm;
}

/** One engine instance. Any exception it throws means the instance is dead: make a new one. */
export class EngineHandle {
  /**
   * @param {object} config the core's `EngineConfig` (`width_px`, `height_px`, …)
   * @throws {Error} named `InvalidConfig` for a bad configuration
   */
  constructor(config) {
    if (!wasm) throw new Error('loadWasm() must finish before an engine is made');
    this.width = config.width_px;
    this.height = config.height_px;
    // The shipped DisNet weights, in the core's flat layout (generated from models/disnet.json).
    this.engine = new Engine(config, DISNET_WEIGHTS);
  }

  /**
   * Copies an RGBA frame of the working size into the engine's input buffer (one copy).
   * @param {Uint8ClampedArray|Uint8Array} rgba width × height × 4 bytes
   */
  writeRgba(rgba) {
    const len = this.engine.input_len();
    if (rgba.length !== len) {
      // Let the core name the error (FrameSizeMismatch) exactly as it does for every caller.
      this.engine.set_input(rgba);
      return;
    }
    const view = new Uint8Array(wasm.memory.buffer, this.engine.input_ptr(), len);
    view.set(rgba);
  }

  /**
   * Copies a `VideoFrame` of the working size straight into the engine's input buffer (the
   * frame's one copy): `VideoFrame.copyTo` as RGBA into WASM memory, called by the core's
   * boundary. Nothing else may call into the engine until the promise settles.
   * @param {VideoFrame} frame
   * @returns {Promise<unknown>} settles when the pixels are in
   * @throws {Error} named `FrameSizeMismatch` for a frame of another size
   */
  copyFrame(frame) {
    return this.engine.copyFrame(frame);
  }

  /**
   * Pushes one orientation sample (the core's `OrientationSample` JSON shape).
   * @returns {string} `accepted`, `ignored_null`, `ignored_invalid` or `ignored_out_of_order`
   */
  pushSample(sample) {
    const { t_ms, screen_angle_deg = 0, reading } = sample;
    if (reading.kind === 'gravity') {
      return this.engine.push_gravity(t_ms, reading.x, reading.y, reading.z, screen_angle_deg);
    }
    return this.engine.push_orientation(
      t_ms,
      reading.alpha_deg ?? undefined,
      reading.beta_deg ?? undefined,
      reading.gamma_deg ?? undefined,
      screen_angle_deg,
    );
  }

  /**
   * Gives the camera's focus reading at `t_ms` (the optical cue).
   * @param {{focus_distance_m?: number, min_m?: number, max_m?: number, step_m?: number}} reading metres
   * @returns {{distance_m: number, sigma_m: number}|{not_applicable: string}} what the cue made of it
   */
  pushFocus(t_ms, { focus_distance_m, min_m, max_m, step_m }) {
    return this.engine.push_focus(t_ms, focus_distance_m, min_m, max_m, step_m);
  }

  /**
   * Gives the learned detector's detections of the frame taken at `t_ms`.
   * @param {Float64Array} flat `[class, score, x1, y1, x2, y2, cut]` per detection, detector pixels
   * @param {Float64Array} looked `[x0, y0, side]` per tile the detector ran, detector pixels
   * @param {number} scale detector pixels → working-frame pixels
   */
  pushDetections(t_ms, flat, looked, scale) {
    this.engine.push_detections(t_ms, flat, looked, scale);
  }

  /**
   * Processes the frame in the input buffer, taken at `t_ms` (ms, the samples' clock).
   * @returns {object} the core's `FrameReport`
   * @throws {Error} named `InvalidTime` for a time that is not finite
   */
  processFrame(t_ms) {
    return this.engine.process_frame(t_ms);
  }

  /** Frees the engine's WASM memory. */
  free() {
    this.engine.free();
  }
}

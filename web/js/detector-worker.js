/**
 * The learned detector's Web Worker (SSD-MobileNetV2, OpenImages v4, run by tract in its own
 * WASM module — megabytes, so loaded only once the classical path already warns). It never
 * blocks the engine's worker: detections are sent back with their frame's time and the page
 * forwards them to the engine, which fuses them with what it sees itself.
 *
 * Messages in:
 * - `{type: 'init', width, height, minScore}` → `{type: 'ready', loadMs}`
 * - `{type: 'frame', t_ms, bitmap, horizonRow}` (an `ImageBitmap` of `width × height`,
 *   transferred; `horizonRow` in its pixels or null) → `{type: 'detections', t_ms, flat, ms}`
 *   with `flat` = `[class, score, x1, y1, x2, y2]` per detection, in its pixels.
 *
 * Any error → `{type: 'error', name, message}`; the page then goes on without it.
 */
import init, { Detector } from '../pkg-ssd/sightline_web_ssd.js';

const MODEL_URL = new URL('../models/ssd_mobilenetv2_oidv4.onnx', import.meta.url);
const WASM_URL = new URL('../pkg-ssd/sightline_web_ssd_bg.wasm', import.meta.url);

/** The loaded module's exports (memory), the detector, its drawing surface and settings. */
let wasm = null;
let detector = null;
let context = null;
let settings = null;

/** Loads the module and the model (cached by the service worker after the first time). */
async function load({ width, height, minScore }) {
  const started = performance.now();
  wasm = await init({ module_or_path: WASM_URL });
  const response = await fetch(MODEL_URL);
  if (!response.ok) throw new Error(`detector model: HTTP ${response.status}`);
  const model = new Uint8Array(await response.arrayBuffer());
  detector = new Detector(model, width, height);
  context = new OffscreenCanvas(width, height).getContext('2d', { willReadFrequently: true, alpha: false });
  settings = { width, height, minScore };
  return { type: 'ready', loadMs: performance.now() - started };
}

/** Runs the detector on one frame. */
function detect({ t_ms, bitmap, horizonRow }) {
  const { width, height, minScore } = settings;
  try {
    context.drawImage(bitmap, 0, 0, width, height);
  } finally {
    bitmap.close();
  }
  const rgba = context.getImageData(0, 0, width, height).data;
  // A fresh view right before the write: WASM memory may have grown since the last one.
  new Uint8Array(wasm.memory.buffer, detector.input_ptr(), detector.input_len()).set(rgba);
  const started = performance.now();
  const flat = detector.detect(horizonRow ?? undefined, minScore);
  return { type: 'detections', t_ms, flat, ms: performance.now() - started };
}

let queue = Promise.resolve();

self.onmessage = (event) => {
  const message = event.data;
  queue = queue
    .then(() => (message.type === 'init' ? load(message) : detect(message)))
    .then((reply) => self.postMessage(reply, reply.flat ? [reply.flat.buffer] : []))
    .catch((error) => {
      message.bitmap?.close?.();
      self.postMessage({ type: 'error', name: error?.name ?? 'Error', message: String(error?.message ?? error) });
    });
};

/**
 * The engine's Web Worker: frames and orientation samples in, reports out, off the main thread.
 *
 * Messages in:
 * - `{type: 'init', config}` → `{type: 'ready', accepts: 'bitmap' | 'pixels'}`
 * - `{type: 'sample', sample}` (the core's `OrientationSample` JSON)
 * - `{type: 'detections', t_ms, flat, looked, scale}` (the learned detector's output and the tiles it ran, see
 *   `detector-worker.js`; boxes × `scale` give working-frame pixels)
 * - `{type: 'focus', t_ms, reading}` (the camera's focus, the core's `FocusReading`); what the
 *   optical cue made of the latest one rides on the next reports as `report.optical`
 * - `{type: 'frame', t_ms, bitmap}` (an `ImageBitmap` or `VideoFrame`, transferred) or
 *   `{type: 'frame', t_ms, pixels}` (an RGBA `ArrayBuffer` of the working size, transferred)
 *   → `{type: 'report', report}`, `report.input` saying how the frame went in: `copied`
 *   (`VideoFrame.copyTo` straight into WASM memory: one copy), `drawn` (drawn at the working
 *   size, its pixels read and written: two) or `pixels` (sent as pixels by the page)
 *
 * Any error → `{type: 'error', name, message}`; after one the engine is dead and the page
 * makes a new worker.
 */
import { loadWasm, EngineHandle } from './engine.js';
import { inputFrame } from './frame-input.js';

/** The engine, once `init` has run. */
let engine = null;
/** What the optical cue made of the latest focus reading (`{t_ms, distance_m, sigma_m}` or
 * `{t_ms, not_applicable}`), or null before any. */
let optical = null;
/** The working-size canvas every frame is drawn to, when OffscreenCanvas 2D is available. */
let context = null;

/** Makes the drawing surface, or null where OffscreenCanvas 2D is missing (older Safari). */
function makeContext(width, height) {
  try {
    const canvas = new OffscreenCanvas(width, height);
    return canvas.getContext('2d', { willReadFrequently: true, alpha: false });
  } catch {
    return null;
  }
}

/** Whether a frame is being copied into WASM memory: every other call waits (see `copyFrame`). */
let copying = false;
/** Samples, detections and focus readings that came during a copy, applied after it. */
const held = [];

/**
 * Puts a transferred frame into the engine's input buffer (see `inputFrame`). While it is being
 * copied into WASM memory every other call waits, so nothing can grow memory under the copy.
 */
function input(bitmap) {
  const { width, height } = engine;
  return inputFrame(bitmap, {
    width,
    height,
    context,
    write: (rgba) => engine.writeRgba(rgba),
    copy: async (frame) => {
      copying = true;
      try {
        await engine.copyFrame(frame);
      } finally {
        copying = false;
        for (const message of held.splice(0)) apply(message);
      }
    },
  });
}

/** Handles one message; returns the reply, if any. */
async function handle(message) {
  switch (message.type) {
    case 'init': {
      await loadWasm();
      engine?.free();
      engine = new EngineHandle(message.config);
      optical = null;
      context = makeContext(engine.width, engine.height);
      return { type: 'ready', accepts: context ? 'bitmap' : 'pixels' };
    }
    case 'frame': {
      if (!engine) throw new Error('frame before init');
      let how = 'pixels';
      if (message.bitmap) how = await input(message.bitmap);
      else engine.writeRgba(new Uint8Array(message.pixels));
      const report = engine.processFrame(message.t_ms);
      if (optical) report.optical = optical;
      report.input = how;
      return { type: 'report', report };
    }
    default:
      throw new Error(`unknown message ${message.type}`);
  }
}

/** `init` and frames are handled strictly in order, one at a time. */
let queue = Promise.resolve();

/** Applies a sample, detections or a focus reading at once; after any error the engine is dead. */
function apply(message) {
  try {
    if (engine && message.type === 'sample') engine.pushSample(message.sample);
    if (engine && message.type === 'detections') engine.pushDetections(message.t_ms, message.flat, message.looked, message.scale);
    if (engine && message.type === 'focus') optical = { t_ms: message.t_ms, ...engine.pushFocus(message.t_ms, message.reading) };
  } catch (error) {
    engine = null;
    self.postMessage({ type: 'error', name: error?.name ?? 'Error', message: String(error?.message ?? error) });
  }
}

self.onmessage = (event) => {
  const message = event.data;
  if (message.type === 'sample' || message.type === 'detections' || message.type === 'focus') {
    // Samples are cheap and frequent: handled at once, outside the queue (a sample newer than a
    // queued frame only helps its interpolation). Before `init` has finished they are dropped.
    // Detections likewise: they carry their own frame's time. During a frame's copy they wait.
    if (copying) held.push(message);
    else apply(message);
    return;
  }
  queue = queue
    .then(() => handle(message))
    .then((reply) => reply && self.postMessage(reply))
    .catch((error) => {
      message.bitmap?.close?.();
      engine = null; // the instance is dead after any exception
      self.postMessage({ type: 'error', name: error?.name ?? 'Error', message: String(error?.message ?? error) });
    });
};

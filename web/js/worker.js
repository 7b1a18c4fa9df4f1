/**
 * The engine's Web Worker: frames and orientation samples in, reports out, off the main thread.
 *
 * Messages in:
 * - `{type: 'init', config}` → `{type: 'ready', accepts: 'bitmap' | 'pixels'}`
 * - `{type: 'sample', sample}` (the core's `OrientationSample` JSON)
 * - `{type: 'detections', t_ms, flat, scale}` (the learned detector's output, see
 *   `detector-worker.js`; boxes × `scale` give working-frame pixels)
 * - `{type: 'focus', t_ms, reading}` (the camera's focus, the core's `FocusReading`); what the
 *   optical cue made of the latest one rides on the next reports as `report.optical`
 * - `{type: 'frame', t_ms, bitmap}` (an `ImageBitmap` or `VideoFrame`, transferred) or
 *   `{type: 'frame', t_ms, pixels}` (an RGBA `ArrayBuffer` of the working size, transferred)
 *   → `{type: 'report', report}`
 *
 * Any error → `{type: 'error', name, message}`; after one the engine is dead and the page
 * makes a new worker.
 */
import { loadWasm, EngineHandle } from './engine.js';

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

/** Draws a transferred frame at the working size and returns its RGBA pixels. */
function pixelsOfBitmap(bitmap) {
  try {
    context.drawImage(bitmap, 0, 0, engine.width, engine.height);
  } finally {
    bitmap.close();
  }
  return context.getImageData(0, 0, engine.width, engine.height).data;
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
      const rgba = message.bitmap ? pixelsOfBitmap(message.bitmap) : new Uint8Array(message.pixels);
      engine.writeRgba(rgba);
      const report = engine.processFrame(message.t_ms);
      if (optical) report.optical = optical;
      return { type: 'report', report };
    }
    default:
      throw new Error(`unknown message ${message.type}`);
  }
}

/** `init` and frames are handled strictly in order, one at a time. */
let queue = Promise.resolve();

self.onmessage = (event) => {
  const message = event.data;
  if (message.type === 'sample' || message.type === 'detections' || message.type === 'focus') {
    // Samples are cheap and frequent: handled at once, outside the queue (a sample newer than a
    // queued frame only helps its interpolation). Before `init` has finished they are dropped.
    // Detections likewise: they carry their own frame's time.
    try {
      if (engine && message.type === 'sample') engine.pushSample(message.sample);
      if (engine && message.type === 'detections') engine.pushDetections(message.t_ms, message.flat, message.scale);
      if (engine && message.type === 'focus') optical = { t_ms: message.t_ms, ...engine.pushFocus(message.t_ms, message.reading) };
    } catch (error) {
      engine = null;
      self.postMessage({ type: 'error', name: error?.name ?? 'Error', message: String(error?.message ?? error) });
    }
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

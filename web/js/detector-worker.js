/**
 * The learned detector's Web Worker (SSD-MobileNetV2, OpenImages v4): the network runs in
 * LiteRT.js on the model's original TFLite file; the tiles, the network's input, the box
 * decoding and the NMS are the core's, in a small WASM module (`sightline_web_ssd`). Megabytes
 * in all, so loaded only once the classical path already warns. It never blocks the engine's
 * worker: detections are sent back with their frame's time and the page forwards them to the
 * engine, which fuses them with what it sees itself.
 *
 * A classic worker, not a module one: LiteRT loads its emscripten build with `importScripts`.
 * Its ES modules (the core's and `frame-input.js`) are loaded with `import()`.
 *
 * Messages in:
 * - `{type: 'init', width, height, minScore}` → `{type: 'ready', loadMs, build}`
 * - `{type: 'frame', t_ms, bitmap, horizonRow, calm}` (an `ImageBitmap` of `width × height`,
 *   transferred; `horizonRow` in its pixels or null; `calm`: the calm turns of the tiles) → `{type: 'detections', t_ms, flat,
 *   looked, ms, networkMs, tiles, round}` with `flat` = `[class, score, x1, y1, x2, y2, cut]`
 *   per detection (`cut`: the sides its tile cut, bits 1 left, 2 top, 4 right, 8 bottom) and `looked` = `[x0, y0, side]` per tile it ran, in its pixels; `ms` the whole
 *   frame's time, `networkMs` LiteRT's share of it, both in ms; `tiles` how many it ran (this
 *   frame's turn of the plan) and `round` in how many frames every full-frame tile of the plan
 *   runs once (the horizon tiles run once in two rounds);
 *   `input` how the frame went in (`copied` by `VideoFrame.copyTo`, or `drawn`).
 *
 * Any error → `{type: 'error', name, message}`; the page then goes on without it.
 */
/* global self */
const base = self.location.href;
const SSD_JS = new URL('../pkg-ssd/sightline_web_ssd.js', base).href;
const FRAME_INPUT_JS = new URL('frame-input.js', base).href;
const SSD_WASM = new URL('../pkg-ssd/sightline_web_ssd_bg.wasm', base).href;
const LITERT_DIR = new URL('../vendor/litert/', base).href;
const MODEL_URL = new URL('../models/ssd_mobilenetv2_oidv4_fp16.tflite', base).href;

/** The network's input and output shapes (the model's, checked at load). */
const INPUT_SHAPE = [1, 300, 300, 3];
const OUTPUTS = [
  [1, 1917, 4],
  [1, 1917, 24],
];

/** The core module's memory and detector, LiteRT's `Tensor` class and compiled model, settings. */
let wasm = null;
let detector = null;
let Tensor = null;
let network = null;
let context = null;
let settings = null;
/** The shared frame input (`frame-input.js`). */
let frameInput = null;

/** Fails unless LiteRT's model has the shapes the decoder expects. */
function checkShapes(model) {
  const shape = (d) => Array.from(d.shape).join('×');
  const inputs = model.getInputDetails().map(shape);
  const outputs = model.getOutputDetails().map(shape);
  const expected = [INPUT_SHAPE.join('×'), OUTPUTS.map((s) => s.join('×'))];
  if (inputs.length !== 1 || inputs[0] !== expected[0] || outputs.join() !== expected[1].join()) {
    const error = new Error(`the model takes ${inputs.join(', ')} and gives ${outputs.join(', ')}`);
    error.name = 'ModelError';
    throw error;
  }
}

/** Loads both modules and the model (cached by the service worker after the first time). */
async function load({ width, height, minScore }) {
  const started = performance.now();
  const ssd = await import(SSD_JS);
  frameInput = await import(FRAME_INPUT_JS);
  wasm = await ssd.default({ module_or_path: SSD_WASM });
  detector = new ssd.Detector(width, height);
  const litert = await import(new URL('litert.js', LITERT_DIR).href);
  // LiteRT's emscripten build logs its set-up (INFO, WARNING: no NPU, …) to stderr, which
  // becomes console errors; they are its chatter, not the page's failures, so they go to the
  // debug log. A real failure rejects a promise below and is reported as an error.
  const log = (text) => console.debug(`LiteRT: ${text}`);
  // And it finds its `.wasm` beside the worker unless told otherwise.
  self.Module = { print: log, printErr: log, locateFile: (file) => new URL(file, LITERT_DIR).href };
  await litert.loadLiteRt(LITERT_DIR);
  const response = await fetch(MODEL_URL);
  if (!response.ok) throw new Error(`detector model: HTTP ${response.status}`);
  network = await litert.loadAndCompile(new Uint8Array(await response.arrayBuffer()), { accelerator: 'wasm' });
  checkShapes(network);
  Tensor = litert.Tensor;
  context = new OffscreenCanvas(width, height).getContext('2d', { willReadFrequently: true, alpha: false });
  settings = { width, height, minScore };
  const relaxed = await litert.supportsFeature('relaxedSimd');
  return { type: 'ready', loadMs: performance.now() - started, build: relaxed ? 'relaxed-simd' : 'compat' };
}

/** A fresh `Float32Array` view of the core module's memory (it may have grown since the last). */
const f32 = (ptr, len) => new Float32Array(wasm.memory.buffer, ptr, len);

/**
 * Runs the network on the core's input for one tile and hands its outputs back to the core.
 * Returns the network's time (ms).
 */
async function runTile(index) {
  detector.tile_input(index);
  const input = new Tensor(f32(detector.tensor_ptr(), detector.tensor_len()), INPUT_SHAPE);
  let outputs = [];
  let ms = 0;
  try {
    const before = performance.now();
    outputs = await network.run(input);
    ms = performance.now() - before;
    f32(detector.boxes_ptr(), detector.boxes_len()).set(outputs[0].toTypedArray());
    f32(detector.logits_ptr(), detector.logits_len()).set(outputs[1].toTypedArray());
  } finally {
    input.delete();
    for (const output of outputs) output.delete();
  }
  detector.decode_tile(index, settings.minScore);
  return ms;
}

/**
 * Puts a transferred frame into the core's frame buffer (see `inputFrame`). Messages are handled
 * one at a time, so nothing else calls into the module during the copy.
 */
function input(bitmap) {
  const { width, height } = settings;
  return frameInput.inputFrame(bitmap, {
    width,
    height,
    context,
    copy: (frame) => detector.copyFrame(frame),
    write: (rgba) => new Uint8Array(wasm.memory.buffer, detector.input_ptr(), detector.input_len()).set(rgba),
  });
}

/** Runs the detector on one frame. */
async function detect({ t_ms, bitmap, horizonRow, calm }) {
  const how = await input(bitmap);
  const started = performance.now();
  const tiles = detector.plan(horizonRow ?? undefined, calm === true);
  let networkMs = 0;
  for (let i = 0; i < tiles; i++) networkMs += await runTile(i);
  const flat = detector.finish();
  const looked = detector.looked();
  const ms = performance.now() - started;
  return { type: 'detections', t_ms, flat, looked, ms, networkMs, tiles, round: detector.round(), input: how };
}

let queue = Promise.resolve();

self.onmessage = (event) => {
  const message = event.data;
  queue = queue
    .then(() => (message.type === 'init' ? load(message) : detect(message)))
    .then((reply) => self.postMessage(reply, reply.flat ? [reply.flat.buffer, reply.looked.buffer] : []))
    .catch((error) => {
      message.bitmap?.close?.();
      self.postMessage({ type: 'error', name: error?.name ?? 'Error', message: String(error?.message ?? error) });
    });
};

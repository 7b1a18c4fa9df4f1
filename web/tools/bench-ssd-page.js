/**
 * The page of `web/tools/bench-ssd.mjs`: runs the app's detector worker at two frame sizes and
 * exposes `window.benchSsd(rounds, iters)`, which resolves to the medians (ms) and ratios.
 */
import { detectorSize } from '../js/detector-link.js';

const WORKER = new URL('../js/detector-worker.js', import.meta.url);

/** A detector worker for `width × height` frames, ready. */
async function worker(width, height) {
  const w = new Worker(WORKER, { name: `bench-${width}x${height}` });
  const ready = await ask(w, { type: 'init', width, height, minScore: 0.4 });
  return { w, width, height, ready };
}

/** Posts `message` and resolves to the worker's reply (rejects on its error). */
function ask(w, message, transfer = []) {
  return new Promise((resolve, reject) => {
    w.onmessage = (event) => (event.data.type === 'error' ? reject(new Error(event.data.message)) : resolve(event.data));
    w.postMessage(message, transfer);
  });
}

/** A deterministic frame: gradients and blocks (the content does not change the cost). */
function bitmap(width, height) {
  const canvas = new OffscreenCanvas(width, height);
  const g = canvas.getContext('2d');
  for (let y = 0; y < height; y += 32) {
    for (let x = 0; x < width; x += 32) {
      g.fillStyle = `rgb(${x % 256}, ${y % 256}, ${((x + y) >> 5) & 1 ? 200 : 40})`;
      g.fillRect(x, y, 32, 32);
    }
  }
  return canvas.transferToImageBitmap();
}

/** Runs `iters` frames through `d`, with `horizonRow` (pixels, or null for no horizon tiles). */
async function frames(d, iters, horizonRow) {
  const replies = [];
  for (let i = 0; i < iters; i++) {
    const b = bitmap(d.width, d.height);
    replies.push(await ask(d.w, { type: 'frame', t_ms: i, bitmap: b, horizonRow }, [b]));
  }
  return replies;
}

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const fixed = (v) => Number(v.toFixed(2));

window.benchSsd = async (rounds, iters) => {
  const size = detectorSize(320, 240);
  const app = await worker(size.width, size.height);
  const one = await worker(300, 300);
  // The app's frame with a level phone's horizon (mid-height): its turn of the plan's square
  // tiles and the horizon's (`app_frames_a_round` frames run every tile once); the 300 × 300
  // frame without one: a single tile, one inference.
  const level = size.height / 2;
  await frames(app, 2, level); // warm-up
  await frames(one, 2, null);
  const appMs = [];
  const oneMs = [];
  const networkMs = [];
  let tiles = 0;
  let round = 1;
  for (let r = 0; r < rounds; r++) {
    const a = await frames(app, iters, level);
    const o = await frames(one, iters, null);
    if (o.some((x) => x.tiles !== 1)) throw new Error('the 300 × 300 frame must be one tile');
    appMs.push(median(a.map((x) => x.ms)));
    oneMs.push(median(o.map((x) => x.ms)));
    networkMs.push(median(o.map((x) => x.networkMs)));
    tiles = a[0].tiles;
    round = a[0].round;
  }
  app.w.terminate();
  one.w.terminate();
  const litert = median(networkMs);
  return {
    rounds,
    iters,
    build: one.ready.build,
    app_frame: `${size.width}x${size.height}`,
    app_frame_tiles: tiles,
    app_frames_a_round: round,
    app_frame_ms: fixed(median(appMs)),
    detector_inference_ms: fixed(median(oneMs)),
    litert_inference_ms: fixed(litert),
    app_frame_over_litert: fixed(median(appMs) / litert),
    detector_inference_over_litert: fixed(median(oneMs) / litert),
  };
};

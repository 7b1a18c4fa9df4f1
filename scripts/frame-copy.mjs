#!/usr/bin/env node
/**
 * How a camera frame goes into WASM memory (issue 14, item 3), timed in one headless Chromium
 * worker, rounds interleaved: an `ImageBitmap` of the working size (320 × 240, noise, as the
 * camera pump grabs it) put into a `WebAssembly.Memory` buffer
 * - `drawn`: drawn on an OffscreenCanvas, `getImageData`, then `Uint8Array.set` (two copies,
 *   the fallback where there is no `VideoFrame`);
 * - `copied`: `new VideoFrame(bitmap)` and `copyTo` as RGBA straight into the buffer (one copy,
 *   what the engine's worker does, through `copyFrame` in web/src/lib.rs).
 * Each bitmap is made fresh (as each camera grab is), outside the timed part.
 *
 * Run: `node scripts/frame-copy.mjs [--rounds 5] [--iters 50]`. Prints one JSON line: the
 * median ms per frame of each way, and their ratio. A measurement, not a test.
 */
import { launch } from '../tests/e2e/helpers.mjs';

const arg = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? Number(process.argv[i + 1]) : fallback;
};
const ROUNDS = arg('rounds', 5);
const ITERS = arg('iters', 50);

/** Runs in the worker: the median ms per frame of both ways over `rounds` interleaved rounds. */
const WORKER = `
onmessage = async ({ data: { rounds, iters } }) => {
  const [w, h] = [320, 240];
  const memory = new WebAssembly.Memory({ initial: 16 });
  const view = () => new Uint8Array(memory.buffer, 4096, w * h * 4);
  const source = new OffscreenCanvas(w, h);
  const noise = source.getContext('2d');
  const pixels = noise.createImageData(w, h);
  const context = new OffscreenCanvas(w, h).getContext('2d', { willReadFrequently: true, alpha: false });
  const bitmap = async (seed) => {
    for (let i = 0; i < pixels.data.length; i++) pixels.data[i] = i % 4 === 3 ? 255 : (i * 31 + seed * 17) & 255;
    noise.putImageData(pixels, 0, 0);
    return createImageBitmap(source);
  };
  const ways = {
    drawn: async (b) => {
      context.drawImage(b, 0, 0, w, h);
      b.close();
      view().set(context.getImageData(0, 0, w, h).data);
    },
    copied: async (b) => {
      const frame = new VideoFrame(b, { timestamp: 0 });
      b.close();
      await frame.copyTo(view(), { format: 'RGBA' });
      frame.close();
    },
  };
  const times = { drawn: [], copied: [] };
  for (let r = 0; r < rounds; r++) {
    for (const [name, way] of Object.entries(ways)) {
      let ms = 0;
      for (let i = 0; i < iters; i++) {
        const b = await bitmap(r * iters + i);
        const t0 = performance.now();
        await way(b);
        ms += performance.now() - t0;
      }
      times[name].push(ms / iters);
    }
  }
  const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
  postMessage({ drawn_ms: median(times.drawn), copied_ms: median(times.copied) });
};`;

const browser = await launch();
try {
  const page = await browser.newPage();
  const result = await page.evaluate(({ source, rounds, iters }) => new Promise((resolve, reject) => {
    const worker = new Worker(URL.createObjectURL(new Blob([source], { type: 'text/javascript' })));
    worker.onmessage = ({ data }) => resolve(data);
    worker.onerror = (e) => reject(new Error(e.message));
    worker.postMessage({ rounds, iters });
  }), { source: WORKER, rounds: ROUNDS, iters: ITERS });
  const ratio = result.copied_ms / result.drawn_ms;
  const ms = (x) => Number(x.toFixed(3));
  console.log(JSON.stringify({ frame: '320x240', rounds: ROUNDS, iters: ITERS, drawn_ms: ms(result.drawn_ms), copied_ms: ms(result.copied_ms), copied_over_drawn: ms(ratio) }));
} finally {
  await browser.close();
}

#!/usr/bin/env node
/**
 * The learned detector's time per 300×300 inference in WASM (Node, SIMD) against native code in
 * the same run: `node web/tools/bench-ssd.mjs [--iters 20] [--rounds 5] [--native target/release/sightline]`.
 * Both run the same model on the same synthetic frame; the ratio is what matters (absolute times
 * drift between runs and machines). Prints one JSON line.
 */
import { readFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';

const root = join(dirname(fileURLToPath(import.meta.url)), '../..');
const arg = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? process.argv[i + 1] : fallback;
};
const iters = Number(arg('iters', '20'));
const native = arg('native', join(root, 'target/release/sightline'));

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

/** A deterministic 300×300 RGBA frame: gradients and blocks (the content does not change the cost). */
function frame() {
  const rgba = new Uint8Array(300 * 300 * 4);
  for (let y = 0; y < 300; y++) {
    for (let x = 0; x < 300; x++) {
      const i = (y * 300 + x) * 4;
      const block = ((x >> 5) + (y >> 5)) & 1;
      rgba.set([x % 256, y % 256, block ? 200 : 40, 255], i);
    }
  }
  return rgba;
}

const { default: init, Detector } = await import(join(root, 'web/pkg-ssd/sightline_web_ssd.js'));
const wasm = await init({ module_or_path: readFileSync(join(root, 'web/pkg-ssd/sightline_web_ssd_bg.wasm')) });
const detector = new Detector(readFileSync(join(root, 'web/models/ssd_mobilenetv2_oidv4.onnx')), 300, 300);
new Uint8Array(wasm.memory.buffer, detector.input_ptr(), detector.input_len()).set(frame());
// Rounds alternate WASM and native, so that both see the same machine load; the ratio is taken
// per round and its median reported with its range.
const rounds = Number(arg('rounds', '5'));
const wasmRound = () => {
  const times = [];
  for (let i = 0; i < iters; i++) {
    const t0 = performance.now();
    detector.detect(undefined, 0.4);
    times.push(performance.now() - t0);
  }
  return median(times);
};
const nativeRound = () =>
  JSON.parse(execFileSync(native, ['bench-ssd', '--iters', String(iters)], { encoding: 'utf8' })).median_ms;
for (let i = 0; i < 3; i++) detector.detect(undefined, 0.4); // warm-up
const wasmMs = [];
const nativeMs = [];
for (let r = 0; r < rounds; r++) {
  wasmMs.push(wasmRound());
  nativeMs.push(nativeRound());
}
const ratios = wasmMs.map((w, r) => w / nativeMs[r]);
const fixed = (v) => Number(v.toFixed(2));
console.log(
  JSON.stringify({
    iters,
    rounds,
    wasm_ms: fixed(median(wasmMs)),
    native_ms: fixed(median(nativeMs)),
    wasm_over_native: fixed(median(ratios)),
    ratio_range: [fixed(Math.min(...ratios)), fixed(Math.max(...ratios))],
  }),
);

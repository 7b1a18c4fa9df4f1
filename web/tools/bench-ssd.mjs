#!/usr/bin/env node
/**
 * The learned detector's cost in the browser engine: `node web/tools/bench-ssd.mjs [--browser]
 * [--rounds 5] [--iters 5]`. In one headless Chromium page (Debian's, `CHROMIUM` to change it),
 * rounds interleaved so that all three see the same machine load, it times:
 * - one app-sized detector frame: the app's own worker (`web/js/detector-worker.js`) at the
 *   detector's frame size (640 × 480) with a level phone's horizon, so the app's tile plan
 *   (one frame runs its turn of the plan's tiles; `app_frames_a_round` frames run them all);
 * - one inference through the app's detector: the same worker on a 300 × 300 frame (one tile),
 *   core input and decoding included;
 * - one bare LiteRT.js inference of the same model: the network's share of the previous line.
 * Prints one JSON line with the medians (ms) and the ratios to LiteRT's inference. `--browser`
 * is the only mode (the network no longer runs outside a browser) and is accepted for the
 * scripts that pass it. A benchmark, never a timed assertion: CI runs it as a smoke test.
 */
import { chromium } from 'playwright-core';
import { startServer } from './serve.mjs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '../..');
const arg = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? Number(process.argv[i + 1]) : fallback;
};
const rounds = arg('rounds', 5);
const iters = arg('iters', 5);

const server = await startServer({ root, port: 0, host: '127.0.0.1' });
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium' });
try {
  const page = await browser.newPage();
  page.on('pageerror', (error) => console.error(`page error: ${error.message}`));
  await page.goto(`${server.url}web/tools/bench-ssd.html`);
  const result = await page.evaluate(({ rounds, iters }) => window.benchSsd(rounds, iters), { rounds, iters });
  console.log(JSON.stringify(result));
} finally {
  await browser.close();
  await server.close();
}

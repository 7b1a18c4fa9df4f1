/**
 * Browser soak: the sample recording runs for `SOAK_SECONDS` (default 30; the on-demand soak,
 * `scripts/soak-browser.sh`, runs 300), and the page's JS heap (after a garbage collection)
 * and the engine worker's WASM memory end within 10 % of where they were after the warm-up
 * (the first third, at most 60 s).
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { setUp, spiedContext, openPage, reports, waitFor } from './helpers.mjs';

const SECONDS = Number(process.env.SOAK_SECONDS ?? 30);
const WARM_UP_S = Math.min(60, SECONDS / 3);
/** Memory may end this much above its post-warm-up level. */
const TOLERANCE = 0.1;

const env = setUp();

/**
 * The page's JS heap after a collection, and the engine worker's WASM memory (bytes). The
 * test's own records (every report, up to 600 of them, every sound, spoken text and live-region
 * line: `helpers.mjs`) are emptied first: they grow for the first minute of any run, by about
 * 0.25 MiB over this soak, and they are not the app's.
 */
async function memory(page, cdp) {
  await page.evaluate(() => {
    for (const records of [window.__reports, window.__tones, window.__spoken, window.__live]) records.length = 0;
  });
  await cdp.send('HeapProfiler.collectGarbage');
  const { usedSize } = await cdp.send('Runtime.getHeapUsage');
  const worker = page.workers().find((w) => w.url().endsWith('/worker.js'));
  const wasm = await worker.evaluate(async () => {
    const engine = await import(new URL('./engine.js', self.location.href).href);
    return (await engine.loadWasm()).memory.buffer.byteLength;
  });
  return { heap: usedSize, wasm };
}

const mib = (bytes) => (bytes / 1048576).toFixed(2);

test(`soak: ${SECONDS} s of the sample, memory flat after the warm-up`, async () => {
  const context = await spiedContext(env.browser, { serviceWorkers: 'block' });
  try {
    const { page, errors } = await openPage(context, `${env.server.url}?source=sample`);
    const cdp = await context.newCDPSession(page);
    await page.click('#start');
    assert.ok(await waitFor(async () => (await reports(page)).length > 0, 20000), 'running');
    await page.waitForTimeout(WARM_UP_S * 1000);
    const warm = await memory(page, cdp);
    const samples = [warm];
    const end = Date.now() + (SECONDS - WARM_UP_S) * 1000;
    while (Date.now() < end) {
      await page.waitForTimeout(Math.min(30000, Math.max(1000, end - Date.now())));
      samples.push(await memory(page, cdp));
    }
    const last = samples.at(-1);
    assert.ok(await waitFor(async () => (await reports(page)).length > 0, 5000), 'still running');
    const count = await page.evaluate(() => window.__reports.at(-1)?.t_ms);
    console.log(
      `[soak] ${SECONDS} s (warm-up ${WARM_UP_S} s), sample time ${(count / 1000).toFixed(0)} s: JS heap ${mib(warm.heap)} → ${mib(last.heap)} MiB, ` +
        `engine WASM ${mib(warm.wasm)} → ${mib(last.wasm)} MiB; samples ${samples.map((s) => `${mib(s.heap)}/${mib(s.wasm)}`).join(', ')}`,
    );
    assert.ok(last.heap <= warm.heap * (1 + TOLERANCE), `JS heap grew ${((last.heap / warm.heap - 1) * 100).toFixed(1)} %`);
    assert.ok(last.wasm <= warm.wasm * (1 + TOLERANCE), `WASM memory grew ${((last.wasm / warm.wasm - 1) * 100).toFixed(1)} %`);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

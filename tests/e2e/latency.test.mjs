/**
 * Obstacles outrank advice: the first warning is heard within 1.0 s of the first report that
 * holds the obstacle, whatever else is being said — here the start-up messages, an ignored
 * link setting, the default-camera note and the screen-lock note (the wake lock refused), all
 * said by a simulated voice at 55 ms a character. Measured over several runs: a box 2 m ahead
 * from the first frame, and an approach from 6 m. `LATENCY_RUNS` (default 2 of each) sets how
 * many; the distribution is printed.
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { setUp, launch, spiedContext, openPage, spokenTimed, reports, holdOrientation, waitFor, writeClip, boxAt, parseWarning } from './helpers.mjs';

const CAMERA = { height_m: 1.4, pitch_deg: 35, hfov_deg: 65 };
/** No `hfov`: the default camera, so the default-camera note is said too. */
const QUERY = `?height=${CAMERA.height_m}&warn=5&units=yards`;
const RUNS = Number(process.env.LATENCY_RUNS ?? 2);
/** The goal (ms). */
const FIRST_WARNING_MS = 1000;

const env = setUp({ browser: false });
const latencies = [];
/** Start tap → first report (ms), per run. */
const startUps = [];

/** One run: returns the first warning's latency after the first report holding an obstacle (ms). */
async function firstWarning(name, sceneAt, durationMs) {
  const { path } = writeClip(name, sceneAt, { durationMs });
  const browser = await launch({ clip: path });
  try {
    const context = await spiedContext(browser, { serviceWorkers: 'block' }, { wakeLock: 'refused' });
    const { page } = await openPage(context, env.server.url + QUERY);
    const release = await holdOrientation(page, { beta: 90 - CAMERA.pitch_deg });
    const startMs = await page.evaluate(() => performance.now());
    await page.click('#start');
    const heard = await waitFor(async () => (await spokenTimed(page)).find((s) => parseWarning(s.text)), 20000, 100);
    const said = await spokenTimed(page);
    // The first report holding the obstacle within the warning distance (5 m): a warning is due.
    const first = (await reports(page)).find((r) => r.obstacles.some((o) => o.distance_m <= 5));
    const firstReportMs = await page.evaluate(() => window.__firstReportMs);
    await release();
    await context.close();
    assert.ok(heard && first, `[${name}] no warning: ${JSON.stringify(said)}`);
    startUps.push(firstReportMs - startMs);
    console.log(`[${name}] start-up: the first report ${Math.round(firstReportMs - startMs)} ms after Start (no service worker: the modules fetched and compiled)`);
    const zero = said[0].at_ms;
    for (const { text, at_ms, whole } of said) console.log(`[${name}] ${((at_ms - zero) / 1000).toFixed(2)} s: "${text}"${whole ? '' : ' (cut off)'}`);
    const latency = heard.at_ms - first.arrived_ms;
    console.log(`[${name}] first report with the obstacle at ${((first.arrived_ms - zero) / 1000).toFixed(2)} s; first warning ${Math.round(latency)} ms later`);
    return latency;
  } finally {
    await browser.close();
  }
}

for (let run = 1; run <= RUNS; run++) {
  test(`run ${run}: a box 2 m ahead from the first frame is warned of within 1 s, whatever is being said`, async () => {
    const latency = await firstWarning(`latency-still-${run}`, () => ({ camera: CAMERA, box: boxAt(2, 0), wall_y_m: 10 }), 100);
    latencies.push({ scene: 'still 2 m', latency });
    assert.ok(latency <= FIRST_WARNING_MS, `${Math.round(latency)} ms`);
  });
  test(`run ${run}: an approach from 6 m is warned of within 1 s of the first report that holds it`, async () => {
    const sceneAt = (t_ms) => ({ camera: CAMERA, box: boxAt(Math.max(1.5, 6 - t_ms / 1500), 0), wall_y_m: 12 });
    // 4 s of it (the camera then loops): the warning is due within 5 m, reached after 1.5 s.
    // Each frame differs, so each is rendered: 8 s took CI's concurrent e2e run 130 s.
    const latency = await firstWarning(`latency-approach-${run}`, sceneAt, 4000);
    latencies.push({ scene: 'approach from 6 m', latency });
    assert.ok(latency <= FIRST_WARNING_MS, `${Math.round(latency)} ms`);
  });
}

test('the distribution', () => {
  const ms = latencies.map((l) => Math.round(l.latency)).sort((a, b) => a - b);
  console.log(`first-warning latency over ${ms.length} runs (ms): ${ms.join(', ')}; median ${ms[Math.floor(ms.length / 2)]}, max ${ms.at(-1)}`);
  const up = startUps.map(Math.round).sort((a, b) => a - b);
  console.log(`start-up, Start tap to first report, over ${up.length} runs (ms): ${up.join(', ')}; median ${up[Math.floor(up.length / 2)]}`);
  assert.ok(ms.length > 0 && up.every(Number.isFinite));
});

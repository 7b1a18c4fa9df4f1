/**
 * The whole path with a fake camera: a synthetic scene rendered by the independent JS renderer
 * is played as the camera (`.y4m`), the orientation comes from CDP, and the test listens to
 * what the page says. Two scenes: a box 2 m ahead, and a box 4 m away on the left.
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  setUp, launch, spiedContext, openPage, spoken, spokenTimed, reports, tones, holdOrientation, waitFor,
  parseWarning, directionOf, writeClip, boxAt,
} from './helpers.mjs';

const CAMERA = { height_m: 1.4, pitch_deg: 35, hfov_deg: 65 };
const QUERY = `?height=${CAMERA.height_m}&hfov=${CAMERA.hfov_deg}&warn=5`;

const env = setUp({ browser: false });

/**
 * Plays `scene` as the camera and returns what was said (all phrases, warnings parsed) within
 * `listenMs` of the first report, plus the last reports for diagnosis. With `until` (a test of
 * the timed utterances) it listens on, up to `untilMs` in all, until `until` holds, then for
 * `listenMs` more: a slow machine's extra notices ("detection is slow…") delay what follows them
 * without making it wrong, and what a test waits for must still be heard once, not twice.
 */
async function listen(name, scene, listenMs = 9000, query = QUERY, { until, untilMs = 40000 } = {}) {
  const { path, truth } = writeClip(name, () => scene);
  const browser = await launch({ clip: path });
  try {
    const context = await spiedContext(browser, { serviceWorkers: 'block' });
    const { page, errors } = await openPage(context, env.server.url + query);
    const release = await holdOrientation(page, { beta: 90 - CAMERA.pitch_deg });
    await page.click('#start');
    const first = await waitFor(async () => (await reports(page)).length > 0, 10000);
    assert.ok(first, `no report within 10 s; said: ${JSON.stringify(await spoken(page))}; errors: ${errors.join(' | ')}`);
    if (until) await waitFor(async () => until(await spokenTimed(page)), untilMs);
    await page.waitForTimeout(listenMs);
    const said = await spoken(page);
    const utterances = await spokenTimed(page);
    const all = await reports(page);
    const last = all.slice(-3);
    const estimates = all.filter((r) => r.warning).map((r) => r.warning);
    const sounds = await tones(page);
    await release();
    await context.close();
    const inputs = [...new Set(all.map((r) => r.input))];
    return { truth, said, utterances, warnings: said.map(parseWarning).filter(Boolean), estimates, last, errors, sounds, inputs };
  } finally {
    await browser.close();
  }
}

/** Asserts one spoken warning is within 10 % of the truth with the right direction. */
function assertHeard(name, { truth, said, warnings, estimates, last, errors }) {
  const direction = directionOf(truth.bearing_deg);
  console.log(`[${name}] truth: ${truth.distance_m.toFixed(2)} m, bearing ${truth.bearing_deg.toFixed(1)}° (${direction})`);
  for (const text of said) console.log(`[${name}] spoken: "${text}"`);
  for (const w of estimates) {
    console.log(`[${name}] engine warning: ${w.distance_m.toFixed(3)} m, bearing ${w.bearing_deg.toFixed(1)}°, ${w.urgency}, ${w.method}`);
  }
  const good = warnings.find(
    (w) => Math.abs(w.distance_m - truth.distance_m) <= 0.1 * truth.distance_m && w.direction === direction,
  );
  assert.ok(
    good,
    `[${name}] no spoken warning within 10 % of ${truth.distance_m.toFixed(2)} m, ${direction}.\n` +
      `spoken: ${JSON.stringify(said)}\nlast reports: ${JSON.stringify(last)}\npage errors: ${errors.join(' | ')}`,
  );
  console.log(`[${name}] OK: "${good.distance_m} metres, ${good.direction}" vs truth ${truth.distance_m.toFixed(2)} m ${direction}`);
}

test('a box 2 m ahead is announced at 2 m (±10 %), "ahead"; every camera frame goes into WASM memory in one copy', async () => {
  const scene = { camera: CAMERA, box: boxAt(2.0, 0), wall_y_m: 10 };
  const heard = await listen('box-2m-ahead', scene);
  assertHeard('2 m ahead', heard);
  // The engine's worker says how each frame went in: `copied` is VideoFrame.copyTo straight
  // into the engine's buffer (web/src/lib.rs `copyFrame`), the one copy per frame.
  assert.deepEqual(heard.inputs, ['copied'], 'each frame copied once, by VideoFrame.copyTo');
});

test('a box 4 m away on the left is announced at 4 m (±10 %), "left", and its pulses pan left', async () => {
  const scene = { camera: CAMERA, box: boxAt(4.0, -14), wall_y_m: 10 };
  const heard = await listen('box-4m-left', scene);
  assertHeard('4 m left', heard);
  const pulses = heard.sounds.filter((s) => s.kind === 'pulse');
  console.log(`[4 m left] ${pulses.length} pulses, pan ${pulses.map((p) => p.pan.toFixed(2)).slice(0, 5).join(', ')}…`);
  assert.ok(pulses.length > 3, 'pulses while the box is within the warning distance (5 m here)');
  assert.ok(pulses.every((p) => p.pan < -0.2), 'panned toward the left');
});

test('with the default camera model the page says once that distances are uncalibrated', async () => {
  const scene = { camera: CAMERA, box: boxAt(2.0, 0), wall_y_m: 10 };
  const note = 'Distances use a default camera setting; calibrate for accuracy.';
  const heardWhole = (utterances) => utterances.some((u) => u.whole && u.text === note);
  // After it is heard whole, 8 s more: long enough for a wrongly repeated notice to come back.
  const { utterances } = await listen('box-2m-default-camera', scene, 8000, '?height=1.4', { until: heardWhole });
  for (const { text, whole } of utterances) console.log(`[default camera] spoken: "${text}"${whole ? '' : ' (cut off)'}`);
  // Heard to the end once (a message cut off by a warning is said again, whole, after it).
  const notes = utterances.filter((u) => u.whole && u.text === note);
  assert.equal(notes.length, 1, `utterances: ${JSON.stringify(utterances)}`);
});

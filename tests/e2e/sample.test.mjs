/**
 * No camera: the page says so and plays the bundled sample recording through the real engine,
 * and speaks its warnings. Checked against the recording's own truth.
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT, setUp, spiedContext, spoken, reports, waitFor, parseWarning, directionOf } from './helpers.mjs';

const env = setUp();

const recording = () => JSON.parse(readFileSync(join(ROOT, 'web/sample/walk/recording.json'), 'utf8'));

/** The recording's truth at a timeline time (loops shifted by the period). */
function truthAt(rec, t_ms) {
  const step = rec.frames[1].t_ms - rec.frames[0].t_ms;
  const period = rec.frames[rec.frames.length - 1].t_ms + step;
  const local = t_ms % period;
  return rec.truth.reduce((best, entry) => (Math.abs(entry.t_ms - local) < Math.abs(best.t_ms - local) ? entry : best));
}

test('without a camera the sample recording plays and its warnings are spoken', async () => {
  const context = await spiedContext(env.browser, { serviceWorkers: 'block' });
  const page = await context.newPage();
  await page.goto(env.server.url);
  await page.click('#start');
  const heard = await waitFor(async () => (await spoken(page)).some((text) => parseWarning(text)), 20000);
  // Keep listening for most of a loop, to print what a newcomer hears.
  if (heard) await page.waitForTimeout(8000);
  const said = await spoken(page);
  const all = await reports(page);
  const rec = recording();
  for (const text of said) console.log(`[sample] spoken: "${text}"`);
  const checked = all
    .filter((r) => r.warning)
    .map((r) => ({ t_ms: r.t_ms, warning: r.warning, truth: truthAt(rec, r.t_ms) }));
  for (const { t_ms, warning, truth } of checked) {
    console.log(
      `[sample] t=${(t_ms / 1000).toFixed(1)} s "${warning.phrase}" (engine ${warning.distance_m.toFixed(2)} m, ` +
        `${warning.bearing_deg.toFixed(1)}°) vs truth ${truth.distance_m.toFixed(2)} m, ${truth.bearing_deg.toFixed(1)}°`,
    );
  }
  assert.ok(said.some((text) => text.startsWith('No camera found. Playing the sample recording')), `said: ${JSON.stringify(said)}`);
  assert.ok(heard, `no warning spoken within 20 s; said: ${JSON.stringify(said)}; last report: ${JSON.stringify(all.at(-1))}`);
  assert.equal(await page.textContent('#said').then((t) => t.length > 0), true, 'the live region shows what was said');
  const right = checked.find(
    ({ warning, truth }) =>
      Math.abs(warning.distance_m - truth.distance_m) <= 0.1 * truth.distance_m &&
      warning.direction === directionOf(truth.bearing_deg),
  );
  assert.ok(right, 'at least one spoken warning agrees with the recording truth (±10 %, same direction)');
  await context.close();
});

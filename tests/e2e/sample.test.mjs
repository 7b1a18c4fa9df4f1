/**
 * No camera: the page says so and plays the bundled sample recording through the real engine,
 * and speaks its warnings. Every warning is checked against the recording's own truth at the
 * frame it was given for: its distance within tilt's error model, its side, and its words.
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT, setUp, spiedContext, spoken, reports, waitFor, parseWarning, directionOf, tiltAllowedM, spokenRange } from './helpers.mjs';
import { WALK, pixelCamera } from '../../web/sample/render.mjs';

const env = setUp();

const recording = () => JSON.parse(readFileSync(join(ROOT, 'web/sample/walk/recording.json'), 'utf8'));

/** The recording's truth at a timeline time (loops shifted by the period). */
function truthAt(rec, t_ms) {
  const step = rec.frames[1].t_ms - rec.frames[0].t_ms;
  const period = rec.frames[rec.frames.length - 1].t_ms + step;
  const local = t_ms % period;
  return rec.truth.reduce((best, entry) => (Math.abs(entry.t_ms - local) < Math.abs(best.t_ms - local) ? entry : best));
}

/** The report's obstacle that its warning is about, in short: its box, method, label and SD. */
function warnedObstacle(report) {
  const o = report.obstacles.find((x) => Math.abs(x.distance_m - report.warning.distance_m) < 1e-9);
  if (!o) return 'no obstacle of the report';
  return `track ${o.id}, box [${o.box.map((v) => Math.round(v)).join(',')}], ${o.method}, ${o.label ?? 'unnamed'}, σ ${o.sigma_m.toFixed(2)} m`;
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
    .map((r) => ({ t_ms: r.t_ms, warning: r.warning, truth: truthAt(rec, r.t_ms), obstacle: warnedObstacle(r) }));
  for (const { t_ms, warning, truth } of checked) {
    console.log(
      `[sample] t=${(t_ms / 1000).toFixed(1)} s "${warning.phrase}" (engine ${warning.distance_m.toFixed(2)} m, ` +
        `${warning.bearing_deg.toFixed(1)}°) vs truth ${truth.distance_m.toFixed(2)} m, ${truth.bearing_deg.toFixed(1)}°`,
    );
  }
  assert.ok(said.some((text) => text.startsWith('No camera found. Playing the sample recording')), `said: ${JSON.stringify(said)}`);
  assert.ok(heard, `no warning spoken within 20 s; said: ${JSON.stringify(said)}; last report: ${JSON.stringify(all.at(-1))}`);
  assert.equal(await page.textContent('#said').then((t) => t.length > 0), true, 'the live region shows what was said');
  // Tolerance: tilt's error model at 3 σ — the foot row's 1.5 px over the walk's focal length;
  // the recording has an orientation sample at every frame's time, so the pitch is exact.
  const model = { height_m: WALK.camera_height_m, focal_px: pixelCamera(WALK.width_px, WALK.height_px, WALK.hfov_deg).f };
  assert.ok(checked.length > 0, 'reports carry the warnings');
  for (const { t_ms, warning, truth, obstacle } of checked) {
    const allowed = tiltAllowedM(truth.distance_m, model);
    // The warned obstacle's own figures, so that a failure says what the engine saw.
    const at = `t=${(t_ms / 1000).toFixed(1)} s "${warning.phrase}" (${obstacle})`;
    console.log(`[sample] ${at}: ${warning.distance_m.toFixed(2)} m vs truth ${truth.distance_m.toFixed(2)} m, allowed ± ${allowed.toFixed(3)} m`);
    assert.ok(Math.abs(warning.distance_m - truth.distance_m) <= allowed, `${at}: ${warning.distance_m.toFixed(2)} m, truth ${truth.distance_m.toFixed(2)} m (± ${allowed.toFixed(2)} m)`);
    const words = spokenRange(warning.phrase);
    assert.ok(words.lo <= truth.distance_m + allowed && words.hi >= truth.distance_m - allowed, `${at} does not say ${truth.distance_m.toFixed(2)} m`);
    assert.equal(warning.direction, directionOf(truth.bearing_deg), `${at}: the side of ${truth.bearing_deg.toFixed(1)}°`);
  }
  await context.close();
});

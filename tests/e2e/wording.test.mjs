/**
 * The wording settings, through the real page and the core's phrase tables: clock-face
 * directions, feet, spoken rounding ("about 2 and a half metres") and a phrase per obstacle
 * for "what's ahead?".
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  setUp, launch, spiedContext, openPage, spoken, reports, holdOrientation, waitFor, writeClip, boxAt, parseWarning,
} from './helpers.mjs';

const CAMERA = { height_m: 1.4, pitch_deg: 35, hfov_deg: 65 };

const env = setUp({ browser: false });

/** Plays a still `scene` with the camera held still; returns what was said and the reports. */
async function listen(name, scene, query) {
  const { path } = writeClip(name, () => scene);
  const browser = await launch({ clip: path });
  try {
    const context = await spiedContext(browser, { serviceWorkers: 'block' });
    const { page } = await openPage(context, `${env.server.url}?height=${CAMERA.height_m}&hfov=${CAMERA.hfov_deg}&warn=5&${query}`);
    const release = await holdOrientation(page, { beta: 90 - CAMERA.pitch_deg });
    await page.click('#start');
    await waitFor(async () => (await spoken(page)).some((t) => parseWarning(t)), 10000);
    const said = await spoken(page);
    const all = await reports(page);
    await release();
    for (const text of said) console.log(`[${name}] spoken: "${text}"`);
    return { said, all };
  } finally {
    await browser.close();
  }
}

test("clock-face directions: a box 3 m away, 20° left, is at 11 o'clock", async () => {
  const { said } = await listen('wording-clock', { camera: CAMERA, box: boxAt(3, -20), wall_y_m: 10 }, 'directions=clock');
  assert.ok(said.some((t) => /^Obstacle, .*, 11 o'clock$/.test(t)), JSON.stringify(said));
});

test('feet: a box 2 m ahead is said in feet (about 6 and a half)', async () => {
  const { said } = await listen('wording-feet', { camera: CAMERA, box: boxAt(2, 0), wall_y_m: 10 }, 'units=feet');
  assert.ok(said.some((t) => /^Obstacle, about (6 and a half|7) feet, ahead$/.test(t)), JSON.stringify(said));
});

test('spoken rounding and a phrase per obstacle: 2.5 m is "about 2 and a half metres"', async () => {
  const { said, all } = await listen('wording-rounding', { camera: CAMERA, box: boxAt(2.5, 0), wall_y_m: 10 }, '');
  assert.ok(said.includes('Obstacle, about 2 and a half metres, ahead'), JSON.stringify(said));
  const described = all.find((r) => r.obstacles.length);
  assert.equal(typeof described?.obstacles[0].phrase, 'string', "each obstacle carries its phrase, for \"what's ahead?\"");
});

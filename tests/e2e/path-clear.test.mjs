/**
 * "Path clear." only when the path was really checked: with the camera pitched 65° down it sees
 * the floor only out to about 1.7 m, so once a box 1.2 m ahead has gone (the clip's second
 * part), nothing beyond that was checked. The page never says "Path clear." then; it asks once
 * for "Point the camera ahead." (The 35° walk of `approach.test.mjs` shows the "clear" that
 * is due.)
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { setUp, launch, spiedContext, openPage, spokenTimed, holdOrientation, waitFor, writeClip, boxAt, parseWarning } from './helpers.mjs';

const CAMERA = { height_m: 1.4, pitch_deg: 65, hfov_deg: 65 };
const SAY = { clear: 'Path clear.', point: 'Point the camera ahead.' };

const env = setUp({ browser: false });

test('the camera at the feet: after the warning, "Point the camera ahead." once, never "Path clear."', async () => {
  // 3 s with the box, then 8 s of bare floor (the clip loops).
  const sceneAt = (t_ms) => ({ camera: CAMERA, ...(t_ms < 3000 ? { box: boxAt(1.2, 0) } : { box: boxAt(30, 0) }), wall_y_m: 40 });
  const { path } = writeClip('path-clear-feet', sceneAt, { durationMs: 11000, fps: 15 });
  const browser = await launch({ clip: path });
  try {
    const context = await spiedContext(browser, { serviceWorkers: 'block' });
    const { page } = await openPage(context, `${env.server.url}?height=${CAMERA.height_m}&hfov=${CAMERA.hfov_deg}`);
    const release = await holdOrientation(page, { beta: 90 - CAMERA.pitch_deg });
    await page.click('#start');
    const warned = await waitFor(async () => (await spokenTimed(page)).find((s) => parseWarning(s.text)), 15000, 100);
    assert.ok(warned, `a warning first: ${JSON.stringify(await spokenTimed(page))}`);
    const pointed = await waitFor(async () => (await spokenTimed(page)).find((s) => s.text === SAY.point), 20000, 200);
    await page.waitForTimeout(4000);
    const said = await spokenTimed(page);
    await release();
    await context.close();
    for (const { text, at_ms } of said) console.log(`[at the feet] ${((at_ms - said[0].at_ms) / 1000).toFixed(2)} s: "${text}"`);
    assert.ok(!said.some((s) => s.text === SAY.clear), 'never "Path clear."');
    assert.ok(pointed, '"Point the camera ahead." instead');
    assert.equal(said.filter((s) => s.text === SAY.point).length, 1, 'once');
  } finally {
    await browser.close();
  }
});

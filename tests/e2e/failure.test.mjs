/**
 * Failure is audible: when the engine cannot run, or stops reporting, the page says so aloud
 * (and restarts it, then gives up after repeated failures) instead of going silent.
 */
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { requireBuild, serveRoot, launch, spiedContext, spoken, reports, waitFor } from './helpers.mjs';

let server;
let browser;
before(async () => {
  requireBuild();
  server = await serveRoot();
  browser = await launch();
});
after(async () => {
  await browser?.close();
  await server?.close();
});

test('an engine that cannot load is spoken, restarted, then given up on', async () => {
  const context = await spiedContext(browser, { serviceWorkers: 'block' });
  await context.route('**/sightline_web_bg.wasm', (route) => route.abort());
  const page = await context.newPage();
  await page.goto(`${server.url}?source=sample`);
  await page.click('#start');
  const gaveUp = await waitFor(async () => (await spoken(page)).some((t) => t.startsWith('Obstacle detection failed')), 20000);
  const said = await spoken(page);
  for (const text of said) console.log(`[failure] spoken: "${text}"`);
  assert.ok(said.some((t) => t.startsWith('Obstacle detection stopped')), `said: ${JSON.stringify(said)}`);
  assert.ok(gaveUp, 'gives up after repeated failures');
  assert.equal(await page.textContent('#start'), 'Start', 'back to the start screen');
  await context.close();
});

test('reports that stop for over a second are spoken and the engine rebuilt', async () => {
  const context = await spiedContext(browser, { serviceWorkers: 'block' });
  const page = await context.newPage();
  await page.goto(`${server.url}?source=sample`);
  await page.click('#start');
  assert.ok(await waitFor(async () => (await reports(page)).length > 0, 15000), 'running');
  // Freeze the sample's frames: the recording's PNGs stop decoding, so no frame reaches the engine.
  await page.evaluate(() => {
    window.createImageBitmap = () => new Promise(() => {});
  });
  const stalled = await waitFor(async () => (await spoken(page)).includes('Obstacle detection stopped. Restarting.'), 5000, 100);
  const said = await spoken(page);
  for (const text of said) console.log(`[watchdog] spoken: "${text}"`);
  assert.ok(stalled, `the stall was not spoken; said: ${JSON.stringify(said)}`);
  await context.close();
});

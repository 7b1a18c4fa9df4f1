/**
 * Offline: after one visit the service worker has precached every file, so with the network
 * off a reload still loads the page and the WASM, and the engine runs (on the sample).
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { setUp, spiedContext, reports, spoken, waitFor } from './helpers.mjs';

const env = setUp();

test('reload with the network off is served by the service worker and still runs', async () => {
  const context = await spiedContext(env.browser, { serviceWorkers: 'allow' });
  const page = await context.newPage();
  await page.goto(`${env.server.url}?source=sample`);
  const cached = await page.evaluate(async () => {
    const registration = await navigator.serviceWorker.ready;
    const names = await caches.keys();
    const cache = await caches.open(names.find((n) => n.startsWith('sightline-')));
    const keys = await cache.keys();
    return { active: Boolean(registration.active), names, count: keys.length, urls: keys.map((k) => new URL(k.url).pathname) };
  });
  console.log(`[offline] caches ${cached.names.join(', ')}: ${cached.count} files precached`);
  assert.ok(cached.active);
  assert.ok(cached.urls.includes('/web/pkg/sightline_web_bg.wasm'), 'the wasm is precached');
  assert.ok(cached.urls.includes('/web/sample/walk/recording.json'), 'the sample is precached');

  await context.setOffline(true);
  // The server is stopped too: nothing can come from the network now.
  await env.server.close();
  env.server = null;
  await page.reload();
  assert.equal(await page.textContent('#start'), 'Start');
  const controlled = await page.evaluate(() => Boolean(navigator.serviceWorker.controller));
  assert.ok(controlled, 'the reloaded page is controlled by the service worker');
  await page.click('#start');
  const ran = await waitFor(async () => (await reports(page)).some((r) => r.status === 'ok'), 15000);
  assert.ok(ran, `no report offline; said: ${JSON.stringify(await spoken(page))}`);
  console.log(`[offline] reloaded offline and the engine ran: ${(await reports(page)).length} reports`);
  await context.close();
});

/**
 * Offline: after one visit the service worker has precached every file — each checked against
 * the build's hash — so with the network off a reload still loads the page and the WASM, and
 * the engine runs (on the sample). Persistent storage is asked for; "Ready to work offline." is
 * said once. A file that is not the build's is never cached; a new version takes over only
 * when Sightline is stopped; a phone with no room for the learned detector says so once and
 * goes on without it.
 *
 * These tests serve the repo root themselves, so that a file can be changed under the page.
 */
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { createServer } from 'node:http';
import { readFile, stat } from 'node:fs/promises';
import { extname, join } from 'node:path';
import { MIME } from '../../web/tools/serve.mjs';
import { ROOT, requireBuild, launch, spiedContext, reports, spoken, waitFor } from './helpers.mjs';

const SAY = {
  ready: 'Ready to work offline.',
  noRoom: 'There is not enough storage on this phone to keep the object detector for offline use: without a network, warnings will not name objects.',
  updated: 'Sightline was updated to a new version.',
};

/**
 * Serves the repo root, except the paths in `overrides` (`path → Buffer`, or null for a 404).
 * @returns {Promise<{url: string, overrides: Map<string, Buffer|null>, close: () => Promise<void>}>}
 */
async function serveWith(overrides = new Map()) {
  const server = createServer(async (request, response) => {
    const path = decodeURIComponent(new URL(request.url, 'http://x').pathname);
    const file = path.endsWith('/') ? `${path}index.html` : path;
    const type = MIME[extname(file)] ?? 'application/octet-stream';
    try {
      const body = overrides.has(file) ? overrides.get(file) : await readFile(join(ROOT, file));
      if (body === null) throw new Error('gone');
      response.writeHead(200, { 'Content-Type': type, 'Cache-Control': 'no-cache' }).end(body);
    } catch {
      response.writeHead(404).end();
    }
  });
  await new Promise((ok) => server.listen(0, '127.0.0.1', ok));
  return {
    url: `http://127.0.0.1:${server.address().port}/`,
    overrides,
    close: () => new Promise((ok) => (server.closeAllConnections(), server.close(() => ok()))),
  };
}

/** The precache list as the service worker reads it. */
async function precache() {
  const text = await readFile(join(ROOT, 'web/pkg/precache.js'), 'utf8');
  const self = {};
  new Function('self', text)(self);
  return self.SIGHTLINE_PRECACHE;
}

let browser = null;
const servers = [];
const serve = async (overrides) => {
  const server = await serveWith(overrides);
  servers.push(server);
  return server;
};
after(async () => {
  await browser?.close();
  for (const server of servers) await server.close().catch(() => {});
});

/** Waits until the page's service worker is active (fails after 30 s: an install that failed). */
async function swReady(page) {
  const ready = await page.evaluate(() =>
    Promise.race([navigator.serviceWorker.ready.then(() => true), new Promise((done) => setTimeout(() => done(false), 30000))]),
  );
  assert.ok(ready, 'the service worker never became active (did the build change since `cargo xtask build`?)');
}

/** A context whose pages use the service worker, and a page of it at `url`, ready. */
async function openControlled(url) {
  browser ??= (requireBuild(), await launch());
  const context = await spiedContext(browser, { serviceWorkers: 'allow' });
  const page = await context.newPage();
  await page.goto(url);
  await page.waitForFunction(() => /^(Ready|Bereit)\./.test(document.getElementById('state').textContent));
  await swReady(page);
  return { context, page };
}

const cacheNames = (page) => page.evaluate(async () => (await caches.keys()).filter((n) => n.startsWith('sightline-')));

test('first visit: every file precached and checked, storage kept, "Ready to work offline." once; reload offline runs', async () => {
  // Without the learned detector's files (they are megabytes, and another test loads them):
  // the page cannot run it, so "everything" is the app's files.
  const server = await serve(new Map([['/web/pkg-ssd/sightline_web_ssd_bg.wasm', null]]));
  const { context, page } = await openControlled(`${server.url}?source=sample&output=voice`);
  const { files } = await precache();
  const cached = await page.evaluate(async () => {
    const names = await caches.keys();
    const cache = await caches.open(names.find((n) => n.startsWith('sightline-')));
    const keys = await cache.keys();
    return { names, urls: keys.map((k) => new URL(k.url).pathname), persisted: window.__persistCalls };
  });
  console.log(`[offline] caches ${cached.names.join(', ')}: ${cached.urls.length} files precached`);
  assert.equal(cached.urls.length, files.length, 'every file');
  assert.ok(cached.urls.includes('/web/pkg/sightline_web_bg.wasm'), 'the wasm is precached');
  assert.ok(cached.urls.includes('/web/pkg-tools/sightline_web_tools_bg.wasm'), 'the tools module is precached');
  assert.ok(cached.urls.includes('/web/sample/walk/recording.json'), 'the sample is precached');
  assert.ok(cached.persisted >= 1, 'persistent storage asked for');
  await page.click('#start');
  assert.ok(await waitFor(async () => (await spoken(page)).includes(SAY.ready), 30000), `said: ${JSON.stringify(await spoken(page))}`);
  await page.click('#start');
  await page.reload();
  await page.waitForFunction(() => /^(Ready|Bereit)\./.test(document.getElementById('state').textContent));
  await page.click('#start');
  await page.waitForTimeout(1500);
  assert.equal((await spoken(page)).filter((t) => t === SAY.ready).length, 0, 'said once only, ever');
  await page.click('#start');

  await context.setOffline(true);
  await server.close();
  await page.reload();
  assert.equal(await page.textContent('#start'), 'Start');
  assert.ok(await page.evaluate(() => Boolean(navigator.serviceWorker.controller)), 'the reloaded page is controlled by the service worker');
  await page.click('#start');
  const ran = await waitFor(async () => (await reports(page)).some((r) => r.status === 'ok'), 15000);
  assert.ok(ran, `no report offline; said: ${JSON.stringify(await spoken(page))}`);
  console.log(`[offline] reloaded offline and the engine ran: ${(await reports(page)).length} reports`);
  await context.close();
});

test('a file that is not the build\'s fails the install: nothing is cached, nothing activates', async () => {
  const tampered = Buffer.concat([await readFile(join(ROOT, 'web/js/ahead.js')), Buffer.from('\n// changed on the way\n')]);
  const server = await serve(new Map([['/web/js/ahead.js', tampered]]));
  browser ??= (requireBuild(), await launch());
  const context = await spiedContext(browser, { serviceWorkers: 'allow' });
  // The worker the page registers, followed from the start (a failed first install clears its
  // registration, so it cannot be looked up afterwards).
  await context.addInitScript(() => {
    const register = ServiceWorkerContainer.prototype.register;
    ServiceWorkerContainer.prototype.register = function (...args) {
      const registered = register.apply(this, args);
      window.__swOutcome = registered.then((registration) => {
        const worker = registration.installing ?? registration.waiting ?? registration.active;
        const ended = () => ['redundant', 'activated'].includes(worker.state);
        return ended() ? worker.state : new Promise((done) => worker.addEventListener('statechange', () => ended() && done(worker.state)));
      });
      return registered;
    };
  });
  const page = await context.newPage();
  await page.goto(`${server.url}?output=voice`);
  await page.waitForFunction(() => window.__swOutcome, null, { timeout: 30000 });
  const outcome = await page.evaluate(() => window.__swOutcome);
  const names = await cacheNames(page);
  console.log(`[tampered] the install ended ${outcome}; caches: ${JSON.stringify(names)}`);
  assert.equal(outcome, 'redundant', 'the install failed');
  assert.deepEqual(names, [], 'nothing kept');
  await context.close();
});

test('an update waits while Sightline runs, and takes over after Stop (the page reloads and says so)', async () => {
  const server = await serve();
  const { context, page } = await openControlled(`${server.url}?source=sample&output=voice`);
  const [before] = await cacheNames(page);
  await page.click('#start');
  assert.ok(await waitFor(async () => (await reports(page)).length > 3, 15000), 'walking');
  // A new build: its precache list differs (the service worker's imported script changes).
  const list = await readFile(join(ROOT, 'web/pkg/precache.js'), 'utf8');
  server.overrides.set('/web/pkg/precache.js', Buffer.from(list.replace(/version: '([0-9a-f]+)'/, "version: '$1-next'")));
  await page.evaluate(async () => (await navigator.serviceWorker.getRegistration()).update());
  const waiting = await waitFor(() => page.evaluate(async () => (await navigator.serviceWorker.getRegistration()).waiting?.state === 'installed'), 15000, 200);
  assert.ok(waiting, 'the new version installed and waits');
  await page.waitForTimeout(4000);
  assert.equal((await page.evaluate(async () => Boolean((await navigator.serviceWorker.getRegistration()).waiting))), true, 'still waiting mid-walk');
  assert.equal(await page.textContent('#start'), 'Stop', 'the walk went on');
  await page.evaluate(() => (window.__beforeUpdate = true));
  await page.click('#start');
  const reloaded = await waitFor(() => page.evaluate(() => window.__beforeUpdate !== true).catch(() => false), 15000, 200);
  assert.ok(reloaded, 'the page reloaded after Stop');
  await page.waitForFunction(() => /^(Ready|Bereit)\./.test(document.getElementById('state').textContent));
  const after = await cacheNames(page);
  console.log(`[update] ${before} → ${after.join(', ')}; shown: "${await page.textContent('#said')}"`);
  assert.deepEqual(after, [`${before}-next`], 'the new version is the one in force, the old cache gone');
  assert.equal(await page.textContent('#said'), SAY.updated);
  await context.close();
});

test('no room for the learned detector: said once, the rest goes on', async () => {
  const server = await serve();
  const { files, lazy, lazyAlternatives } = await precache();
  const size = async (list) => (await Promise.all(list.map((f) => stat(join(ROOT, f === './' ? 'index.html' : f))))).reduce((s, st) => s + st.size, 0);
  // The detector as this browser loads it: the shared files and one of LiteRT's builds.
  const [core, detector] = [await size(files), await size([...lazy, ...lazyAlternatives[0]])];
  browser ??= (requireBuild(), await launch());
  const context = await spiedContext(browser, { serviceWorkers: 'allow' });
  const page = await context.newPage();
  // Room for the app's files, not for the detector's.
  const quota = core + 4 * 1048576;
  const cdp = await context.newCDPSession(page);
  await cdp.send('Storage.overrideQuotaForOrigin', { origin: server.url.replace(/\/$/, ''), quotaSize: quota });
  console.log(`[quota] app files ${(core / 1048576).toFixed(1)} MiB, detector ${(detector / 1048576).toFixed(1)} MiB, quota ${(quota / 1048576).toFixed(1)} MiB`);
  await page.goto(`${server.url}?source=sample&output=voice`);
  await page.waitForFunction(() => /^(Ready|Bereit)\./.test(document.getElementById('state').textContent));
  await swReady(page);
  await page.click('#start');
  const told = await waitFor(async () => (await spoken(page)).includes(SAY.noRoom), 90000, 500);
  const count = (await reports(page)).length;
  await page.waitForTimeout(3000);
  const said = await spoken(page);
  for (const text of said) console.log(`[quota] spoken: "${text}"`);
  assert.ok(told, 'the missing room is said');
  assert.equal(said.filter((t) => t === SAY.noRoom).length, 1, 'once');
  assert.ok((await reports(page)).length > count, 'and the engine runs on');
  assert.equal(await page.textContent('#start'), 'Stop');
  await context.close();
});

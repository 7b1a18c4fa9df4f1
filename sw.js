/**
 * Sightline's service worker: offline after the first visit.
 *
 * - Precaches every app file listed in `web/pkg/precache.js` (written by `cargo xtask build`:
 *   `self.SIGHTLINE_PRECACHE = { version, files, lazy, hashes }`, the version a hash of every
 *   file's content, `hashes` each file's SHA-256), into a cache named by that version. Every
 *   file is checked against its hash before it is stored: a file that is not the build's (a
 *   proxy's page, a half-deployed server) fails the install, and the old version stays.
 * - On activate, deletes every other Sightline cache.
 * - The learned detector's files (`lazy`: megabytes) are not precached: they are cached, checked
 *   the same way, the first time the page loads them. Of `lazyAlternatives` (LiteRT's WASM
 *   builds, each a list of files) a browser loads one: the detector is cached when every `lazy`
 *   file and one whole alternative are. When the phone has no room for them
 *   (a quota error) they are served this time but left out of the cache, the pages are told,
 *   and the rest goes on.
 * - Serves cache-first (query strings ignored: `/?height=1.2` is the cached page).
 * - Never calls `skipWaiting()` by itself: a new version waits until a page that is not
 *   running a walk asks for the switch (`{type: 'skip-waiting'}`), so the app never switches
 *   versions in the middle of a walk (STYLE.md #16).
 * - Tells its pages what is cached (`{type: 'offline-status', core, detector}`: `core` true when
 *   every app file is; `detector` `cached`, `quota` or `missing`) after activating, after each
 *   learned-detector file, and when asked (`{type: 'offline-status?'}`).
 */
/* global self, caches, importScripts, crypto */
importScripts('./web/pkg/precache.js');

const { version, files, lazy = [], lazyAlternatives = [], hashes = {} } = self.SIGHTLINE_PRECACHE;
const href = (file) => new URL(file, self.location).href;
const LAZY = new Set([...lazy, ...lazyAlternatives.flat()].map(href));
const HASHES = new Map(Object.entries(hashes).map(([file, hex]) => [href(file), hex]));
const PREFIX = 'sightline-';
const CACHE = `${PREFIX}${version}`;
/** The phone refused to store the learned detector (this worker's lifetime). */
let noRoom = false;

/** The SHA-256 of `bytes`, in hex. */
async function sha256Hex(bytes) {
  const digest = new Uint8Array(await crypto.subtle.digest('SHA-256', bytes));
  return Array.from(digest, (b) => b.toString(16).padStart(2, '0')).join('');
}

/**
 * `response` as a fresh response when its body is the build's file at `url`.
 * @throws {Error} when it is not (or the build lists no hash for it)
 */
async function checked(url, response) {
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  const body = await response.arrayBuffer();
  const expected = HASHES.get(url.split('?')[0]);
  if (!expected || (await sha256Hex(body)) !== expected) throw new Error(`${url}: not the file of this build`);
  return new Response(body, { status: response.status, statusText: response.statusText, headers: response.headers });
}

/** What is cached now, for the pages. */
async function offlineStatus() {
  const cache = await caches.open(CACHE);
  const has = async (file) => Boolean(await cache.match(file));
  const all = async (list) => (await Promise.all(list.map(has))).every(Boolean);
  const core = await all(files);
  const oneBuild = lazyAlternatives.length === 0 || (await Promise.all(lazyAlternatives.map(all))).some(Boolean);
  const lazyCached = (await all(lazy)) && oneBuild;
  return { type: 'offline-status', core, detector: lazyCached ? 'cached' : noRoom ? 'quota' : 'missing' };
}

/** Tells every page what is cached. */
async function broadcastStatus() {
  const status = await offlineStatus();
  for (const client of await self.clients.matchAll({ includeUncontrolled: true })) client.postMessage(status);
}

self.addEventListener('install', (event) => {
  event.waitUntil(
    (async () => {
      const cache = await caches.open(CACHE);
      try {
        await Promise.all(
          files.map(async (file) => {
            const response = await fetch(new Request(file, { cache: 'reload' }));
            await cache.put(file, await checked(href(file), response));
          }),
        );
      } catch (error) {
        // Nothing half-checked is kept: this version does not install, the old one stays.
        await caches.delete(CACHE);
        throw error;
      }
    })(),
  );
});

self.addEventListener('activate', (event) => {
  event.waitUntil(
    (async () => {
      for (const name of await caches.keys()) {
        if (name.startsWith(PREFIX) && name !== CACHE) await caches.delete(name);
      }
      await self.clients.claim();
      await broadcastStatus();
    })(),
  );
});

self.addEventListener('message', (event) => {
  if (event.data?.type === 'skip-waiting') self.skipWaiting();
  if (event.data?.type === 'offline-status?') event.waitUntil(offlineStatus().then((status) => event.source?.postMessage(status)));
});

/** A learned-detector file from the network, checked, and cached when there is room. */
async function fetchLazy(request, cache) {
  const url = request.url;
  const response = await checked(url, await fetch(request));
  try {
    await cache.put(request, response.clone());
  } catch (error) {
    if (error?.name !== 'QuotaExceededError') throw error;
    noRoom = true;
  }
  await broadcastStatus();
  return response;
}

self.addEventListener('fetch', (event) => {
  const { request } = event;
  if (request.method !== 'GET' || new URL(request.url).origin !== self.location.origin) return;
  event.respondWith(
    (async () => {
      const cache = await caches.open(CACHE);
      const cached = await cache.match(request, { ignoreSearch: true });
      if (cached) return cached;
      try {
        if (LAZY.has(request.url.split('?')[0])) return await fetchLazy(request, cache);
        return await fetch(request);
      } catch (error) {
        // Offline and not precached: a navigation still gets the app's page.
        if (request.mode === 'navigate') {
          const page = await cache.match('./index.html');
          if (page) return page;
        }
        throw error;
      }
    })(),
  );
});

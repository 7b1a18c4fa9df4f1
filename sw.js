/**
 * Sightline's service worker: offline after the first visit.
 *
 * - Precaches every app file listed in `web/pkg/precache.js` (written by `cargo xtask build`:
 *   `self.SIGHTLINE_PRECACHE = { version, files }`, the version being a hash of every file's
 *   content), into a cache named by that version.
 * - On activate, deletes every other Sightline cache.
 * - The learned detector's files (`lazy`: megabytes) are not precached: they are cached the
 *   first time the page loads them, into the same versioned cache.
 * - Serves cache-first (query strings ignored: `/?height=1.2` is the cached page).
 * - Never calls `skipWaiting()` by itself: a new version waits until every Sightline page is
 *   closed, so the app never switches versions in the middle of a walk (STYLE.md #16). A page
 *   may ask for the switch by posting `{type: 'skip-waiting'}` when it is idle.
 */
/* global self, caches, importScripts */
importScripts('./web/pkg/precache.js');

const { version, files, lazy = [] } = self.SIGHTLINE_PRECACHE;
const LAZY = new Set(lazy.map((file) => new URL(file, self.location).href));
const PREFIX = 'sightline-';
const CACHE = `${PREFIX}${version}`;

self.addEventListener('install', (event) => {
  event.waitUntil(
    caches.open(CACHE).then((cache) => cache.addAll(files.map((file) => new Request(file, { cache: 'reload' })))),
  );
});

self.addEventListener('activate', (event) => {
  event.waitUntil(
    (async () => {
      for (const name of await caches.keys()) {
        if (name.startsWith(PREFIX) && name !== CACHE) await caches.delete(name);
      }
      await self.clients.claim();
    })(),
  );
});

self.addEventListener('message', (event) => {
  if (event.data?.type === 'skip-waiting') self.skipWaiting();
});

self.addEventListener('fetch', (event) => {
  const { request } = event;
  if (request.method !== 'GET' || new URL(request.url).origin !== self.location.origin) return;
  event.respondWith(
    (async () => {
      const cache = await caches.open(CACHE);
      const cached = await cache.match(request, { ignoreSearch: true });
      if (cached) return cached;
      try {
        const response = await fetch(request);
        if (response.ok && LAZY.has(new URL(request.url).href.split('?')[0])) {
          await cache.put(request, response.clone());
        }
        return response;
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

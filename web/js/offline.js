/**
 * Offline after the first visit (`sw.js` precaches every file, checked against the build's
 * hashes), and updates that never switch versions in the middle of a walk:
 *
 * - asks for persistent storage (`navigator.storage.persist()`), so the phone keeps the files;
 * - "Ready to work offline." is said once, the first time everything is cached: the app's files,
 *   and the learned detector's (or it is known to be left out);
 * - when the phone had no room for the learned detector, that is said once: the rest goes on;
 * - a new version waits while Sightline runs, and takes over only while it is stopped: at the
 *   next launch, or a moment after Stop. The page then reloads itself (and says so).
 */
import { SAY } from './words.js';

/** Where the once-told notes are remembered (`localStorage`). */
const TOLD_KEY = 'sightline.told';
/** Marks a reload for an update (`sessionStorage`), so the reloaded page can say so. */
const UPDATED_KEY = 'sightline.updated';
/** After Stop, an update waits this long (ms), so that "Sightline stopped." is heard first. */
const AFTER_STOP_MS = 3000;

/** Storage calls that may throw (private browsing) return `fallback` instead. */
function guarded(call, fallback = null) {
  try {
    return call();
  } catch {
    return fallback;
  }
}

/**
 * Registers the service worker and wires what it tells.
 * @param {{running: () => boolean, tell: (text: string, level: string) => void, url: URL,
 *          local?: Storage, session?: Storage}} options
 * @returns {{stopped: () => void, detectorUnavailable: () => void}} `stopped`: Sightline was
 *   stopped (a waiting update may take over); `detectorUnavailable`: this browser cannot run the
 *   learned detector, so "everything" is the app's files
 */
export function bindOffline({ running, tell, url, local = globalThis.localStorage, session = globalThis.sessionStorage }) {
  const none = { stopped() {}, detectorUnavailable() {} };
  if (!('serviceWorker' in navigator)) return none;
  const told = guarded(() => JSON.parse(local.getItem(TOLD_KEY) ?? '{}'), {}) ?? {};
  const tellOnce = (key, text) => {
    if (told[key]) return;
    told[key] = true;
    guarded(() => local.setItem(TOLD_KEY, JSON.stringify(told)));
    tell(text, 'notice');
  };
  if (guarded(() => session.getItem(UPDATED_KEY)) !== null) {
    guarded(() => session.removeItem(UPDATED_KEY));
    tell(SAY.updated, 'info');
  }

  let detectorOut = false;
  let status = null;
  const onStatus = (next) => {
    status = next;
    if (next.detector === 'quota') tellOnce('noRoomForDetector', SAY.noRoomForDetector);
    if (next.core && (next.detector !== 'missing' || detectorOut)) tellOnce('offlineReady', SAY.offlineReady);
  };
  navigator.serviceWorker.addEventListener('message', (event) => {
    if (event.data?.type === 'offline-status') onStatus(event.data);
  });

  // A new version took over (not the first install, whose worker claims this page): reload,
  // while stopped, to run it.
  let controlled = Boolean(navigator.serviceWorker.controller);
  let reloadOwed = false;
  const reloadWhenStopped = () => {
    if (running()) return;
    guarded(() => session.setItem(UPDATED_KEY, 'yes'));
    location.reload();
  };
  navigator.serviceWorker.addEventListener('controllerchange', () => {
    const firstInstall = !controlled;
    controlled = true;
    if (firstInstall) return;
    reloadOwed = true;
    reloadWhenStopped();
  });

  let registration = null;
  /** A waiting version takes over only while Sightline is stopped. */
  const activateWaiting = () => {
    if (!running()) registration?.waiting?.postMessage({ type: 'skip-waiting' });
  };
  navigator.serviceWorker
    .register(url)
    .then(async (registered) => {
      if (!registered) return; // registration refused (a test harness, a browser setting)
      registration = registered;
      navigator.storage?.persist?.().catch(() => {});
      activateWaiting();
      registered.addEventListener('updatefound', () => {
        const installing = registered.installing;
        installing?.addEventListener('statechange', () => installing.state === 'installed' && activateWaiting());
      });
      (await navigator.serviceWorker.ready).active?.postMessage({ type: 'offline-status?' });
    })
    .catch((error) => console.warn(`Sightline: no offline support: ${error?.message ?? error}`));

  return {
    stopped() {
      setTimeout(() => {
        if (reloadOwed) reloadWhenStopped();
        else activateWaiting();
      }, AFTER_STOP_MS);
    },
    detectorUnavailable() {
      detectorOut = true;
      if (status) onStatus(status);
    },
  };
}

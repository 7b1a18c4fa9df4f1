/**
 * A crash is told: while a walk runs, a flag in `sessionStorage` (it survives a reload of the
 * tab, not a new tab) says so. A walk that ends — Stop, a failure that was said, or the page
 * being left (`pagehide`) — clears it; a renderer crash or an operating system that kills the
 * tab does not, so a page that finds the flag at load knows the last walk ended uncleanly.
 */
const KEY = 'sightline.walking';

/** Storage that may be missing or refuse (private browsing): every call is guarded. */
const guarded = (call) => {
  try {
    return call();
  } catch {
    return null;
  }
};

/** A walk began (the flag holds the wall-clock time, for the record). */
export function markWalking(storage = globalThis.sessionStorage) {
  guarded(() => storage.setItem(KEY, String(Date.now())));
}

/** The walk ended cleanly. */
export function markEnded(storage = globalThis.sessionStorage) {
  guarded(() => storage.removeItem(KEY));
}

/**
 * Whether the last walk in this tab ended uncleanly; the flag is cleared, so it is told once.
 * @returns {boolean}
 */
export function endedUncleanly(storage = globalThis.sessionStorage) {
  const found = guarded(() => storage.getItem(KEY)) !== null;
  if (found) markEnded(storage);
  return found;
}

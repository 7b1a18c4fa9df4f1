/**
 * Keeps the screen on while running (a locked phone stops the camera) with the Screen Wake Lock
 * API, acquired again each time the page is visible. Where it is missing or refused, `onRefused`
 * is told (the page says once that the screen may lock).
 */
export class ScreenLock {
  /** @type {WakeLockSentinel|null} */
  lock = null;
  released = false;

  /** @param {() => void} onRefused */
  constructor(onRefused) {
    this.onRefused = onRefused;
  }

  /** Asks for the lock (again) while the page is visible. */
  async acquire() {
    if (this.released || document.visibilityState !== 'visible') return;
    try {
      if (!navigator.wakeLock) throw new Error('no Screen Wake Lock API');
      const lock = await navigator.wakeLock.request('screen');
      if (this.released) return lock.release();
      this.lock = lock;
    } catch {
      if (!this.released) this.onRefused();
    }
  }

  /** Lets the screen lock again, for good. */
  release() {
    this.released = true;
    this.lock?.release().catch(() => {});
    this.lock = null;
  }
}

/**
 * Failure is audible: the watchdog notices when reports stop, and bounds how often the page
 * rebuilds the engine before it gives up and says so. Pure: it is told the time.
 */

/** No report for longer than this while running means detection has stopped (ms). */
export const STALL_MS = 1000;
/** More restarts than `MAX_RESTARTS` within `RESTART_WINDOW_MS` means give up. */
export const MAX_RESTARTS = 3;
export const RESTART_WINDOW_MS = 20000;

export class Watchdog {
  constructor({ stallMs = STALL_MS, maxRestarts = MAX_RESTARTS, windowMs = RESTART_WINDOW_MS } = {}) {
    this.stallMs = stallMs;
    this.maxRestarts = maxRestarts;
    this.windowMs = windowMs;
    this.lastReportMs = null;
    this.restarts = [];
  }

  /** (Re)arms the watchdog: a report is now expected within `stallMs` of `nowMs`. */
  arm(nowMs) {
    this.lastReportMs = nowMs;
  }

  /** Disarms it (stopped, or the page is hidden and the camera paused). */
  disarm() {
    this.lastReportMs = null;
  }

  /** A report arrived. */
  report(nowMs) {
    this.lastReportMs = nowMs;
  }

  /** True when armed and no report arrived for longer than `stallMs`. */
  stalled(nowMs) {
    return this.lastReportMs !== null && nowMs - this.lastReportMs > this.stallMs;
  }

  /**
   * Records a restart at `nowMs`.
   * @returns {'restart'|'give-up'} give up after too many restarts in the window
   */
  restart(nowMs) {
    this.restarts = this.restarts.filter((t) => nowMs - t < this.windowMs);
    this.restarts.push(nowMs);
    this.arm(nowMs);
    return this.restarts.length > this.maxRestarts ? 'give-up' : 'restart';
  }
}

/**
 * Failure is audible: the watchdog notices when reports stop, and bounds how often the page
 * rebuilds the engine before it gives up and says so. Pure: it is told the time.
 *
 * - Reports are expected within `STALL_MS`, or within `STALL_FACTOR` × the median gap between
 *   the last reports when the phone is slower than that (a slow phone is not a stalled one).
 *   While a frame is being processed (the engine is busy, not dead: a phone loading the learned
 *   detector, or simply slow) the limit is `BUSY_STALL_MS`; the page says the phone is slow
 *   once a report is later than `STALL_MS` (`late`).
 * - While an engine is starting (its WASM compiling, its worker loading) the first report may
 *   take up to `STARTUP_MS`.
 * - It gives up after more than `MAX_RESTARTS` restarts in a row with no report between them:
 *   an engine that comes back after each restart, however slowly, is never given up on.
 */

/** No report for longer than this while running means detection has stopped (ms). */
export const STALL_MS = 1000;
/** While a frame is being processed: no report for this long means the engine stopped (ms). */
export const BUSY_STALL_MS = 3000;
/** On a slow phone: no report for this many median gaps means it stopped. */
export const STALL_FACTOR = 4;
/** The first report of an engine that is starting may take this long (ms). */
export const STARTUP_MS = 10000;
/** Restarts in a row without a report before giving up. */
export const MAX_RESTARTS = 3;
/** Report gaps kept for the median. */
const GAPS_KEPT = 9;
/** A median gap longer than this (ms) means the phone is too slow for timely warnings. */
export const SLOW_GAP_MS = 1000;

export class Watchdog {
  constructor({ stallMs = STALL_MS, startupMs = STARTUP_MS, maxRestarts = MAX_RESTARTS } = {}) {
    this.stallMs = stallMs;
    this.startupMs = startupMs;
    this.maxRestarts = maxRestarts;
    this.lastReportMs = null;
    /** Waiting for an engine's first report. */
    this.starting = false;
    /** Restarts since the last report. */
    this.failedRestarts = 0;
    /** The last gaps between reports (ms). */
    this.gaps = [];
  }

  /**
   * (Re)arms the watchdog at `nowMs`: a report is now expected.
   * @param {number} nowMs
   * @param {{starting?: boolean}} [options] `starting`: an engine is loading, allow `STARTUP_MS`
   */
  arm(nowMs, { starting = false } = {}) {
    this.lastReportMs = nowMs;
    this.starting = starting;
    this.gaps = [];
  }

  /** Disarms it (stopped, the page is hidden, or the camera stopped). */
  disarm() {
    this.lastReportMs = null;
  }

  /** A report arrived. */
  report(nowMs) {
    if (this.lastReportMs !== null && !this.starting) {
      this.gaps.push(nowMs - this.lastReportMs);
      if (this.gaps.length > GAPS_KEPT) this.gaps.shift();
    }
    this.lastReportMs = nowMs;
    this.starting = false;
    this.failedRestarts = 0;
  }

  /** The median gap between recent reports (ms), 0 before there are any. */
  get medianGapMs() {
    if (!this.gaps.length) return 0;
    const sorted = [...this.gaps].sort((a, b) => a - b);
    return sorted[Math.floor(sorted.length / 2)];
  }

  /**
   * How long a report may take now (ms).
   * @param {boolean} [busy] a frame is being processed
   */
  limitMs(busy = false) {
    if (this.starting) return this.startupMs;
    return Math.max(busy ? BUSY_STALL_MS : this.stallMs, STALL_FACTOR * this.medianGapMs);
  }

  /** True when the phone is too slow for timely warnings (a full set of gaps, median over `SLOW_GAP_MS`). */
  get slow() {
    return this.gaps.length >= GAPS_KEPT && this.medianGapMs > SLOW_GAP_MS;
  }

  /** True when armed, past start-up, and the last report is older than `STALL_MS`. */
  late(nowMs) {
    return this.lastReportMs !== null && !this.starting && nowMs - this.lastReportMs > this.stallMs;
  }

  /**
   * True when armed and no report arrived within `limitMs(busy)`.
   * @param {number} nowMs
   * @param {boolean} [busy] a frame is being processed
   */
  stalled(nowMs, busy = false) {
    return this.lastReportMs !== null && nowMs - this.lastReportMs > this.limitMs(busy);
  }

  /**
   * Records a restart at `nowMs` (the engine starts again).
   * @returns {'restart'|'give-up'} give up after too many restarts in a row without a report
   */
  restart(nowMs) {
    this.failedRestarts += 1;
    this.arm(nowMs, { starting: true });
    return this.failedRestarts > this.maxRestarts ? 'give-up' : 'restart';
  }
}

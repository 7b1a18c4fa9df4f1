/**
 * "Path clear": said at most once after a warning, and only when the path has really been
 * clear for a while. A wrong "clear" is worse than silence, so every doubt resets the wait:
 *
 * 1. Only reports with status `ok` count; one without a pose (`no_pose`) restarts the wait.
 * 2. Reports must keep coming: a gap longer than `maxGapMs` (frames stopped, page hidden, the
 *    engine restarting) restarts the wait.
 * 3. Clear means no obstacle nearer than the warning distance plus `marginM` (hysteresis: an
 *    obstacle hovering at the edge does not make the path clear).
 * 4. The path must stay clear for `holdMs` and at least `minReports` reports.
 * 5. It is said only after a warning, and once: the next "clear" needs a new warning first.
 *
 * Interim: the core will decide this (a `clear` event with its phrase from the locale table);
 * until then the page decides it here from the reports. Pure: it is told the time.
 */
import { nearestM } from './report.js';

/** How long the path must stay clear before "clear" is said (ms). */
export const CLEAR_HOLD_MS = 3000;
/** Obstacles within the warning distance plus this (metres) keep the path from being clear. */
export const CLEAR_MARGIN_M = 0.5;
/** Reports further apart than this (ms) mean the watch lost sight of the path. */
export const CLEAR_MAX_GAP_MS = 1000;
/** Fewest reports a clear stretch must contain. */
export const CLEAR_MIN_REPORTS = 5;

export class ClearWatch {
  /**
   * @param {{warnM: number, holdMs?: number, marginM?: number, maxGapMs?: number, minReports?: number}} options
   *   `warnM`: the warning distance (metres)
   */
  constructor({ warnM, holdMs = CLEAR_HOLD_MS, marginM = CLEAR_MARGIN_M, maxGapMs = CLEAR_MAX_GAP_MS, minReports = CLEAR_MIN_REPORTS }) {
    this.clearBeyondM = warnM + marginM;
    this.holdMs = holdMs;
    this.maxGapMs = maxGapMs;
    this.minReports = minReports;
    /** A warning was given and no "clear" since. */
    this.owed = false;
    this.lastReportMs = null;
    /** Start (ms) and report count of the current clear stretch, or null. */
    this.clearSinceMs = null;
    this.clearReports = 0;
  }

  /**
   * One report arrived at `nowMs`.
   * @param {import('./report.js').FrameReport} report
   * @param {number} nowMs
   * @returns {boolean} true when "clear" should be said now
   */
  observe(report, nowMs) {
    const gap = this.lastReportMs === null ? Infinity : nowMs - this.lastReportMs;
    this.lastReportMs = nowMs;
    if (report.warning) this.owed = true;
    const clear = report.status === 'ok' && !report.warning && nearestM(report) > this.clearBeyondM;
    if (!clear || gap > this.maxGapMs) {
      this.clearSinceMs = clear ? nowMs : null;
      this.clearReports = clear ? 1 : 0;
      return false;
    }
    this.clearSinceMs ??= nowMs;
    this.clearReports += 1;
    if (!this.owed || nowMs - this.clearSinceMs < this.holdMs || this.clearReports < this.minReports) return false;
    this.owed = false;
    return true;
  }

  /** Reports stopped or the engine was rebuilt: the clear stretch starts again. */
  interrupt() {
    this.lastReportMs = null;
    this.clearSinceMs = null;
    this.clearReports = 0;
  }
}

/**
 * "Path clear": said at most once after a warning, and only when the path has really been
 * checked and found clear for a while. A wrong "clear" is worse than silence, so every doubt
 * resets the wait:
 *
 * 1. Only reports with status `ok` and a pose count; one without (`no_pose`) restarts the wait.
 * 2. The camera must see the floor the claim is about: along the image's centre column the
 *    floor in view (`pose.floor`, from the core) must reach from the close-warning distance or
 *    nearer out to the warning distance plus `marginM` or farther. A camera pointed at the feet,
 *    at the sky, or level (the near floor out of view) checks nothing.
 * 3. Reports must keep coming, each about a fresh frame (the page passes only those): a gap
 *    longer than `maxGapMs` (the camera stopped, the page hidden, the engine restarting)
 *    restarts the wait.
 * 4. Clear means no obstacle nearer than the warning distance plus `marginM` (hysteresis: an
 *    obstacle hovering at the edge does not make the path clear).
 * 5. The path must stay clear for `holdMs` of continuous analysis and at least `minReports`
 *    reports.
 * 6. It is said only after a warning, and once: the next "clear" needs a new warning first.
 *
 * When a "clear" is owed and everything holds but the view (the camera looks at the feet or
 * above the floor), the watch asks once for "Point the camera ahead." — a level camera that
 * misses only the near floor gets no advice: holding it upright is what the page asks for.
 * Pure: it is told the time.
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

/**
 * How the floor in view relates to the claim: `seen` (near enough and far enough), `level`
 * (only the near floor is missing), `away` (the far floor is missing, or there is no floor).
 * @param {{floor?: {near_m: number, far_m: number|null}|null}|null|undefined} pose the report's
 * @param {number} nearM the floor must be seen from this near (metres)
 * @param {number} farM out to this far (metres)
 * @returns {'seen'|'level'|'away'}
 */
export function floorView(pose, nearM, farM) {
  const floor = pose?.floor;
  if (!floor || !Number.isFinite(floor.near_m)) return 'away';
  if (floor.far_m !== null && !(floor.far_m >= farM)) return 'away';
  return floor.near_m <= nearM ? 'seen' : 'level';
}

export class ClearWatch {
  /**
   * @param {{warnM: number, closeM: number, holdMs?: number, marginM?: number, maxGapMs?: number, minReports?: number}} options
   *   `warnM`, `closeM`: the warning and close-warning distances (metres)
   */
  constructor({ warnM, closeM, holdMs = CLEAR_HOLD_MS, marginM = CLEAR_MARGIN_M, maxGapMs = CLEAR_MAX_GAP_MS, minReports = CLEAR_MIN_REPORTS }) {
    this.clearBeyondM = warnM + marginM;
    this.closeM = closeM;
    this.holdMs = holdMs;
    this.maxGapMs = maxGapMs;
    this.minReports = minReports;
    /** A warning was given and no "clear" since. */
    this.owed = false;
    /** "Point the camera ahead." was asked for in the current stretch. */
    this.pointed = false;
    this.lastReportMs = null;
    /** Start (ms) and report count of the current stretch, and whether the view held in all of it. */
    this.sinceMs = null;
    this.reports = 0;
    this.viewed = true;
  }

  /**
   * One report of a fresh frame arrived at `nowMs`.
   * @param {import('./report.js').FrameReport} report
   * @param {number} nowMs
   * @returns {'clear'|'point'|null} "clear" or "point the camera ahead" when either is due now
   */
  observe(report, nowMs) {
    const gap = this.lastReportMs === null ? Infinity : nowMs - this.lastReportMs;
    this.lastReportMs = nowMs;
    if (report.warning) this.owed = true;
    const view = report.status === 'ok' ? floorView(report.pose, this.closeM, this.clearBeyondM) : null;
    const nothingNear = view !== null && !report.warning && nearestM(report) > this.clearBeyondM;
    if (!nothingNear) {
      this.restart(null);
      return null;
    }
    if (gap > this.maxGapMs || this.sinceMs === null) {
      this.restart(nowMs, view);
    } else {
      this.reports += 1;
      this.viewed &&= view === 'seen';
    }
    if (!this.owed || nowMs - this.sinceMs < this.holdMs || this.reports < this.minReports) return null;
    if (this.viewed) {
      this.owed = false;
      return 'clear';
    }
    if (view === 'away' && !this.pointed) {
      this.pointed = true;
      return 'point';
    }
    if (view === 'seen') this.restart(nowMs, view);
    return null;
  }

  /** Starts a new stretch at `sinceMs` (null: none yet). */
  restart(sinceMs, view = null) {
    this.sinceMs = sinceMs;
    this.reports = sinceMs === null ? 0 : 1;
    this.viewed = view === 'seen';
    if (view === 'seen') this.pointed = false;
  }

  /** Reports stopped, the camera stopped or the engine was rebuilt: the stretch starts again. */
  interrupt() {
    this.lastReportMs = null;
    this.restart(null);
  }
}

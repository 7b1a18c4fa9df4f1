/**
 * Battery: the camera frame rate follows what is near. With nothing within reach the engine
 * looks 5 times a second (a walker covers under 0.3 m between looks); as soon as something is
 * within `NEAR_FACTOR` × the warning distance it looks 15 times a second, and it stays fast
 * for `SLOW_DOWN_AFTER_MS` after the last near report. The learned detector follows the same
 * state (`detector-link.js`): at most one frame every `DETECTOR_CALM_MS` while nothing is
 * near, as often as it can while something is. Pure: it is told the time.
 */
import { nearestM } from './report.js';

/** Frame interval while something is near (ms): 15 frames a second. */
export const FAST_FRAME_MS = 1000 / 15;
/** Frame interval while nothing is near (ms): 5 frames a second, well inside the 1 s watchdog. */
export const SLOW_FRAME_MS = 200;
/** "Near" is within this multiple of the warning distance. */
export const NEAR_FACTOR = 1.5;
/** Stay fast this long after the last near report (ms). */
export const SLOW_DOWN_AFTER_MS = 2000;
/**
 * While nothing is near, the learned detector starts a frame at most this often (ms, start to
 * start): it is most of the app's CPU (a detector frame is 6 network runs), and what it adds
 * then is a name for something beyond reach; the classical detectors warn without it.
 */
export const DETECTOR_CALM_MS = 1000;

export class FramePacer {
  /** @param {{warnM: number}} options the warning distance (metres) */
  constructor({ warnM }) {
    this.nearM = warnM * NEAR_FACTOR;
    this.lastNearMs = -Infinity;
  }

  /**
   * A report arrived at `nowMs`.
   * @param {import('./report.js').FrameReport} report
   */
  observe(report, nowMs) {
    if (report.status === 'ok' && nearestM(report) <= this.nearM) this.lastNearMs = nowMs;
  }

  /** True while something was near in the last `SLOW_DOWN_AFTER_MS` before `nowMs`. */
  near(nowMs) {
    return nowMs - this.lastNearMs < SLOW_DOWN_AFTER_MS;
  }

  /**
   * The interval to the next frame at `nowMs` (ms).
   * @param {number} nowMs
   */
  periodMs(nowMs) {
    return this.near(nowMs) ? FAST_FRAME_MS : SLOW_FRAME_MS;
  }

  /**
   * The shortest interval between two learned-detector frames at `nowMs` (ms): 0 while
   * something is near.
   * @param {number} nowMs
   */
  detectorPeriodMs(nowMs) {
    return this.near(nowMs) ? 0 : DETECTOR_CALM_MS;
  }
}

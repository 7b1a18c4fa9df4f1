/**
 * Battery: the camera frame rate follows what is near. With nothing within reach the engine
 * looks 5 times a second (a walker covers under 0.3 m between looks); as soon as something is
 * within `NEAR_FACTOR` × the warning distance it looks 15 times a second, and it stays fast
 * for `SLOW_DOWN_AFTER_MS` after the last near report. The learned detector follows the same
 * state (`detector-link.js`): while nothing is near and no track waits to be confirmed, it runs
 * each full-frame tile of its plan as seldom as the tile's answers stay in use
 * (`DETECTIONS_STALE_MS`, less twice the time a round of those tiles takes, so that the tile's
 * next answer arrives before its last goes stale), a frame taking only its turn of the tiles
 * (the horizon tiles, whose answers are used twice as long, take theirs in the frames between,
 * and so run half as often: src/detect/ssd/tiles.rs `ZOOMED_ROUNDS`); while something is
 * near, or a report has tracks pending (something new, to confirm or drop and to name), it runs
 * as often as it can. Pure: it is told the time.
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
 * How long the engine uses a learned-detector answer (ms), as `DETECTIONS_STALE_MS` in
 * src/observe/detections.rs (`tests/page_tables.rs` checks). While nothing is near or pending,
 * the detector starts a frame no sooner than this less twice its last frame's time after the
 * last: it is most of the app's CPU, and answers that never lapse keep far tracks confirmed as
 * if it ran all the time (a lapse each second lost 3 of 110 KITTI objects at 10–30 m).
 */
export const DETECTIONS_STALE_MS = 2400;

export class FramePacer {
  /** @param {{warnM: number}} options the warning distance (metres) */
  constructor({ warnM }) {
    this.nearM = warnM * NEAR_FACTOR;
    this.lastNearMs = -Infinity;
    /** Whether the latest report had tracks pending confirmation. */
    this.pending = false;
  }

  /**
   * A report arrived at `nowMs`.
   * @param {import('./report.js').FrameReport} report
   */
  observe(report, nowMs) {
    if (report.status === 'ok' && nearestM(report) <= this.nearM) this.lastNearMs = nowMs;
    this.pending = report.pending > 0;
  }

  /** True while something was near in the last `SLOW_DOWN_AFTER_MS` before `nowMs`. */
  near(nowMs) {
    return nowMs - this.lastNearMs < SLOW_DOWN_AFTER_MS;
  }

  /**
   * True at `nowMs` while nothing is near and no track is pending: the learned detector keeps to
   * its budget, and takes its tiles in calm turns (the horizon tiles half as often as the
   * full-frame ones, src/detect/ssd/tiles.rs `Pace`).
   * @param {number} nowMs
   */
  calm(nowMs) {
    return !this.near(nowMs) && !this.pending;
  }

  /**
   * The interval to the next frame at `nowMs` (ms).
   * @param {number} nowMs
   */
  periodMs(nowMs) {
    return this.near(nowMs) ? FAST_FRAME_MS : SLOW_FRAME_MS;
  }

  /**
   * The shortest interval between two learned-detector frames at `nowMs` (ms), when its last
   * frame took `lastFrameMs` and its plan's full-frame tiles run once in `round` frames: 0 while
   * something is near or tracks are pending. Each tile runs as often as when a frame ran the
   * whole plan (one round's time, `round × lastFrameMs`, in the place of that frame's), its
   * budget shared over the round's frames.
   * @param {number} nowMs
   * @param {number} lastFrameMs
   * @param {number} [round]
   */
  detectorPeriodMs(nowMs, lastFrameMs, round = 1) {
    if (!this.calm(nowMs)) return 0;
    const frames = Math.max(1, round);
    return Math.max(0, DETECTIONS_STALE_MS - 2 * lastFrameMs * frames) / frames;
  }
}

/**
 * The orientation sensor is watched: reports without a pose (no orientation events, or none
 * valid) for longer than `NO_POSE_GRACE_MS` are told once, urgently, and the pose coming back
 * after that is told once. A gap shorter than the grace (start-up, a sensor hiccup) is not worth
 * a word. Pure: it is told the time.
 */

/** No orientation for this long is told (ms). */
export const NO_POSE_GRACE_MS = 2000;

export class PoseWatch {
  /** Since when reports have had no pose (ms), or null while they have one. */
  sinceMs = null;
  /** Whether the loss was told (and "back" is owed). */
  told = false;

  /**
   * @param {{graceMs?: number, told?: boolean}} [options] `told`: the loss counts as told
   *   already (the user refused the motion permission, and was told so)
   */
  constructor({ graceMs = NO_POSE_GRACE_MS, told = false } = {}) {
    this.graceMs = graceMs;
    this.told = told;
  }

  /**
   * What to say about a report of `status` at `nowMs`, if anything.
   * @param {string} status the report's status (`no_pose` when it had no orientation)
   * @param {number} nowMs
   * @returns {'lost'|'back'|null}
   */
  report(status, nowMs) {
    if (status === 'no_pose') {
      this.sinceMs ??= nowMs;
      if (this.told || nowMs - this.sinceMs <= this.graceMs) return null;
      this.told = true;
      return 'lost';
    }
    const owed = this.told && this.sinceMs !== null;
    this.told = false;
    this.sinceMs = null;
    return owed ? 'back' : null;
  }
}

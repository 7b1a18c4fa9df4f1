/**
 * The tones are watched: when the pulses are the only way warnings reach the user (the tones
 * channel, or warnings that say nothing) and the phone has paused the sound (an `AudioContext`
 * suspended or interrupted: iOS after a call or Siri), the user is told, once, and told again
 * when the tones are back. A pause shorter than `PAUSE_GRACE_MS` (the page resuming it) is not
 * worth a word. Pure: it is told the time.
 */

/** A pause of the sound this long is told (ms). */
export const PAUSE_GRACE_MS = 500;

export class AudioWatch {
  constructor({ graceMs = PAUSE_GRACE_MS } = {}) {
    this.graceMs = graceMs;
    /** Since when the sound has been paused (ms), or null while it plays. */
    this.pausedSinceMs = null;
    /** Whether the pause was told (and "back" is owed). */
    this.told = false;
  }

  /**
   * What to say at `nowMs`, if anything.
   * @param {string} state the player's state (`running`, `suspended`, `interrupted`, `none`, …)
   * @param {boolean} pulsesOnly whether the pulses are the only channel of warnings now
   * @param {number} nowMs
   * @returns {'paused'|'back'|null}
   */
  check(state, pulsesOnly, nowMs) {
    if (state === 'running') {
      this.pausedSinceMs = null;
      if (!this.told) return null;
      this.told = false;
      return 'back';
    }
    if (state !== 'suspended' && state !== 'interrupted') return null;
    this.pausedSinceMs ??= nowMs;
    if (this.told || !pulsesOnly || nowMs - this.pausedSinceMs < this.graceMs) return null;
    this.told = true;
    return 'paused';
  }
}

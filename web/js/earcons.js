/**
 * Earcons and haptics, decided without a browser: which sound to play when. `tones.js` plays
 * them (WebAudio, `navigator.vibrate`).
 *
 * While the most urgent obstacle (the report's first: in the walker's path before beside it,
 * then the soonest contact, then the nearest — the one the warnings are about) is within the
 * warning distance a short pulse repeats, faster as it gets closer (`pulseIntervalMs`), panned
 * toward its side (`panOf`); within the
 * close-warning distance the pulse becomes a distinct, higher and harsher tone at the fastest
 * rate. One-shot cues mark "path clear" and failures. Every sound is data (`Sound`), so tests
 * check what was scheduled.
 */

/** Pulse interval at the warning distance (ms): the slowest. */
export const SLOWEST_PULSE_MS = 900;
/** Pulse interval just outside the close-warning distance (ms). */
export const FASTEST_PULSE_MS = 250;
/** Interval of the close tone, inside the close-warning distance (ms). */
export const CLOSE_PULSE_MS = 150;
/** A bearing this far off (degrees) is panned fully to that side. */
export const FULL_PAN_DEG = 30;
/** Pulses stop when the obstacle has not been seen for this long (ms). */
export const TARGET_HOLD_MS = 600;
/** Once pulsing, the obstacle must move this far (metres) beyond the warning distance to stop it. */
export const TARGET_OFF_MARGIN_M = 0.25;
/** Stop-all audio silences the distance pulses (not the close tone) for this long (ms). */
export const HUSH_MS = 5000;

/**
 * One note of a sound.
 * @typedef {object} Note
 * @property {number} offset_ms from the sound's start
 * @property {number} frequency_hz
 * @property {number} duration_ms
 * @property {OscillatorType} wave
 * @property {number} gain 0–1
 */

/**
 * A sound to play: its notes, its stereo position and its vibration.
 * @typedef {object} Sound
 * @property {'pulse'|'close'|'clear'|'failure'} kind
 * @property {Note[]} notes
 * @property {number} pan -1 (left) … 1 (right)
 * @property {number[]} vibrate_ms a `navigator.vibrate` pattern (on, off, on, … ms)
 * @property {number} [interval_ms] pulses: the interval to the next pulse
 * @property {number} [distance_m] pulses: the obstacle's distance
 */

const note = (frequency_hz, duration_ms, wave, gain, offset_ms = 0) => ({ offset_ms, frequency_hz, duration_ms, wave, gain });

/** One-shot cues: a soft rising pair for "path clear", a falling triple for a failure. */
export const CUES = Object.freeze({
  clear: { kind: 'clear', notes: [note(523, 90, 'sine', 0.25), note(784, 140, 'sine', 0.25, 110)], pan: 0, vibrate_ms: [] },
  failure: {
    kind: 'failure',
    notes: [note(440, 160, 'sawtooth', 0.3), note(330, 160, 'sawtooth', 0.3, 200), note(220, 260, 'sawtooth', 0.3, 400)],
    pan: 0,
    vibrate_ms: [200, 100, 200, 100, 300],
  },
});

/**
 * The pulse interval for an obstacle at `distanceM` (ms): `SLOWEST_PULSE_MS` at the warning
 * distance, falling linearly to `FASTEST_PULSE_MS` at the close-warning distance, and
 * `CLOSE_PULSE_MS` inside it.
 * @param {number} distanceM metres
 * @param {{warnM: number, closeM: number}} distances metres
 */
export function pulseIntervalMs(distanceM, { warnM, closeM }) {
  if (distanceM <= closeM) return CLOSE_PULSE_MS;
  const span = Math.max(warnM - closeM, 1e-6);
  const along = Math.min(1, (distanceM - closeM) / span);
  return Math.round(FASTEST_PULSE_MS + along * (SLOWEST_PULSE_MS - FASTEST_PULSE_MS));
}

/**
 * Stereo position of a bearing: -1 fully left … 1 fully right, linear up to `FULL_PAN_DEG`.
 * @param {number} bearingDeg degrees, positive right
 */
export function panOf(bearingDeg) {
  return Math.max(-1, Math.min(1, bearingDeg / FULL_PAN_DEG));
}

/**
 * The pulse for an obstacle.
 * @param {{distance_m: number, bearing_deg: number}} target
 * @param {{warnM: number, closeM: number}} distances metres
 * @returns {Sound}
 */
export function pulseFor(target, distances) {
  const close = target.distance_m <= distances.closeM;
  return {
    kind: close ? 'close' : 'pulse',
    notes: [close ? note(1320, 45, 'square', 0.22) : note(880, 50, 'sine', 0.35)],
    pan: panOf(target.bearing_deg),
    vibrate_ms: [close ? 60 : 20],
    interval_ms: pulseIntervalMs(target.distance_m, distances),
    distance_m: target.distance_m,
  };
}

/** When to pulse, from the reports. Pure: it is told the time (ms). */
export class EarconScheduler {
  /** @param {{warnM: number, closeM: number}} distances the warning and close-warning distances (metres) */
  constructor({ warnM, closeM }) {
    this.distances = { warnM, closeM };
    /** The obstacle pulsed for: `{distance_m, bearing_deg, seenMs}`, or null. */
    this.target = null;
    this.lastPulseMs = null;
    this.hushedUntilMs = -Infinity;
  }

  /**
   * A report arrived at `nowMs`: its most urgent obstacle, when within the warning distance,
   * becomes the target. A report without a pose, or nothing near, ends the pulses.
   * @param {import('./report.js').FrameReport} report
   */
  observe(report, nowMs) {
    const nearest = report.status === 'ok' ? report.obstacles?.[0] : undefined;
    const reachM = this.distances.warnM + (this.target ? TARGET_OFF_MARGIN_M : 0);
    this.target = nearest && nearest.distance_m <= reachM ? { distance_m: nearest.distance_m, bearing_deg: nearest.bearing_deg, seenMs: nowMs } : null;
  }

  /** Reports stopped, the page is hidden or Sightline stopped: no pulses until the next report. */
  lose() {
    this.target = null;
  }

  /** Stop-all audio: silences distance pulses for `ms` (the close tone still plays). */
  hush(nowMs, ms = HUSH_MS) {
    this.hushedUntilMs = nowMs + ms;
  }

  /**
   * The pulse due at `nowMs`, if any. Call it often (every ~25 ms); the interval is measured
   * from the last pulse, so a target that comes closer speeds up at once.
   * @returns {Sound|null}
   */
  due(nowMs) {
    if (this.target && nowMs - this.target.seenMs > TARGET_HOLD_MS) this.target = null;
    if (!this.target) return null;
    const pulse = pulseFor(this.target, this.distances);
    if (this.lastPulseMs !== null && nowMs - this.lastPulseMs < pulse.interval_ms) return null;
    this.lastPulseMs = nowMs;
    if (pulse.kind === 'pulse' && nowMs < this.hushedUntilMs) return null;
    return pulse;
  }
}

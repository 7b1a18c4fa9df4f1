/**
 * Device orientation: `deviceorientation` events (alpha/beta/gamma, degrees) with the screen's
 * rotation (`screen.orientation.angle`), as the core's `OrientationSample` JSON. All-null events
 * (desktops and headless browsers fire one) are dropped here; the core ignores them too.
 */

/**
 * The sample for one event, or null when every angle is null.
 * @param {{alpha: number|null, beta: number|null, gamma: number|null}} event
 * @param {number} screenAngleDeg `screen.orientation.angle` (0, 90, 180, 270)
 * @param {number} tMs the time (ms, `performance.now()` clock)
 */
export function sampleFromEvent(event, screenAngleDeg, tMs) {
  const { alpha = null, beta = null, gamma = null } = event;
  if (alpha === null && beta === null && gamma === null) return null;
  return {
    t_ms: tMs,
    screen_angle_deg: screenAngleDeg,
    reading: { kind: 'euler', alpha_deg: alpha, beta_deg: beta, gamma_deg: gamma },
  };
}

/** The screen's rotation in degrees (counter-clockwise turns of the device). */
export function screenAngle() {
  const angle = globalThis.screen?.orientation?.angle ?? globalThis.orientation ?? 0;
  return Number.isFinite(angle) ? ((angle % 360) + 360) % 360 : 0;
}

/**
 * Asks for motion permission where the browser requires it (iOS Safari). Must be called
 * inside the Start tap's handler, before any other `await`.
 * @returns {Promise<'granted'|'denied'|'not-needed'>}
 */
export async function requestOrientationPermission() {
  const request = globalThis.DeviceOrientationEvent?.requestPermission;
  if (typeof request !== 'function') return 'not-needed';
  try {
    return (await request.call(globalThis.DeviceOrientationEvent)) === 'granted' ? 'granted' : 'denied';
  } catch {
    return 'denied';
  }
}

/**
 * Listens to `deviceorientation` and calls `onSample` with each non-null sample.
 * @returns {() => void} stops listening
 */
export function listenOrientation(onSample) {
  const listener = (event) => {
    const sample = sampleFromEvent(event, screenAngle(), performance.now());
    if (sample) onSample(sample);
  };
  window.addEventListener('deviceorientation', listener);
  return () => window.removeEventListener('deviceorientation', listener);
}

/**
 * "What's ahead?": the current obstacles, most urgent first (the core's order), by direction,
 * from the latest report — or, when there is no fresh report to speak of, why not. It never
 * says "clear": "nothing detected" is all a camera can honestly claim. Pure.
 */

/** Obstacles named at most. */
export const AHEAD_MAX = 3;
/** A report older than this (ms) says nothing about now. */
export const AHEAD_FRESH_MS = 1000;
/** Half-width of the "ahead" sector (degrees), as the core's `AHEAD_HALF_WIDTH_DEG`. */
const AHEAD_HALF_WIDTH_DEG = 10;

/**
 * Interim words for one obstacle, "Obstacle, 2.5 metres, left" ("Person, …" when the detector
 * knows its class), used only while the core's reports carry no `phrase` per obstacle (see the
 * core change requested in issue 5); the rounding is the core's `spoken_distance_m` (under 1
 * below 0.75 m, half metres to 5 m, whole metres beyond).
 * @param {import('./report.js').TrackedObstacle} obstacle
 */
export function obstaclePhrase(obstacle) {
  if (obstacle.phrase) return obstacle.phrase;
  const d = obstacle.distance_m;
  const spoken = d < 0.75 ? 0 : d < 5.25 ? Math.round(d * 2) / 2 : Math.round(d);
  const distance = spoken === 0 ? 'under 1 metre' : `${spoken} ${spoken === 1 ? 'metre' : 'metres'}`;
  const b = obstacle.bearing_deg;
  const direction = b < -AHEAD_HALF_WIDTH_DEG ? 'left' : b > AHEAD_HALF_WIDTH_DEG ? 'right' : 'ahead';
  return `${obstacle.label ?? 'Obstacle'}, ${distance}, ${direction}`;
}

/**
 * What to answer "what's ahead?" with.
 * @param {{running: boolean, report: import('./report.js').FrameReport|null, ageMs: number}} state
 *   whether Sightline is running, the latest report and how long ago it arrived (ms)
 * @returns {string}
 */
export function describeAhead({ running, report, ageMs }) {
  if (!running) return 'Sightline is not running. Tap Start to begin.';
  if (!report || ageMs > AHEAD_FRESH_MS) return 'No recent view: obstacle detection is not running right now.';
  if (report.status !== 'ok') return 'Distances unavailable: no orientation from the motion sensors.';
  const obstacles = report.obstacles ?? [];
  if (!obstacles.length) return 'Nothing detected in view.';
  const named = obstacles.slice(0, AHEAD_MAX).map((o) => `${obstaclePhrase(o)}.`);
  const more = obstacles.length - named.length;
  if (more > 0) named.push(`And ${more} more.`);
  return named.join(' ');
}

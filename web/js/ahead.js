/**
 * "What's ahead?": the current obstacles, most urgent first (the core's order), each in the
 * core's words for it (`phrase`: "Obstacle, about 2 metres, ahead", in the user's units and
 * directions) — or, when there is no fresh report to speak of, why not. It never says "clear":
 * "nothing detected" is all a camera can honestly claim. Pure.
 */

/** Obstacles named at most. */
export const AHEAD_MAX = 3;
/** A report older than this (ms) says nothing about now. */
export const AHEAD_FRESH_MS = 1000;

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
  const named = obstacles.slice(0, AHEAD_MAX).map((o) => `${o.phrase}.`);
  const more = obstacles.length - named.length;
  if (more > 0) named.push(`And ${more} more.`);
  return named.join(' ');
}

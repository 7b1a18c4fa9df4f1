/**
 * "What's ahead?": the current obstacles, most urgent first (the core's order), each in the
 * core's words for it (`phrase`: "Obstacle, about 2 metres, ahead", in the user's units and
 * directions) — or, when there is no fresh report to speak of, why not. It never says "clear":
 * "nothing detected" is all a camera can honestly claim. Pure (in the words' language).
 */
import { AHEAD_SAY, say } from './words.js';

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
  if (!running) return AHEAD_SAY.notRunning;
  if (!report || ageMs > AHEAD_FRESH_MS) return AHEAD_SAY.noView;
  if (report.status !== 'ok') return AHEAD_SAY.noPose;
  const obstacles = report.obstacles ?? [];
  if (!obstacles.length) return AHEAD_SAY.nothing;
  const named = obstacles.slice(0, AHEAD_MAX).map((o) => `${o.phrase}.`);
  const more = obstacles.length - named.length;
  if (more > 0) named.push(say('aheadMore', more));
  return named.join(' ');
}

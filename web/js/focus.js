/**
 * The optical cue's input (seed 002 §3.1): the camera's focus distance, where the video track
 * reports it (`getSettings().focusDistance`, metres; Chrome on many Android phones), with the
 * range from `getCapabilities().focusDistance` (`{min, max, step}`). Elsewhere (most desktops,
 * iOS) the cue does not apply and nothing is said about it: the reader returns null.
 */

/** A finite number, or undefined (what the engine's binding takes for "not reported"). */
const finite = (value) => (Number.isFinite(value) ? value : undefined);

/**
 * A reader of `track`'s focus, called once per frame.
 * @param {MediaStreamTrack|undefined} track the camera's video track
 * @returns {() => ({focus_distance_m: number, min_m?: number, max_m?: number, step_m?: number}|null)}
 *   the core's `FocusReading` (metres), or null when the track reports no focus distance
 */
export function focusReader(track) {
  let range = {};
  try {
    range = track?.getCapabilities?.()?.focusDistance ?? {};
  } catch {
    // Some browsers throw before the track is live: no range then, the reading may still come.
  }
  const range_m = { min_m: finite(range.min), max_m: finite(range.max), step_m: finite(range.step) };
  return () => {
    let distance;
    try {
      distance = track?.getSettings?.()?.focusDistance;
    } catch {
      return null;
    }
    return Number.isFinite(distance) ? { focus_distance_m: distance, ...range_m } : null;
  };
}

/**
 * The core's `FrameReport`, as the page reads it (serde JSON from `process_frame`), and the
 * one question several modules ask of it.
 *
 * @typedef {object} TrackedObstacle a confirmed track (`src/track.rs`)
 * @property {number} distance_m smoothed horizontal distance (metres)
 * @property {number} sigma_m its standard deviation (metres)
 * @property {number} bearing_deg bearing of its foot's centre (degrees, positive right)
 * @property {number|null} time_to_contact_s seconds to contact, when closing
 * @property {string|null} label the learned detector's class, when known
 * @property {string} phrase its words in the user's wording ("Person, about 3 metres, 11 o'clock")
 *
 * @typedef {object} FrameReport
 * @property {number} t_ms the frame's time (ms)
 * @property {'ok'|'no_pose'} status `no_pose`: no orientation, nothing could be measured
 * @property {TrackedObstacle[]} obstacles confirmed obstacles, the most urgent first (in the
 *   walker's path, then the soonest contact, then the nearest), the rest by distance
 * @property {number} pending tracks begun and not yet confirmed
 * @property {{phrase: string, band_phrase: string, distance_m: number, bearing_deg: number, urgency: 'warning'|'close',
 *   interrupt: boolean, repeat: boolean}|null} warning what to say now, if anything (`repeat`: the
 *   words of the warning before it, said again after the repeat interval; no news)
 */

/**
 * The distance of the nearest obstacle in a report (metres), `Infinity` when there is none.
 * @param {FrameReport} report
 */
export function nearestM(report) {
  return (report.obstacles ?? []).reduce((nearest, o) => Math.min(nearest, o.distance_m), Infinity);
}

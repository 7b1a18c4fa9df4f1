/**
 * The camera is watched: a dead camera must never look like a clear path. Pure (it is told the
 * time and what the page saw) and tested in Node; `camera-source.js` feeds it.
 *
 * The camera counts as stopped when
 * - its track has ended (`readyState` or the `ended` event: a revoked permission, another app)
 *   or is muted (`mute`: a phone call, the system taking the camera);
 * - its frames stopped changing for `STILL_MS` (a frozen stream: every real sensor has noise,
 *   so two frames of a live camera never hash alike), or no frame came at all for that long;
 * - its frames are black for `STILL_MS` (a covered lens, a privacy shutter, a stream the
 *   browser blanked).
 * Both need at least `MIN_GRABS` grabs in that time: frames are grabbed only when the engine
 * is free, so a slow phone grabbing every 1.5 s still has each grab judged against the last.
 * It counts as working again after `FRESH_FRAMES` fresh frames in a row (changing, not black)
 * on a live, unmuted track. Frames that are not fresh are never analysed.
 */

/** Frames unchanged, black or missing this long mean the camera stopped (ms). */
export const STILL_MS = 1000;
/** Fresh frames in a row that mean the camera works again. */
export const FRESH_FRAMES = 3;
/** Grabs (or failed grabs) a verdict of frozen or black needs. */
export const MIN_GRABS = 2;
/** A frame whose mean luma is below this and whose brightest sample is below `BLACK_MAX` is black (0–255). */
export const BLACK_MEAN = 8;
export const BLACK_MAX = 24;

/**
 * A cheap digest of a frame's pixels (RGBA): an FNV-1a hash of every sample's luma, the mean
 * and the maximum luma. Meant for a small nearest-neighbour copy of the frame (a few hundred
 * samples), so that sensor noise is kept, not averaged away.
 * @param {Uint8ClampedArray|Uint8Array} rgba
 * @returns {{hash: number, meanLuma: number, maxLuma: number}}
 */
export function digestOf(rgba) {
  let hash = 0x811c9dc5;
  let sum = 0;
  let max = 0;
  const n = Math.floor(rgba.length / 4);
  for (let i = 0; i < n * 4; i += 4) {
    // Rec. 601 luma in integer arithmetic.
    const y = (77 * rgba[i] + 150 * rgba[i + 1] + 29 * rgba[i + 2]) >> 8;
    hash = Math.imul(hash ^ y, 0x01000193) >>> 0;
    sum += y;
    if (y > max) max = y;
  }
  return { hash, meanLuma: n ? sum / n : 0, maxLuma: max };
}

/** Whether a digest is of a black frame. */
export const isBlack = (digest) => digest.meanLuma < BLACK_MEAN && digest.maxLuma < BLACK_MAX;

/**
 * The camera's state from its track and its frames.
 * @typedef {'ended'|'muted'|'frozen'|'black'} LossReason
 */
export class CameraWatch {
  /** @param {{stillMs?: number, freshFrames?: number}} [options] */
  constructor({ stillMs = STILL_MS, freshFrames = FRESH_FRAMES } = {}) {
    this.stillMs = stillMs;
    this.freshFrames = freshFrames;
    /** Why the camera counts as stopped (kept until it works again), or null. */
    this.lostReason = null;
    this.begin(null);
  }

  /**
   * (Re)starts watching at `nowMs` (null: not yet): a new stream, nothing seen yet. A camera
   * that counted as stopped still does until fresh frames come.
   */
  begin(nowMs) {
    /** The track's state: `live`, `muted` or `ended`. */
    this.track = 'live';
    /** When the watch began, the last frame that changed (ms), and the last digest. */
    this.startedMs = nowMs;
    this.lastChangeMs = null;
    this.lastHash = null;
    /** Grabs since the last change (failed ones included), and when black frames began (ms). */
    this.stillGrabs = 0;
    this.blackSinceMs = null;
    this.blackGrabs = 0;
    /** Fresh frames in a row. */
    this.freshRun = 0;
  }

  /** The track's `readyState`/`muted` as last seen: `live`, `muted` or `ended`. */
  trackState(state) {
    this.track = state;
    if (state !== 'live') this.freshRun = 0;
  }

  /**
   * A frame was grabbed at `nowMs`.
   * @param {{hash: number, meanLuma: number, maxLuma: number}} digest its `digestOf`
   * @returns {boolean} true when it is fresh: changed since the last one and not black
   */
  frame(digest, nowMs) {
    const changed = digest.hash !== this.lastHash;
    this.lastHash = digest.hash;
    if (changed) {
      this.lastChangeMs = nowMs;
      this.stillGrabs = 0;
    } else {
      this.stillGrabs += 1;
    }
    const black = isBlack(digest);
    this.blackGrabs = black ? this.blackGrabs + 1 : 0;
    if (!black) this.blackSinceMs = null;
    else this.blackSinceMs ??= nowMs;
    const fresh = changed && !black && this.track === 'live';
    this.freshRun = fresh ? this.freshRun + 1 : 0;
    return fresh;
  }

  /** A grab found no frame to take (the video has no data). */
  noFrame() {
    this.stillGrabs += 1;
    this.freshRun = 0;
  }

  /**
   * Why the camera counts as stopped at `nowMs`, or null while it works. Once stopped it stays
   * so until `FRESH_FRAMES` fresh frames in a row.
   * @returns {LossReason|null}
   */
  lost(nowMs) {
    const reason = this.reasonNow(nowMs);
    if (reason) this.lostReason = reason;
    else if (this.lostReason && this.freshRun >= this.freshFrames) this.lostReason = null;
    return this.lostReason;
  }

  /** The reason the camera looks stopped right now, or null. */
  reasonNow(nowMs) {
    if (this.track === 'ended' || this.track === 'muted') return this.track;
    if (this.startedMs === null) return null;
    if (this.blackGrabs >= MIN_GRABS && nowMs - this.blackSinceMs >= this.stillMs) return 'black';
    const since = this.lastChangeMs ?? this.startedMs;
    return this.stillGrabs >= MIN_GRABS && nowMs - since >= this.stillMs ? 'frozen' : null;
  }
}

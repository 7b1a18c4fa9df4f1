/**
 * The rear camera as a frame source: frames grabbed at the pacer's rate (fast when something
 * is near) whenever the engine is free, and never while the page is hidden; each frame's
 * digest goes to the camera watch (`camera-watch.js`) first, and only fresh frames reach the
 * engine and the learned detector.
 *
 * When the camera stops (the session asks `check` several times a second) it is brought back
 * where it can be: the video is played again when it was paused (iOS pauses it when the page
 * is hidden), and a camera whose track ended or whose frames froze is opened again every
 * `REOPEN_AFTER_MS`, up to `REOPEN_TRIES` times. A muted or black camera is waited for.
 */
import { openCamera, grabFrame, classifyCameraError } from './camera.js';
import { CameraWatch, digestOf } from './camera-watch.js';
import { focusReader } from './focus.js';
import { engineConfig, workingSize } from './settings.js';

/** The digest's copy of each frame: nearest-neighbour samples, so that sensor noise is kept. */
const DIGEST_SIZE = { width: 40, height: 30 };
/** A camera that ended or froze is opened again this long after it stopped, and after each failed try (ms). */
export const REOPEN_AFTER_MS = 2000;
/** Tries at opening it again before Sightline gives up on it. */
export const REOPEN_TRIES = 5;
/** A grab this recent (ms) that was not fresh means frames are being held back. */
const WITHHELD_MS = 500;

/** The track's state for the watch. */
const stateOf = (track) => (track.readyState === 'ended' ? 'ended' : track.muted ? 'muted' : 'live');

export class CameraSource {
  /** @type {'camera'} */
  kind = 'camera';
  /** @type {{width: number, height: number, track: MediaStreamTrack, stop: () => void}|null} */
  camera = null;
  /** @type {{width: number, height: number}} the engine's working size */
  size = { width: 0, height: 0 };
  watch = new CameraWatch();
  /** @type {(() => object|null)|null} the focus reading, per frame */
  focus = null;
  grabbing = false;
  /** When the last reopen was tried (ms), how many failed, and whether one is under way. */
  reopenedMs = -Infinity;
  reopenTries = 0;
  reopening = false;
  /** @type {CanvasRenderingContext2D|OffscreenCanvasRenderingContext2D|null} */
  digestContext = null;
  /** The last grab: when (ms) and whether its frame was fresh. */
  lastGrab = { ms: -Infinity, fresh: true };
  timer = null;

  /** @param {HTMLVideoElement} video */
  constructor(video) {
    this.video = video;
  }

  /**
   * Opens the camera (the first time: errors are the caller's to classify).
   * @returns {Promise<void>}
   */
  async open() {
    this.camera = await openCamera(this.video);
    this.size = workingSize(this.camera.width, this.camera.height);
    this.focus = focusReader(this.camera.track);
    const track = this.camera.track;
    const changed = () => track === this.camera?.track && this.watch.trackState(stateOf(track));
    for (const type of ['ended', 'mute', 'unmute']) track.addEventListener(type, changed);
    this.watch.begin(performance.now());
  }

  /** The engine configuration for this camera's working size. */
  config(settings) {
    return engineConfig(settings, this.size.width, this.size.height);
  }

  /**
   * Starts pumping frames into `engine` every `periodMs(now)` (the pacer's rate).
   * @param {{idle: boolean}} engine
   * @param {Function} take see `pump`
   * @param {() => boolean} alive
   * @param {(nowMs: number) => number} periodMs
   */
  play(engine, take, alive, periodMs) {
    const loop = () => {
      if (!alive()) return;
      if (document.visibilityState === 'visible') this.pump(engine, take, alive);
      this.timer = setTimeout(loop, periodMs(performance.now()));
    };
    loop();
  }

  /**
   * One pump step: grabs a frame when the engine is free and hands it to `take` if fresh.
   * @param {{idle: boolean}} engine
   * @param {(bitmap: ImageBitmap, t_ms: number, regrab: (w: number, h: number) => Promise<ImageBitmap>, focus?: object|null) => void} take
   * @param {() => boolean} alive whether the session still runs
   */
  async pump(engine, take, alive) {
    if (!engine.idle || this.grabbing || !this.camera) return;
    this.grabbing = true;
    try {
      const t_ms = performance.now();
      const bitmap = await grabFrame(this.video, this.size.width, this.size.height);
      if (!alive()) return bitmap.close();
      const fresh = this.watch.frame(this.digest(bitmap), t_ms);
      this.lastGrab = { ms: t_ms, fresh };
      if (!fresh || this.watch.lostReason) return bitmap.close();
      const focus = this.focus?.();
      take(bitmap, t_ms, (width, height) => grabFrame(this.video, width, height), focus);
    } catch {
      this.lastGrab = { ms: performance.now(), fresh: false };
      this.watch.noFrame(); // no frame to take (the video is starting, or has stopped)
    } finally {
      this.grabbing = false;
    }
  }

  /** The digest of a frame, from a small nearest-neighbour copy. */
  digest(bitmap) {
    const { width, height } = DIGEST_SIZE;
    // OffscreenCanvas where there is one (Safari before 16.4 has none).
    const canvas = () =>
      typeof OffscreenCanvas === 'function' ? new OffscreenCanvas(width, height) : Object.assign(document.createElement('canvas'), { width, height });
    this.digestContext ??= canvas().getContext('2d', { willReadFrequently: true });
    this.digestContext.imageSmoothingEnabled = false;
    this.digestContext.drawImage(bitmap, 0, 0, width, height);
    return digestOf(this.digestContext.getImageData(0, 0, width, height).data);
  }

  /**
   * Whether frames are being held back because they are not fresh (the last grab, within
   * `WITHHELD_MS`, was not): then missing reports are the camera's doing, which the watch
   * decides on, not the engine's.
   */
  withholding(nowMs) {
    return !this.lastGrab.fresh && nowMs - this.lastGrab.ms < WITHHELD_MS;
  }

  /**
   * Looks at the camera at `nowMs` and tries to bring a stopped one back.
   * @param {number} nowMs
   * @param {(kind: 'denied'|'failed') => void} onGiveUp told when it cannot be opened again
   * @returns {import('./camera-watch.js').LossReason|null} why it counts as stopped, or null
   */
  check(nowMs, onGiveUp) {
    if (this.camera) this.watch.trackState(stateOf(this.camera.track));
    const reason = this.watch.lost(nowMs);
    if (!reason) {
      this.reopenTries = 0;
      this.reopenedMs = -Infinity;
      return null;
    }
    if (this.video.paused) this.playVideo();
    if ((reason === 'ended' || reason === 'frozen') && !this.reopening && nowMs - this.reopenedMs >= REOPEN_AFTER_MS) {
      if (this.reopenedMs === -Infinity) this.reopenedMs = nowMs; // the first try waits the delay too
      else this.reopen(nowMs, onGiveUp);
    }
    return reason;
  }

  /** Opens the camera again in place of a dead stream. */
  async reopen(nowMs, onGiveUp) {
    this.reopening = true;
    this.reopenedMs = nowMs;
    this.camera?.stop();
    this.camera = null;
    try {
      await this.open();
    } catch (error) {
      this.reopenTries += 1;
      const kind = classifyCameraError(error);
      if (kind === 'denied' || this.reopenTries >= REOPEN_TRIES) onGiveUp(kind === 'denied' ? 'denied' : 'failed');
    } finally {
      this.reopening = false;
      this.reopenedMs = performance.now();
    }
  }

  /**
   * The page is visible again: the video is played again (iOS pauses it while hidden) and the
   * watch starts afresh (no frame was grabbed while hidden).
   */
  resume() {
    this.watch.begin(performance.now());
    this.playVideo();
  }

  /** Plays the video (a paused one shows one frame forever). */
  playVideo() {
    this.video.play?.()?.catch?.(() => {});
  }

  /** Stops pumping and releases the camera. */
  stop() {
    clearTimeout(this.timer);
    this.camera?.stop();
    this.camera = null;
  }
}

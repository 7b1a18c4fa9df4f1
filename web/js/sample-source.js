/**
 * The bundled sample recording as a frame source (`sample.js` plays its timeline): its
 * orientation samples go to the engine as they fall due, and its newest due frame whenever the
 * engine is free; nothing is played while the page is hidden. Every frame it gives is a fresh
 * one (the recording's own), so it has no camera to watch.
 */
import { RecordingPlayer, loadRecording } from './sample.js';
import { withWording } from './settings.js';

/** How often the timeline is looked at (ms). */
const TICK_MS = 20;
const SAMPLE_URL = new URL('../sample/walk/', import.meta.url);

export class SampleSource {
  /** @type {'sample'} */
  kind = 'sample';
  /** @type {{recording: object, blobs: Blob[]}|null} */
  loaded = null;
  /** @type {RecordingPlayer|null} */
  player = null;
  grabbing = false;
  startedMs = 0;
  timer = null;

  /** Loads the recording (throws when it cannot be loaded). */
  async open() {
    this.loaded = await loadRecording(SAMPLE_URL);
    this.player = new RecordingPlayer(this.loaded.recording);
  }

  /** The engine configuration: the recording's, in the user's wording. */
  config(settings) {
    return withWording(this.loaded.recording.config, settings);
  }

  /**
   * Starts playing into `engine`, calling `take(bitmap, t_ms, regrab)` with each frame.
   * @param {{idle: boolean, sample: (s: object) => void}} engine
   * @param {(bitmap: ImageBitmap, t_ms: number, regrab: () => Promise<ImageBitmap>) => void} take
   * @param {() => boolean} alive whether the session still runs
   */
  play(engine, take, alive) {
    this.startedMs = performance.now();
    const tick = async () => {
      const { samples, frame } = this.player.advance(performance.now() - this.startedMs);
      for (const sample of samples) engine.sample(sample);
      if (!frame || !engine.idle || this.grabbing || document.visibilityState !== 'visible') return;
      this.grabbing = true;
      try {
        const blob = this.loaded.blobs[frame.index];
        const bitmap = await createImageBitmap(blob);
        if (!alive()) return bitmap.close();
        take(bitmap, frame.t_ms, () => createImageBitmap(blob));
      } finally {
        this.grabbing = false;
      }
    };
    this.timer = setInterval(tick, TICK_MS);
  }

  /** A sample's frames are always fresh: it never counts as stopped, nor holds frames back. */
  check() {
    return null;
  }

  /** See `CameraSource.withholding`: never. */
  withholding() {
    return false;
  }

  /** Nothing to do when the page comes back: the timeline goes on. */
  resume() {}

  /** Stops playing. */
  stop() {
    clearInterval(this.timer);
  }
}

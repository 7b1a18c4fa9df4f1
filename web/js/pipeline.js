/**
 * The page's side of the engine worker: starts it with a configuration, sends orientation
 * samples and frames (one frame in flight at a time; a frame that arrives while one is being
 * processed is dropped, so the pipeline never falls behind real time), and hands back reports
 * and errors. `rebuild()` replaces a dead or stalled worker with a fresh one.
 */
export class EngineWorker {
  /**
   * @param {object} config the core's `EngineConfig`
   * @param {{onReport: (report: object) => void, onError: (error: {name: string, message: string}) => void}} handlers
   */
  constructor(config, { onReport, onError }) {
    this.config = config;
    this.onReport = onReport;
    this.onError = onError;
    this.worker = null;
    this.start();
  }

  /** Starts a worker and sends it `init`. */
  start() {
    /** Whether the engine is made, whether a frame is in flight, how frames are accepted. */
    this.ready = false;
    this.busy = false;
    this.accepts = 'bitmap';
    const worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module', name: 'sightline-engine' });
    worker.onmessage = (event) => {
      if (worker !== this.worker) return;
      const message = event.data;
      if (message.type === 'ready') {
        this.ready = true;
        this.accepts = message.accepts;
      } else if (message.type === 'report') {
        this.busy = false;
        this.onReport(message.report);
      } else if (message.type === 'error') {
        this.ready = false;
        this.onError({ name: message.name, message: message.message });
      }
    };
    worker.onerror = (event) => {
      if (worker !== this.worker) return;
      event.preventDefault?.();
      this.ready = false;
      this.onError({ name: 'WorkerError', message: event.message || 'the engine worker failed to load' });
    };
    this.worker = worker;
    worker.postMessage({ type: 'init', config: this.config });
  }

  /** Terminates the current worker and starts a new one with the same configuration. */
  rebuild() {
    this.worker?.terminate();
    this.start();
  }

  /** Stops for good. */
  stop() {
    this.worker?.terminate();
    this.worker = null;
    this.ready = false;
  }

  /** True when a frame can be sent now. */
  get idle() {
    return this.ready && !this.busy;
  }

  /**
   * Sends the learned detector's detections of the frame at `t_ms` and the tiles they were
   * looked for in (dropped until ready).
   */
  detections(t_ms, flat, looked, scale) {
    if (this.ready) this.worker.postMessage({ type: 'detections', t_ms, flat, looked, scale }, [flat.buffer, looked.buffer]);
  }

  /** Sends the camera's focus reading at `t_ms` (the core's `FocusReading`; dropped until ready). */
  focus(t_ms, reading) {
    if (this.ready) this.worker.postMessage({ type: 'focus', t_ms, reading });
  }

  /** Sends one orientation sample (dropped until the engine is ready). */
  sample(sample) {
    if (this.ready) this.worker.postMessage({ type: 'sample', sample });
  }

  /**
   * Sends one frame taken at `t_ms`, transferring it. `bitmap` is an `ImageBitmap` (or
   * `VideoFrame`) of any size; where the worker cannot draw (no OffscreenCanvas 2D), it is drawn
   * here at the working size and its pixels are sent instead.
   * @returns {boolean} false when the frame was dropped (not ready, or one already in flight)
   */
  frame(bitmap, t_ms, scratch) {
    if (!this.idle) {
      bitmap.close();
      return false;
    }
    this.busy = true;
    if (this.accepts === 'bitmap') {
      this.worker.postMessage({ type: 'frame', t_ms, bitmap }, [bitmap]);
      return true;
    }
    const { width_px: w, height_px: h } = this.config;
    scratch.width = w;
    scratch.height = h;
    const context = scratch.getContext('2d', { willReadFrequently: true });
    context.drawImage(bitmap, 0, 0, w, h);
    bitmap.close();
    const pixels = context.getImageData(0, 0, w, h).data.buffer;
    this.worker.postMessage({ type: 'frame', t_ms, pixels }, [pixels]);
    return true;
  }
}

/**
 * The page's side of the learned detector: started once the engine has produced its first
 * report (so the classical path warns before the big module loads), fed a frame whenever it is
 * idle (it runs slower than the camera), its detections forwarded to the engine worker, boxes
 * scaled to the engine's working frame. If it cannot load, or fails, the app goes on with the
 * classical detectors only (`unavailable: …`); when its answers keep coming too late to be of use
 * it goes on too (`slow`). The session says both.
 */
import { DETECTIONS_STALE_MS } from './pace.js';

/** Long side of the frames given to the detector (pixels): twice the engine's working size. */
export const DETECTOR_LONG_SIDE = 640;
/** Detections scoring below this are dropped. */
const MIN_SCORE = 0.4;
/** How many of the last detector frames the median time is taken over. */
const TIMES_KEPT = 15;
/**
 * Answers in a row that come too late to be used (`DETECTIONS_STALE_MS` after their frame was
 * offered) that mean the detector cannot keep up on this phone (told once, as `slow`). A few in a
 * row happen anyway: the first, while the runtime warms up, and any after the page was hidden.
 */
export const LATE_IN_A_ROW = 5;

/** The detector frame size for a working size, keeping its aspect. */
export function detectorSize(width, height) {
  const scale = DETECTOR_LONG_SIDE / Math.max(width, height);
  return { width: Math.round(width * scale), height: Math.round(height * scale) };
}

export class DetectorLink {
  /**
   * @param {{width_px: number, height_px: number}} config the engine's configuration
   * @param {{detections: (t_ms: number, flat: Float64Array, looked: Float64Array, scale: number) => void}} engine
   * @param {(state: string) => void} onState told 'loading', 'ready', 'unavailable: …' or, once,
   *   'slow' (its last `LATE_IN_A_ROW` answers all came too late to be used)
   * @param {(medianMs: number) => void} onTiming told the median time of the last frames (ms)
   */
  constructor(config, engine, onState = () => {}, onTiming = () => {}) {
    this.working = { width: config.width_px, height: config.height_px };
    this.size = detectorSize(config.width_px, config.height_px);
    this.engine = engine;
    this.onState = onState;
    this.onTiming = onTiming;
    this.worker = null;
    this.state = 'idle';
    this.busy = false;
    this.horizonRow = null;
    /** In how many detector frames every tile of the last frame's plan runs once. */
    this.lastRound = 1;
    /** Processing times (ms) of the last detector frames, for the status text. */
    this.times = [];
    /** When the last frame it took was taken (ms). */
    this.lastTakenMs = -Infinity;
    /** When (page clock, ms) the frame in flight was offered. */
    this.offeredMs = 0;
    /** Answers in a row that arrived too late to be used, and whether `slow` was told. */
    this.lateInARow = 0;
    this.toldSlow = false;
  }

  /**
   * Counts an answer arriving at `nowMs` for the frame offered at `offeredMs` (both on the page's
   * clock, `performance.now()`: a frame's own `t_ms` is the sample recording's time when it
   * plays); tells `slow` once.
   */
  arrived(offeredMs, nowMs) {
    this.lateInARow = nowMs - offeredMs > DETECTIONS_STALE_MS ? this.lateInARow + 1 : 0;
    if (this.lateInARow < LATE_IN_A_ROW || this.toldSlow) return;
    this.toldSlow = true;
    this.onState('slow');
  }

  /** Records one detector frame's reply and announces it. */
  timed({ t_ms, ms, flat, tiles, round, networkMs, input }) {
    this.times.push(ms);
    if (this.times.length > TIMES_KEPT) this.times.shift();
    const sorted = [...this.times].sort((a, b) => a - b);
    this.onTiming(sorted[Math.floor(sorted.length / 2)]);
    const detail = { t_ms, ms, count: flat.length / 7, tiles, round, networkMs, input };
    globalThis.dispatchEvent?.(new CustomEvent('sightline:detections', { detail }));
  }

  /** Called with every engine report: starts the detector after the first, keeps the horizon. */
  observe(report) {
    const row = report?.pose?.horizon_row;
    this.horizonRow = Number.isFinite(row) ? (row * this.size.height) / this.working.height : null;
    if (this.state === 'idle') this.start();
  }

  /** Loads the detector's worker, module and model. */
  start() {
    if (typeof OffscreenCanvas === 'undefined' || typeof WebAssembly !== 'object') {
      this.fail('this browser cannot run it off the page');
      return;
    }
    this.state = 'loading';
    this.onState('loading');
    // A classic worker: LiteRT loads its emscripten build with `importScripts`.
    const worker = new Worker(new URL('./detector-worker.js', import.meta.url), { name: 'sightline-detector' });
    worker.onmessage = (event) => {
      const message = event.data;
      if (message.type === 'ready') {
        this.state = 'ready';
        this.onState('ready');
      } else if (message.type === 'detections') {
        this.busy = false;
        this.timed(message);
        this.arrived(this.offeredMs, performance.now());
        this.lastRound = message.round;
        this.engine.detections(message.t_ms, message.flat, message.looked, this.working.width / this.size.width);
      } else if (message.type === 'error') {
        this.fail(`${message.name}: ${message.message}`);
      }
    };
    worker.onerror = (event) => {
      event.preventDefault?.();
      this.fail(event.message || 'its worker failed to load');
    };
    worker.postMessage({ type: 'init', ...this.size, minScore: MIN_SCORE });
    this.worker = worker;
  }

  /** Gives up on the detector for this session. */
  fail(reason) {
    this.worker?.terminate();
    this.worker = null;
    this.state = 'unavailable';
    this.onState(`unavailable: ${reason}`);
  }

  /** The last detector frame's processing time (ms; 0 before the first). */
  get lastFrameMs() {
    return this.times.at(-1) ?? 0;
  }

  /** True when it can take a frame now. */
  get idle() {
    return this.state === 'ready' && !this.busy;
  }

  /**
   * Offers a frame taken at `t_ms`: when idle and at least `periodMs` after the last frame it
   * took (the battery budget, `pace.js`), `grab(width, height)` is called for an `ImageBitmap`
   * of the detector's size, which is transferred to the worker; `calm` (nothing near, nothing
   * pending) chooses the calm turns of its tiles.
   * @param {(width: number, height: number) => Promise<ImageBitmap>} grab
   * @param {number} t_ms
   * @param {number} [periodMs]
   * @param {boolean} [calm]
   */
  async offer(grab, t_ms, periodMs = 0, calm = false) {
    if (!this.idle || t_ms - this.lastTakenMs < periodMs) return;
    this.busy = true;
    this.lastTakenMs = t_ms;
    this.offeredMs = performance.now();
    try {
      const bitmap = await grab(this.size.width, this.size.height);
      if (!this.worker) return bitmap.close();
      this.worker.postMessage({ type: 'frame', t_ms, bitmap, horizonRow: this.horizonRow, calm }, [bitmap]);
    } catch {
      this.busy = false;
    }
  }

  /** Stops for good. */
  stop() {
    this.worker?.terminate();
    this.worker = null;
    this.state = 'stopped';
  }
}

/**
 * The calibration screen: the known-width flow (seed 001) and the camera height, guided by
 * speech and big buttons.
 *
 * Known width: the user stands a card or sheet (a preset, or a rectangle of a typed long side)
 * at a measured distance and taps Begin. The camera opens; a few frames a second are analysed
 * on the main thread by the core (`Calibrator.analyse`: largest 4-cornered region, then
 * found / too small / cut off / tilted / not found), and the outcome is said when it changes
 * (and a problem again every few seconds while it lasts). Whenever the object has been found in
 * `STEADY_FRAMES` frames in a row with widths agreeing within `STEADY_REL`, a shot is taken
 * (about one a second: the count is shown, not said, so that the guidance is heard);
 * after `SHOTS` shots the core combines them (outliers rejected) and the focal length is stored
 * as `calibration` (`focal_per_long_side` with `focal_rel_sigma`), which `engineConfig` uses.
 * Check measures the object at another distance with the stored calibration and says
 * "Checked: 1.02 metres measured, 1.00 metres expected".
 *
 * The camera height, on the same screen, is `camera-height.js`.
 *
 * The flow's decisions (`guidanceText`, `Steadiness`) are pure and tested without a browser.
 */
import { loadTools } from './tools.js';
import { openCamera, grabFrame } from './camera.js';
import { saveSettings } from './settings-store.js';
import { inRange, rangeOf } from './settings.js';
import { bindCameraHeight, numberOf } from './camera-height.js';
import { CALIBRATION_SAY, errorWords } from './words.js';
import { setLabel } from './page-words.js';

/** Shots per calibration. */
export const SHOTS = 5;
/** Consecutive `found` frames (widths within `STEADY_REL`) that make a shot. */
export const STEADY_FRAMES = 4;
/** Largest relative spread of the widths of a steady run (dimensionless). */
export const STEADY_REL = 0.02;
/** Time between analysed frames (ms). */
const ANALYSE_MS = 250;
/** An unchanged outcome is said again after this (ms). */
const REPEAT_GUIDANCE_MS = 4000;
/** A check passes within this relative error. */
export const CHECK_TOLERANCE = 0.05;
/** Frames are analysed at most this long on their long side (pixels). */
const MAX_LONG_SIDE = 640;

/** The presets' words, for what is said. */
const OBJECT_WORDS = { id1_card: 'card', a4: 'sheet', us_letter: 'sheet', custom: 'rectangle' };

/** The reference object's accepted distances (metres). */
const OBJECT_DISTANCES = rangeOf('object_distance_m');

/**
 * What to say for one frame's analysis (the core's guidance), e.g. "Too small: move it
 * closer, and enter the new distance."
 * @param {{outcome: string}} analysis `Calibrator.analyse`'s result
 * @param {string} word "card", "sheet" or "rectangle"
 */
export function guidanceText(analysis, word) {
  switch (analysis.outcome) {
    case 'found':
      return CALIBRATION_SAY.found(word);
    case 'too_small':
      return CALIBRATION_SAY.tooSmall(word);
    case 'cut_off_at_edge':
      return CALIBRATION_SAY.cutOff(word);
    case 'tilted':
      return CALIBRATION_SAY.tilted(word);
    default:
      return CALIBRATION_SAY.notFound(word);
  }
}

/** Decides when a shot is due: a run of `found` frames whose widths agree. */
export class Steadiness {
  constructor({ frames = STEADY_FRAMES, rel = STEADY_REL } = {}) {
    this.frames = frames;
    this.rel = rel;
    this.widths = [];
  }

  /**
   * One analysis; true when a shot is due now (the run then starts again).
   * @param {{outcome: string, width_px?: number}} analysis
   */
  observe(analysis) {
    if (analysis.outcome !== 'found') {
      this.widths = [];
      return false;
    }
    this.widths.push(analysis.width_px);
    if (this.widths.length > this.frames) this.widths.shift();
    if (this.widths.length < this.frames) return false;
    const spread = Math.max(...this.widths) / Math.min(...this.widths) - 1;
    if (spread > this.rel) return false;
    this.widths = [];
    return true;
  }
}

/** The analysed frame size for a `width × height` video: long side at most 640, even sides. */
function analysisSize(width, height) {
  const scale = Math.min(1, MAX_LONG_SIDE / Math.max(width, height));
  const even = (v) => Math.max(16, 2 * Math.round((v * scale) / 2));
  return { width: even(width), height: even(height) };
}

/**
 * Wires the calibration screen.
 * @param {object} options
 * @param {Storage|undefined} options.storage
 * @param {HTMLVideoElement} options.video the page's (hidden) video element
 * @param {{form: HTMLFormElement, begin: HTMLButtonElement, check: HTMLButtonElement,
 *          checkDistance: HTMLInputElement, status: HTMLElement, heightForm: HTMLFormElement,
 *          heightSave: HTMLButtonElement, heightBody: HTMLButtonElement,
 *          heightAim: HTMLButtonElement, heightAims: HTMLButtonElement,
 *          heightStatus: HTMLElement}} options.ui
 * @param {(text: string) => void} options.say says an answer to the user (any channel)
 * @param {(text: string) => void} options.unlock inside a tap: unlocks speech and says `text`
 * @param {() => void} options.beforeCamera frees the camera (stops walking) before it is opened
 * @param {() => object} options.settings the settings in force
 * @param {(changes: object) => void} options.onSaved the settings just stored
 * @returns {{stop: () => void, active: () => boolean}}
 */
export function bindCalibration({ storage, video, ui, say, unlock, beforeCamera, settings, onSaved }) {
  /** The running capture, or null. */
  let run = null;

  const tell = (text, status = ui.status) => {
    status.textContent = text;
    say(text);
  };

  const store = (changes) => {
    const saved = saveSettings(storage, changes);
    onSaved(changes);
    return saved;
  };

  /** Ends the capture (the camera is released); says `text` when given. */
  const stop = (text) => {
    if (!run) return;
    clearTimeout(run.timer);
    run.camera?.stop();
    run.calibrator?.free();
    run = null;
    setLabel(ui.begin, 'ui.calibBegin');
    if (text) tell(text);
  };

  /** The reference object the form describes, or null with what to fix said. */
  const objectOfForm = () => {
    const { object, custom_mm: custom } = ui.form.elements;
    if (object.value !== 'custom') return { spec: { kind: object.value }, word: OBJECT_WORDS[object.value] };
    const mm = numberOf(custom);
    if (!(mm >= 10 && mm <= 10000)) return null;
    return { spec: { kind: 'custom', long_side_m: mm / 1000, short_side_m: null }, word: OBJECT_WORDS.custom };
  };

  /**
   * Opens the camera and analyses frames until `onSteady(calibrator)` returns true.
   * @param {'calibrate'|'check'} mode
   */
  const capture = async (mode, object, onSteady) => {
    const current = { mode, timer: null, camera: null, calibrator: null };
    run = current;
    try {
      const { Calibrator } = await loadTools();
      const camera = await openCamera(video);
      if (run !== current) return camera.stop();
      current.camera = camera;
      const size = analysisSize(camera.width, camera.height);
      current.calibrator = new Calibrator(object.spec, size.width, size.height);
      // OffscreenCanvas where there is one (Safari before 16.4 has none).
      const canvas =
        typeof OffscreenCanvas === 'function'
          ? new OffscreenCanvas(size.width, size.height)
          : Object.assign(document.createElement('canvas'), { width: size.width, height: size.height });
      const context = canvas.getContext('2d', { willReadFrequently: true });
      const steadiness = new Steadiness();
      let said = { text: '', at: -Infinity };
      const step = async () => {
        if (run !== current) return;
        try {
          const bitmap = await grabFrame(video, size.width, size.height);
          if (run !== current) return bitmap.close();
          context.drawImage(bitmap, 0, 0);
          bitmap.close();
          const { data } = context.getImageData(0, 0, size.width, size.height);
          const analysis = current.calibrator.analyse(new Uint8Array(data.buffer));
          const text = guidanceText(analysis, object.word);
          const now = performance.now();
          if (steadiness.observe(analysis) && onSteady(current.calibrator)) return;
          if (run !== current) return;
          const repeat = analysis.outcome !== 'found' && now - said.at > REPEAT_GUIDANCE_MS;
          if (text !== said.text || repeat) {
            said = { text, at: now };
            tell(text);
          }
        } catch (error) {
          if (error?.name?.startsWith('Calibration') || error?.name === 'FrameSizeMismatch') {
            stop(CALIBRATION_SAY.failed(errorWords(error)));
            return;
          }
          // No frame yet (the video is still starting): try again.
        }
        if (run === current) current.timer = setTimeout(step, ANALYSE_MS);
      };
      step();
    } catch (error) {
      console.error(`Sightline calibration: ${error?.name}: ${error?.message}`);
      if (run === current) stop(error?.name?.startsWith('Calibration') ? CALIBRATION_SAY.failed(errorWords(error)) : CALIBRATION_SAY.cameraFailed);
    }
  };

  /** Begin / stop the known-width calibration. */
  ui.begin.addEventListener('click', () => {
    if (run) {
      unlock(CALIBRATION_SAY.stopped);
      stop();
      ui.status.textContent = CALIBRATION_SAY.stopped;
      return;
    }
    const object = objectOfForm();
    const distance_m = numberOf(ui.form.elements.distance_m);
    if (!object) return unlock(CALIBRATION_SAY.badCustom);
    if (!inRange('object_distance_m', distance_m)) return unlock(CALIBRATION_SAY.badDistance(OBJECT_DISTANCES));
    beforeCamera();
    unlock(CALIBRATION_SAY.begin);
    ui.status.textContent = CALIBRATION_SAY.begin;
    setLabel(ui.begin, 'ui.calibStop');
    capture('calibrate', object, (calibrator) => {
      const n = calibrator.take_shot(distance_m);
      if (n < SHOTS) {
        // Shown, not said: the guidance ("found, hold still") is what must be heard.
        ui.status.textContent = CALIBRATION_SAY.shot(n, SHOTS);
        return false;
      }
      const result = calibrator.finish();
      const calibration = {
        focal_per_long_side: result.focal_per_long_side,
        focal_rel_sigma: result.focal_rel_sigma,
        focal_px: result.focal_px,
        width_px: result.width_px,
        height_px: result.height_px,
        object: object.spec.kind,
        long_side_m: object.spec.long_side_m ?? null,
        distance_m,
        shots: result.used.filter(Boolean).length,
      };
      const saved = store({ calibration, focal: null, hfov: null });
      const percent = Math.max(1, Math.round(calibration.focal_rel_sigma * 100));
      stop(CALIBRATION_SAY.done(calibration.shots, percent, saved));
      return true;
    });
  });

  /** Check the stored calibration at another distance. */
  ui.check.addEventListener('click', () => {
    if (run) stop();
    const calibration = settings().calibration;
    const object = objectOfForm();
    const distance_m = numberOf(ui.checkDistance);
    if (!calibration) return unlock(CALIBRATION_SAY.noCalibration);
    if (!object) return unlock(CALIBRATION_SAY.badCustom);
    if (!inRange('object_distance_m', distance_m)) return unlock(CALIBRATION_SAY.badCheckDistance(OBJECT_DISTANCES));
    beforeCamera();
    unlock(CALIBRATION_SAY.checking);
    ui.status.textContent = CALIBRATION_SAY.checking;
    capture('check', object, (calibrator) => {
      const v = calibrator.check(calibration.focal_per_long_side, calibration.focal_rel_sigma, distance_m, CHECK_TOLERANCE);
      const checked = { measured_m: v.measured_m, expected_m: v.expected_m, error_rel: v.error_rel, passed: v.passed };
      store({ calibration: { ...calibration, checked } });
      stop(CALIBRATION_SAY.checked(v.measured_m, v.expected_m, CHECK_TOLERANCE * 100, v.passed));
      return true;
    });
  });

  bindCameraHeight({ ui, store, tell, unlock, settings });

  return { stop: () => stop(CALIBRATION_SAY.stopped), active: () => run !== null };
}

/**
 * Two-shot stereo with one phone: take a picture, slide the phone sideways by the baseline
 * (guided by speech), take a second one. The core checks from the orientation at each shot that
 * the phone did not turn (a turn of 1° shifts every disparity by `f·tan 1°`, tens of pixels),
 * then measures the coloured object in the pair as the two-picture section does.
 */
import { openCamera, grabFrame } from './camera.js';
import { listenOrientation, requestOrientationPermission } from './orientation.js';
import { stereoAnswer, pixelsOf, showResult } from './stereo.js';
import { TWO_SHOT_SAY, say as message } from './words.js';

/** Largest turn between the shots (degrees), the core's default. */
export const MAX_ROTATION_DEG = 1;
/** An orientation sample older than this at a shot does not count (ms). */
export const SAMPLE_FRESH_MS = 1000;
/** Time for the camera to settle its exposure after it opens (ms). */
const SETTLE_MS = 600;

/** The latest orientation sample, if fresh at `nowMs`. */
export function freshSample(sample, nowMs) {
  return sample && nowMs - sample.t_ms <= SAMPLE_FRESH_MS ? sample : null;
}

/**
 * Wires the two buttons.
 * @param {object} options
 * @param {{first: HTMLButtonElement, second: HTMLButtonElement, baseline: HTMLInputElement,
 *          colour: HTMLSelectElement, result: HTMLElement}} options.ui
 * @param {() => Promise<object>} options.camera the `CameraIntrinsics` in force (stated or calibrated)
 * @param {(text: string, level?: string) => void} options.say
 * @param {(text: string) => void} options.unlock
 * @param {() => Promise<{stereoColourBlob: Function, twoShotCheck: Function}>} options.methods
 * @param {() => {units: string, step_m: number, language: string}} [options.wording] the user's units, step (metres) and language
 * @param {() => boolean} [options.pauseWalking] stops the obstacle warnings (the camera is taken
 *   for the pictures); true when they were running
 */
export function bindTwoShot({ ui, camera, say, unlock, methods, wording = () => ({}), pauseWalking = () => false }) {
  /** The open camera and the orientation listener, while the mode is in use. */
  let open = null;
  let latest = null;
  /** The first shot: `{width, height, rgba, sample}`. */
  let first = null;
  const tell = (text, level = 'asked') => {
    ui.result.textContent = text;
    say(text, level);
  };

  /** Opens the camera (and the orientation) once; returns the video. */
  async function ensureCamera() {
    if (open) return open.video;
    const video = document.createElement('video');
    const stopOrientation = listenOrientation((sample) => (latest = sample));
    try {
      const cam = await openCamera(video);
      open = { video, cam, stopOrientation };
    } catch (error) {
      stopOrientation();
      throw error;
    }
    await new Promise((resolve) => setTimeout(resolve, SETTLE_MS));
    return video;
  }

  /** Releases the camera and the orientation listener. */
  function release() {
    open?.cam.stop();
    open?.stopOrientation();
    open = null;
  }

  /** One picture at the camera's size with the orientation at that moment. */
  async function shoot() {
    const video = await ensureCamera();
    const sample = freshSample(latest, performance.now());
    const bitmap = await grabFrame(video, video.videoWidth, video.videoHeight);
    return { ...pixelsOf(bitmap), sample };
  }

  const baseline = () => {
    const value = Number(ui.baseline.value);
    return value >= 0.01 && value <= 2 ? value : null;
  };

  ui.first.addEventListener('click', async () => {
    requestOrientationPermission();
    const baseline_m = baseline();
    if (baseline_m === null) return unlock(TWO_SHOT_SAY.baseline);
    const paused = pauseWalking() ? `${TWO_SHOT_SAY.paused} ` : '';
    unlock(`${paused}${TWO_SHOT_SAY.takingFirst}`);
    try {
      first = await shoot();
    } catch (error) {
      console.error(`Sightline two-shot: ${error?.name}: ${error?.message}`);
      release();
      return tell(TWO_SHOT_SAY.camera, 'alert');
    }
    showResult(ui.result, null);
    const { lengthWords } = await methods();
    tell(TWO_SHOT_SAY.first(lengthWords(baseline_m, wording())));
  });

  ui.second.addEventListener('click', async () => {
    if (!first || !open) return unlock(TWO_SHOT_SAY.needFirst);
    const baseline_m = baseline();
    if (baseline_m === null) return unlock(TWO_SHOT_SAY.baseline);
    unlock(TWO_SHOT_SAY.takingSecond);
    let second;
    try {
      second = await shoot();
    } catch (error) {
      console.error(`Sightline two-shot: ${error?.name}: ${error?.message}`);
      release();
      return tell(TWO_SHOT_SAY.camera, 'alert');
    }
    const { twoShotCheck, stereoColourBlob, measurementWords } = await methods();
    const check = twoShotCheck(first.sample, second.sample, MAX_ROTATION_DEG);
    ui.result.dataset.twoShot = check.outcome;
    // Turned, or no orientation to tell: the first picture is kept, the second is taken again.
    if (check.outcome !== 'steady') return tell(message(check.message));
    release();
    const colour = ui.colour.value;
    const { width, height } = first;
    const cam = await camera();
    const answer = stereoAnswer(
      () => stereoColourBlob(first.rgba, second.rgba, width, height, baseline_m, cam, colour),
      colour,
      (d, s) => measurementWords(d, s, wording()),
    );
    first = null;
    showResult(ui.result, answer.result);
    tell(`${message(check.message)} ${answer.text}`, answer.level);
  });
}

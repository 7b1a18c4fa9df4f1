/**
 * Distance from two pictures (seeds 000 and 003): the user loads a left and a right picture of
 * a brightly coloured object, taken with the phone moved straight sideways by a measured
 * baseline and facing the same way (two phones side by side, or one phone moved), picks the
 * object's colour, and hears its distance with the uncertainty. The core finds the object as an
 * HSV colour blob in both pictures and turns the disparity of its centroids into a depth, with
 * the focal length of the pictures' EXIF (or the calibration's, or the phone default).
 */
import { focal35mm } from './stereo-exif.js';
import { STEREO_SAY, errorWords } from './words.js';

/** Longest side the pictures are decoded at (pixels): enough disparity, bounded memory. */
export const MAX_SIDE_PX = 1600;

/**
 * The words of a distance and its SD (metres): the core's (`measurementWords` of the tools'
 * module, in the user's units and language), "2.4 metres, give or take 10 centimetres".
 * @typedef {(distance_m: number, sigma_m: number) => string} MeasuredWords
 */

/**
 * The words for a stereo answer.
 * @param {{distance_m: number, sigma_m: number, calibrated: boolean}} result the binding's
 * @param {string} colour
 * @param {MeasuredWords} measured
 */
export function stereoWords(result, colour, measured) {
  const words = STEREO_SAY.distance(colour, measured(result.distance_m, result.sigma_m));
  return result.calibrated ? words : `${words} ${STEREO_SAY.defaultCamera}`;
}

/**
 * Measures a pair and words the answer, or why there is none.
 * @param {() => {distance_m: number, sigma_m: number, calibrated: boolean}} measure calls the binding
 * @param {string} colour
 * @param {MeasuredWords} measured
 * @returns {{text: string, level: 'asked'|'alert', result?: object}}
 */
export function stereoAnswer(measure, colour, measured) {
  try {
    const result = measure();
    return { text: stereoWords(result, colour, measured), level: 'asked', result };
  } catch (error) {
    if (error?.name === 'NoMatch') return { text: STEREO_SAY.notFound(colour), level: 'asked' };
    if (error?.name === 'BeyondRange') return { text: STEREO_SAY.swapped, level: 'asked' };
    console.error(`Sightline stereo: ${error?.name}: ${error?.message}`);
    return { text: STEREO_SAY.failed(errorWords(error)), level: 'alert' };
  }
}

/**
 * The RGBA pixels of a bitmap (closed afterwards).
 * @param {ImageBitmap} bitmap
 */
export function pixelsOf(bitmap) {
  const { width, height } = bitmap;
  const context = new OffscreenCanvas(width, height).getContext('2d', { willReadFrequently: true });
  context.drawImage(bitmap, 0, 0);
  bitmap.close();
  return { width, height, rgba: context.getImageData(0, 0, width, height).data };
}

/** Decodes a picture file into RGBA at most `MAX_SIDE_PX` on its longer side. */
async function decode(file) {
  const probe = await createImageBitmap(file);
  const scale = Math.min(1, MAX_SIDE_PX / Math.max(probe.width, probe.height));
  const width = Math.max(1, Math.round(probe.width * scale));
  const height = Math.max(1, Math.round(probe.height * scale));
  probe.close();
  return pixelsOf(await createImageBitmap(file, { resizeWidth: width, resizeHeight: height, resizeQuality: 'high' }));
}

/**
 * The camera to use: the left picture's own, from its EXIF `FocalLengthIn35mmFilm` through the
 * core's conversion (`cameraFrom35mm`: the diagonal convention, its range and its SD), which
 * describes that very photo; else the one in force (stated, or the calibration's made on the
 * video stream, whose crop may differ from a photo's; else the core's phone default).
 */
async function cameraFor(calibrated, file, width, height, cameraFrom35mm) {
  const f35 = focal35mm(new Uint8Array(await file.arrayBuffer()));
  if (f35 === null) return calibrated;
  try {
    return cameraFrom35mm(f35, width, height);
  } catch {
    return calibrated; // an implausible tag (0 is "unknown"): the photo says nothing
  }
}

/**
 * Wires the section.
 * @param {object} options
 * @param {{left: HTMLInputElement, right: HTMLInputElement, baseline: HTMLInputElement,
 *          colour: HTMLSelectElement, measure: HTMLButtonElement, result: HTMLElement}} options.ui
 * @param {() => Promise<object>} options.camera the `CameraIntrinsics` in force (stated or calibrated)
 * @param {(text: string, level?: string) => void} options.say the page's feedback
 * @param {(text: string) => void} options.unlock speaks inside the tap (unlocks speech)
 * @param {() => Promise<{stereoColourBlob: Function, cameraFrom35mm: Function, measurementWords: Function}>} options.methods
 * @param {() => {units: string, step_m: number, language: string}} [options.wording] the user's units, step (metres) and language
 */
export function bindStereo({ ui, camera, say, unlock, methods, wording = () => ({}) }) {
  const tell = (text, level = 'asked') => {
    ui.result.textContent = text;
    say(text, level);
  };
  ui.measure.addEventListener('click', async () => {
    unlock(STEREO_SAY.measuring);
    const [left, right] = [ui.left.files?.[0], ui.right.files?.[0]];
    if (!left || !right) return tell(STEREO_SAY.missing);
    const baseline_m = Number(ui.baseline.value);
    if (!(baseline_m >= 0.01 && baseline_m <= 2)) return tell(STEREO_SAY.baseline);
    const colour = ui.colour.value;
    let pair;
    try {
      pair = await Promise.all([decode(left), decode(right)]);
    } catch {
      return tell(STEREO_SAY.unreadable);
    }
    const [l, r] = pair;
    if (l.width !== r.width || l.height !== r.height) return tell(STEREO_SAY.sizes);
    const { stereoColourBlob, cameraFrom35mm, measurementWords } = await methods();
    const inForce = await camera();
    const cam = await cameraFor(inForce, left, l.width, l.height, cameraFrom35mm).catch(() => inForce);
    const measured = (d, s) => measurementWords(d, s, wording());
    const answer = stereoAnswer(() => stereoColourBlob(l.rgba, r.rgba, l.width, l.height, baseline_m, cam, colour), colour, measured);
    showResult(ui.result, answer.result);
    tell(answer.text, answer.level);
  });
}

/**
 * Shows a result's figures on `element` (`data-distance-m`, `data-sigma-m`, `data-way`: seed
 * 003's `points`, a whole-`region` match or the `centroid`s), or clears them.
 */
export function showResult(element, result) {
  element.dataset.distanceM = result ? String(result.distance_m) : '';
  element.dataset.sigmaM = result ? String(result.sigma_m) : '';
  element.dataset.way = result ? result.way : '';
}

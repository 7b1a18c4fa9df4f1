/**
 * The camera height, on the calibration screen: typed in, the core's `height_from_body` (body
 * height × the hold's fraction), or `height_from_floor_aims` (the view's centre held on floor
 * marks at known distances for `AIM_MS` each, `h = d · tan α`), stored as `height` and the
 * `camera_height` record (with its SD).
 */
import { loadTools } from './tools.js';
import { inRange, rangeOf } from './settings.js';
import { listenOrientation, requestOrientationPermission } from './orientation.js';
import { say, metresExact, rangeWords } from './words.js';

/** A setting's range as said: "0.2 to 2.5". */
const said = (key) => rangeWords(rangeOf(key));

/** How long one floor aim records the orientation (ms). */
export const AIM_MS = 2000;
/** Fewest orientation samples an aim needs (the core's `MIN_SAMPLES_PER_AIM`). */
const MIN_AIM_SAMPLES = 15;

/** A number from a form field, or NaN. */
export const numberOf = (field) => (field.value.trim() === '' ? NaN : Number(field.value));

/**
 * Wires the camera height form.
 * @param {object} options
 * @param {{heightForm: HTMLFormElement, heightSave: HTMLElement, heightBody: HTMLElement,
 *          heightAim: HTMLElement, heightAims: HTMLElement, heightStatus: HTMLElement}} options.ui
 * @param {(changes: object) => boolean} options.store saves settings (false: for this visit only)
 * @param {(text: string, status: HTMLElement) => void} options.tell shows and says a message
 * @param {(text: string) => void} options.unlock says a message inside the user's tap
 * @param {() => object} options.settings the settings in force
 */
export function bindCameraHeight({ ui, store, tell, unlock, settings }) {
  /** Saves a camera height result of the core. */
  const saveHeight = async (compute, how) => {
    const status = ui.heightStatus;
    try {
      const tools = await loadTools();
      const record = compute(tools);
      // A height is entered in metres: its SD is said in centimetres, whatever the walk's units.
      // Worded before it is stored, so that a failure here never says "not saved" of a saved one.
      const sigma = tools.lengthWords(record.sigma_m, { units: 'metres', step_m: settings().step, language: settings().language });
      const saved = store({ height: record.height_m, camera_height: record });
      ui.heightForm.elements.height_m.value = record.height_m.toFixed(2);
      tell(say(saved ? 'heightSaved' : 'heightThisVisit', { height: metresExact(record.height_m), how, sigma }), status);
    } catch (error) {
      tell(say('heightNotSaved', { error: error?.message ?? error }), status);
    }
  };

  ui.heightSave.addEventListener('click', () => {
    const height_m = numberOf(ui.heightForm.elements.height_m);
    if (!inRange('height', height_m)) return unlock(say('heightBad', { range: said('height') }));
    unlock(say('heightSaving'));
    saveHeight((tools) => tools.cameraHeightEntered(height_m), '');
  });

  ui.heightBody.addEventListener('click', () => {
    const body_m = numberOf(ui.heightForm.elements.body_height_m);
    const hold = ui.heightForm.elements.hold.value;
    if (!inRange('body_height_m', body_m)) return unlock(say('heightBodyBad', { range: said('body_height_m') }));
    unlock(say('heightWorking'));
    const holdWords = say(`hold${hold[0].toUpperCase()}${hold.slice(1)}`);
    saveHeight((tools) => tools.cameraHeightFromBody(body_m, hold), say('heightFromBody', { hold: holdWords }));
  });

  /** The floor aims recorded so far: `{distance_m, samples}` each. */
  let aims = [];

  ui.heightAim.addEventListener('click', () => {
    const distance_m = numberOf(ui.heightForm.elements.mark_m);
    if (!inRange('floor_mark_m', distance_m)) return unlock(say('heightMarkBad', { range: said('floor_mark_m') }));
    const permission = requestOrientationPermission(); // inside the tap (iOS)
    unlock(say('aimHold'));
    (async () => {
      if ((await permission) === 'denied') return tell(say('aimDenied'), ui.heightStatus);
      const samples = [];
      const stopListening = listenOrientation((sample) => samples.push(sample));
      await new Promise((done) => setTimeout(done, AIM_MS));
      stopListening();
      if (samples.length < MIN_AIM_SAMPLES) {
        return tell(say('aimTooFew', samples.length), ui.heightStatus);
      }
      aims.push({ distance_m, samples });
      tell(say('aimRecorded', aims.length), ui.heightStatus);
    })();
  });

  ui.heightAims.addEventListener('click', () => {
    if (!aims.length) return unlock(say('aimNone'));
    unlock(say('heightWorking'));
    const recorded = aims;
    aims = [];
    const from = recorded.length === 1 ? say('heightFromAim') : say('heightFromAims', recorded.length);
    saveHeight((tools) => tools.cameraHeightFromFloorAims(recorded), from);
  });

  const height = settings().height;
  if (height) ui.heightForm.elements.height_m.value = String(height);
}

/**
 * The camera height, on the calibration screen: typed in, the core's `height_from_body` (body
 * height × the hold's fraction), or `height_from_floor_aims` (the view's centre held on floor
 * marks at known distances for `AIM_MS` each, `h = d · tan α`), stored as `height` and the
 * `camera_height` record (with its SD).
 */
import { loadTools } from './tools.js';
import { inRange, rangeOf } from './settings.js';
import { listenOrientation, requestOrientationPermission } from './orientation.js';

/** A range as said: "0.2 to 2.5". */
const said = (key) => rangeOf(key).join(' to ');

/** How long one floor aim records the orientation (ms). */
export const AIM_MS = 2000;
/** Fewest orientation samples an aim needs (the core's `MIN_SAMPLES_PER_AIM`). */
const MIN_AIM_SAMPLES = 15;

/** Says a distance in metres, two decimals ("1.02 metres"). */
export const metres = (m) => `${m.toFixed(2)} metres`;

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
      const record = compute(await loadTools());
      const saved = store({ height: record.height_m, camera_height: record });
      ui.heightForm.elements.height_m.value = record.height_m.toFixed(2);
      const sigmaCm = Math.max(1, Math.round(record.sigma_m * 100));
      tell(
        `Camera height ${saved ? 'saved' : 'set for this visit'}: ${metres(record.height_m)}${how}, ` +
          `give or take ${sigmaCm} centimetre${sigmaCm === 1 ? '' : 's'}. ` +
          'It applies when you next tap Start.',
        status,
      );
    } catch (error) {
      tell(`Camera height not saved: ${error?.message ?? error}.`, status);
    }
  };

  ui.heightSave.addEventListener('click', () => {
    const height_m = numberOf(ui.heightForm.elements.height_m);
    if (!inRange('height', height_m)) return unlock(`Enter the camera height, ${said('height')} metres, then tap Save again.`);
    unlock('Saving the camera height.');
    saveHeight((tools) => tools.cameraHeightEntered(height_m), '');
  });

  ui.heightBody.addEventListener('click', () => {
    const body_m = numberOf(ui.heightForm.elements.body_height_m);
    const hold = ui.heightForm.elements.hold.value;
    if (!inRange('body_height_m', body_m)) return unlock(`Enter your body height, ${said('body_height_m')} metres, then tap again.`);
    unlock('Working out the camera height.');
    saveHeight((tools) => tools.cameraHeightFromBody(body_m, hold), `, from your body height at ${hold} height`);
  });

  /** The floor aims recorded so far: `{distance_m, samples}` each. */
  let aims = [];

  ui.heightAim.addEventListener('click', () => {
    const distance_m = numberOf(ui.heightForm.elements.mark_m);
    if (!inRange('floor_mark_m', distance_m)) return unlock(`Enter the floor mark's distance, ${said('floor_mark_m')} metres, then tap again.`);
    const permission = requestOrientationPermission(); // inside the tap (iOS)
    unlock('Hold the centre of the view on the mark, and keep still.');
    (async () => {
      if ((await permission) === 'denied') return tell('Motion permission refused, so no aim can be recorded.', ui.heightStatus);
      const samples = [];
      const stopListening = listenOrientation((sample) => samples.push(sample));
      await new Promise((done) => setTimeout(done, AIM_MS));
      stopListening();
      if (samples.length < MIN_AIM_SAMPLES) {
        return tell(`Aim not recorded: only ${samples.length} readings came from the motion sensors.`, ui.heightStatus);
      }
      aims.push({ distance_m, samples });
      tell(`Aim ${aims.length} recorded. Aim at another mark, or tap Work it out from my aims.`, ui.heightStatus);
    })();
  });

  ui.heightAims.addEventListener('click', () => {
    if (!aims.length) return unlock('Record an aim at a floor mark first.');
    unlock('Working out the camera height.');
    const recorded = aims;
    aims = [];
    saveHeight((tools) => tools.cameraHeightFromFloorAims(recorded), `, from ${recorded.length} floor aim${recorded.length === 1 ? '' : 's'}`);
  });

  const height = settings().height;
  if (height) ui.heightForm.elements.height_m.value = String(height);
}

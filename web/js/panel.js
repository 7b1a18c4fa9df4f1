/**
 * The first-run choice of channel and the Settings panel. Both save to the device
 * (`localStorage`, through `settings.js`'s store) and report each change to the page. The
 * panel's "Reset all" button empties the store (every setting and the calibration) and reports
 * each setting that changed back to its default.
 *
 * Focus is moved only once, and only because the user's own choice removed the focused
 * button: after the first-run choice, focus goes to Start.
 */
import { DEFAULTS, resolveSettings } from './settings.js';
import { readStore, saveSettings, writeStore } from './settings-store.js';
import { STORE_SAY, problemText, say } from './words.js';

/** Settings the running engine was configured with: a change applies at the next Start. */
const AT_NEXT_START = new Set(['warn', 'close', 'repeat', 'directions', 'units', 'step', 'language', 'height']);

/** Fields of the form that show a setting's value as text. */
const TEXT_FIELDS = ['repeat', 'warn', 'close', 'directions', 'units', 'step', 'verbosity', 'rate', 'language', 'voice'];

/** Saves one setting on the device; false when storage is unavailable (private browsing). */
function store(storage, key, value) {
  return saveSettings(storage, { [key]: value });
}

/**
 * Wires the first-run section and the Settings form.
 * @param {object} options
 * @param {Storage|undefined} options.storage
 * @param {object} options.settings the settings in force (from `resolveSettings`)
 * @param {boolean} options.chosen whether the channel was chosen before (stored or in the link)
 * @param {{firstRun: HTMLElement, form: HTMLFormElement, note: HTMLElement, start: HTMLElement,
 *          reset: HTMLButtonElement}} options.ui
 * @param {(key: string, value: unknown, atNextStart: boolean) => void} options.onChange
 * @param {() => boolean} options.running whether Sightline is running now
 * @param {(text: string) => void} options.tell says a message (the note is also shown)
 * @returns {{show: (settings: object) => void}} refreshes the form (after a calibration, say)
 */
export function bindPanel({ storage, settings, chosen, ui, onChange, running, tell }) {
  const { firstRun, form, note, start, reset } = ui;
  fillForm(form, settings);
  if (!chosen) firstRun.hidden = false;
  for (const button of firstRun.querySelectorAll('button[data-output]')) {
    button.addEventListener('click', () => {
      const output = button.dataset.output;
      store(storage, 'output', output);
      form.elements.output.value = output;
      firstRun.hidden = true;
      start.focus();
      onChange('output', output, false);
    });
  }
  form.addEventListener('submit', (event) => event.preventDefault());
  form.addEventListener('change', (event) => {
    const field = event.target;
    const key = field.name;
    const raw = field.type === 'checkbox' ? (field.checked ? 'on' : 'off') : field.value;
    const { settings: next, errors } = resolveSettings(new URLSearchParams({ [key]: raw }), readStore(storage).stored);
    // Problems with this value (not with older stored ones).
    const fresh = errors.filter((error) => error.origin !== 'stored');
    const problems = fresh.map(problemText).join('; ');
    if (fresh.some((problem) => problem.setting === key)) {
      note.textContent = say('notSaved', { problems });
      return;
    }
    const saved = store(storage, key, next[key]);
    const later = AT_NEXT_START.has(key) && running();
    note.textContent = say(saved ? 'savedSetting' : 'visitOnlySetting', {
      later: later ? say('appliesAtStart') : '',
      problems: problems ? ` (${problems})` : '',
    });
    onChange(key, next[key], later);
  });
  reset.addEventListener('click', () => {
    const saved = writeStore(storage, {});
    const later = running();
    for (const key of Object.keys(DEFAULTS)) {
      if (key === 'source' || settings[key] === DEFAULTS[key]) continue;
      onChange(key, DEFAULTS[key], later && AT_NEXT_START.has(key));
    }
    for (const key of ['calibration', 'camera_height']) if (settings[key]) onChange(key, null, later);
    fillForm(form, settings);
    const text = saved ? STORE_SAY.reset : STORE_SAY.resetVisit;
    note.textContent = `${text}${later ? say('distancesAtStart') : ''}`;
    tell(note.textContent);
  });
  return { show: (current) => fillForm(form, current) };
}

/** Shows the settings in force in the form (a voice not in the list shows as the default). */
function fillForm(form, settings) {
  const { elements } = form;
  elements.output.value = settings.output;
  elements.tones.checked = settings.tones === 'on';
  elements.haptics.checked = settings.haptics === 'on';
  listVoices(elements.voice, settings.voice);
  for (const key of TEXT_FIELDS) elements[key].value = String(settings[key]);
}

/**
 * Fills the voice list with the browser's voices (they may arrive late: `voiceschanged`),
 * keeping `chosen` selectable even before its voice is listed.
 */
function listVoices(select, chosen) {
  const synth = globalThis.speechSynthesis;
  const fill = () => {
    const names = new Set([chosen, ...(synth?.getVoices() ?? []).map((v) => v.name)].filter(Boolean));
    const current = select.value || chosen;
    for (const option of [...select.options]) if (option.value) option.remove();
    for (const name of names) select.append(new Option(name, name));
    select.value = current;
  };
  fill();
  if (synth && !select.dataset.listening) {
    select.dataset.listening = 'yes';
    synth.addEventListener?.('voiceschanged', fill);
  }
}

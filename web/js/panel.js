/**
 * The first-run choice of channel and the Settings panel. Both save to the device
 * (`localStorage`, the same object `settings.js` reads) and report each change to the page.
 *
 * Focus is moved only once, and only because the user's own choice removed the focused
 * button: after the first-run choice, focus goes to Start.
 */
import { STORAGE_KEY, loadStored, resolveSettings } from './settings.js';

/** Settings the running engine was configured with: a change applies at the next Start. */
const AT_NEXT_START = new Set(['warn', 'close', 'repeat', 'directions', 'units', 'step']);

/** Saves one setting on the device; false when storage is unavailable (private browsing). */
function store(storage, key, value) {
  try {
    const stored = loadStored(storage);
    stored[key] = value;
    storage.setItem(STORAGE_KEY, JSON.stringify(stored));
    return true;
  } catch {
    return false;
  }
}

/**
 * Wires the first-run section and the Settings form.
 * @param {object} options
 * @param {Storage|undefined} options.storage
 * @param {object} options.settings the settings in force (from `resolveSettings`)
 * @param {boolean} options.chosen whether the channel was chosen before (stored or in the link)
 * @param {{firstRun: HTMLElement, form: HTMLFormElement, note: HTMLElement, start: HTMLElement}} options.ui
 * @param {(key: string, value: unknown, atNextStart: boolean) => void} options.onChange
 * @param {() => boolean} options.running whether Sightline is running now
 */
export function bindPanel({ storage, settings, chosen, ui, onChange, running }) {
  const { firstRun, form, note, start } = ui;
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
    const { settings: next, errors } = resolveSettings(new URLSearchParams({ [key]: raw }), loadStored(storage));
    // Problems with this value (not with older stored ones), without resolveSettings' "link " prefix.
    const problems = errors.filter((error) => !error.startsWith('stored ')).map((error) => error.replace(/^link /, ''));
    if (problems.some((problem) => problem.startsWith(`${key}:`))) {
      note.textContent = `Not saved: ${problems.join('; ')}.`;
      return;
    }
    const saved = store(storage, key, next[key]);
    const later = AT_NEXT_START.has(key) && running();
    note.textContent =
      `${saved ? 'Saved' : 'Applied to this visit only (this browser keeps no settings)'}` +
      `${later ? ': applies when you next tap Start' : ''}${problems.length ? ` (${problems.join('; ')})` : ''}.`;
    onChange(key, next[key], later);
  });
}

/** Shows the settings in force in the form. */
function fillForm(form, settings) {
  const { elements } = form;
  elements.output.value = settings.output;
  elements.tones.checked = settings.tones === 'on';
  for (const key of ['repeat', 'warn', 'close', 'directions', 'units', 'step']) elements[key].value = String(settings[key]);
}

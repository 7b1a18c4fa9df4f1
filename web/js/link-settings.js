/**
 * Settings from a link apply to that visit only, and are never silently made permanent: a link
 * such as `?output=reader&tones=off` would otherwise silence, for good, a user who has no screen
 * reader. What the link changes (against the stored settings and the defaults) is shown with a
 * button to keep it on this phone; only that tap stores it. `source` is never kept.
 */
import { DEFAULTS, resolveSettings } from './settings.js';
import { saveSettings } from './settings-store.js';
import { decimal, say, settingName } from './words.js';

/**
 * The settings a link changes: `[key, value]` for each one whose value differs from what would
 * apply without the link.
 * @param {object} settings the settings in force (link over store)
 * @param {string[]} fromQuery the keys the link gave
 * @param {object} stored the validated store
 * @returns {[string, unknown][]}
 */
export function linkChanges(settings, fromQuery, stored) {
  const without = resolveSettings('', stored).settings;
  return fromQuery.filter((key) => key !== 'source' && key in DEFAULTS && settings[key] !== without[key]).map((key) => [key, settings[key]]);
}

/** The changes in words, in the current language: "warning distance 5, field of view 65". */
export const describeChanges = (changes) =>
  changes.map(([key, value]) => `${settingName(key)} ${typeof value === 'number' ? decimal(value) : value}`).join(', ');

/**
 * Shows what the link changes and stores it when the user taps "keep".
 * @param {{storage: Storage|undefined, changes: [string, unknown][],
 *          ui: {note: HTMLElement, keep: HTMLButtonElement}, tell: (text: string) => void}} options
 */
export function bindLinkSettings({ storage, changes, ui, tell }) {
  if (!changes.length) return;
  const words = describeChanges(changes);
  ui.note.textContent = say('linkVisitOnly', { changes: words });
  ui.note.hidden = false;
  ui.keep.hidden = false;
  ui.keep.addEventListener('click', () => {
    const saved = saveSettings(storage, Object.fromEntries(changes));
    ui.keep.hidden = true;
    ui.note.textContent = saved ? say('linkKept', { changes: words }) : say('linkNotKept');
    tell(ui.note.textContent);
  });
}

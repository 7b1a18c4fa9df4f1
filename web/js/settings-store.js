/**
 * The settings store on the device: `localStorage`, key `STORAGE_KEY`,
 * `{schema: SCHEMA_VERSION, values: {…}}` (the Settings panel, the calibration screen and a
 * confirmed link write it). `readStore` validates it on load: a value that is damaged or out of
 * range is reset to its default (removed from the store) and described in `problems` (worded
 * by `words.js` `problemText`), for the page to tell the user; an unreadable store is reset
 * whole; schema 1 is migrated. Nothing here throws on what storage holds.
 */
import { DEFAULTS, RECORDS, echo, isRecord, parseValue } from './settings.js';

/** Where settings are kept on the device (`localStorage`). */
export const STORAGE_KEY = 'sightline.settings';
/** The store's schema version: 1 was a flat object under `LEGACY_KEY`. */
export const SCHEMA_VERSION = 2;
/** Where schema 1 kept settings (migrated on load). */
export const LEGACY_KEY = 'sightline.settings.v1';

/** The default of `key`: a value, `null` for none (a record, an unset value), `""` for the browser's. */
const defaultOf = (key) => (key in DEFAULTS ? DEFAULTS[key] : null);

/**
 * Validates stored values: keeps the good ones, describes each bad one (reset to its default).
 * @param {object} values
 * @returns {{stored: object, problems: import('./words.js').SettingProblem[]}}
 */
function validateStored(values) {
  const stored = {};
  const problems = [];
  const reset = (key, message, values = {}) => problems.push({ message, setting: key, values: { ...values, default: defaultOf(key) } });
  for (const [key, value] of Object.entries(values)) {
    if (key === 'source' || value === null || value === undefined) continue; // never kept
    if (RECORDS[key]) {
      if (RECORDS[key](value)) stored[key] = value;
      else reset(key, 'storedDamaged');
      continue;
    }
    if (!(key in DEFAULTS)) continue; // from elsewhere: not ours to judge
    const typed = typeof value === 'number' || typeof value === 'string';
    const parsed = typed ? parseValue(key, String(value)) : { error: 'not a value' };
    if (parsed.error) reset(key, 'storedInvalid', { value: echo(JSON.stringify(value)) });
    else stored[key] = parsed.ok;
  }
  if (stored.close !== undefined && stored.close > (stored.warn ?? DEFAULTS.warn)) {
    delete stored.close;
    reset('close', 'storedBeyondWarn');
  }
  return { stored, problems };
}

/**
 * Reads and validates the stored settings. Damaged values are removed from the store (so the
 * defaults apply from now on) and described in `problems`; schema 1 is migrated. Never throws:
 * without storage (private browsing) there is nothing stored.
 * @param {Storage|undefined} storage
 * @returns {{stored: object, problems: import('./words.js').SettingProblem[]}}
 */
export function readStore(storage) {
  let text;
  let legacy = false;
  try {
    text = storage?.getItem(STORAGE_KEY) ?? null;
    if (text === null) {
      text = storage?.getItem(LEGACY_KEY) ?? null;
      legacy = text !== null;
    }
  } catch {
    return { stored: {}, problems: [] };
  }
  if (text === null) return { stored: {}, problems: [] };
  let parsed;
  try {
    parsed = JSON.parse(text);
  } catch {
    parsed = undefined;
  }
  let values;
  if (legacy && isRecord(parsed)) values = parsed;
  else if (isRecord(parsed) && parsed.schema === SCHEMA_VERSION && isRecord(parsed.values)) values = parsed.values;
  else {
    const newer = isRecord(parsed) && Number.isInteger(parsed.schema) && parsed.schema > SCHEMA_VERSION;
    writeStore(storage, {});
    return { stored: {}, problems: [{ message: newer ? 'storeNewer' : 'storeUnreadable' }] };
  }
  const { stored, problems } = validateStored(values);
  if (legacy || problems.length) writeStore(storage, stored);
  return { stored, problems };
}

/**
 * Writes `values` as the whole store (and drops schema 1's key). False when storage is
 * unavailable or full.
 */
export function writeStore(storage, values) {
  try {
    storage.setItem(STORAGE_KEY, JSON.stringify({ schema: SCHEMA_VERSION, values }));
    storage.removeItem(LEGACY_KEY);
    return true;
  } catch {
    return false;
  }
}

/**
 * Saves `changes` into the store (a value of `undefined` or `null` removes that key).
 * @returns {boolean} false when storage is unavailable (private browsing)
 */
export function saveSettings(storage, changes) {
  const { stored } = readStore(storage);
  for (const [key, value] of Object.entries(changes)) {
    if (value === undefined || value === null) delete stored[key];
    else stored[key] = value;
  }
  return writeStore(storage, stored);
}

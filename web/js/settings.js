/**
 * Settings that change distances and warnings and how they reach the user, from the page
 * URL's query string (a caregiver can prepare a link; a test can set up a scene) over settings
 * stored on the device (the Settings panel and the calibration screen write them).
 *
 * | parameter | meaning | unit | range |
 * |---|---|---|---|
 * | `height` | camera height above the floor | m | 0.2–2.5 |
 * | `hfov` | field of view across the image's longer side | degrees | 20–150 |
 * | `focal` | focal length / longer image side (`focal_per_long_side`) | — | 0.2–5 |
 * | `warn` | warn of obstacles nearer than this | m | 0.5–8 |
 * | `close` | "close" urgency below this | m | 0.5–8 (≤ warn) |
 * | `repeat` | repeat an unchanged warning after | s | 2–30 |
 * | `output` | how warnings reach the user: `voice` (the app's), `reader` (the screen reader, through `aria-live`), `tones` (tones and vibration only) | | |
 * | `tones` | tones and vibration alongside speech: `on`, `off` | | |
 * | `verbosity` | what a warning says: `numbers` (the core's distance), `bands` ("near", "very close"), `tones` (nothing: the pulses only) | | |
 * | `rate` | speech rate of the app's voice | × normal | 0.5–2 |
 * | `voice` | name of the app's voice (`speechSynthesis.getVoices()`); empty: the browser's default | | |
 * | `haptics` | vibration with the tones: `on`, `off` | | |
 * | `language` | language of the warnings (the core's locale tables): `en`, `de` | | |
 * | `directions` | `sides` (left, ahead, right) or `clock` (10 to 2 o'clock) | | |
 * | `units` | `metres`, `feet` or `steps` | | |
 * | `step` | the user's step, for distances in steps | m | 0.3–1.5 |
 * | `source` | `camera` (default: the camera, the sample if there is none) or `sample` | | |
 *
 * Besides these, two records are kept on the device only (never in a link): `calibration`, the
 * known-width calibration's focal length (`focal_per_long_side`, with `focal_rel_sigma`), and
 * `camera_height`, how the camera height was found (`height_m`, `sigma_m`, `source`).
 *
 * The numeric ranges lie within the core's (`EngineConfig::validate`), so a value accepted here
 * is accepted there. The core words the phrases from `directions`, `units`, `step` and
 * `language`.
 *
 * The store (`localStorage`, key `STORAGE_KEY`) is `{schema: SCHEMA_VERSION, values: {…}}`.
 * `readStore` validates it on load: a value that is damaged or out of range is reset to its
 * default (removed from the store) and described in `problems`, for the page to tell the user;
 * an unreadable store is reset whole. Nothing here throws on what storage holds.
 *
 * Pure functions only, apart from the `storage` object the caller passes.
 */

/** Where settings are kept on the device (`localStorage`). */
export const STORAGE_KEY = 'sightline.settings';
/** The store's schema version: 1 was a flat object under `LEGACY_KEY`. */
export const SCHEMA_VERSION = 2;
/** Where schema 1 kept settings (migrated on load). */
export const LEGACY_KEY = 'sightline.settings.v1';

/** Defaults: they match the core's `EngineConfig` defaults (and `VoiceChannel`'s rate). */
export const DEFAULTS = Object.freeze({
  height: 1.4,
  hfov: null,
  focal: null,
  warn: 2.5,
  close: 1.0,
  repeat: 4,
  output: 'voice',
  tones: 'on',
  verbosity: 'numbers',
  rate: 1.1,
  voice: '',
  haptics: 'on',
  language: 'en',
  directions: 'sides',
  units: 'metres',
  step: 0.7,
  source: 'camera',
});

/** Numeric parameters: [min, max, what it is (for messages)]. */
const RANGES = {
  height: [0.2, 2.5, 'camera height in metres'],
  hfov: [20, 150, 'field of view in degrees'],
  focal: [0.2, 5, 'focal length over the long side'],
  warn: [0.5, 8, 'warning distance in metres'],
  close: [0.5, 8, 'close distance in metres'],
  repeat: [2, 30, 'repeat interval in seconds'],
  rate: [0.5, 2, 'speech rate'],
  step: [0.3, 1.5, 'step length in metres'],
};

/** Parameters with a fixed set of values. */
export const CHOICES = Object.freeze({
  output: ['voice', 'reader', 'tones'],
  tones: ['on', 'off'],
  verbosity: ['numbers', 'bands', 'tones'],
  haptics: ['on', 'off'],
  language: ['en', 'de'],
  directions: ['sides', 'clock'],
  units: ['metres', 'feet', 'steps'],
  source: ['camera', 'sample'],
});

/** Longest voice name accepted (characters). */
const MAX_VOICE_NAME = 200;

/** Ranges of the calibration record's numbers: [min, max]. */
const CALIBRATION_RANGES = {
  focal_per_long_side: [0.2, 5],
  focal_rel_sigma: [0, 0.5],
  distance_m: [0.05, 50],
  shots: [1, 100],
};

/**
 * Merges stored settings and the query string (the query wins), validating each value.
 * Invalid values are dropped with a message; the rest still apply. The device records
 * (`calibration`, `camera_height`) come from `stored` only.
 * @param {string|URLSearchParams} query e.g. `location.search`
 * @param {object} [stored] previously saved settings (same keys), e.g. `readStore(…).stored`
 * @returns {{settings: object, errors: string[], fromQuery: string[]}}
 */
export function resolveSettings(query, stored = {}) {
  const params = typeof query === 'string' ? new URLSearchParams(query) : query;
  const settings = { ...DEFAULTS };
  const errors = [];
  const fromQuery = [];
  const apply = (key, raw, origin) => {
    const value = parseValue(key, raw);
    if (value.error) {
      errors.push(`${origin} ${key}: ${value.error}`);
      return;
    }
    settings[key] = value.ok;
    if (origin === 'link') fromQuery.push(key);
  };
  for (const key of Object.keys(DEFAULTS)) {
    if (stored && stored[key] !== undefined && stored[key] !== null) apply(key, String(stored[key]), 'stored');
  }
  for (const key of Object.keys(DEFAULTS)) {
    if (params.has(key)) apply(key, params.get(key), 'link');
  }
  for (const [key, check] of Object.entries(RECORDS)) {
    if (stored?.[key] === undefined || stored[key] === null) continue;
    if (check(stored[key])) settings[key] = stored[key];
    else errors.push(`stored ${key}: not a valid record`);
  }
  if (settings.close > settings.warn) {
    errors.push(`close distance ${settings.close} m is beyond the warning distance ${settings.warn} m: using ${settings.warn} m`);
    settings.close = settings.warn;
  }
  if (settings.hfov !== null && settings.focal !== null) {
    errors.push('both hfov and focal given: using focal');
    settings.hfov = null;
  }
  return { settings, errors, fromQuery };
}

/** Parses one parameter: `{ok: value}` or `{error: text}`. */
function parseValue(key, raw) {
  if (key === 'voice') {
    const name = String(raw);
    return name.length <= MAX_VOICE_NAME ? { ok: name } : { error: `a voice name longer than ${MAX_VOICE_NAME} characters` };
  }
  const choices = CHOICES[key];
  if (choices) {
    return choices.includes(raw) ? { ok: raw } : { error: `"${raw}" is not one of ${choices.join(', ')}` };
  }
  const [min, max, what] = RANGES[key];
  const text = String(raw).trim();
  const value = text === '' ? NaN : Number(text);
  if (!Number.isFinite(value) || value < min || value > max) {
    return { error: `"${raw}" is not a ${what} in ${min}–${max}` };
  }
  return { ok: value };
}

/** Whether `value` is a finite number in `[min, max]`. */
const within = (value, [min, max]) => typeof value === 'number' && Number.isFinite(value) && value >= min && value <= max;

/** Whether `value` is a plain object (not an array, not null). */
const isRecord = (value) => typeof value === 'object' && value !== null && !Array.isArray(value);

/**
 * Checks of the device records: true when the record can be used as it is.
 * - `calibration`: `{focal_per_long_side, focal_rel_sigma, object, distance_m, shots, checked?}`;
 * - `camera_height`: `{height_m, sigma_m, source}` (the core's `CameraHeight`).
 */
const RECORDS = {
  calibration: (c) =>
    isRecord(c) &&
    Object.entries(CALIBRATION_RANGES).every(([key, range]) => within(c[key], range)) &&
    typeof c.object === 'string' &&
    (c.checked === undefined || (isRecord(c.checked) && within(c.checked.measured_m, [0, 1000]) && within(c.checked.expected_m, [0.05, 50]))),
  camera_height: (h) =>
    isRecord(h) && within(h.height_m, [0.2, 2.5]) && within(h.sigma_m, [0, 1]) && ['entered', 'body_height', 'floor_aims'].includes(h.source),
};

/** How each setting is named when the user is told it was reset. */
const SPOKEN_NAME = {
  height: 'camera height',
  hfov: 'field of view',
  focal: 'focal length',
  warn: 'warning distance',
  close: 'close-warning distance',
  repeat: 'repeat interval',
  output: 'way warnings reach you',
  tones: 'tones with speech',
  verbosity: 'verbosity',
  rate: 'speech rate',
  voice: 'voice',
  haptics: 'vibration',
  language: 'language',
  directions: 'direction style',
  units: 'units',
  step: 'step length',
  calibration: 'camera calibration',
  camera_height: 'camera height record',
};

/** The default as said: "2.5", "metres", or "none" for an unset value. */
const spokenDefault = (key) => {
  if (key === 'calibration' || key === 'camera_height' || DEFAULTS[key] === null) return 'none';
  return DEFAULTS[key] === '' ? "the browser's default" : String(DEFAULTS[key]);
};

/**
 * Validates stored values: keeps the good ones, describes each bad one (reset to its default).
 * @param {object} values
 * @returns {{stored: object, problems: string[]}}
 */
function validateStored(values) {
  const stored = {};
  const problems = [];
  const reset = (key, why) => problems.push(`The stored ${SPOKEN_NAME[key]} ${why}, so it was reset to its default (${spokenDefault(key)}).`);
  for (const [key, value] of Object.entries(values)) {
    if (key === 'source' || value === null || value === undefined) continue; // never kept
    if (RECORDS[key]) {
      if (RECORDS[key](value)) stored[key] = value;
      else reset(key, 'was damaged');
      continue;
    }
    if (!(key in DEFAULTS)) continue; // from elsewhere: not ours to judge
    const typed = typeof value === 'number' || typeof value === 'string';
    const parsed = typed ? parseValue(key, String(value)) : { error: 'not a value' };
    if (parsed.error) reset(key, `was not valid (${JSON.stringify(value)})`);
    else stored[key] = parsed.ok;
  }
  if (stored.close !== undefined && stored.close > (stored.warn ?? DEFAULTS.warn)) {
    delete stored.close;
    reset('close', 'was beyond the warning distance');
  }
  return { stored, problems };
}

/** Whole-store messages. */
export const STORE_SAY = Object.freeze({
  unreadable: 'The stored settings could not be read, so every setting was reset to its default.',
  newer: 'The stored settings come from a newer version of Sightline, so every setting was reset to its default.',
  reset: 'Every setting was reset to its default, and the calibration was removed.',
});

/**
 * Reads and validates the stored settings. Damaged values are removed from the store (so the
 * defaults apply from now on) and described in `problems`; schema 1 is migrated. Never throws:
 * without storage (private browsing) there is nothing stored.
 * @param {Storage|undefined} storage
 * @returns {{stored: object, problems: string[]}}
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
    return { stored: {}, problems: [newer ? STORE_SAY.newer : STORE_SAY.unreadable] };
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

/**
 * The working size for a video of `width × height`: the long side 320 px, the aspect kept,
 * never upscaled, both sides even.
 * @returns {{width: number, height: number}}
 */
export function workingSize(width, height, longSide = 320) {
  const scale = Math.min(1, longSide / Math.max(width, height));
  const even = (v) => Math.max(2, 2 * Math.round((v * scale) / 2));
  return { width: even(width), height: even(height) };
}

/** Relative SD of a focal length the user stated (`focal` or `hfov`). */
const STATED_FOCAL_REL_SIGMA = 0.02;

/**
 * The core's `EngineConfig` for the given settings and working size. A focal length or field
 * of view from the settings counts as calibrated (the user stated it); else the stored
 * calibration applies, with its own uncertainty; otherwise the core's uncalibrated
 * 26 mm-equivalent prior. The camera height's SD is the stored record's when it is about the
 * height in force.
 */
export function engineConfig(settings, width, height) {
  const config = {
    width_px: width,
    height_px: height,
    camera_height_m: settings.height,
    language: settings.language ?? DEFAULTS.language,
    warn: {
      warn_distance_m: settings.warn,
      close_distance_m: settings.close,
      repeat_interval_ms: settings.repeat * 1000,
      ...wordingOf(settings),
    },
  };
  const record = settings.camera_height;
  if (record && Math.abs(record.height_m - settings.height) < 1e-9) config.camera_height_sigma_m = record.sigma_m;
  const stated = settings.focal ?? (settings.hfov === null ? null : 0.5 / Math.tan((settings.hfov * Math.PI) / 360));
  const calibration = settings.calibration;
  if (stated !== null) {
    config.camera = { focal_per_long_side: stated, principal_point_rel: [0.5, 0.5], calibrated: true, focal_rel_sigma: STATED_FOCAL_REL_SIGMA };
  } else if (calibration) {
    config.camera = {
      focal_per_long_side: calibration.focal_per_long_side,
      principal_point_rel: [0.5, 0.5],
      calibrated: true,
      focal_rel_sigma: calibration.focal_rel_sigma,
    };
  }
  return config;
}

/** The core's `warn` fields for how phrases are worded: directions, units, step length. */
function wordingOf(settings) {
  return { directions: settings.directions, units: settings.units, step_length_m: settings.step };
}

/**
 * `config` (a recording's, say) with the user's wording of phrases: the sample recording is
 * heard in the directions, units and language the user chose.
 * @param {object} config the core's `EngineConfig`
 * @param {object} settings
 */
export function withWording(config, settings) {
  return { ...config, language: settings.language ?? DEFAULTS.language, warn: { ...config.warn, ...wordingOf(settings) } };
}

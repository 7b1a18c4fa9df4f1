/**
 * Settings that change distances and warnings and how they reach the user, from the page
 * URL's query string (a caregiver can prepare a link; a test can set up a scene) over settings
 * stored on the device (the Settings panel and the calibration screen write them).
 *
 * | parameter | meaning | unit |
 * |---|---|---|
 * | `height` | camera height above the floor | m |
 * | `hfov` | field of view across the image's longer side | degrees |
 * | `focal` | focal length / longer image side (`focal_per_long_side`) | — |
 * | `warn` | warn of obstacles nearer than this | m |
 * | `close` | "close" urgency below this | m |
 * | `repeat` | repeat an unchanged warning after | s |
 * | `output` | how warnings reach the user: `voice` (the app's), `reader` (the screen reader, through `aria-live`), `tones` (tones and vibration only) |
 * | `tones` | tones and vibration alongside speech: `on`, `off` |
 * | `verbosity` | what a warning says: `numbers` (the core's distance), `bands` ("near", "very close"), `tones` (nothing: the pulses only) |
 * | `rate` | speech rate of the app's voice | × normal |
 * | `voice` | name of the app's voice (`speechSynthesis.getVoices()`); empty: the browser's default |
 * | `haptics` | vibration with the tones: `on`, `off` |
 * | `language` | language of the warnings and the walk's messages (the core's locale and message tables): `en`, `de` |
 * | `directions` | `sides` (left, ahead, right) or `clock` (10 to 2 o'clock) |
 * | `units` | `metres`, `feet` or `steps` |
 * | `step` | the user's step, for distances in steps | m |
 * | `source` | `camera` (default: the camera, the sample if there is none) or `sample` |
 * (Their ranges, defaults and choices are the schema's: `settings-schema.js`.)
 *
 * Besides these, two records are kept on the device only (never in a link): `calibration`, the
 * known-width calibration's focal length (`focal_per_long_side`, with `focal_rel_sigma`), and
 * `camera_height`, how the camera height was found (`height_m`, `sigma_m`, `source`).
 *
 * The numeric ranges lie within the core's (`EngineConfig::validate`; `tests/page_tables.rs`
 * tries both ends), so a value accepted here is accepted there. The core words the phrases
 * from `directions`, `units`, `step` and `language`.
 *
 * Settings from a link apply to that visit only (`fromQuery` says which); the page stores them
 * only when the user asks (`link-settings.js`). The store itself is `settings-store.js`.
 *
 * Every range, default and choice comes from the core's schema (`src/settings.rs`), and every
 * name and problem's words from its message table (`words.js`): the page
 * reads it from `settings-schema.js`, generated from it and checked against it by
 * `tests/page_tables.rs`.
 *
 * Pure functions only.
 */
import { SCHEMA } from './settings-schema.js';

/** The core's settings schema (`src/settings.rs`, generated into `settings-schema.js`). */
const SETTINGS = SCHEMA.settings;
const ofType = (type) => SETTINGS.filter((s) => s.type === type);

/** Defaults: the core's `EngineConfig` defaults (and `VoiceChannel`'s rate), from the schema. */
export const DEFAULTS = Object.freeze(Object.fromEntries(SETTINGS.map((s) => [s.key, s.default])));

/** Numeric parameters: [min, max]. */
const RANGES = Object.fromEntries(ofType('number').map((s) => [s.key, s.range]));

/** Parameters with a fixed set of values. */
export const CHOICES = Object.freeze(Object.fromEntries(ofType('choice').map((s) => [s.key, s.choices])));

/** Longest voice name accepted (characters). */
const MAX_VOICE_NAME = SETTINGS.find((s) => s.key === 'voice').max_chars;

/** Each device record's number fields: `{field: [min, max]}`. */
const recordRanges = (key) => Object.fromEntries(SCHEMA.records.find((r) => r.key === key).ranges);
const CALIBRATION_RANGES = recordRanges('calibration');
const HEIGHT_RECORD_RANGES = recordRanges('camera_height');

/** The calibration screen's inputs: `{object_distance_m, body_height_m, floor_mark_m}` → [min, max]. */
const INPUT_RANGES = Object.fromEntries(SCHEMA.inputs);

/**
 * The range `[min, max]` of a numeric setting (`warn`, …) or of a calibration input
 * (`object_distance_m`, `body_height_m`, `floor_mark_m`), in its unit.
 */
export function rangeOf(key) {
  const range = RANGES[key] ?? INPUT_RANGES[key];
  if (!range) throw new Error(`no range for ${key}`);
  return range;
}

/** `value` within the range of `key` (see `rangeOf`). */
export function inRange(key, value) {
  const [min, max] = rangeOf(key);
  return typeof value === 'number' && value >= min && value <= max;
}

/**
 * Gives the page's number inputs their ranges from the schema: each element with
 * `data-range="key"` gets `min` and `max` (`page-words.js` words a label's range).
 * @param {ParentNode} root
 */
export function applyRanges(root) {
  for (const input of root.querySelectorAll('[data-range]')) {
    const [min, max] = rangeOf(input.dataset.range);
    input.min = String(min);
    input.max = String(max);
  }
}

/**
 * Merges stored settings and the query string (the query wins), validating each value.
 * Invalid values are dropped, each described as a problem (`words.js` `problemText` words it,
 * with its `origin`: `link` or `stored`); the rest still apply. The device records
 * (`calibration`, `camera_height`) come from `stored` only.
 * @param {string|URLSearchParams} query e.g. `location.search`
 * @param {object} [stored] previously saved settings (same keys), e.g. `readStore(…).stored`
 * @returns {{settings: object, errors: import('./words.js').SettingProblem[], fromQuery: string[]}}
 */
export function resolveSettings(query, stored = {}) {
  const params = typeof query === 'string' ? new URLSearchParams(query) : query;
  const settings = { ...DEFAULTS };
  const errors = [];
  const fromQuery = [];
  const apply = (key, raw, origin) => {
    const value = parseValue(key, raw);
    if (value.error) {
      errors.push({ ...value.error, origin });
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
    else errors.push({ message: 'settingBadRecord', setting: key, origin: 'stored' });
  }
  if (settings.close > settings.warn) {
    errors.push({ message: 'settingCloseBeyond', values: { close: settings.close, warn: settings.warn } });
    settings.close = settings.warn;
  }
  if (settings.hfov !== null && settings.focal !== null) {
    errors.push({ message: 'settingBothFocal' });
    settings.hfov = null;
  }
  return { settings, errors, fromQuery };
}

/** Longest part of a bad value echoed in a message (characters). */
export const ECHO_MAX = 20;

/**
 * A value as it may be echoed in a message: control and format characters (a link can carry
 * any) dropped, cut to `ECHO_MAX` characters with an ellipsis.
 * @param {unknown} raw
 */
export function echo(raw) {
  const text = String(raw).replace(/[\p{Cc}\p{Cf}]/gu, '');
  return text.length > ECHO_MAX ? `${text.slice(0, ECHO_MAX)}…` : text;
}

/** Parses one parameter: `{ok: value}` or `{error: problem}` (any value echoed cut short). */
export function parseValue(key, raw) {
  if (key === 'voice') {
    const name = String(raw);
    return name.length <= MAX_VOICE_NAME ? { ok: name } : { error: { message: 'settingVoiceLong', setting: key, values: { n: MAX_VOICE_NAME } } };
  }
  const choices = CHOICES[key];
  if (choices) {
    return choices.includes(raw) ? { ok: raw } : { error: { message: 'settingNotChoice', setting: key, values: { value: echo(raw), choices: choices.join(', ') } } };
  }
  const [min, max] = RANGES[key];
  const text = String(raw).trim();
  const value = text === '' ? NaN : Number(text);
  if (!Number.isFinite(value) || value < min || value > max) {
    return { error: { message: 'settingNotNumber', setting: key, values: { value: echo(raw), min, max } } };
  }
  return { ok: value };
}

/** Whether `value` is a finite number in `[min, max]`. */
const within = (value, [min, max]) => typeof value === 'number' && Number.isFinite(value) && value >= min && value <= max;

/** Whether `value` is a plain object (not an array, not null). */
export const isRecord = (value) => typeof value === 'object' && value !== null && !Array.isArray(value);

/**
 * Checks of the device records: true when the record can be used as it is.
 * - `calibration`: `{focal_per_long_side, focal_rel_sigma, object, distance_m, shots, checked?}`;
 * - `camera_height`: `{height_m, sigma_m, source}` (the core's `CameraHeight`).
 */
export const RECORDS = {
  calibration: (c) =>
    isRecord(c) &&
    Object.entries(CALIBRATION_RANGES).every(([key, range]) => within(c[key], range)) &&
    typeof c.object === 'string' &&
    (c.checked === undefined || (isRecord(c.checked) && within(c.checked.measured_m, [0, 1000]) && within(c.checked.expected_m, CALIBRATION_RANGES.distance_m))),
  camera_height: (h) =>
    isRecord(h) &&
    Object.entries(HEIGHT_RECORD_RANGES).every(([key, range]) => within(h[key], range)) &&
    ['entered', 'body_height', 'floor_aims'].includes(h.source),
};


/**
 * The working size for a video of `width × height`: the long side the core's (320 px), the aspect kept,
 * never upscaled, both sides even.
 * @returns {{width: number, height: number}}
 */
export function workingSize(width, height, longSide = SCHEMA.working_long_side_px) {
  const scale = Math.min(1, longSide / Math.max(width, height));
  const even = (v) => Math.max(2, 2 * Math.round((v * scale) / 2));
  return { width: even(width), height: even(height) };
}

/**
 * The core's `EngineConfig` for the given settings and working size. A focal length or field
 * of view from the settings is the core's `stated_focal` (calibrated: the user stated it, and
 * the core turns a field of view into a focal length); else the stored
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
  const calibration = settings.calibration;
  if (settings.focal !== null) {
    config.stated_focal = { focal_per_long_side: settings.focal };
  } else if (settings.hfov !== null) {
    config.stated_focal = { hfov_deg: settings.hfov };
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

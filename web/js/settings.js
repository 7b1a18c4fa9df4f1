/**
 * Settings that change distances and warnings and how they reach the user, from the page
 * URL's query string (a caregiver can prepare a link; a test can set up a scene) over settings
 * stored on the device (the Settings panel writes them).
 *
 * | parameter | meaning | unit | range |
 * |---|---|---|---|
 * | `height` | camera height above the floor | m | 0.2–2.5 |
 * | `hfov` | field of view across the image's longer side | degrees | 20–150 |
 * | `focal` | focal length / longer image side (`focal_per_long_side`) | — | 0.2–5 |
 * | `warn` | warn of obstacles nearer than this | m | 0.5–8 |
 * | `close` | "close" urgency below this | m | 0.3–8 (≤ warn) |
 * | `repeat` | repeat an unchanged warning after | s | 2–30 |
 * | `output` | how warnings reach the user: `voice` (the app's), `reader` (the screen reader, through `aria-live`), `tones` (tones and vibration only) | | |
 * | `tones` | tones and vibration alongside speech: `on`, `off` | | |
 * | `directions` | `sides` (left, ahead, right) or `clock` (10 to 2 o'clock) | | |
 * | `units` | `metres`, `feet` or `steps` | | |
 * | `step` | the user's step, for distances in steps | m | 0.3–1.5 |
 * | `source` | `camera` (default: the camera, the sample if there is none) or `sample` | | |
 *
 * The numeric ranges lie within the core's (`EngineConfig::validate`), so a value accepted here
 * is accepted there. The core words the phrases from `directions`, `units` and `step`.
 *
 * Pure functions only: the caller passes the query string and the stored object.
 */

/** Where settings are kept on the device (`localStorage`). */
export const STORAGE_KEY = 'sightline.settings.v1';

/** Defaults: they match the core's `EngineConfig` defaults. */
export const DEFAULTS = Object.freeze({
  height: 1.4,
  hfov: null,
  focal: null,
  warn: 2.5,
  close: 1.0,
  repeat: 4,
  output: 'voice',
  tones: 'on',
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
  close: [0.3, 8, 'close distance in metres'],
  repeat: [2, 30, 'repeat interval in seconds'],
  step: [0.3, 1.5, 'step length in metres'],
};

/** Parameters with a fixed set of values. */
export const CHOICES = Object.freeze({
  output: ['voice', 'reader', 'tones'],
  tones: ['on', 'off'],
  directions: ['sides', 'clock'],
  units: ['metres', 'feet', 'steps'],
  source: ['camera', 'sample'],
});

/**
 * Merges stored settings and the query string (the query wins), validating each value.
 * Invalid values are dropped with a message; the rest still apply.
 * @param {string|URLSearchParams} query e.g. `location.search`
 * @param {object} [stored] previously saved settings (same keys)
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

/**
 * The core's `EngineConfig` for the given settings and working size. A focal length or field
 * of view from the settings counts as calibrated (the user stated it); otherwise the core's
 * uncalibrated 26 mm-equivalent prior applies.
 */
export function engineConfig(settings, width, height) {
  const config = {
    width_px: width,
    height_px: height,
    camera_height_m: settings.height,
    warn: {
      warn_distance_m: settings.warn,
      close_distance_m: settings.close,
      repeat_interval_ms: settings.repeat * 1000,
      ...wordingOf(settings),
    },
  };
  const focal = settings.focal ?? (settings.hfov === null ? null : 0.5 / Math.tan((settings.hfov * Math.PI) / 360));
  if (focal !== null) {
    config.camera = {
      focal_per_long_side: focal,
      principal_point_rel: [0.5, 0.5],
      calibrated: true,
      focal_rel_sigma: 0.02,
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
 * heard in the directions and units the user chose.
 * @param {object} config the core's `EngineConfig`
 * @param {object} settings
 */
export function withWording(config, settings) {
  return { ...config, warn: { ...config.warn, ...wordingOf(settings) } };
}

/** Reads stored settings (an empty object when there are none or storage is unavailable). */
export function loadStored(storage) {
  try {
    return JSON.parse(storage?.getItem(STORAGE_KEY) ?? '{}') ?? {};
  } catch {
    return {};
  }
}

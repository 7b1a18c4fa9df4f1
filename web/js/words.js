/**
 * Everything the page itself says, looked up by key in the user's language from the core's
 * message table (`src/messages/`, generated into `messages.js`): plain words, what happened,
 * and what still works. The warnings and measured lengths are the core's own phrases.
 */
import { MESSAGES } from './messages.js';

/** The language of the page's words: a locale of the core's (`en`, `de`). */
let language = 'en';

/** Sets the language the page's words are said in (an unknown one: English). */
export function setLanguage(tag) {
  language = MESSAGES[tag] ? tag : 'en';
}

/** The language the page's words are said in now (`en`, `de`). */
export const currentLanguage = () => language;

/**
 * The text of `key` in the current language, its placeholders filled: a number `values` is
 * `{n}`; an object's properties are `{name}` each.
 * @param {string} key
 * @param {number|Record<string, string|number>} [values]
 */
export function say(key, values) {
  const text = MESSAGES[language][key] ?? MESSAGES.en[key];
  if (text === undefined) throw new Error(`no message ${key}`);
  if (values === undefined) return text;
  const named = typeof values === 'object' ? values : { n: values };
  return text.replace(/\{(\w+)\}/g, (whole, name) => (name in named ? String(named[name]) : whole));
}

/**
 * What went wrong, in words, from a thrown error's `name` (the engine's, the tools' or the
 * browser's): "too few usable shots". Its `message`, the core's English sentence, is for the
 * console only.
 */
export function errorWords(error) {
  const key = `error.${error?.name}`;
  return say(MESSAGES.en[key] === undefined ? 'error.other' : key);
}

/** A bearing in degrees (negative left) in words: "straight ahead", "12° left". */
export function bearingWords(bearing_deg) {
  if (Math.abs(bearing_deg) < 0.5) return say('bearingAhead');
  return say(bearing_deg < 0 ? 'bearingLeft' : 'bearingRight', Math.round(Math.abs(bearing_deg)));
}

/**
 * A frozen table whose properties are the messages of `aliases` (by `alias → key`), read in the
 * language current when each is read, and the `functions` that fill a message's placeholders.
 */
function table(aliases, functions = {}) {
  const out = { ...functions };
  for (const [alias, key] of Object.entries(aliases)) {
    Object.defineProperty(out, alias, { get: () => say(key), enumerable: true });
  }
  return Object.freeze(out);
}

/** Each key as its own alias. */
const same = (...keys) => Object.fromEntries(keys.map((key) => [key, key]));

/** What the page says of a walk. */
export const SAY = table(
  same(
    'starting',
    'running',
    'noCamera',
    'sampleAsked',
    'denied',
    'cameraFailed',
    'cameraStopped',
    'cameraBlack',
    'cameraBack',
    'motionDenied',
    'noPose',
    'poseBack',
    'uncalibrated',
    'stalled',
    'crashed',
    'gaveUp',
    'slow',
    'tonesPaused',
    'tonesBack',
    'stopped',
    'hidden',
    'visible',
    'noWakeLock',
    'sampleFailed',
    'unclean',
    'offlineReady',
    'updated',
    'detectorOut',
    'detectorSlow',
    'noRoomForDetector',
  ),
);

/** What is said when the channel is chosen. */
export const CHANNEL_SAY = table({ voice: 'channelVoice', reader: 'channelReader', tones: 'channelTones' });

/** Words of the feedback itself. */
export const FEEDBACK_SAY = table(same('clear', 'pointAhead', 'speechFailed', 'nothingYet'));

/** `x` with `digits` decimals (all it has when omitted), in the language's decimal point. */
export const decimal = (x, digits) => (digits === undefined ? String(x) : x.toFixed(digits)).replace('.', say('decimalPoint'));

/** A length in metres to the centimetre: "1.50 metres" (a calibration's figures). */
export const metresExact = (m) => say('metresExact', { n: decimal(m, 2) });

/** "0.05 to 50": a setting's range, `[lo, hi]`. */
export const rangeWords = ([lo, hi]) => say('range', { lo: decimal(lo), hi: decimal(hi) });

/** A colour of the stereo pair's object (`red`, `yellow`, `green`, `blue`) in words. */
const colourWord = (colour) => say(`colour${colour[0].toUpperCase()}${colour.slice(1)}`);

/** What the stereo pair says besides the distance's own words. */
export const STEREO_SAY = table(
  {
    missing: 'stereoMissing',
    baseline: 'stereoBaseline',
    sizes: 'stereoSizes',
    unreadable: 'stereoUnreadable',
    swapped: 'stereoSwapped',
    measuring: 'stereoMeasuring',
    defaultCamera: 'stereoDefaultCamera',
  },
  {
    notFound: (colour) => say('stereoNotFound', { colour: colourWord(colour) }),
    distance: (colour, distance) => say('stereoDistance', { colour: colourWord(colour), distance }),
    failed: (error) => say('stereoFailed', { error }),
  },
);

/** What the two-shot mode says besides the core's check and the distance. */
export const TWO_SHOT_SAY = table(
  {
    takingFirst: 'twoShotTakingFirst',
    takingSecond: 'twoShotTakingSecond',
    needFirst: 'twoShotNeedFirst',
    paused: 'twoShotPaused',
    camera: 'twoShotCamera',
    baseline: 'twoShotBaseline',
  },
  { first: (baseline) => say('twoShotFirst', { baseline }) },
);

/** What the AR distance says. */
export const XR_SAY = table(
  {
    unsupported: 'xrUnsupported',
    offered: 'xrOffered',
    started: 'xrStarted',
    noSurface: 'xrNoSurface',
    ended: 'xrEnded',
    paused: 'xrPaused',
    failed: 'xrFailed',
  },
  {
    placed: (distance) => say('xrPlaced', { distance }),
    anchor: (distance) => say('xrAnchor', { distance }),
  },
);

/**
 * What the known-width calibration says. Its reference object is `card`, `sheet` or
 * `rectangle` (a word's forms are the core's: "the card", "The card", "No card").
 */
export const CALIBRATION_SAY = table(
  {
    begin: 'calBegin',
    stopped: 'calStopped',
    cameraFailed: 'calCameraFailed',
    badCustom: 'calBadCustom',
    noCalibration: 'calNoCalibration',
    checking: 'calChecking',
  },
  {
    badDistance: (range) => say('calBadDistance', { range: rangeWords(range) }),
    badCheckDistance: (range) => say('calBadCheckDistance', { range: rangeWords(range) }),
    failed: (error) => say('calFailed', { error }),
    shot: (n, total) => say('calShot', { n, total }),
    found: (object) => say('calFound', { the: say(`${object}The`) }),
    tooSmall: (object) => say('calTooSmall', { The: say(`${object}TheStart`) }),
    cutOff: (object) => say('calCutOff', { The: say(`${object}TheStart`) }),
    tilted: (object) => say('calTilted', { The: say(`${object}TheStart`) }),
    notFound: (object) => say('calNotFound', { No: say(`${object}No`) }),
    done: (shots, percent, saved) =>
      `${say('calDone', { shots, percent })} ${say(saved ? 'calSaved' : 'calThisVisit')} ${say('calHowToCheck')}`,
    checked: (measured_m, expected_m, percent, passed) =>
      `${say('calChecked', { measured: metresExact(measured_m), expected: metresExact(expected_m) })} ${say(passed ? 'calCheckGood' : 'calCheckBad', { n: percent })}`,
  },
);

/** The answers to "what's ahead?" that are not the core's phrases. */
export const AHEAD_SAY = table({ notRunning: 'aheadNotRunning', noView: 'aheadNoView', noPose: 'aheadNoPose', nothing: 'aheadNothing' });

/** What a setting is called ("warning distance"), from its key in links and the store. */
export const settingName = (key) => say(`setting.${key}`);

/** What the page says of the settings store as a whole. */
export const STORE_SAY = table({ unreadable: 'storeUnreadable', newer: 'storeNewer', reset: 'storeReset', resetVisit: 'storeResetVisit' });

/**
 * A problem with a setting or the store, as `settings.js` and `settings-store.js` report it: a
 * message key, the setting it is about (if any, named in `{name}`) and the values its text
 * needs. Worded when told, so in the language the settings chose.
 * @typedef {{message: string, setting?: string|null, values?: object, origin?: 'link'|'stored'}} SettingProblem
 */

/**
 * A problem in words, in the current language: numbers with the locale's decimal point, and a
 * `default` of `null` as "none", of `""` as the browser's default.
 * @param {SettingProblem} problem
 */
export function problemText({ message, setting, values = {} }) {
  const word = (name, v) => {
    if (name === 'default' && v === null) return say('defaultNone');
    if (name === 'default' && v === '') return say('defaultBrowser');
    return typeof v === 'number' ? decimal(v) : String(v);
  };
  const worded = Object.fromEntries(Object.entries(values).map(([name, v]) => [name, word(name, v)]));
  return say(message, setting ? { ...worded, name: settingName(setting) } : worded);
}

/**
 * Everything the page itself says (the calibration's words are still in `calibrate.js`), looked
 * up by key in the user's language from the core's message table (`src/messages.rs`, generated
 * into `messages.js`): plain words, what happened, and what still works. The warnings are the
 * core's own phrases.
 */
import { MESSAGES } from './messages.js';

/** The language of the page's words: a locale of the core's (`en`, `de`). */
let language = 'en';

/** Sets the language the page's words are said in (an unknown one: English). */
export function setLanguage(tag) {
  language = MESSAGES[tag] ? tag : 'en';
}

/** The text of `key` in the current language, `{n}` replaced by `n`. */
export function say(key, n) {
  const text = MESSAGES[language][key] ?? MESSAGES.en[key];
  if (text === undefined) throw new Error(`no message ${key}`);
  return n === undefined ? text : text.replace('{n}', String(n));
}

/** A frozen table whose properties are the messages of `keys` (by `alias → key`), read in the
 * language current when each is read. */
function table(aliases) {
  const out = {};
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

/** The answers to "what's ahead?" that are not the core's phrases. */
export const AHEAD_SAY = table({ notRunning: 'aheadNotRunning', noView: 'aheadNoView', noPose: 'aheadNoPose', nothing: 'aheadNothing' });

/**
 * Sightline's page: the wiring. The settings (the store, and a link's for this visit), what the
 * user hears and feels (`feedback.js`), the Start tap (permissions, the audio and speech unlock)
 * that starts a walk (`session.js`: the camera or the sample, the engine, its checks), the
 * page's visibility, the buttons and keys (`controls.js`), the first-run choice and Settings
 * (`panel.js`), the calibration screen, the other ways to measure a distance, and offline
 * support (`offline.js`).
 *
 * Every report is dispatched as a `sightline:report` event on `window` (by the session), and
 * every sound played as `sightline:tone` (the tests listen to both).
 */
import { applyRanges, resolveSettings, engineConfig } from './settings.js';
import { readStore } from './settings-store.js';
import { linkChanges, bindLinkSettings } from './link-settings.js';
import { SAY, CHANNEL_SAY, problemText, say } from './words.js';
import { applyPageWords, setLabel } from './page-words.js';
import { Feedback } from './feedback.js';
import { TonePlayer } from './tones.js';
import { requestOrientationPermission } from './orientation.js';
import { Watchdog } from './watchdog.js';
import { Session } from './session.js';
import { endedUncleanly, markEnded } from './walk-flag.js';
import { bindOffline } from './offline.js';
import { bindControls } from './controls.js';
import { bindPanel } from './panel.js';
import { bindCalibration } from './calibrate.js';
import { bindXr } from './xr.js';
import { bindStereo } from './stereo.js';
import { bindTwoShot } from './stereo-two-shot.js';
import { loadTools } from './tools.js';

const byId = (id) => document.getElementById(id);
const ui = {
  start: byId('start'),
  state: byId('state'),
  said: byId('said'),
  detectorTime: byId('detector-time'),
  preview: byId('preview'),
  video: byId('camera'),
};

// Every number input's range (and the ranges its label says) from the core's schema.
applyRanges(document);

const storage = globalThis.localStorage;
/** The store, validated: damaged values were reset to their defaults (`storeProblems` says which). */
const { stored, problems: storeProblems } = readStore(storage);
/** A link's settings apply to this visit only (`fromQuery`): they are stored only on request. */
const { settings, errors: settingErrors, fromQuery } = resolveSettings(location.search, stored);

const player = new TonePlayer({
  onPlayed: (sound) => window.dispatchEvent(new CustomEvent('sightline:tone', { detail: { ...sound, at_ms: performance.now() } })),
});
const feedback = new Feedback({
  settings,
  regions: { polite: byId('live-polite'), assertive: byId('live-assertive') },
  player,
  show: (text) => (ui.said.textContent = text),
});
player.haptics = settings.haptics === 'on';
// The page's labels in the language the settings chose (the feedback's).
applyPageWords(document);
const watchdog = new Watchdog();
/** The running walk, or null. */
let session = null;

/** Applies one changed setting to this visit (the feedback and tones at once). */
function applySetting(key, value) {
  settings[key] = value;
  settings.close = Math.min(settings.close, settings.warn);
  feedback.configure(settings);
  player.haptics = settings.haptics === 'on';
  if (key === 'language') applyPageWords(document);
}

/** Shows the state (and the button's label). */
function setState(text, running) {
  ui.state.textContent = text;
  setLabel(ui.start, running ? 'ui.stop' : 'ui.start');
  document.body.dataset.state = running ? 'running' : 'idle';
}

/** Stops the walk, if one runs, saying `phrase`. */
function stop(phrase = SAY.stopped) {
  session?.stop(phrase);
}

/** The Start/Stop tap. Permission requests and the audio unlock happen before any await. */
function toggle() {
  if (session) {
    stop();
    return;
  }
  if (calibration.active()) calibration.stop();
  if (xr.active()) xr.stop();
  const motion = requestOrientationPermission();
  feedback.unlock(SAY.starting);
  setState(say('startingState'), true);
  const current = new Session({
    feedback,
    settings,
    player,
    watchdog,
    ui,
    setState,
    onEnd: (ended) => {
      if (session === ended) session = null;
      offline.stopped();
    },
    onDetector: (state) => {
      console.info(`Sightline detector: ${state}`);
      if (state.startsWith('unavailable')) offline.detectorUnavailable();
    },
    onDetectorTiming: (medianMs) => {
      ui.detectorTime.hidden = false;
      ui.detectorTime.textContent = say('detectorTime', { n: Math.round(medianMs) });
    },
  });
  session = current;
  current.start(motion).catch((error) => current.fail(SAY.cameraFailed, error));
}

/** While the page is hidden nothing is processed: said, and no watchdog alarms until it is back. */
document.addEventListener('visibilitychange', () => {
  const visible = document.visibilityState === 'visible';
  if (visible) player.resume();
  session?.visibility(visible);
});
// The phone may pause the sound (a call, Siri): the next tap or key brings it back.
for (const type of ['pointerdown', 'keydown']) document.addEventListener(type, () => player.resume(), { capture: true });
// Leaving the page ends a walk cleanly; a crash does not (`walk-flag.js`).
window.addEventListener('pagehide', () => markEnded());

bindControls(
  { start: ui.start, repeat: byId('repeat'), ahead: byId('ahead'), hush: byId('hush') },
  { toggle, repeat: () => feedback.repeatLast(), ahead: () => feedback.ahead(), hush: () => feedback.hush() },
);
bindPanel({
  storage,
  settings,
  chosen: stored.output !== undefined || fromQuery.includes('output'),
  ui: { firstRun: byId('first-run'), form: byId('settings-form'), note: byId('settings-note'), start: ui.start, reset: byId('reset-all') },
  running: () => session !== null,
  tell: (text) => feedback.say(text, 'asked'),
  onChange(key, value) {
    applySetting(key, value);
    if (key === 'output') feedback.say(CHANNEL_SAY[value], 'asked');
  },
});
bindLinkSettings({
  storage,
  changes: linkChanges(settings, fromQuery, stored),
  ui: { note: byId('link-note'), keep: byId('link-keep') },
  tell: (text) => feedback.say(text, 'asked'),
});
const calibration = bindCalibration({
  storage,
  video: ui.video,
  ui: {
    form: byId('calib-form'),
    begin: byId('calib-begin'),
    check: byId('calib-check'),
    checkDistance: byId('calib-check-distance'),
    status: byId('calib-status'),
    heightForm: byId('height-form'),
    heightSave: byId('height-save'),
    heightBody: byId('height-body-save'),
    heightAim: byId('height-aim'),
    heightAims: byId('height-aims-save'),
    heightStatus: byId('height-status'),
  },
  say: (text) => feedback.say(text, 'asked'),
  unlock: (text) => feedback.unlock(text),
  beforeCamera: () => stop(),
  settings: () => settings,
  onSaved(changes) {
    // A value the link gave stays in force for this visit.
    for (const [key, value] of Object.entries(changes)) if (!(value === null && fromQuery.includes(key))) applySetting(key, value);
  },
});
/** The other methods, each on its own tap: the AR anchor, the stereo pair. */
const methodPage = {
  say: (text, level) => feedback.say(text, level),
  unlock: (text) => feedback.unlock(text),
  methods: loadTools,
  wording: () => ({ units: settings.units, step_m: settings.step, language: settings.language }),
  // AR distance and the two-shot pictures take the camera: the obstacle warnings stop first.
  pauseWalking: () => {
    if (!session) return false;
    stop();
    return true;
  },
};
const xr = bindXr({
  ...methodPage,
  button: byId('ar-start'),
  note: byId('ar-note'),
  status: byId('ar-status'),
  overlay: byId('ar-overlay'),
});
const stereoUi = { baseline: byId('stereo-baseline'), colour: byId('stereo-colour'), result: byId('stereo-result') };
/** The camera in force (a stated focal length, else the calibration's, else the default), from the core. */
const camera = async () => {
  const { camera: calibrated, stated_focal } = engineConfig(settings, 1, 1);
  return (await loadTools()).cameraInForce(calibrated, stated_focal);
};
bindStereo({ ...methodPage, ui: { ...stereoUi, left: byId('stereo-left'), right: byId('stereo-right'), measure: byId('stereo-measure') }, camera });
bindTwoShot({ ...methodPage, ui: { ...stereoUi, first: byId('twoshot-first'), second: byId('twoshot-second') }, camera });

/** Offline after the first visit; updates only while stopped. */
const offline = bindOffline({
  running: () => session !== null,
  tell: (text, level) => feedback.tell(text, level),
  url: new URL('../../sw.js', import.meta.url),
});

// What happened before this page could speak: told now on screen (and to a screen reader), and
// aloud at the first tap. Each once: a crash of the last walk, a damaged store, link settings
// that were ignored.
if (endedUncleanly()) feedback.tell(SAY.unclean, 'alert');
// Worded now that the settings have set the language (the feedback's).
const storeTold = storeProblems.map(problemText);
const ignored = settingErrors.map(problemText);
if (storeTold.length) byId('settings-note').textContent = storeTold.join(' ');
for (const problem of storeTold) feedback.tell(problem);
for (const problem of ignored) feedback.tell(say('settingIgnored', { problem }));
const ready = [say('ready'), ...storeTold].join(' ');
setState(`${ready} ${ignored.length ? say('someIgnored', { problems: ignored.join('; ') }) : say('tapStart')}`, false);

/**
 * Sightline's page: the wiring. The Start tap (permissions, the audio and speech unlock), the
 * source (the rear camera, or the bundled sample recording when there is none or the link asks
 * for it), the engine worker and its watchdog, the frame pacing, the page's visibility and the
 * screen wake lock. What the user hears and feels goes through `feedback.js`; the buttons and
 * keys are in `controls.js`, the first-run choice and Settings in `panel.js`.
 *
 * Every report is also dispatched as a `sightline:report` event on `window`, and every sound
 * played as `sightline:tone` (the tests listen to both).
 */
import { resolveSettings, readStore, saveSettings, engineConfig, withWording, workingSize } from './settings.js';
import { Feedback } from './feedback.js';
import { TonePlayer } from './tones.js';
import { openCamera, grabFrame, classifyCameraError } from './camera.js';
import { requestOrientationPermission, listenOrientation } from './orientation.js';
import { RecordingPlayer, loadRecording } from './sample.js';
import { EngineWorker } from './pipeline.js';
import { DetectorLink } from './detector-link.js';
import { Watchdog } from './watchdog.js';
import { FramePacer } from './pace.js';
import { bindControls } from './controls.js';
import { bindPanel } from './panel.js';
import { bindCalibration } from './calibrate.js';
import { focusReader } from './focus.js';
import { bindXr } from './xr.js';
import { bindStereo } from './stereo.js';
import { bindTwoShot } from './stereo-two-shot.js';
import { loadMethods } from './engine.js';

/** Everything the page says, in one place: plain words, and what still works. */
const SAY = {
  starting: 'Starting Sightline.',
  running: 'Running. Hold the phone upright, camera facing ahead.',
  noCamera: 'No camera found. Playing the sample recording: its warnings are not about your surroundings.',
  sampleAsked: 'Playing the sample recording, as the link asks: its warnings are not about your surroundings.',
  denied: 'Camera permission refused. Sightline cannot warn of obstacles without the camera. Allow the camera for this page, then tap Start.',
  cameraFailed: 'The camera could not start, so Sightline cannot warn of obstacles. Close other apps that use the camera, then tap Start.',
  motionDenied: 'Motion permission refused, so Sightline cannot measure distances and will not warn. Allow motion access for this site, then tap Start again.',
  noPose: "No orientation from the phone's motion sensors, so Sightline cannot measure distances and will not warn. It will say when they work again.",
  poseBack: 'Motion sensors working again: distances are back.',
  uncalibrated: 'Distances use a default camera setting; calibrate for accuracy.',
  stalled: 'Obstacle detection stopped. Restarting.',
  crashed: 'Obstacle detection stopped after an error. Restarting.',
  gaveUp: 'Obstacle detection failed and has stopped: there are no warnings now. Tap Start to try again.',
  stopped: 'Sightline stopped.',
  hidden: 'Sightline paused: no warnings while the screen is off or another app is in front.',
  visible: 'Sightline running again.',
  noWakeLock: 'This phone may turn the screen off, and that pauses Sightline: set a longer screen timeout.',
  sampleFailed: 'The sample recording could not be loaded, so there is nothing to play.',
};

/** What is said when the channel is chosen. */
const CHANNEL_SAY = {
  voice: "Warnings will be spoken in the app's voice.",
  reader: 'Warnings will go to your screen reader.',
  tones: 'Warnings will come as tones and vibration.',
};

const SAMPLE_TICK_MS = 20;
const NO_POSE_GRACE_MS = 2000;
const SAMPLE_URL = new URL('../sample/walk/', import.meta.url);

const byId = (id) => document.getElementById(id);
const ui = {
  start: byId('start'),
  state: byId('state'),
  said: byId('said'),
  preview: byId('preview'),
  video: byId('camera'),
};

const storage = globalThis.localStorage;
/** The store, validated: damaged values were reset to their defaults (`storeProblems` says which). */
const { stored, problems: storeProblems } = readStore(storage);
const { settings, errors: settingErrors, fromQuery } = resolveSettings(location.search, stored);
rememberLinkSettings();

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
const watchdog = new Watchdog();
/** The running session, or null. */
let session = null;
/** Said once per page: the default-camera note, the screen-lock note. */
let toldUncalibrated = false;
let toldNoWakeLock = false;

/** Saves the settings a link gave (not `source`), so the installed app keeps them. */
function rememberLinkSettings() {
  const keep = fromQuery.filter((key) => key !== 'source');
  // Private browsing without storage: the link still applies to this visit.
  if (keep.length) saveSettings(storage, Object.fromEntries(keep.map((key) => [key, settings[key]])));
}

/** Applies one changed setting to this visit (the feedback and tones at once). */
function applySetting(key, value) {
  settings[key] = value;
  settings.close = Math.min(settings.close, settings.warn);
  feedback.configure(settings);
  player.haptics = settings.haptics === 'on';
}

/** Shows the state (and the button's label). */
function setState(text, running) {
  ui.state.textContent = text;
  ui.start.textContent = running ? 'Stop' : 'Start';
  document.body.dataset.state = running ? 'running' : 'idle';
}

/** The Start/Stop tap. Permission requests and the audio unlock happen before any await. */
function toggle() {
  if (session) {
    stop(SAY.stopped);
    return;
  }
  if (calibration.active()) calibration.stop();
  if (xr.active()) xr.stop();
  const motion = requestOrientationPermission();
  feedback.unlock(SAY.starting);
  setState('Starting…', true);
  start(motion).catch((error) => fail(SAY.cameraFailed, error));
}

/** Starts the camera, or the sample when there is none or the link asks for it. */
async function start(motion) {
  for (const problem of storeProblems.splice(0)) feedback.say(problem);
  for (const error of settingErrors) feedback.say(`Setting ignored: ${error}.`);
  session = { source: null, stops: [], noPoseSince: null, toldNoPose: false };
  const current = session;
  if (settings.source === 'sample') {
    feedback.say(SAY.sampleAsked);
    await startSample(current);
    return;
  }
  let camera;
  try {
    camera = await openCamera(ui.video);
  } catch (error) {
    const kind = classifyCameraError(error);
    if (kind === 'no-camera') {
      feedback.say(SAY.noCamera);
      await startSample(current);
    } else {
      fail(kind === 'denied' ? SAY.denied : SAY.cameraFailed, error);
    }
    return;
  }
  if (session !== current) return camera.stop();
  current.source = 'camera';
  current.stops.push(() => camera.stop());
  current.focus = focusReader(camera.track);
  if ((await motion) === 'denied') {
    current.toldNoPose = true;
    feedback.say(SAY.motionDenied, 'alert');
  }
  if (session !== current) return;
  const size = workingSize(camera.width, camera.height);
  run(current, engineConfig(settings, size.width, size.height));
  current.stops.push(listenOrientation((sample) => current.engine.sample(sample)));
  pace(current, () => pumpCamera(current, size));
  setState('Running on the camera.', true);
  feedback.say(SAY.running);
}

/**
 * Calls `pump` at the pacer's rate (fast when something is near, slow otherwise), and not at
 * all while the page is hidden.
 */
function pace(current, pump) {
  const loop = () => {
    if (session !== current) return;
    if (document.visibilityState === 'visible') pump();
    current.frameTimer = setTimeout(loop, current.pacer.periodMs(performance.now()));
  };
  loop();
  current.stops.push(() => clearTimeout(current.frameTimer));
}

/** Grabs one camera frame when the engine is free. */
async function pumpCamera(current, size) {
  if (session !== current || !current.engine.idle || current.grabbing) return;
  current.grabbing = true;
  try {
    const t_ms = performance.now();
    const bitmap = await grabFrame(ui.video, size.width, size.height);
    if (session !== current) return bitmap.close();
    showPreview(bitmap);
    const focus = current.focus?.();
    if (focus) current.engine.focus(t_ms, focus);
    current.engine.frame(bitmap, t_ms, ui.preview);
    current.detector.offer((width, height) => grabFrame(ui.video, width, height), t_ms);
  } catch {
    // No frame yet (the video is still starting): the watchdog speaks if this persists.
  } finally {
    current.grabbing = false;
  }
}

/** Plays the bundled sample recording through the same engine (paused while hidden). */
async function startSample(current) {
  let loaded;
  try {
    loaded = await loadRecording(SAMPLE_URL);
  } catch (error) {
    fail(SAY.sampleFailed, error);
    return;
  }
  if (session !== current) return;
  current.source = 'sample';
  const recording = new RecordingPlayer(loaded.recording);
  run(current, withWording(loaded.recording.config, settings));
  const startedMs = performance.now();
  const tick = async () => {
    const { samples, frame } = recording.advance(performance.now() - startedMs);
    for (const sample of samples) current.engine.sample(sample);
    if (!frame || !current.engine.idle || current.grabbing || document.visibilityState !== 'visible') return;
    current.grabbing = true;
    try {
      const bitmap = await createImageBitmap(loaded.blobs[frame.index]);
      if (session !== current) return bitmap.close();
      showPreview(bitmap);
      current.engine.frame(bitmap, frame.t_ms, ui.preview);
      current.detector.offer(() => createImageBitmap(loaded.blobs[frame.index]), frame.t_ms);
    } finally {
      current.grabbing = false;
    }
  };
  const timer = setInterval(tick, SAMPLE_TICK_MS);
  current.stops.push(() => clearInterval(timer));
  setState('Running on the sample recording (not your camera).', true);
}

/**
 * Keeps the screen on while running (a locked phone stops the camera) with the Screen Wake
 * Lock API, re-acquired when the page is visible again. Where it is missing or refused, the
 * page says once that the screen may lock.
 */
async function keepScreenOn(current) {
  if (session !== current || document.visibilityState !== 'visible') return;
  try {
    if (!navigator.wakeLock) throw new Error('no Screen Wake Lock API');
    const lock = await navigator.wakeLock.request('screen');
    if (session !== current) return lock.release();
    current.wakeLock = lock;
  } catch {
    if (session !== current || toldNoWakeLock) return;
    toldNoWakeLock = true;
    feedback.say(SAY.noWakeLock, 'alert');
  }
}

/** Starts the engine worker, the feedback and the watchdog for a session. */
function run(current, config) {
  current.pacer = new FramePacer({ warnM: config.warn.warn_distance_m });
  current.engine = new EngineWorker(config, {
    onReport: (report) => onReport(current, report),
    onError: (error) => onEngineError(current, error),
  });
  current.stops.push(() => current.engine.stop());
  // The learned detector loads after the first report and helps when it can; never required.
  current.detector = new DetectorLink(config, current.engine, (state) => console.info(`Sightline detector: ${state}`));
  current.stops.push(() => current.detector.stop());
  feedback.start(config.warn);
  watchdog.arm(performance.now());
  const timer = setInterval(() => checkWatchdog(current), 250);
  current.stops.push(() => clearInterval(timer));
  keepScreenOn(current);
  current.stops.push(() => current.wakeLock?.release().catch(() => {}));
}

/**
 * One report from the engine: the one-time notes, the sensors' state, then the feedback. A
 * report that arrives after the page was hidden is about a frame from before: not said.
 */
function onReport(current, report) {
  if (session !== current) return;
  const now = performance.now();
  watchdog.report(now);
  if (document.visibilityState !== 'visible') return;
  current.pacer.observe(report, now);
  current.detector.observe(report);
  window.dispatchEvent(new CustomEvent('sightline:report', { detail: { source: current.source, report } }));
  if (current.source === 'camera' && report.camera_calibrated === false && !toldUncalibrated) {
    toldUncalibrated = true;
    feedback.say(SAY.uncalibrated);
  }
  if (report.status === 'no_pose') {
    current.noPoseSince ??= now;
    if (!current.toldNoPose && now - current.noPoseSince > NO_POSE_GRACE_MS) {
      current.toldNoPose = true;
      feedback.say(SAY.noPose, 'alert');
    }
  } else {
    if (current.toldNoPose && current.noPoseSince !== null) feedback.say(SAY.poseBack);
    current.toldNoPose = false;
    current.noPoseSince = null;
  }
  feedback.report(report);
}

/** An engine error: the instance is dead; say so and rebuild it. */
function onEngineError(current, error) {
  if (session !== current) return;
  console.error(`Sightline engine: ${error.name}: ${error.message}`);
  setState(`Restarting after an engine error (${error.name}: ${error.message}).`, true);
  restart(current, SAY.crashed);
}

/** Speaks when reports stop, and rebuilds the worker. */
function checkWatchdog(current) {
  if (session !== current || document.visibilityState !== 'visible') return;
  if (watchdog.stalled(performance.now())) restart(current, SAY.stalled);
}

/** Rebuilds the engine after a failure, or gives up after too many in a row. */
function restart(current, phrase) {
  feedback.lost();
  if (watchdog.restart(performance.now()) === 'give-up') {
    fail(SAY.gaveUp);
    return;
  }
  feedback.say(phrase, 'alert');
  current.engine.rebuild();
}

/** Shows the frame being processed (for sighted helpers; hidden from screen readers). */
function showPreview(bitmap) {
  const canvas = ui.preview;
  if (canvas.width !== bitmap.width || canvas.height !== bitmap.height) {
    canvas.width = bitmap.width;
    canvas.height = bitmap.height;
  }
  canvas.getContext('2d')?.drawImage(bitmap, 0, 0);
}

/**
 * Ends the session (the camera is released) and says why.
 * @param {string} phrase
 * @param {'asked'|'alert'} [level]
 */
function stop(phrase, level = 'asked') {
  const current = session;
  session = null;
  watchdog.disarm();
  for (const stopOne of current?.stops ?? []) stopOne();
  feedback.stop(phrase, level);
  setState(phrase, false);
}

/** Something failed that Sightline cannot go on without: said, shown with the detail, stopped. */
function fail(phrase, error) {
  stop(phrase, 'alert');
  if (error) {
    console.error(`Sightline: ${error.name}: ${error.message}`);
    ui.state.textContent = `${phrase} (${error.name ?? 'Error'}: ${error.message ?? error})`;
  }
}

/** While the page is hidden nothing is processed: said, and no watchdog alarms until it is back. */
document.addEventListener('visibilitychange', () => {
  if (!session) return;
  if (document.visibilityState === 'visible') {
    watchdog.arm(performance.now());
    keepScreenOn(session);
    feedback.say(SAY.visible, 'asked');
    setState(session.source === 'sample' ? 'Running on the sample recording (not your camera).' : 'Running on the camera.', true);
  } else {
    watchdog.disarm();
    feedback.lost();
    feedback.say(SAY.hidden, 'alert');
    setState(SAY.hidden, true);
  }
});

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
  beforeCamera: () => session && stop(SAY.stopped),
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
  methods: loadMethods,
  wording: () => ({ units: settings.units, step_m: settings.step }),
  // AR distance and the two-shot pictures take the camera: the obstacle warnings stop first.
  pauseWalking: () => {
    if (!session) return false;
    stop(SAY.stopped);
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
bindStereo({
  ...methodPage,
  ui: {
    left: byId('stereo-left'),
    right: byId('stereo-right'),
    baseline: byId('stereo-baseline'),
    colour: byId('stereo-colour'),
    measure: byId('stereo-measure'),
    result: byId('stereo-result'),
  },
  camera: () => engineConfig(settings, 1, 1).camera,
});
// A damaged store was reset: told on screen and to a screen reader now (the status region),
// and aloud at the first Start (speech needs a tap first).
if (storeProblems.length) byId('settings-note').textContent = storeProblems.join(' ');
const ready = storeProblems.length ? `Ready. ${storeProblems.join(' ')}` : 'Ready.';
bindTwoShot({
  ...methodPage,
  ui: {
    first: byId('twoshot-first'),
    second: byId('twoshot-second'),
    baseline: byId('stereo-baseline'),
    colour: byId('stereo-colour'),
    result: byId('stereo-result'),
  },
  camera: () => engineConfig(settings, 1, 1).camera,
});
setState(settingErrors.length ? `${ready} Some settings were ignored: ${settingErrors.join('; ')}.` : `${ready} Tap Start.`, false);

/** Offline after the first visit: the service worker precaches every file. */
if ('serviceWorker' in navigator) {
  navigator.serviceWorker.register(new URL('../../sw.js', import.meta.url)).catch((error) => {
    console.warn(`Sightline: no offline support: ${error?.message ?? error}`);
  });
}

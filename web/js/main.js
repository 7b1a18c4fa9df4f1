/**
 * Sightline's page: the Start button, permissions, the choice of source (the rear camera, or
 * the bundled sample recording when there is no camera or the link asks for it), and what the
 * user hears. The engine runs in a worker (`pipeline.js`); this file only wires and speaks.
 *
 * Every report is also dispatched as a `sightline:report` event on `window` (for tests and
 * for future tones/vibration), and every phrase shown in the live status region.
 */
import { resolveSettings, loadStored, engineConfig, workingSize, STORAGE_KEY } from './settings.js';
import { Speaker } from './speech.js';
import { openCamera, grabFrame, classifyCameraError } from './camera.js';
import { requestOrientationPermission, listenOrientation } from './orientation.js';
import { RecordingPlayer, loadRecording } from './sample.js';
import { EngineWorker } from './pipeline.js';
import { Watchdog } from './watchdog.js';

/** Everything the page says, in one place. */
const SAY = {
  starting: 'Starting Sightline.',
  running: 'Running. Hold the phone upright, camera facing ahead.',
  noCamera: 'No camera found. Playing the sample recording: its warnings are not about your surroundings.',
  sampleAsked: 'Playing the sample recording, as the link asks: its warnings are not about your surroundings.',
  denied: 'Camera permission refused. Sightline needs the camera to warn of obstacles.',
  cameraFailed: 'The camera could not start.',
  motionDenied: 'Motion permission refused: Sightline needs it to measure distances.',
  noPose: "No orientation from the phone's motion sensors: distances are unavailable.",
  uncalibrated: 'Distances use a default camera setting; calibrate for accuracy.',
  stalled: 'Obstacle detection stopped. Restarting.',
  crashed: (message) => `Obstacle detection stopped: ${message}. Restarting.`,
  gaveUp: 'Obstacle detection failed and has stopped. Tap Start to try again.',
  stopped: 'Sightline stopped.',
  sampleFailed: 'The sample recording could not be loaded.',
};

const CAMERA_FPS = 15;
const SAMPLE_TICK_MS = 20;
const NO_POSE_GRACE_MS = 2000;
const SAMPLE_URL = new URL('../sample/walk/', import.meta.url);

const ui = {
  start: document.getElementById('start'),
  state: document.getElementById('state'),
  said: document.getElementById('said'),
  preview: document.getElementById('preview'),
  video: document.getElementById('camera'),
};

const { settings, errors: settingErrors, fromQuery } = resolveSettings(location.search, loadStored(globalThis.localStorage));
rememberLinkSettings();

const speaker = new Speaker({ onSpoken: (text) => (ui.said.textContent = text) });
const watchdog = new Watchdog();
/** The running session, or null. */
let session = null;
/** Said once per page: the default-camera note. */
let toldUncalibrated = false;

/** Saves the distance settings a link gave (not `source`), so the installed app keeps them. */
function rememberLinkSettings() {
  const keep = fromQuery.filter((key) => key !== 'source');
  if (!keep.length) return;
  try {
    const stored = loadStored(globalThis.localStorage);
    for (const key of keep) stored[key] = settings[key];
    globalThis.localStorage.setItem(STORAGE_KEY, JSON.stringify(stored));
  } catch {
    // Private browsing without storage: the link still applies to this visit.
  }
}

/** Shows the state in the live region (and in the button's label). */
function setState(text, running) {
  ui.state.textContent = text;
  ui.start.textContent = running ? 'Stop' : 'Start';
  document.body.dataset.state = running ? 'running' : 'idle';
}

/** The Start/Stop tap. Permission requests and the speech unlock happen before any await. */
function onTap() {
  if (session) {
    stop(SAY.stopped);
    return;
  }
  const motion = requestOrientationPermission();
  speaker.unlock(SAY.starting);
  setState('Starting…', true);
  start(motion).catch((error) => fail(`${SAY.cameraFailed} ${error?.message ?? ''}`.trim()));
}

/** Starts the camera, or the sample when there is none or the link asks for it. */
async function start(motion) {
  for (const error of settingErrors) speaker.say(`Setting ignored: ${error}.`);
  session = { source: null, stops: [], noPoseSince: null, toldNoPose: false };
  const current = session;
  if (settings.source === 'sample') {
    speaker.say(SAY.sampleAsked);
    await startSample(current);
    return;
  }
  let camera;
  try {
    camera = await openCamera(ui.video);
  } catch (error) {
    const kind = classifyCameraError(error);
    if (kind === 'no-camera') {
      speaker.say(SAY.noCamera);
      await startSample(current);
    } else if (kind === 'denied') {
      fail(SAY.denied);
    } else {
      fail(`${SAY.cameraFailed} ${error?.message ?? ''}`.trim());
    }
    return;
  }
  if (session !== current) return camera.stop();
  if ((await motion) === 'denied') speaker.say(SAY.motionDenied);
  current.source = 'camera';
  current.stops.push(() => camera.stop());
  const size = workingSize(camera.width, camera.height);
  run(current, engineConfig(settings, size.width, size.height));
  current.stops.push(listenOrientation((sample) => current.engine.sample(sample)));
  const timer = setInterval(() => pumpCamera(current, size), 1000 / CAMERA_FPS);
  current.stops.push(() => clearInterval(timer));
  setState('Running on the camera.', true);
  speaker.say(SAY.running);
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
    current.engine.frame(bitmap, t_ms, ui.preview);
  } catch {
    // No frame yet (the video is still starting): the watchdog speaks if this persists.
  } finally {
    current.grabbing = false;
  }
}

/** Plays the bundled sample recording through the same engine. */
async function startSample(current) {
  let loaded;
  try {
    loaded = await loadRecording(SAMPLE_URL);
  } catch (error) {
    fail(`${SAY.sampleFailed} ${error?.message ?? ''}`.trim());
    return;
  }
  if (session !== current) return;
  current.source = 'sample';
  const player = new RecordingPlayer(loaded.recording);
  run(current, loaded.recording.config);
  const startedMs = performance.now();
  const tick = async () => {
    const { samples, frame } = player.advance(performance.now() - startedMs);
    for (const sample of samples) current.engine.sample(sample);
    if (!frame || !current.engine.idle || current.grabbing) return;
    current.grabbing = true;
    try {
      const bitmap = await createImageBitmap(loaded.blobs[frame.index]);
      if (session !== current) return bitmap.close();
      showPreview(bitmap);
      current.engine.frame(bitmap, frame.t_ms, ui.preview);
    } finally {
      current.grabbing = false;
    }
  };
  const timer = setInterval(tick, SAMPLE_TICK_MS);
  current.stops.push(() => clearInterval(timer));
  setState('Running on the sample recording (not your camera).', true);
}

/**
 * Keeps the screen on while running (a locked phone stops the camera), where the browser
 * offers the Screen Wake Lock API; re-acquired when the page becomes visible again.
 */
async function keepScreenOn(current) {
  if (session !== current || document.visibilityState !== 'visible' || !navigator.wakeLock) return;
  try {
    const lock = await navigator.wakeLock.request('screen');
    if (session !== current) return lock.release();
    current.wakeLock = lock;
  } catch {
    // Refused (battery saver, no gesture): the app still runs while the screen stays on.
  }
}

/** Starts the engine worker and the watchdog for a session. */
function run(current, config) {
  current.engine = new EngineWorker(config, {
    onReport: (report) => onReport(current, report),
    onError: (error) => onEngineError(current, error),
  });
  current.stops.push(() => current.engine.stop());
  watchdog.arm(performance.now());
  const timer = setInterval(() => checkWatchdog(current), 250);
  current.stops.push(() => clearInterval(timer));
  keepScreenOn(current);
  current.stops.push(() => current.wakeLock?.release().catch(() => {}));
}

/** One report from the engine: speak its warning, and the one-time notes. */
function onReport(current, report) {
  if (session !== current) return;
  const now = performance.now();
  watchdog.report(now);
  window.dispatchEvent(new CustomEvent('sightline:report', { detail: { source: current.source, report } }));
  if (current.source === 'camera' && report.camera_calibrated === false && !toldUncalibrated) {
    toldUncalibrated = true;
    speaker.say(SAY.uncalibrated);
  }
  if (report.status === 'no_pose') {
    current.noPoseSince ??= now;
    if (!current.toldNoPose && now - current.noPoseSince > NO_POSE_GRACE_MS) {
      current.toldNoPose = true;
      speaker.say(SAY.noPose);
    }
  } else {
    current.noPoseSince = null;
  }
  speaker.sayWarning(report);
}

/** An engine error: the instance is dead; say so and rebuild it. */
function onEngineError(current, error) {
  if (session !== current) return;
  console.error(`Sightline engine: ${error.name}: ${error.message}`);
  restart(current, SAY.crashed(error.message));
}

/** Speaks when reports stop, and rebuilds the worker. */
function checkWatchdog(current) {
  if (session !== current || document.visibilityState !== 'visible') return;
  if (watchdog.stalled(performance.now())) restart(current, SAY.stalled);
}

/** Rebuilds the engine after a failure, or gives up after too many in a row. */
function restart(current, phrase) {
  if (watchdog.restart(performance.now()) === 'give-up') {
    stop(SAY.gaveUp);
    return;
  }
  speaker.say(phrase, { interrupt: true });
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

/** Ends the session and says why. */
function stop(phrase) {
  const current = session;
  session = null;
  watchdog.disarm();
  for (const stopOne of current?.stops ?? []) stopOne();
  speaker.say(phrase, { interrupt: true });
  setState(phrase, false);
}

/** A start that could not proceed: said, and back to the start screen. */
function fail(phrase) {
  stop(phrase);
}

/** While the page is hidden the camera is paused: no watchdog alarms until it is back. */
document.addEventListener('visibilitychange', () => {
  if (document.visibilityState === 'visible' && session) {
    watchdog.arm(performance.now());
    keepScreenOn(session);
  }
});

ui.start.addEventListener('click', onTap);
setState(settingErrors.length ? `Ready. Some link settings were ignored: ${settingErrors.join('; ')}.` : 'Ready. Tap Start.', false);

/** Offline after the first visit: the service worker precaches every file. */
if ('serviceWorker' in navigator) {
  navigator.serviceWorker.register(new URL('../../sw.js', import.meta.url)).catch((error) => {
    console.warn(`Sightline: no offline support: ${error?.message ?? error}`);
  });
}

/**
 * One walk, from Start to Stop: a `Session` owns the frame source (the rear camera, or the
 * sample recording when there is none or the link asks for it), the engine worker, the learned
 * detector's link, the checks that keep it honest (the watchdog, the camera watch, the sound),
 * the screen wake lock, and what the walk says about its own state.
 *
 * Every report of a fresh frame is dispatched as a `sightline:report` event on `window` (the
 * tests listen to it) and handed to the feedback. Nothing said comes from a frame analysed
 * before the camera stopped: the engine is rebuilt (its tracks forgotten) when it does.
 */
import { SAY, errorWords, say } from './words.js';
import { classifyCameraError } from './camera.js';
import { CameraSource } from './camera-source.js';
import { SampleSource } from './sample-source.js';
import { listenOrientation } from './orientation.js';
import { EngineWorker } from './pipeline.js';
import { DetectorLink } from './detector-link.js';
import { FramePacer } from './pace.js';
import { ScreenLock } from './wake-lock.js';
import { AudioWatch } from './audio-watch.js';
import { PoseWatch } from './pose-watch.js';
import { showPreview } from './preview.js';
import { markWalking, markEnded } from './walk-flag.js';

/** How often the watchdog, the camera and the sound are looked at (ms). */
const CHECK_MS = 250;
/** Notes said once per page, whatever the session: their keys. */
const told = new Set();

/**
 * What a session needs of the page.
 * @typedef {object} PageParts
 * @property {import('./feedback.js').Feedback} feedback
 * @property {object} settings the settings in force
 * @property {import('./tones.js').TonePlayer} player
 * @property {import('./watchdog.js').Watchdog} watchdog
 * @property {{video: HTMLVideoElement, preview: HTMLCanvasElement, state: HTMLElement}} ui
 * @property {(text: string, running: boolean) => void} setState
 * @property {(session: Session) => void} onEnd told once the session has ended
 * @property {(state: string) => void} onDetector told the learned detector's state
 * @property {(medianMs: number) => void} onDetectorTiming told its median time a frame (ms)
 */

export class Session {
  /** @type {CameraSource|SampleSource|null} */
  source = null;
  /** @type {EngineWorker|null} */
  engine = null;
  /** @type {DetectorLink|null} */
  detector = null;
  /** @type {FramePacer|null} */
  pacer = null;
  /** @type {ScreenLock|null} */
  screen = null;
  /** What to undo when the session ends. @type {(() => void)[]} */
  stops = [];
  running = true;
  pose = new PoseWatch();
  /** @type {import('./camera-watch.js').LossReason|null} why the camera counts as stopped (told) */
  cameraLost = null;
  audio = new AudioWatch();

  /** @param {PageParts} page */
  constructor(page) {
    this.page = page;
    this.feedback = page.feedback;
    this.watchdog = page.watchdog;
  }

  /**
   * Starts the camera, or the sample when there is none or the link asks for it.
   * @param {Promise<string>} motion the motion permission asked for in the Start tap
   */
  async start(motion) {
    markWalking();
    if (this.page.settings.source === 'sample') {
      this.feedback.say(SAY.sampleAsked);
      await this.startSample();
      return;
    }
    const camera = new CameraSource(this.page.ui.video);
    try {
      await camera.open();
    } catch (error) {
      const kind = classifyCameraError(error);
      if (!this.running) return;
      if (kind === 'no-camera') {
        this.feedback.say(SAY.noCamera);
        await this.startSample();
      } else {
        this.fail(kind === 'denied' ? SAY.denied : SAY.cameraFailed, error);
      }
      return;
    }
    if (!this.running) return camera.stop();
    this.source = camera;
    this.stops.push(() => camera.stop());
    if ((await motion) === 'denied') {
      // Told now: the missing pose that follows is not told again.
      this.pose.told = true;
      this.feedback.say(SAY.motionDenied, 'alert');
    }
    if (!this.running) return;
    this.run(camera.config(this.page.settings));
    this.stops.push(listenOrientation((sample) => this.engine.sample(sample)));
    camera.play(this.engine, this.take, () => this.running, (nowMs) => this.pacer.periodMs(nowMs));
    this.page.setState(this.runningText, true);
    this.feedback.say(SAY.running);
  }

  /** Plays the bundled sample recording through the same engine. */
  async startSample() {
    const sample = new SampleSource();
    try {
      await sample.open();
    } catch (error) {
      this.fail(SAY.sampleFailed, error);
      return;
    }
    if (!this.running) return;
    this.source = sample;
    this.stops.push(() => sample.stop());
    this.run(sample.config(this.page.settings));
    sample.play(this.engine, this.take, () => this.running);
    this.page.setState(this.runningText, true);
  }

  /** What the state line says while running. */
  get runningText() {
    return this.source?.kind === 'sample' ? 'Running on the sample recording (not your camera).' : 'Running on the camera.';
  }

  /** Starts the engine worker, the learned detector, the feedback, the checks and the wake lock. */
  run(config) {
    this.pacer = new FramePacer({ warnM: config.warn.warn_distance_m });
    this.engine = new EngineWorker(config, {
      onReport: (report) => this.onReport(report),
      onError: (error) => this.onEngineError(error),
    });
    this.stops.push(() => this.engine.stop());
    // The learned detector loads after the first report and helps when it can; never required.
    this.detector = new DetectorLink(
      config,
      this.engine,
      (state) => this.detectorState(state),
      (medianMs) => this.page.onDetectorTiming(medianMs),
    );
    this.stops.push(() => this.detector.stop());
    this.feedback.start(config.warn);
    this.watchdog.arm(performance.now(), { starting: true });
    const timer = setInterval(() => this.check(), CHECK_MS);
    this.stops.push(() => clearInterval(timer));
    this.screen = new ScreenLock(() => this.tellOnce('noWakeLock', SAY.noWakeLock));
    this.screen.acquire();
    this.stops.push(() => this.screen.release());
  }

  /** The learned detector's state: to the page; its loss, or its lagging, said once. */
  detectorState(state) {
    this.page.onDetector(state);
    // A lagging detector only costs names (which tones never give): a note, below the rest.
    if (state.startsWith('unavailable')) this.tellOnce('detectorOut', SAY.detectorOut);
    else if (state === 'slow') this.tellOnce('detectorSlow', SAY.detectorSlow, 'info');
  }

  /** A fresh frame from the source: to the preview, the engine and the learned detector. */
  take = (bitmap, t_ms, regrab, focus) => {
    if (!this.running) return bitmap.close();
    showPreview(this.page.ui.preview, bitmap);
    if (focus) this.engine.focus(t_ms, focus);
    this.engine.frame(bitmap, t_ms, this.page.ui.preview);
    const { pacer, detector } = this;
    detector.offer(regrab, t_ms, pacer.detectorPeriodMs(t_ms, detector.lastFrameMs, detector.lastRound), pacer.calm(t_ms));
  };

  /**
   * One report from the engine: the one-time notes, the sensors' state, then the feedback. A
   * report that arrives after the page was hidden is about a frame from before: not said.
   */
  onReport(report) {
    if (!this.running) return;
    const now = performance.now();
    this.watchdog.report(now);
    if (document.visibilityState !== 'visible' || this.cameraLost) return;
    this.pacer.observe(report, now);
    this.detector.observe(report);
    window.dispatchEvent(new CustomEvent('sightline:report', { detail: { source: this.source.kind, report } }));
    if (this.source.kind === 'camera' && report.camera_calibrated === false) this.tellOnce('uncalibrated', SAY.uncalibrated, 'info');
    if (this.watchdog.slow) this.tellOnce('slow', SAY.slow);
    const pose = this.pose.report(report.status, now);
    if (pose === 'lost') this.feedback.say(SAY.noPose, 'alert');
    else if (pose === 'back') this.feedback.say(SAY.poseBack, 'notice');
    this.feedback.report(report);
  }

  /** Says a note once per page. */
  tellOnce(key, text, level = 'notice') {
    if (told.has(key)) return;
    told.add(key);
    this.feedback.say(text, level);
  }

  /** Every `CHECK_MS` while visible: the camera, the sound, then the watchdog. */
  check() {
    if (!this.running || document.visibilityState !== 'visible') return;
    const now = performance.now();
    this.checkCamera(now);
    if (!this.running) return;
    const due = this.audio.check(this.page.player.state, this.feedback.pulsesOnly, now);
    if (due === 'paused') this.feedback.say(SAY.tonesPaused, 'alert');
    else if (due === 'back') this.feedback.say(SAY.tonesBack, 'notice');
    if (this.cameraLost || this.source.withholding(now)) return;
    const busy = this.engine.busy;
    if (this.watchdog.stalled(now, busy)) this.restart(SAY.stalled);
    else if (busy && this.watchdog.late(now)) this.tellOnce('slow', SAY.slow);
  }

  /**
   * The camera stopped: said at once, urgently; the pulses and the "clear" wait stop, the
   * engine is rebuilt (its tracks forgotten) and no frame is analysed until fresh ones come.
   */
  checkCamera(now) {
    const reason = this.source.check(now, (kind) => this.fail(kind === 'denied' ? SAY.denied : SAY.cameraFailed));
    if (!this.running) return;
    if (reason && !this.cameraLost) {
      this.cameraLost = reason;
      this.watchdog.disarm();
      this.feedback.lost();
      this.engine.rebuild();
      const text = reason === 'black' ? SAY.cameraBlack : SAY.cameraStopped;
      this.feedback.say(text, 'alert');
      this.page.setState(text, true);
    } else if (!reason && this.cameraLost) {
      this.cameraLost = null;
      this.watchdog.arm(now, { starting: true });
      this.feedback.say(SAY.cameraBack, 'notice');
      this.page.setState(this.runningText, true);
    }
  }

  /** An engine error: the instance is dead; say so and rebuild it. */
  onEngineError(error) {
    if (!this.running) return;
    console.error(`Sightline engine: ${error.name}: ${error.message}`);
    this.page.setState(say('restartingAfterError', { error: errorWords(error) }), true);
    this.restart(SAY.crashed);
  }

  /** Rebuilds the engine after a failure, or gives up after too many in a row. */
  restart(phrase) {
    this.feedback.lost();
    if (this.watchdog.restart(performance.now()) === 'give-up') {
      this.fail(SAY.gaveUp);
      return;
    }
    this.feedback.say(phrase, 'alert');
    this.engine.rebuild();
  }

  /** The page was hidden (nothing is processed: said, no alarms) or, `visible`, is again. */
  visibility(visible) {
    if (!this.running) return;
    if (visible) {
      this.watchdog.arm(performance.now(), { starting: this.watchdog.starting });
      this.source?.resume();
      this.screen?.acquire();
      this.page.player.resume();
      this.feedback.say(SAY.visible, 'asked');
      this.page.setState(this.runningText, true);
    } else {
      this.watchdog.disarm();
      this.feedback.lost();
      this.feedback.say(SAY.hidden, 'alert');
      this.page.setState(SAY.hidden, true);
    }
  }

  /**
   * Ends the session (the camera is released) and says why.
   * @param {string} phrase
   * @param {'asked'|'alert'} [level] `asked` when the user stopped it, `alert` on a failure
   */
  stop(phrase, level = 'asked') {
    if (!this.running) return;
    this.running = false;
    this.watchdog.disarm();
    for (const undo of this.stops) undo();
    markEnded();
    this.feedback.stop(phrase, level);
    this.page.setState(phrase, false);
    this.page.onEnd(this);
  }

  /** Something failed that Sightline cannot go on without: said, shown with the detail, stopped. */
  fail(phrase, error) {
    this.stop(phrase, 'alert');
    if (!error) return;
    console.error(`Sightline: ${error.name}: ${error.message}`);
    this.page.ui.state.textContent = `${phrase} (${errorWords(error)})`;
  }
}

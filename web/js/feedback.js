/**
 * What the user hears and feels, through one channel at a time (the `output` setting):
 *
 * | channel | warnings and notes | failures, and what the user asks for | tones and vibration |
 * |---|---|---|---|
 * | `voice` | the app's voice | the app's voice | when `tones` is on |
 * | `reader` | the screen reader (`aria-live`) | the screen reader | when `tones` is on |
 * | `tones` | not spoken | the app's voice | always |
 *
 * In the `reader` channel `speechSynthesis` is never called; in the others the live regions
 * stay empty, so a screen reader and the app's voice never talk over each other. Every failure
 * also plays the failure cue. When the app's voice fails (or the browser has none), the page
 * says so through the screen reader's regions, delivers what was left unsaid there, and from
 * then on behaves as the `reader` channel with tones on.
 *
 * Everything said is also shown in the visible status line (`show`), for sighted helpers.
 *
 * Speech needs a tap first (iOS, and Chrome on Android): what the page must tell before the
 * first tap (`tell`: a crash, a store reset, an ignored link setting) is shown at once, written
 * at once where the channel is the screen reader, and said at the first tap otherwise.
 */
import { PRIORITY } from './speech-queue.js';
import { VoiceChannel } from './voice.js';
import { LiveRegionChannel } from './live.js';
import { ClearWatch } from './clear.js';
import { EarconScheduler, CUES } from './earcons.js';
import { describeAhead } from './ahead.js';
import { warningText, speechLang } from './verbosity.js';
import { FEEDBACK_SAY, setLanguage } from './words.js';
import { DEFAULTS } from './settings.js';

/** Words of the feedback itself (in `words.js`, in the user's language). */
export { FEEDBACK_SAY };

/** How often the earcon scheduler and the voice are looked at (ms). */
const TICK_MS = 20;

export class Feedback {
  /**
   * @param {object} options
   * @param {{output: string, tones: string}} options.settings channel, tones with speech
   *   (`on`/`off`), verbosity, voice and language (see `configure`)
   * @param {{polite: HTMLElement, assertive: HTMLElement}} options.regions the `aria-live` regions
   * @param {import('./tones.js').TonePlayer} options.player
   * @param {(text: string) => void} options.show shows a phrase on screen
   * @param {{synth?: SpeechSynthesis, Utterance?: typeof SpeechSynthesisUtterance}} [options.speech]
   *   the browser's speech API (default: the page's)
   * @param {() => number} [options.now] the clock (ms)
   */
  constructor({ settings, regions, player, show, speech = {}, now = () => performance.now() }) {
    this.now = now;
    this.show = show;
    this.player = player;
    this.voice = new VoiceChannel({ ...speech, now, onFailure: (reason, unsaid) => this.voiceFailed(reason, unsaid) });
    this.live = new LiveRegionChannel({ ...regions, now });
    this.configure(settings);
    /** The app's voice failed (or there is none): the `reader` channel and tones take over. */
    this.speechFailed = false;
    this.running = false;
    /** The latest report and when it came (ms), for "what's ahead?". */
    this.latest = null;
    this.latestMs = -Infinity;
    /** The last item said, for "repeat". */
    this.last = null;
    this.scheduler = null;
    this.clear = null;
    this.timer = null;
    /** Whether a tap has unlocked speech, and what waits for it (`{text, level}`). */
    this.unlocked = false;
    this.pending = [];
  }

  /**
   * Applies the channel, tones, verbosity, voice (rate, name) and language settings (they take
   * effect at once; the repeat interval is the engine's).
   */
  configure({ output, tones, verbosity = DEFAULTS.verbosity, rate = DEFAULTS.rate, voice = DEFAULTS.voice, language = DEFAULTS.language }) {
    this.output = output;
    this.tonesWithSpeech = tones === 'on';
    this.verbosity = verbosity;
    this.language = language;
    setLanguage(language);
    this.voice.rate = rate;
    this.voice.voiceName = voice;
  }

  /** Whether tones and vibration play now. */
  get tonesOn() {
    return this.pulsesOnly || this.tonesWithSpeech || this.speechFailed;
  }

  /** Whether warnings reach the user as pulses only (nothing of them is said or written). */
  get pulsesOnly() {
    return this.output === 'tones' || this.verbosity === 'tones';
  }

  /**
   * Inside the Start tap: unlocks audio and speech (iOS needs both started by a tap) and says
   * `text` at once, cutting off anything still being said.
   */
  unlock(text) {
    this.player.unlock();
    this.hushSpeech();
    this.unlocked = true;
    for (const { text: told, level } of this.pending.splice(0)) this.say(told, level);
    this.say(text, 'asked');
  }

  /**
   * Tells a page message that may come before the first tap: said now when speech is unlocked
   * or the channel is the screen reader, else shown now and said at the first tap.
   * @param {string} text
   * @param {'info'|'notice'|'alert'} [level]
   */
  tell(text, level = 'info') {
    if (this.unlocked || this.output === 'reader') {
      this.say(text, level);
      return;
    }
    this.show(text);
    this.pending.push({ text, level });
  }

  /**
   * Says a page message.
   * @param {string} text
   * @param {'info'|'notice'|'asked'|'alert'} [level] `info` for notes (not said in the tones
   *   channel), `notice` for the walk's own state (the camera or sensors back, the screen may
   *   lock: said in every channel), `asked` for the answer to the user's own action, `alert` for
   *   failures (said urgently, with the failure cue)
   */
  say(text, level = 'info') {
    if (level === 'alert') this.player.play(CUES.failure);
    const kind = level === 'asked' ? 'asked' : 'message';
    const priority = PRIORITY[level];
    this.deliver({ text, priority, kind, notice: level !== 'info', lang: speechLang(this.language) });
  }

  /**
   * Starts feedback for a running engine with these warning distances.
   * @param {{warn_distance_m: number, close_distance_m: number}} warn the engine's `warn` config
   */
  start(warn) {
    const distances = { warnM: warn.warn_distance_m, closeM: warn.close_distance_m };
    this.scheduler = new EarconScheduler(distances);
    this.clear = new ClearWatch(distances);
    this.running = true;
    this.latest = null;
    clearInterval(this.timer);
    this.timer = setInterval(() => this.tick(), TICK_MS);
  }

  /**
   * Sightline stopped: silence now, then `text`.
   * @param {string} text
   * @param {'asked'|'alert'} [level] `asked` when the user stopped it, `alert` when it stopped
   *   because something failed
   */
  stop(text, level = 'asked') {
    this.running = false;
    clearInterval(this.timer);
    this.timer = null;
    this.scheduler = null;
    this.clear = null;
    this.hushSpeech();
    this.say(text, level);
  }

  /**
   * One report from the engine, about a fresh frame: its warning, "path clear" (or "point the
   * camera ahead") when it is due, and the pulses.
   * @param {{status: string, obstacles: object[], warning: object|null}} report the core's FrameReport
   */
  report(report) {
    const nowMs = this.now();
    this.latest = report;
    this.latestMs = nowMs;
    if (!this.running) return;
    this.scheduler.observe(report, nowMs);
    const warning = report.warning;
    const text = warning?.phrase ? warningText(warning, this.verbosity) : null;
    if (text) {
      const priority = warning.urgency === 'close' ? PRIORITY.close : PRIORITY.warning;
      this.deliver({ text, priority, kind: 'warning', interrupt: Boolean(warning.interrupt), repeat: Boolean(warning.repeat), lang: speechLang(this.language) });
    }
    const due = this.clear.observe(report, nowMs);
    if (due === 'clear') {
      if (this.tonesOn) this.player.play(CUES.clear);
      if (this.verbosity !== 'tones') this.deliver({ text: FEEDBACK_SAY.clear, priority: PRIORITY.info, kind: 'warning', lang: speechLang(this.language) });
    } else if (due === 'point') {
      this.deliver({ text: FEEDBACK_SAY.pointAhead, priority: PRIORITY.info, kind: 'message', lang: speechLang(this.language) });
    }
  }

  /**
   * Reports stopped, the camera stopped, the page was hidden or the engine is being rebuilt: no
   * pulses, and no "clear" yet. (Which warnings are news again is the engine's: a rebuilt one
   * has said nothing.)
   */
  lost() {
    this.scheduler?.lose();
    this.clear?.interrupt();
  }

  /** Repeat: says the last thing said again, now. */
  repeatLast() {
    this.say(this.last?.text ?? FEEDBACK_SAY.nothingYet, 'asked');
  }

  /** "What's ahead?": the nearest obstacles from the latest report, by direction. */
  ahead() {
    this.say(describeAhead({ running: this.running, report: this.latest, ageMs: this.now() - this.latestMs }), 'asked');
  }

  /** Quiet: stops what is being said and waiting, and the distance pulses for a while. */
  hush() {
    this.hushSpeech();
    this.scheduler?.hush(this.now());
  }

  /** Cancels speech in every channel. */
  hushSpeech() {
    this.voice.hush();
    this.live.hush();
  }

  /** Which channel an item goes to: `voice`, `reader`, or `none` (tones only). */
  channelOf(item) {
    const output = this.speechFailed && this.output !== 'reader' ? 'reader' : this.output;
    if (output !== 'tones') return output;
    if (item.notice) return this.speechFailed ? 'reader' : 'voice';
    return 'none';
  }

  /** Shows an item and sends it to its channel. */
  deliver(item) {
    this.show(item.text);
    this.last = item;
    const channel = this.channelOf(item);
    if (channel === 'voice' && !this.voice.available) this.voiceFailed('no speech synthesis in this browser', [item]);
    else if (channel === 'voice') this.voice.say(item);
    else if (channel === 'reader') this.live.say(item);
  }

  /** The app's voice failed: say so through the screen reader's regions and hand over. */
  voiceFailed(reason, unsaid) {
    const first = !this.speechFailed;
    this.speechFailed = true;
    if (first) {
      console.warn(`Sightline: speech failed (${reason}); using tones and the screen reader's live regions`);
      this.say(FEEDBACK_SAY.speechFailed, 'alert');
    }
    for (const item of unsaid) this.live.say(item);
  }

  /** Plays the pulse that is due and lets the voice recover from lost events. */
  tick() {
    const sound = this.scheduler?.due(this.now());
    if (sound && this.tonesOn) this.player.play(sound);
    this.voice.tick();
  }
}

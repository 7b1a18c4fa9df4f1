/**
 * The app's own voice: carries out a `SpeechQueue`'s actions with `speechSynthesis`, one
 * utterance at a time, and notices when the voice has stopped working.
 *
 * A voice fails in three ways, and each ends with `onFailure(reason, unsaid)` (once), so that
 * the page delivers what was left unsaid another way (the live regions and the pulses):
 * 1. an utterance error other than being cut off (`synthesis-failed`, `audio-hardware`, …);
 * 2. no `start` event within `START_TIMEOUT_MS` of `speak()` (Chrome on Android can accept an
 *    utterance and then never start, end or fail it);
 * 3. no `end` event by `maxSpeakMs(text)` after its `start`.
 * In cases 2 and 3 the voice is first given a second chance: `cancel()`, and the utterance is
 * spoken again. Only when that one is stuck too does the voice count as failed. The clock for
 * case 2 runs from the first utterance not started, so that a warning that cuts in on a stuck
 * message does not restart it: a stuck voice is handed over within 2 s.
 */
import { SpeechQueue } from './speech-queue.js';

/** A voice that has not started an utterance this long after `speak()` is stuck (ms). */
export const START_TIMEOUT_MS = 1000;
/**
 * The second chance's time to start (ms): shorter, so that a stuck voice is handed over within
 * 2 s of the first `speak()` (1000 + 800 ms, leaving 200 ms for the page's 20 ms clock to run
 * late on a busy phone: measured 1.93 s with 900 ms here on a loaded machine).
 */
export const RETRY_START_TIMEOUT_MS = 800;

/**
 * The longest an utterance of `text` may take after its start before the voice counts as stuck
 * (ms): generous for a slow voice (100 ms a character, twice a real voice's) plus 3 s.
 * @param {string} text
 */
export function maxSpeakMs(text) {
  return 3000 + 100 * text.length;
}

/** `error` values of an utterance that mean "cut off on purpose", not "speech is broken". */
const CUT_OFF = new Set(['interrupted', 'canceled']);

export class VoiceChannel {
  /**
   * @param {{synth?: SpeechSynthesis, Utterance?: typeof SpeechSynthesisUtterance,
   *          lang?: string, rate?: number,
   *          onFailure?: (reason: string, unsaid: import('./speech-queue.js').SpeechItem[]) => void,
   *          now?: () => number}} [options]
   */
  constructor({
    synth = globalThis.speechSynthesis,
    Utterance = globalThis.SpeechSynthesisUtterance,
    lang = 'en-GB',
    rate = 1,
    onFailure = () => {},
    now = () => performance.now(),
  } = {}) {
    this.synth = synth;
    this.Utterance = Utterance;
    this.lang = lang;
    this.rate = rate;
    /** The name of the voice to use (`getVoices()`); empty or not found: the browser's default. */
    this.voiceName = '';
    this.onFailure = onFailure;
    this.now = now;
    this.queue = new SpeechQueue();
    this.failed = !this.available;
    /** The utterance being spoken: kept referenced so no browser collects it before `end`. */
    this.utterance = null;
    /** The current utterance's item, when it was handed over and when it started (ms, or null). */
    this.spoken = null;
    /** When the oldest `speak()` not yet followed by any `start` was made (ms), or null. */
    this.unstartedSinceMs = null;
    /** Whether the second chance (cancel and speak again) has been used since the last `end`. */
    this.retried = false;
  }

  /** True when this browser can speak at all. */
  get available() {
    return Boolean(this.synth && this.Utterance);
  }

  /** Offers an item (see `SpeechQueue.offer`). */
  say(item) {
    this.apply(this.queue.offer(item, this.now()));
  }

  /** Cancels what is being said and everything waiting. */
  hush() {
    this.apply(this.queue.hush());
    this.unstartedSinceMs = null;
  }

  /** Call often (every ~20 ms): notices a stuck voice (cases 2 and 3). */
  tick() {
    const spoken = this.spoken;
    if (!spoken || this.failed) return;
    const nowMs = this.now();
    const stuck =
      spoken.startedMs === null
        ? nowMs - (this.unstartedSinceMs ?? spoken.atMs) > (this.retried ? RETRY_START_TIMEOUT_MS : START_TIMEOUT_MS) && 'no start'
        : nowMs - spoken.startedMs > maxSpeakMs(spoken.item.text) && 'no end';
    if (!stuck) return;
    if (this.retried) {
      this.fail(`the voice is stuck (${stuck}, twice)`, spoken.item);
      return;
    }
    this.retried = true;
    this.unstartedSinceMs = nowMs;
    this.utterance = null;
    this.synth.cancel();
    this.speak(spoken.item);
  }

  /** Carries out the queue's actions. */
  apply(actions) {
    for (const action of actions) {
      if (!this.available || this.failed) return;
      if (action.type === 'cancel') {
        this.utterance = null;
        this.spoken = null;
        this.synth.cancel();
      } else {
        this.speak(action.item);
      }
    }
  }

  /**
   * The voice failed while saying `item`: it and everything waiting are handed to
   * `onFailure(reason, unsaid)`, so the page can deliver them another way.
   */
  fail(reason, item) {
    this.failed = true;
    const unsaid = [item, ...this.queue.waiting.map((w) => w.item)];
    this.queue.hush();
    this.utterance = null;
    this.spoken = null;
    try {
      this.synth.cancel();
    } catch {
      // A broken voice may throw here too: it is given up on anyway.
    }
    this.onFailure(reason, unsaid);
  }

  /** Hands one item to the browser and listens for its start and end. */
  speak(item) {
    const utterance = new this.Utterance(item.text);
    utterance.lang = item.lang ?? this.lang;
    utterance.rate = this.rate;
    const voice = this.voiceName ? this.synth.getVoices?.().find((v) => v.name === this.voiceName) : null;
    if (voice) utterance.voice = voice;
    const spoken = { item, atMs: this.now(), startedMs: null };
    // Events of an utterance that is no longer the current one (cut off, retried) are ignored.
    const mine = () => this.utterance === utterance;
    utterance.addEventListener('start', () => {
      if (!mine()) return;
      spoken.startedMs = this.now();
      this.unstartedSinceMs = null;
    });
    const done = () => {
      if (!mine()) return;
      this.utterance = null;
      this.spoken = null;
      this.retried = false;
      this.apply(this.queue.finished(item, this.now()));
    };
    utterance.addEventListener('end', done);
    utterance.addEventListener('error', (event) => {
      if (!mine()) return;
      if (CUT_OFF.has(event.error)) done();
      else this.fail(event.error ?? 'unknown', item);
    });
    this.utterance = utterance;
    this.spoken = spoken;
    this.unstartedSinceMs ??= spoken.atMs;
    this.synth.speak(utterance);
  }
}

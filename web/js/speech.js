/**
 * Speech: what the user hears is the product, and one voice at a time is the rule.
 *
 * `SpeechQueue` decides what to say and when, without a browser (it is told the time and
 * returns actions; tested in Node). `VoiceChannel` carries those actions out with
 * `speechSynthesis`, one utterance at a time (the browser's own queue is never used, so a more
 * urgent phrase can always cut in).
 *
 * Rules of the queue:
 * 1. Priorities (`PRIORITY`): a more urgent item cancels a less urgent one being spoken; a
 *    warning the core marks `interrupt` (something got closer) cancels one of equal priority.
 *    A message being said is cut off only by news: not by a warning that repeats the last one
 *    (the same words, after the repeat interval), and, once it has been cut off and resumed,
 *    only by a close warning.
 * 2. Only the newest warning is worth saying: a warning replaces any warning still waiting,
 *    and a warning that waited longer than `STALE_WARNING_MS` is dropped (the core will say the
 *    current one again). Likewise a user request replaces an earlier one still waiting.
 * 3. An identical warning is not repeated within the repeat interval (`repeatMs`, the user's
 *    setting, 2–30 s) unless `force` (the user asked for it again).
 * 4. Messages (start, failures, notes) are never dropped: they wait their turn by priority, and
 *    one cut off by something more urgent is said again, whole, after it (rule 1 makes sure it
 *    gets through).
 * 5. A browser that loses an utterance's `end` event does not block the queue: an utterance
 *    is taken as finished after `maxSpeakMs(text)`.
 */

/** How urgent an item is; a higher number cuts in on a lower one. */
export const PRIORITY = Object.freeze({
  /** Page notes: "Running", "Sightline stopped", "Path clear". */
  info: 0,
  /** A warning within the warning distance. */
  warning: 1,
  /** What the user asked for: repeat-last, "what's ahead?". */
  asked: 2,
  /** Something failed: the camera, the engine, the sensors. */
  alert: 3,
  /** A warning within the close-warning distance. */
  close: 4,
});

/**
 * What an item is, for rules 2–4: `warning` (a core warning, or "path clear"), `message`
 * (page text that must be heard), `asked` (the user's request).
 * @typedef {'warning'|'message'|'asked'} ItemKind
 */

/**
 * One thing to say.
 * @typedef {object} SpeechItem
 * @property {string} text
 * @property {number} priority one of `PRIORITY`
 * @property {ItemKind} kind
 * @property {boolean} [interrupt] the core's "closer than the last warning" flag
 * @property {boolean} [force] bypasses the repeat interval (user-asked repeats)
 * @property {string} [lang] its language (BCP 47) when not the channel's
 */

/** @typedef {{type: 'speak', item: SpeechItem} | {type: 'cancel'}} SpeechAction */

/** A warning that waited longer than this (ms) is no longer about where the obstacle is. */
export const STALE_WARNING_MS = 2500;
/**
 * Slack on the repeat interval (ms): the core repeats a warning after exactly the interval of
 * frame time, and reports arrive with a few tens of ms of jitter; the page must not drop it.
 */
export const REPEAT_SLACK_MS = 300;
/** The repeat interval's default and the user's range (ms). */
export const REPEAT_DEFAULT_MS = 4000;

/**
 * The longest an utterance of `text` may take before it counts as finished (ms): generous
 * for a slow voice (100 ms a character) plus start-up.
 * @param {string} text
 */
export function maxSpeakMs(text) {
  return 3000 + 100 * text.length;
}

/**
 * Rule 1: whether `item` cuts off what is being said.
 * @param {SpeechItem} item
 * @param {{item: SpeechItem, resumed: boolean}} current
 * @param {boolean} repeat `item` repeats the last warning
 */
function cutsIn(item, { item: said, resumed }, repeat) {
  if (said.kind === 'message' && (repeat || (resumed && item.priority < PRIORITY.close))) return false;
  return item.priority > said.priority || (Boolean(item.interrupt) && item.priority === said.priority);
}

/** The speech policy. Pure: every method is told the time (ms, any monotonic clock). */
export class SpeechQueue {
  /** @param {{repeatMs?: number}} [options] */
  constructor({ repeatMs = REPEAT_DEFAULT_MS } = {}) {
    this.repeatMs = repeatMs;
    /** The item being spoken: `{item, startedMs, resumed}`, or null. */
    this.current = null;
    /** Items waiting, `{item, offeredMs, resumed}`, most urgent first (first come first within a priority). */
    this.waiting = [];
    /** Warning text → when it was last accepted (ms), for rule 3. */
    this.lastWarned = new Map();
    /** The words of the last warning accepted, for rule 1's repeats. */
    this.lastWarningText = null;
  }

  /** The item being spoken, or null. */
  get speaking() {
    return this.current?.item ?? null;
  }

  /**
   * Offers an item at `nowMs`.
   * @param {SpeechItem} item
   * @param {number} nowMs
   * @returns {SpeechAction[]} what to do now
   */
  offer(item, nowMs) {
    // 1. Rule 3: an identical warning within the repeat interval is dropped.
    let repeat = false;
    if (item.kind === 'warning' && !item.force) {
      const last = this.lastWarned.get(item.text);
      if (last !== undefined && nowMs - last < this.repeatMs - REPEAT_SLACK_MS) return [];
      this.lastWarned.set(item.text, nowMs);
      this.forgetOldWarnings(nowMs);
      repeat = item.text === this.lastWarningText;
      this.lastWarningText = item.text;
    }
    // 2. Rule 2: a warning or request replaces one of its kind still waiting.
    if (item.kind !== 'message') this.waiting = this.waiting.filter((w) => w.item.kind !== item.kind);
    this.enqueue({ item, offeredMs: nowMs, resumed: false }, (w) => w.item.priority < item.priority);
    // 3. Rule 1: cut in on something less urgent.
    const current = this.current;
    if (!current || !cutsIn(item, current, repeat)) return this.next(nowMs);
    this.current = null;
    // Rule 4: a message cut off is said again, first among its priority.
    if (current.item.kind === 'message') {
      this.enqueue({ item: current.item, offeredMs: nowMs, resumed: true }, (w) => w.item.priority <= current.item.priority);
    }
    return [{ type: 'cancel' }, ...this.next(nowMs)];
  }

  /**
   * The browser finished (or failed) speaking `item`. Events of items no longer current
   * (cancelled ones) are ignored.
   * @returns {SpeechAction[]}
   */
  finished(item, nowMs) {
    if (!this.current || this.current.item !== item) return [];
    this.current = null;
    return this.next(nowMs);
  }

  /**
   * Rule 5: lets an utterance whose `end` never came count as finished.
   * @returns {SpeechAction[]}
   */
  tick(nowMs) {
    const current = this.current;
    if (current && nowMs - current.startedMs > maxSpeakMs(current.item.text)) return this.finished(current.item, nowMs);
    return [];
  }

  /**
   * Stops everything: what is being said and everything waiting (stop-all audio, Stop).
   * @returns {SpeechAction[]}
   */
  hush() {
    const actions = this.current ? [{ type: 'cancel' }] : [];
    this.current = null;
    this.waiting = [];
    return actions;
  }

  /** Inserts a waiting entry before the first one `before` picks (else last). */
  enqueue(entry, before) {
    const at = this.waiting.findIndex(before);
    this.waiting.splice(at < 0 ? this.waiting.length : at, 0, entry);
  }

  /** Starts the next item that is still worth saying, if nothing is being said. */
  next(nowMs) {
    if (this.current) return [];
    while (this.waiting.length) {
      const { item, offeredMs, resumed } = this.waiting.shift();
      if (item.kind === 'warning' && nowMs - offeredMs > STALE_WARNING_MS) continue;
      this.current = { item, startedMs: nowMs, resumed };
      return [{ type: 'speak', item }];
    }
    return [];
  }

  /** Keeps the repeat memory small: entries older than the interval no longer matter. */
  forgetOldWarnings(nowMs) {
    for (const [text, t] of this.lastWarned) {
      if (nowMs - t >= this.repeatMs) this.lastWarned.delete(text);
    }
  }
}

/** `error` values of an utterance that mean "cut off on purpose", not "speech is broken". */
const CUT_OFF = new Set(['interrupted', 'canceled']);

/**
 * The app's own voice: carries out a `SpeechQueue`'s actions with `speechSynthesis`.
 * An utterance error other than being cut off (`synthesis-failed`, `synthesis-unavailable`,
 * `audio-hardware`, `not-allowed`, …) means the voice cannot be relied on: `onFailure` is
 * called once, with what was left unsaid, and the page falls back to another channel.
 */
export class VoiceChannel {
  /**
   * @param {{synth?: SpeechSynthesis, Utterance?: typeof SpeechSynthesisUtterance,
   *          lang?: string, rate?: number, repeatMs?: number,
   *          onFailure?: (reason: string, unsaid: SpeechItem[]) => void,
   *          now?: () => number}} [options]
   */
  constructor({
    synth = globalThis.speechSynthesis,
    Utterance = globalThis.SpeechSynthesisUtterance,
    lang = 'en-GB',
    rate = 1.1,
    repeatMs = REPEAT_DEFAULT_MS,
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
    this.queue = new SpeechQueue({ repeatMs });
    this.failed = !this.available;
    /** The utterance being spoken: kept referenced so no browser collects it before `end`. */
    this.utterance = null;
  }

  /** True when this browser can speak at all. */
  get available() {
    return Boolean(this.synth && this.Utterance);
  }

  /** Sets the repeat interval (ms). */
  set repeatMs(ms) {
    this.queue.repeatMs = ms;
  }

  /** Offers an item (see `SpeechQueue.offer`). */
  say(item) {
    this.apply(this.queue.offer(item, this.now()));
  }

  /** Cancels what is being said and everything waiting. */
  hush() {
    this.apply(this.queue.hush());
  }

  /** Call now and then (every ~100 ms): recovers from lost `end` events. */
  tick() {
    this.apply(this.queue.tick(this.now()));
  }

  /** Carries out the queue's actions. */
  apply(actions) {
    for (const action of actions) {
      if (!this.available) return;
      if (action.type === 'cancel') {
        this.utterance = null;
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
    this.onFailure(reason, unsaid);
  }

  /** Hands one item to the browser and listens for its end. */
  speak(item) {
    const utterance = new this.Utterance(item.text);
    utterance.lang = item.lang ?? this.lang;
    utterance.rate = this.rate;
    const voice = this.voiceName ? this.synth.getVoices?.().find((v) => v.name === this.voiceName) : null;
    if (voice) utterance.voice = voice;
    const done = () => {
      if (this.utterance === utterance) this.utterance = null;
      this.apply(this.queue.finished(item, this.now()));
    };
    utterance.addEventListener('end', done);
    utterance.addEventListener('error', (event) => {
      if (CUT_OFF.has(event.error) || this.failed) done();
      else this.fail(event.error ?? 'unknown', item);
    });
    this.utterance = utterance;
    this.synth.speak(utterance);
  }
}

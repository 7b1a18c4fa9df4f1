/**
 * What to say and when, without a browser: `SpeechQueue` is told the time and returns actions
 * (tested in Node). `voice.js` carries them out with `speechSynthesis`, `live.js` with the
 * screen reader's live regions. One voice at a time is the rule: the browser's own queue is
 * never used, so a more urgent phrase can always cut in.
 *
 * Rules of the queue:
 * 1. Priorities (`PRIORITY`): obstacles outrank advice, and only failures outrank obstacles.
 *    A more urgent item cuts off a less urgent one being said; a warning the core marks
 *    `interrupt` (something got closer, or a new obstacle in the path) cuts off one of equal
 *    priority. The one exception: a warning the core marks `repeat` (the same words as the
 *    warning before it, after the repeat interval) is no news and waits for a message being said.
 * 2. Only the newest warning is worth saying: a warning replaces any warning still waiting
 *    ("path clear" never replaces a real one), and a warning that waited longer than
 *    `STALE_WARNING_MS` is dropped (the core will say the current one again). Likewise a user
 *    request replaces an earlier one still waiting.
 * 3. Messages (start, failures, notes) are never dropped: they wait their turn by priority, and
 *    one cut off by something more urgent is said again, whole, after it.
 *
 * When a warning is said again, and whether the same words are, is the core's warning policy
 * (`src/warn.rs`), not the queue's: it says each warning it is offered.
 */

/** How urgent an item is; a higher number cuts in on a lower one. */
export const PRIORITY = Object.freeze({
  /** Page notes and advice: "Running", "Sightline stopped", "Path clear", the default camera. */
  info: 0,
  /** The walk's own state: the camera or the sensors working again, the screen may lock. */
  notice: 1,
  /** What the user asked for: repeat-last, "what's ahead?". */
  asked: 1,
  /** A warning within the warning distance. */
  warning: 2,
  /** A warning within the close-warning distance. */
  close: 3,
  /** Something failed: the camera, the engine, the sensors, the voice. */
  alert: 4,
});

/**
 * What an item is, for rules 2 and 3: `warning` (a core warning, or "path clear"), `message`
 * (page text that must be heard), `asked` (the user's request).
 * @typedef {'warning'|'message'|'asked'} ItemKind
 */

/**
 * One thing to say.
 * @typedef {object} SpeechItem
 * @property {string} text
 * @property {number} priority one of `PRIORITY`
 * @property {ItemKind} kind
 * @property {boolean} [interrupt] the core's "cut off what is being said" flag
 * @property {boolean} [repeat] the core's "the words of the warning before" flag (no news)
 * @property {string} [lang] its language (BCP 47) when not the channel's
 * @property {boolean} [notice] a page message said in every channel (`feedback.js`)
 */

/** @typedef {{type: 'speak', item: SpeechItem} | {type: 'cancel'}} SpeechAction */

/** A warning that waited longer than this (ms) is no longer about where the obstacle is. */
export const STALE_WARNING_MS = 2500;

/**
 * Rule 1: whether `item` cuts off `said`, the item being said.
 * @param {SpeechItem} item
 * @param {SpeechItem} said
 */
function cutsIn(item, said) {
  if (item.repeat && said.kind === 'message') return false;
  return item.priority > said.priority || (Boolean(item.interrupt) && item.priority === said.priority);
}

/** Rule 2: whether a waiting `entry` is replaced by the newer `item` of its kind. */
function replaces(item, { item: waiting }) {
  if (item.kind === 'message' || waiting.kind !== item.kind) return false;
  return !(item.priority < PRIORITY.warning && waiting.priority >= PRIORITY.warning);
}

/** The speech policy. Pure: every method is told the time (ms, any monotonic clock). */
export class SpeechQueue {
  constructor() {
    /** The item being spoken: `{item, startedMs}`, or null. */
    this.current = null;
    /** Items waiting, `{item, offeredMs}`, most urgent first (first come first within a priority). */
    this.waiting = [];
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
    // 1. Rule 2: a warning or request replaces one of its kind still waiting.
    this.waiting = this.waiting.filter((w) => !replaces(item, w));
    this.enqueue({ item, offeredMs: nowMs }, (w) => w.item.priority < item.priority);
    // 2. Rule 1: cut in on something less urgent.
    const current = this.current;
    if (!current || !cutsIn(item, current.item)) return this.next(nowMs);
    this.current = null;
    // Rule 3: a message cut off is said again, first among its priority.
    if (current.item.kind === 'message') {
      this.enqueue({ item: current.item, offeredMs: nowMs }, (w) => w.item.priority <= current.item.priority);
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
      const { item, offeredMs } = this.waiting.shift();
      if (item.kind === 'warning' && nowMs - offeredMs > STALE_WARNING_MS) continue;
      this.current = { item, startedMs: nowMs };
      return [{ type: 'speak', item }];
    }
    return [];
  }
}

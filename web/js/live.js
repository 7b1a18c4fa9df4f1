/**
 * The screen reader's channel: for VoiceOver and TalkBack users, what Sightline would say is
 * written into `aria-live` regions and their screen reader says it, in its own voice and at
 * its own rate; the app's voice stays silent, so two voices never talk over each other.
 *
 * Close warnings and failures go to the assertive region (the screen reader cuts in), the rest
 * to the polite one. Each text is a new line added to its region (a log: `aria-relevant`
 * additions), so texts written in quick succession are each announced rather than the last one
 * replacing the others, and a repeated text is announced again; only the last `LIVE_KEEP` lines
 * are kept. The same `SpeechQueue` rules decide what is written and in which order; as the page
 * cannot know when a screen reader has finished, each item counts as said once written.
 */
import { SpeechQueue, PRIORITY } from './speech-queue.js';

/** Lines kept in each region. */
export const LIVE_KEEP = 3;

export class LiveRegionChannel {
  /**
   * @param {{polite: HTMLElement, assertive: HTMLElement, now?: () => number}} options
   */
  constructor({ polite, assertive, now = () => performance.now() }) {
    this.polite = polite;
    this.assertive = assertive;
    this.now = now;
    this.queue = new SpeechQueue();
  }

  /**
   * Writes `item` for the screen reader, unless the queue's rules drop it (stale).
   * @param {import('./speech-queue.js').SpeechItem} item
   */
  say(item) {
    const nowMs = this.now();
    let actions = this.queue.offer(item, nowMs);
    while (actions.length) {
      const next = [];
      for (const action of actions) {
        if (action.type !== 'speak') continue;
        this.write(action.item);
        next.push(...this.queue.finished(action.item, nowMs));
      }
      actions = next;
    }
  }

  /** Forgets what was waiting (stop-all audio); a screen reader's own speech is its user's. */
  hush() {
    this.queue.hush();
  }

  /** Adds the text as a line of the region for its priority. */
  write(item) {
    const region = item.priority >= PRIORITY.close ? this.assertive : this.polite;
    const line = region.ownerDocument.createElement('p');
    line.textContent = item.text;
    // The screen reader reads it in its language (a German warning in a German voice).
    if (item.lang) line.lang = item.lang;
    region.append(line);
    while (region.childElementCount > LIVE_KEEP) region.firstElementChild.remove();
  }
}

/**
 * Speech: what the user hears is the product. Speaks through `speechSynthesis`; a warning
 * marked `interrupt` (something got closer) cancels what is being said first. Every phrase
 * is also passed to `onSpoken` so the page's live region shows it.
 */
export class Speaker {
  /**
   * @param {{synth?: SpeechSynthesis, Utterance?: typeof SpeechSynthesisUtterance,
   *          onSpoken?: (text: string) => void, lang?: string}} [options]
   */
  constructor({ synth = globalThis.speechSynthesis, Utterance = globalThis.SpeechSynthesisUtterance, onSpoken = () => {}, lang = 'en-GB' } = {}) {
    this.synth = synth;
    this.Utterance = Utterance;
    this.onSpoken = onSpoken;
    this.lang = lang;
    /** Utterances in flight: kept referenced so no browser collects them before `end`. */
    this.pending = new Set();
  }

  /** True when this browser can speak at all. */
  get available() {
    return Boolean(this.synth && this.Utterance);
  }

  /**
   * Speaks `text`. With `interrupt`, cancels current and queued speech first.
   * @param {string} text
   * @param {{interrupt?: boolean, rate?: number}} [options]
   */
  say(text, { interrupt = false, rate = 1.1 } = {}) {
    this.onSpoken(text);
    if (!this.available) return;
    if (interrupt) {
      this.synth.cancel();
      this.pending.clear();
    }
    const utterance = new this.Utterance(text);
    utterance.lang = this.lang;
    utterance.rate = rate;
    const done = () => this.pending.delete(utterance);
    utterance.addEventListener('end', done);
    utterance.addEventListener('error', done);
    this.pending.add(utterance);
    this.synth.speak(utterance);
  }

  /**
   * Speaks a report's warning, if it has one.
   * @param {{warning: {phrase: string, interrupt: boolean}|null}} report
   * @returns {boolean} whether something was said
   */
  sayWarning(report) {
    const warning = report?.warning;
    if (!warning?.phrase) return false;
    this.say(warning.phrase, { interrupt: Boolean(warning.interrupt) });
    return true;
  }

  /** Unlocks speech on browsers that need a first utterance inside a tap (iOS). */
  unlock(text) {
    this.say(text, { interrupt: true });
  }
}

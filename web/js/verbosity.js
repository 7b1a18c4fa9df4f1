/**
 * How much a warning says (the `verbosity` setting). The core words every warning as
 * "Label, distance, direction" in the user's language (`phrase.rs`); the core has no distance
 * bands, so they are chosen here, from the warning's urgency:
 *
 * | verbosity | says |
 * |---|---|
 * | `numbers` | the core's phrase: "Obstacle, about 2 and a half metres, ahead" |
 * | `bands` | "Obstacle, near, ahead" within the warning distance, "Obstacle, very close, ahead" within the close distance |
 * | `tones` | nothing: the distance pulses carry it |
 */

/** The band words per language (the core's locale tags) and urgency. */
const BANDS = Object.freeze({
  en: { warning: 'near', close: 'very close' },
  de: { warning: 'nah', close: 'sehr nah' },
});

/**
 * The words to say for a warning, or null when nothing is said.
 * @param {{phrase: string, urgency: 'warning'|'close'}} warning the core's warning
 * @param {'numbers'|'bands'|'tones'} verbosity
 * @param {string} [language] the core's locale tag
 * @returns {string|null}
 */
export function warningText(warning, verbosity, language = 'en') {
  if (verbosity === 'tones') return null;
  if (verbosity !== 'bands') return warning.phrase;
  const parts = warning.phrase.split(', ');
  if (parts.length !== 3) return warning.phrase; // not the core's shape: say it as it is
  const words = BANDS[language] ?? BANDS.en;
  parts[1] = warning.urgency === 'close' ? words.close : words.warning;
  return parts.join(', ');
}

/** The speech language of warnings in a core locale (the page's own messages are English). */
export function speechLang(language) {
  return language === 'de' ? 'de-DE' : 'en-GB';
}

/**
 * How much a warning says (the `verbosity` setting). The core words every warning as
 * "Label, distance, direction" in the user's language (`phrase.rs`), and once more with the
 * distance band in place of the number (`band_phrase`, from the warning's urgency):
 *
 * | verbosity | says |
 * |---|---|
 * | `numbers` | the core's phrase: "Obstacle, about 2 and a half metres, ahead" |
 * | `bands` | "Obstacle, near, ahead" within the warning distance, "Obstacle, very close, ahead" within the close distance |
 * | `tones` | nothing: the distance pulses carry it |
 */

/**
 * The words to say for a warning, or null when nothing is said.
 * @param {{phrase: string, band_phrase?: string}} warning the core's warning
 * @param {'numbers'|'bands'|'tones'} verbosity
 * @returns {string|null}
 */
export function warningText(warning, verbosity) {
  if (verbosity === 'tones') return null;
  return verbosity === 'bands' ? (warning.band_phrase ?? warning.phrase) : warning.phrase;
}

/** The speech language of the page's words and warnings in a core locale. */
export function speechLang(language) {
  return language === 'de' ? 'de-DE' : 'en-GB';
}

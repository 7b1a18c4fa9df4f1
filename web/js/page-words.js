/**
 * The page's own labels in the user's language (the core's label table, `src/messages/labels.rs`):
 * each element with `data-say="key"` gets that text, its `{range}` filled with the range of the
 * setting named by `data-say-range`; each `data-say-label="key"` gets it as its `aria-label`;
 * the document gets the language as its `lang`. The English in `index.html` is what shows
 * before this runs. A button whose label changes (Start and Stop) is given its key with
 * `setLabel`, so that a change of language keeps it.
 */
import { currentLanguage, rangeWords, say } from './words.js';
import { rangeOf } from './settings.js';

/** Puts the current language's labels in place under `root` (a `Document`). */
export function applyPageWords(root) {
  root.documentElement.lang = currentLanguage();
  for (const element of root.querySelectorAll('[data-say]')) {
    const range = element.dataset.sayRange;
    element.textContent = say(element.dataset.say, range ? { range: rangeWords(rangeOf(range)) } : undefined);
  }
  for (const element of root.querySelectorAll('[data-say-label]')) {
    element.setAttribute('aria-label', say(element.dataset.sayLabel));
  }
}

/** Labels `element` with the text of `key` now, and at every later `applyPageWords`. */
export function setLabel(element, key) {
  element.dataset.say = key;
  element.textContent = say(key);
}

/**
 * Controls that work without sight: big buttons (Start/Stop, Repeat, What's ahead?, Quiet)
 * and the same actions as single keys, for a keyboard or a switch. Keys act only when no
 * modifier is held and no form field has focus, so they never clash with typing or with the
 * browser's and the screen reader's own shortcuts; the buttons carry `aria-keyshortcuts`.
 * Nothing here moves focus.
 */

/** Key (`KeyboardEvent.key`, lower case) → action name. */
export const SHORTCUTS = Object.freeze({
  s: 'toggle',
  r: 'repeat',
  a: 'ahead',
  escape: 'hush',
  q: 'hush',
});

/**
 * The action for a key press, or null when the key is not ours or should be left alone.
 * @param {{key: string, ctrlKey?: boolean, altKey?: boolean, metaKey?: boolean, repeat?: boolean,
 *          defaultPrevented?: boolean, target?: {tagName?: string, isContentEditable?: boolean}}} event
 * @returns {string|null} one of the `SHORTCUTS` actions
 */
export function actionOfKey(event) {
  if (event.ctrlKey || event.altKey || event.metaKey || event.repeat || event.defaultPrevented) return null;
  const tag = event.target?.tagName;
  if (tag === 'INPUT' || tag === 'SELECT' || tag === 'TEXTAREA' || event.target?.isContentEditable) return null;
  return SHORTCUTS[event.key?.toLowerCase()] ?? null;
}

/**
 * Wires the buttons and the keys to `actions`.
 * @param {{start: HTMLElement, repeat: HTMLElement, ahead: HTMLElement, hush: HTMLElement}} buttons
 * @param {{toggle: () => void, repeat: () => void, ahead: () => void, hush: () => void}} actions
 */
export function bindControls(buttons, actions) {
  buttons.start.addEventListener('click', actions.toggle);
  buttons.repeat.addEventListener('click', actions.repeat);
  buttons.ahead.addEventListener('click', actions.ahead);
  buttons.hush.addEventListener('click', actions.hush);
  document.addEventListener('keydown', (event) => {
    const action = actionOfKey(event);
    if (!action) return;
    // Space and Enter on a focused button already click it; a letter on a button does not.
    event.preventDefault();
    actions[action]();
  });
}

/**
 * The words of the single-shot methods' answers (the AR anchor, the stereo pair): a distance
 * with its uncertainty, in the user's units (metres, feet or steps), rounded to a tenth.
 */

/** One foot (metres). */
const FOOT_M = 0.3048;

/**
 * "2.4 metres, give or take 10 centimetres"; "7.9 feet, give or take 4 inches";
 * "3.4 steps, give or take 0.1 steps".
 * @param {number} distance_m metres, finite and positive
 * @param {number} sigma_m one SD (metres)
 * @param {{units?: 'metres'|'feet'|'steps', step_m?: number}} [wording] the user's units and step length (metres)
 */
export function distanceWords(distance_m, sigma_m, { units = 'metres', step_m = 0.7 } = {}) {
  const say = (metres, small) => amount(metres, { units, step_m, small });
  return `${say(distance_m, false)}, give or take ${say(Math.max(sigma_m, 0.01), true)}`;
}

/**
 * A length in words: in metres, centimetres under a metre; in feet, inches under a foot when
 * `small`; in steps, tenths of steps. Otherwise to one decimal.
 * @param {number} metres
 * @param {{units?: 'metres'|'feet'|'steps', step_m?: number, small?: boolean}} [wording]
 */
export function amount(metres, { units = 'metres', step_m = 0.7, small = true } = {}) {
  if (units === 'feet') {
    const feet = metres / FOOT_M;
    if (small && feet < 1) return counted(Math.max(1, Math.round(feet * 12)), 'inch', 'inches');
    return counted(Math.round(feet * 10) / 10, 'foot', 'feet');
  }
  if (units === 'steps') return counted(Math.max(0.1, Math.round((metres / step_m) * 10) / 10), 'step', 'steps');
  if (metres < 1) return counted(Math.max(1, Math.round(metres * 100)), 'centimetre', 'centimetres');
  return counted(Math.round(metres * 10) / 10, 'metre', 'metres');
}

/** "1 metre", "2.5 metres". */
const counted = (n, one, many) => `${n} ${n === 1 ? one : many}`;

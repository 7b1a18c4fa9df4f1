/**
 * The words of the single-shot methods' answers (the AR anchor, the stereo pair): a distance
 * with its uncertainty, rounded to what the uncertainty allows.
 */

/**
 * "2.4 metres, give or take 10 centimetres"; under a metre in centimetres.
 * @param {number} distance_m metres, finite and positive
 * @param {number} sigma_m one SD (metres)
 */
export function distanceWords(distance_m, sigma_m) {
  return `${amount(distance_m)}, give or take ${amount(Math.max(sigma_m, 0.01))}`;
}

/**
 * A length in words: centimetres under a metre, else metres to one decimal.
 * @param {number} metres
 */
export function amount(metres) {
  if (metres < 1) {
    const cm = Math.max(1, Math.round(metres * 100));
    return `${cm} ${cm === 1 ? 'centimetre' : 'centimetres'}`;
  }
  const m = Math.round(metres * 10) / 10;
  return `${m} ${m === 1 ? 'metre' : 'metres'}`;
}

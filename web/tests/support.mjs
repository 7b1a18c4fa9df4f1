/** Helpers the page's unit tests share: a seeded PRNG and an in-memory `Storage`. */

/**
 * A small seeded PRNG (mulberry32): the random tests are replayed exactly from their seed.
 * @param {number} seed
 * @returns {() => number} uniform in [0, 1)
 */
export function random(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** A `Storage` over a plain object (`items`). */
export function memoryStorage(items = {}) {
  return {
    items,
    getItem: (key) => (key in items ? items[key] : null),
    setItem: (key, value) => (items[key] = String(value)),
    removeItem: (key) => delete items[key],
  };
}

/**
 * The wording settings, through the real page and the core's phrase tables: clock-face
 * directions, feet, spoken rounding ("about 2 and a half metres") and a phrase per obstacle
 * for "what's ahead?".
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  setUp, launch, spiedContext, openPage, spoken, reports, live, holdOrientation, waitFor, writeClip, boxAt, parseWarning,
} from './helpers.mjs';
import { MESSAGES } from '../../web/js/messages.js';

const CAMERA = { height_m: 1.4, pitch_deg: 35, hfov_deg: 65 };

const env = setUp({ browser: false });

/** Plays a still `scene` with the camera held still; returns what was said, the reports and
 * the live regions' lines (after `until(said)` holds: by default, a warning was said). */
async function listen(name, scene, query, until = (said) => said.some((t) => parseWarning(t))) {
  const { path } = writeClip(name, () => scene);
  const browser = await launch({ clip: path });
  try {
    const context = await spiedContext(browser, { serviceWorkers: 'block' });
    const { page } = await openPage(context, `${env.server.url}?height=${CAMERA.height_m}&hfov=${CAMERA.hfov_deg}&warn=5&${query}`);
    const release = await holdOrientation(page, { beta: 90 - CAMERA.pitch_deg });
    await page.click('#start');
    await waitFor(async () => until(await spoken(page), await live(page)), 10000);
    const said = await spoken(page);
    const all = await reports(page);
    const lines = (await live(page)).map((l) => l.text);
    await release();
    for (const text of said) console.log(`[${name}] spoken: "${text}"`);
    for (const text of lines) console.log(`[${name}] live region: "${text}"`);
    return { said, all, lines };
  } finally {
    await browser.close();
  }
}

test("clock-face directions: a box 3 m away, 20° left, is at 11 o'clock", async () => {
  const { said } = await listen('wording-clock', { camera: CAMERA, box: boxAt(3, -20), wall_y_m: 10 }, 'directions=clock');
  assert.ok(said.some((t) => /^Obstacle, .*, 11 o'clock$/.test(t)), JSON.stringify(said));
});

test('feet: a box 2 m ahead is said in feet (about 6 and a half)', async () => {
  const { said } = await listen('wording-feet', { camera: CAMERA, box: boxAt(2, 0), wall_y_m: 10 }, 'units=feet');
  assert.ok(said.some((t) => /^Obstacle, about (6 and a half|7) feet, ahead$/.test(t)), JSON.stringify(said));
});

test('spoken rounding and a phrase per obstacle: 2.5 m is "about 2 and a half metres"', async () => {
  const { said, all } = await listen('wording-rounding', { camera: CAMERA, box: boxAt(2.5, 0), wall_y_m: 10 }, '');
  assert.ok(said.includes('Obstacle, about 2 and a half metres, ahead'), JSON.stringify(said));
  const described = all.find((r) => r.obstacles.length);
  assert.equal(typeof described?.obstacles[0].phrase, 'string', "each obstacle carries its phrase, for \"what's ahead?\"");
});

/** A German warning: "Hindernis, etwa 3 Meter, geradeaus" (or a class's German name). */
const GERMAN_WARNING = /^[A-ZÄÖÜ][\wäöüß]*, (etwa|unter) [\d,]+ (Meter|Fuß|Schritte?), (links|geradeaus|rechts|auf \d+ Uhr)$/;

/** Whether `text` is one of the page's German messages or a German warning. */
const german = (text) => Object.values(MESSAGES.de).includes(text) || GERMAN_WARNING.test(text);

test('?language=de: everything heard, and everything the live regions get, is German', async () => {
  const scene = { camera: CAMERA, box: boxAt(3, 0), wall_y_m: 10 };
  const { said } = await listen('language-de-voice', scene, 'language=de');
  const { lines } = await listen('language-de-reader', scene, 'language=de&output=reader', (_, lines) => lines.some((l) => GERMAN_WARNING.test(l.text)));
  assert.ok(said.some((t) => GERMAN_WARNING.test(t)) && said.includes(MESSAGES.de.starting), JSON.stringify(said));
  assert.ok(lines.some((t) => GERMAN_WARNING.test(t)) && lines.includes(MESSAGES.de.running), JSON.stringify(lines));
  for (const text of [...said, ...lines]) assert.ok(german(text), `not German: "${text}"`);
});

/**
 * Whether `text` is made of German messages and labels only: each is cut out of it, the
 * longest first (a message's `{placeholders}` match the values filled in), and what is left
 * must be spaces and punctuation (the page joins messages: "Bereit. Tippen Sie auf Start.").
 */
function madeOfGerman(text) {
  const escape = (t) => t.replace(/[.*+?^$()|[\]\\]/g, '\\$&');
  const texts = [...new Set(Object.values(MESSAGES.de))].sort((a, b) => b.length - a.length);
  let rest = text;
  for (const t of texts) rest = rest.replace(new RegExp(escape(t).replace(/\\?\{\w+\\?\}/g, '.+?'), 'g'), ' ');
  return /^[\s.,:;()…–-]*$/.test(rest);
}

test('?language=de: everything on the screen is German: labels, buttons, choices, the state, the title', async () => {
  const browser = await launch();
  try {
    const context = await spiedContext(browser, { serviceWorkers: 'block' });
    const { page } = await openPage(context, `${env.server.url}?language=de`);
    const screen = await page.evaluate(() => {
      const texts = [];
      const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
      for (let node = walker.nextNode(); node; node = walker.nextNode()) {
        const parent = node.parentElement;
        // A language's own name ("English") says itself in its language; JavaScript is on.
        if (parent.closest('noscript, script, [lang]:not(html)') || !node.textContent.trim()) continue;
        texts.push(node.textContent.trim());
      }
      const labels = [...document.querySelectorAll('[aria-label]')].map((e) => e.getAttribute('aria-label'));
      return { texts, labels, title: document.title, lang: document.documentElement.lang };
    });
    assert.equal(screen.lang, 'de');
    assert.ok(screen.texts.includes(MESSAGES.de['ui.hint']) && screen.texts.includes(MESSAGES.de['ui.start']), JSON.stringify(screen.texts));
    const english = new Set(Object.entries(MESSAGES.en).filter(([key, t]) => MESSAGES.de[key] !== t).map(([, t]) => t));
    for (const text of [screen.title, ...screen.labels, ...screen.texts.filter((t) => t !== 'Sightline')]) {
      assert.ok(madeOfGerman(text) && !english.has(text), `not German: "${text}"`);
    }
    // The button's label follows a walk, in the same language.
    await page.click('#start');
    await page.waitForFunction((stop) => document.getElementById('start').textContent === stop, MESSAGES.de['ui.stop']);
  } finally {
    await browser.close();
  }
});

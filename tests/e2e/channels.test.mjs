/**
 * One channel at a time, chosen on the first run or in Settings: the app's voice, the screen
 * reader (the `aria-live` regions; speechSynthesis is then never called) or tones and vibration
 * only. And the controls that work without sight: keys and big buttons for repeat, "what's
 * ahead?" and quiet, none of which moves focus. All on the bundled sample recording.
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { setUp, spiedContext, openPage, spoken, reports, tones, live, waitFor, parseWarning } from './helpers.mjs';

const env = setUp();

/** A fresh context (nothing stored) and its page at `query`. */
async function fresh(query, options) {
  const context = await spiedContext(env.browser, { serviceWorkers: 'block' });
  const { page, errors } = await openPage(context, `${env.server.url}${query}`, options);
  return { context, page, errors };
}

/** Prints what the user got in a run. */
async function print(name, page) {
  for (const text of await spoken(page)) console.log(`[${name}] spoken: "${text}"`);
  for (const { region, text } of await live(page)) console.log(`[${name}] ${region}: "${text}"`);
}

test('screen-reader channel: the live regions get every text, speechSynthesis is never called', async () => {
  const { context, page } = await fresh('?output=reader&source=sample');
  await page.click('#start');
  const warned = await waitFor(async () => (await live(page)).some((l) => parseWarning(l.text)), 20000);
  await page.waitForTimeout(3000);
  await print('reader', page);
  const written = await live(page);
  assert.ok(warned, 'warnings are written for the screen reader');
  assert.deepEqual(await spoken(page), [], 'the app voice never speaks');
  assert.deepEqual(written.slice(0, 2).map((l) => l.text), [
    'Starting Sightline.',
    'Playing the sample recording, as the link asks: its warnings are not about your surroundings.',
  ]);
  const warnings = written.filter((l) => parseWarning(l.text));
  const closeOnes = warnings.filter((l) => parseWarning(l.text).distance_m <= 1);
  assert.ok(closeOnes.every((l) => l.region === 'live-assertive'), 'close warnings are assertive');
  assert.ok(warnings.filter((l) => !closeOnes.includes(l)).every((l) => l.region === 'live-polite'), 'the others polite');
  assert.ok((await tones(page)).some((s) => s.kind === 'pulse' || s.kind === 'close'), 'tones with speech are on by default');
  await context.close();
});

test('tones channel: warnings are tones only; failures and answers are still spoken', async () => {
  const { context, page } = await fresh('?output=tones&source=sample');
  await page.click('#start');
  const pulsed = await waitFor(async () => (await tones(page)).some((s) => s.kind === 'pulse' || s.kind === 'close'), 20000);
  await page.keyboard.press('a');
  await page.waitForTimeout(2500);
  await print('tones', page);
  const said = await spoken(page);
  assert.ok(pulsed, 'pulses play');
  assert.ok(!said.some((t) => parseWarning(t)), 'no warning is spoken');
  assert.equal(said[0], 'Starting Sightline.', 'the answer to Start is spoken');
  assert.ok(said.length >= 2, `"what's ahead?" is answered aloud: ${JSON.stringify(said)}`);
  assert.deepEqual(await live(page), []);
  await context.close();
});

test('first run: the choice is explained, made with one button, remembered, and focus goes to Start', async () => {
  const { context, page } = await fresh('?source=sample', { firstRun: true });
  assert.equal(await page.isVisible('#first-run'), true, 'the first-run choice is shown');
  const described = await page.getAttribute('button[data-output="reader"]', 'aria-describedby');
  assert.match(await page.textContent(`#${described}`), /screen reader says the warnings/);
  await page.click('button[data-output="reader"]');
  assert.equal(await page.isVisible('#first-run'), false);
  assert.equal(await page.evaluate(() => document.activeElement.id), 'start', 'focus on Start: the chosen button is gone');
  assert.ok(await waitFor(async () => (await live(page)).some((l) => l.text === 'Warnings will go to your screen reader.'), 2000));
  assert.deepEqual(await spoken(page), []);
  await page.reload();
  await page.waitForFunction(() => /^(Ready|Bereit)\./.test(document.getElementById('state').textContent));
  assert.equal(await page.isVisible('#first-run'), false, 'remembered');
  assert.equal(await page.isChecked('input[name="output"][value="reader"]'), true, 'and shown in Settings');
  await context.close();
});

test('controls: keys and buttons for repeat, what is ahead and quiet; focus is never moved', async () => {
  const { context, page } = await fresh('?source=sample');
  for (const [id, keys] of [['start', 'S'], ['repeat', 'R'], ['ahead', 'A'], ['hush', 'Escape Q']]) {
    assert.equal(await page.getAttribute(`#${id}`, 'aria-keyshortcuts'), keys, id);
  }
  await page.focus('#ahead');
  await page.keyboard.press('s');
  assert.ok(await waitFor(async () => (await reports(page)).some((r) => r.obstacles.length), 20000), 'started by the key');
  assert.equal(await page.textContent('#start'), 'Stop');
  // What's ahead? (Enter on the focused button), answered in sentences: "Obstacle, 2 metres, ahead. …"
  const isAnswer = (t) =>
    t === 'Nothing detected in view.' ||
    t.split(/(?<=\.) /).every((sentence) => /^And \d+ more\.$/.test(sentence) || (sentence.endsWith('.') && parseWarning(sentence.slice(0, -1))));
  await page.keyboard.press('Enter');
  assert.ok(await waitFor(async () => (await spoken(page)).find(isAnswer), 4000, 100), `"what's ahead?" answered: ${JSON.stringify(await spoken(page))}`);
  // Repeat (the key): the last thing said, said again. Read and pressed in one go, so that no
  // warning comes in between.
  const last = await page.evaluate(() => {
    const text = document.getElementById('said').textContent;
    const before = window.__spoken.filter((s) => s.text === text).length;
    document.dispatchEvent(new KeyboardEvent('keydown', { key: 'r' }));
    return { text, before };
  });
  const count = async () => (await spoken(page)).filter((t) => t === last.text).length;
  assert.ok(await waitFor(async () => (await count()) > last.before, 8000, 100), `"${last.text}" repeated`);
  // Quiet (Escape) cuts off what is being said, and silences the distance pulses for a while.
  const quietAt = await page.evaluate(() => {
    document.dispatchEvent(new KeyboardEvent('keydown', { key: 'a' }));
    const cancels = window.__cancels;
    document.dispatchEvent(new KeyboardEvent('keydown', { key: 'Escape' }));
    return { cancels, at_ms: performance.now(), after: window.__cancels };
  });
  assert.ok(quietAt.after > quietAt.cancels, 'quiet cancels speech');
  await page.waitForTimeout(3000);
  const pulsesAfter = (await tones(page)).filter((s) => s.kind === 'pulse' && s.at_ms > quietAt.at_ms && s.at_ms < quietAt.at_ms + 3000);
  assert.deepEqual(pulsesAfter, [], 'no distance pulses during the quiet (the close tone may still sound)');
  await print('controls', page);
  assert.equal(await page.evaluate(() => document.activeElement.id), 'ahead', 'focus stayed where the user put it');
  await page.keyboard.press('s');
  assert.equal(await page.textContent('#start'), 'Start', 'stopped by the key');
  await context.close();
});

test('settings: changes are checked, saved, and the channel applies at once', async () => {
  const { context, page } = await fresh('?source=sample');
  await page.click('#settings summary');
  await page.fill('#set-repeat', '40');
  await page.dispatchEvent('#set-repeat', 'change');
  assert.match(await page.textContent('#settings-note'), /^Not saved: repeat/, 'out of range');
  await page.fill('#set-repeat', '10');
  await page.dispatchEvent('#set-repeat', 'change');
  assert.match(await page.textContent('#settings-note'), /^Saved/);
  await page.selectOption('#set-directions', 'clock');
  assert.match(await page.textContent('#settings-note'), /^Saved/);
  await page.check('input[name="output"][value="reader"]');
  assert.ok(await waitFor(async () => (await live(page)).some((l) => l.text === 'Warnings will go to your screen reader.'), 2000));
  const saved = await page.evaluate(() => JSON.parse(localStorage.getItem('sightline.settings')).values);
  assert.equal(saved.repeat, 10);
  assert.equal(saved.directions, 'clock');
  assert.equal(saved.output, 'reader');
  await page.click('#start');
  assert.ok(await waitFor(async () => (await live(page)).some((l) => l.text === 'Starting Sightline.'), 3000));
  const clock = await waitFor(async () => (await live(page)).find((l) => / o'clock$/.test(l.text)), 20000);
  assert.ok(clock, `warnings in clock hours: ${JSON.stringify(await live(page))}`);
  assert.deepEqual(await spoken(page), [], 'the voice is not used after switching');
  await context.close();
});

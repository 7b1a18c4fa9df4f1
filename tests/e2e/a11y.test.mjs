/** Accessibility: axe-core finds no violations on any screen; the controls are large touch targets. */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import AxeBuilder from '@axe-core/playwright';
import { setUp, spiedContext, openPage, reports, waitFor } from './helpers.mjs';

const env = setUp();

/** Runs axe and fails with every violation listed. */
async function assertNoViolations(page, where) {
  const { violations, passes } = await new AxeBuilder({ page }).analyze();
  const listed = violations.map((v) => `${v.id} (${v.impact}): ${v.help} — ${v.nodes.map((n) => n.target.join(' ')).join(', ')}`);
  console.log(`[a11y] ${where}: ${passes.length} rules pass, ${violations.length} violations`);
  assert.deepEqual(listed, [], `axe violations on the ${where}`);
}

test('the first-run, start, settings and running screens have no axe violations; the controls are big', async () => {
  const context = await spiedContext(env.browser, { serviceWorkers: 'block' });
  const { page } = await openPage(context, `${env.server.url}?source=sample`, { firstRun: true });
  assert.equal(await page.isVisible('#first-run'), true);
  await assertNoViolations(page, 'first-run screen');
  await page.click('button[data-output="voice"]');
  await assertNoViolations(page, 'start screen');
  // The button is labelled, and big; the other controls are large touch targets too.
  const box = await page.locator('#start').boundingBox();
  const viewport = page.viewportSize();
  assert.ok(box.height * box.width > 0.3 * viewport.height * viewport.width, 'Start fills much of the screen');
  for (const id of ['repeat', 'ahead', 'hush']) {
    const control = await page.locator(`#${id}`).boundingBox();
    assert.ok(control.height >= 64 && control.width >= 64, `${id}: ${control.width} × ${control.height} px`);
  }
  await page.click('#settings summary');
  await assertNoViolations(page, 'settings');
  await page.click('#settings summary');
  await page.click('#start');
  assert.ok(await waitFor(async () => (await reports(page)).length > 0, 15000), 'running');
  assert.equal(await page.textContent('#start'), 'Stop');
  await assertNoViolations(page, 'running screen');
  await context.close();
});

// Accessibility: axe-core (from node_modules, evaluated in the page: the CSP admits no
// injected script tag) on every view, with results showing.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { after, before, describe, it } from 'node:test';
import { foreignRequests, idle, startPage, stopPage } from './helpers.mjs';

const axeSource = readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');
let server, chrome, page, problems;

before(async () => ({ server, chrome, page, problems } = await startPage()));
after(() => stopPage({ server, chrome }));

async function axe(selector) {
  if (!(await page.evaluate(() => !!window.axe))) await page.evaluate(axeSource);
  const result = await page.evaluate((sel) => window.axe.run(sel, { resultTypes: ['violations'] }), selector);
  return result.violations
    .filter((v) => ['serious', 'critical'].includes(v.impact))
    .map(
      (v) =>
        `${v.id}: ${v.help} — ${v.nodes
          .map((n) => n.target.join(' '))
          .slice(0, 3)
          .join(', ')}`,
    );
}

describe('accessibility', () => {
  it('Profile view has no serious or critical axe violations', async () => {
    assert.deepEqual(await axe('body'), []);
  });

  it('Profile view with the optimized profile has no serious or critical axe violations', async () => {
    await page.check('#opt-on');
    await page.waitForFunction(() => document.querySelectorAll('#opt-list tbody tr').length > 0);
    await idle(page, '#opt-progress');
    assert.deepEqual(await axe('body'), []);
    await page.uncheck('#opt-on');
  });

  it('Calibrate view with a report has no serious or critical axe violations', async () => {
    await page.click('#tab-calibrate');
    await page.click('#cal-load-example');
    await page.waitForFunction(
      () => document.querySelector('#cal-progress').hidden && !document.querySelector('#cal-results').hidden,
      null,
      { timeout: 30000 },
    );
    assert.deepEqual(await axe('body'), []);
  });

  it('Check view with results, comparison and each reference kind has no serious or critical axe violations', async () => {
    await page.click('#tab-check');
    await page.click('#chk-example');
    await page.waitForFunction(
      () =>
        !document.querySelector('#chk-results').hidden &&
        !document.querySelector('#chk-compare').hidden &&
        document.querySelector('#chk-progress').hidden,
      null,
      { timeout: 60000 },
    );
    assert.deepEqual(await axe('body'), []);
    for (const ref of ['#chk-ref-typed', '#chk-ref-wmm']) {
      await page.check(ref);
      assert.deepEqual(await axe('#chk-view'), [], ref);
    }
    await page.check('#chk-ref-cal');
  });

  it('Accuracy view with Monte Carlo results has no serious or critical axe violations', async () => {
    await page.click('#tab-accuracy');
    await page.waitForSelector('#acc-chart-ratio .uplot');
    await page.fill('#acc-mc-runs', '50');
    await page.click('#acc-mc-run');
    await idle(page, '#acc-mc-progress');
    assert.deepEqual(await axe('body'), []);
  });

  it('requested nothing outside its own origin and logged no errors', async () => {
    assert.deepEqual(foreignRequests(chrome.requests, new URL(server.url).origin), []);
    assert.deepEqual(problems, []);
  });
});

// Accessibility: axe-core (vendored from node_modules, injected locally) on both views.
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { after, before, describe, it } from 'node:test';
import { browser, openPage, serve } from './helpers.mjs';

const axePath = createRequire(import.meta.url).resolve('axe-core/axe.min.js');
let server, chrome, page;

before(async () => {
  server = await serve();
  chrome = await browser();
  ({ page } = await openPage(chrome.context, server.url));
});
after(async () => {
  await chrome?.close();
  server?.close();
});

async function axe(selector) {
  await page.addScriptTag({ path: axePath });
  const result = await page.evaluate((sel) => window.axe.run(sel, { resultTypes: ['violations'] }), selector);
  return result.violations.filter((v) => ['serious', 'critical'].includes(v.impact))
    .map((v) => `${v.id}: ${v.help} — ${v.nodes.map((n) => n.target.join(' ')).slice(0, 3).join(', ')}`);
}

describe('accessibility', () => {
  it('Profile view has no serious or critical axe violations', async () => {
    assert.deepEqual(await axe('body'), []);
  });

  it('Calibrate view with a report has no serious or critical axe violations', async () => {
    await page.click('#tab-calibrate');
    await page.click('#load-example');
    await page.waitForFunction(() => document.querySelector('#progress').hidden && !document.querySelector('#calib-results').hidden, null, { timeout: 30000 });
    assert.deepEqual(await axe('body'), []);
  });
});

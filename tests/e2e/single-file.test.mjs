// dist/drillcal.html opened from file:// (no server): same table, plots, worker, no network.
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import { after, before, describe, it } from 'node:test';
import { pathToFileURL } from 'node:url';
import { browser, foreignRequests, canvasStats, DIST_HTML, enterDip, EXPECTED_73, FIXTURES, openPage, readProfile, screenshotPath } from './helpers.mjs';

let chrome, page, requests, problems;

before(async () => {
  assert.ok(existsSync(DIST_HTML), `${DIST_HTML} is missing: run node scripts/single-file.mjs`);
  chrome = await browser();
  ({ page, requests, problems } = await openPage(chrome.context, pathToFileURL(DIST_HTML).href));
});
after(async () => chrome?.close());

describe('single-file build from file://', () => {
  it('shows the dip-73 table and group maxima', async () => {
    const p = await readProfile(page);
    assert.equal(p.dip, 73);
    assert.deepEqual(p.common, EXPECTED_73.common);
    assert.deepEqual(p.maxima, EXPECTED_73.maxima);
    await enterDip(page, "61°50'");
    assert.deepEqual((await readProfile(page)).maxima, { scale: 5.9, misalignment: 11.8, bias: 3.0, alignment: 3.0 });
    await enterDip(page, '73');
    const stats = await canvasStats(page, '#view-profile');
    assert.equal(stats.length, 5);
    for (const s of stats) assert.ok(s.width > 200 && s.painted > 500 && s.colours > 5, JSON.stringify(s));
    await page.screenshot({ path: screenshotPath('single-file-profile'), fullPage: true });
  });

  it('calibrates in its worker (Load example and an uploaded file)', async () => {
    await page.click('#tab-calibrate');
    await page.click('#load-example');
    await page.waitForFunction(() => document.querySelector('#progress').hidden && !document.querySelector('#calib-results').hidden, null, { timeout: 30000 });
    assert.equal(await page.textContent('#calib-error'), '');
    assert.match(await page.textContent('#calib-source'), /12 rows with table angles; steps run sf za xa/);
    await page.fill('#c-g', '9.80665');
    await page.fill('#c-g-axes', '-Y+Z-X');
    await page.fill('#c-h-axes', '+X-Z+Y');
    await page.setInputFiles('#file', `${FIXTURES}/sap6-BB.csv`);
    await page.waitForFunction(() => document.querySelector('#calib-source').textContent.startsWith('sap6-BB.csv'), null, { timeout: 30000 });
    const stats = await canvasStats(page, '#view-calibrate');
    assert.equal(stats.length, 3);
    for (const s of stats) assert.ok(s.width > 200 && s.painted > 300 && s.colours > 5, JSON.stringify(s));
    await page.screenshot({ path: screenshotPath('single-file-calibrate'), fullPage: true });
  });

  it('made no network request and logged no errors', async () => {
    assert.deepEqual(foreignRequests(chrome.requests, 'file://'), []);
    assert.deepEqual(requests.filter((u) => u.startsWith('file://')), [pathToFileURL(DIST_HTML).href], 'one file, nothing beside it');
    assert.deepEqual(problems, []);
  });
});

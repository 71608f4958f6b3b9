// Accuracy view over http: dual versus common in both fairness modes, the ratio sweep, and
// the Monte Carlo check in the worker (progress, cancel).
import assert from 'node:assert/strict';
import { after, before, describe, it } from 'node:test';
import { canvasStats, enterDip, foreignRequests, idle, screenshotPath, startPage, stopPage } from './helpers.mjs';

let server, chrome, page, problems;

before(async () => ({ server, chrome, page, problems } = await startPage()));
after(() => stopPage({ server, chrome }));

const num = (s) => parseFloat(String(s).replace('\u2212', '-'));
const cell = (param, col) => page.textContent(`#acc-pred-table tr[data-param="${param}"] [data-col="${col}"]`);
const shownDip = () => page.textContent('#acc-dip');

describe('accuracy view', () => {
  it('predicts dual versus common at dip 73 in both fairness modes', async (t) => {
    await enterDip(page, '73');
    await page.click('#tab-accuracy');
    await page.waitForFunction(() => document.querySelector('#acc-dip').textContent === '73.00°');
    assert.equal(await page.inputValue('#acc-dip-field'), '73', 'the dip is shared with the Profile view');
    assert.ok(Math.abs(num(await cell('m_xx', 'g-ratio-dwell')) - 1.4) <= 0.001, await cell('m_xx', 'g-ratio-dwell'));
    assert.equal(await cell('m_xx', 'g-ratio-time'), '0.990');
    assert.equal(await page.$$eval('#acc-pred-table tbody tr[data-param]', (r) => r.length), 12);
    // the fairness modes are spelled out, with this dip's counts
    const fair = await page.textContent('.fair');
    assert.match(
      fair,
      /Equal dwell\s*The same time per orientation: the common profile \(same-axis pairing\) takes 12 readings, the dual 24/,
    );
    assert.match(
      fair,
      /Equal total time\s*The same total dwell: the common profile dwells 2× longer per orientation, so its reading noise is σ·√\(12\/24\)/,
    );
    // survey angles: seven stated attitudes, RMS and ratio rows
    const attitudes = await page.$$eval('#acc-survey-table tbody tr', (rows) =>
      rows.map((r) =>
        [...r.cells]
          .slice(0, 3)
          .map((c) => c.textContent)
          .join(' '),
      ),
    );
    assert.deepEqual(attitudes, [
      '5° 45° 30°',
      '30° 0° 90°',
      '60° 135° 200°',
      '85° 80° 300°',
      '90° 0° 60°',
      '90° 90° 0°',
      '90° 270° 135°',
    ]);
    assert.match(
      await page.textContent('#acc-survey-table tfoot'),
      /RMS over the attitudes.*Ratio common \/ dual \(RMS\)/s,
    );
    t.diagnostic(`accuracy: ${await page.textContent('#acc-meta')}`);
  });

  it('draws the common/dual ratio versus dip with the current dip marked', async () => {
    await page.waitForSelector('#acc-chart-ratio .uplot canvas');
    const [s] = await canvasStats(page, '#acc-chart-ratio');
    assert.ok(s.width > 300 && s.height > 150 && s.painted > 500 && s.colours > 5, JSON.stringify(s));
    const legend = await page.$$eval('#acc-chart-ratio .u-legend .u-series', (x) =>
      x.map((e) => e.textContent.trim()).filter(Boolean),
    );
    assert.deepEqual(legend, [
      'accelerometer, worst sensor-frame σ',
      'magnetometer, worst sensor-frame σ',
      'azimuth',
      'inclination',
    ]);
  });

  it('follows a dip typed here in the Profile view too, and says what is wrong with bad input', async () => {
    await page.fill('#acc-dip-field', '45');
    await page.waitForFunction(() => document.querySelector('#acc-dip').textContent === '45.00°');
    assert.ok(
      await page.$('#acc-chart-ratio .uplot canvas'),
      'the ratio chart is kept (it does not depend on the dip)',
    );
    assert.equal(await page.inputValue('#prof-dip'), '45');
    await page.waitForFunction(() => document.querySelector('#prof-dip-shown').textContent === '45.00°');
    await page.fill('#acc-noise-g', '0');
    await page.press('#acc-noise-g', 'Enter');
    await page.waitForFunction(() => document.querySelector('#acc-error').textContent !== '');
    assert.match(
      await page.textContent('#acc-error'),
      /noise-g: the noise must be a finite number > 0, got 0\. The results below are still for δ = 45\.00°/,
    );
    assert.equal(await shownDip(), '45.00°');
    await page.fill('#acc-noise-g', '0.001');
    await page.fill('#acc-dip-field', '73');
    await page.press('#acc-dip-field', 'Enter');
    await page.waitForFunction(
      () =>
        document.querySelector('#acc-dip').textContent === '73.00°' &&
        document.querySelector('#acc-error').textContent === '',
    );
  });

  it('runs a Monte Carlo of 100 modules in the worker, observed next to predicted', async (t) => {
    await page.fill('#acc-mc-runs', '100');
    await page.click('#acc-mc-run');
    await idle(page, '#acc-mc-progress');
    assert.equal(await page.textContent('#acc-mc-error'), '');
    assert.equal(await page.textContent('#acc-mc-runs-done'), '100');
    const worst = num(await page.textContent('#acc-mc-worst'));
    assert.ok(worst < 25, `worst deviation ${worst} %`);
    assert.equal(await page.$$eval('#acc-mc-table tbody tr[data-param]', (r) => r.length), 24);
    assert.equal(await page.$$eval('#acc-mc-survey-table tbody tr', (r) => r.length), 7);
    // every |ratio − 1| > 10 % is marked, and nothing else
    const marks = await page.$$eval('#acc-mc-table [data-col^="ratio"]', (cells) =>
      cells.map((c) => [parseFloat(c.textContent), c.classList.contains('off-cell')]),
    );
    for (const [r, off] of marks) {
      if (Math.abs(r - 1) > 0.105) assert.ok(off, `ratio ${r} is not marked`); // shown to two decimals
      if (Math.abs(r - 1) < 0.095) assert.ok(!off, `ratio ${r} is marked`);
    }
    t.diagnostic(`monte carlo: ${await page.textContent('#acc-mc-summary')}`);
    assert.ok(await page.$('#acc-chart-ratio .uplot canvas'));
    await page.screenshot({ path: screenshotPath('accuracy-73'), fullPage: true });
  });

  it('cancels a long Monte Carlo and runs again', async () => {
    await page.fill('#acc-mc-runs', '200000');
    await page.click('#acc-mc-run');
    await page.waitForFunction(() => document.querySelector('#acc-mc-progress-bar').value > 0);
    assert.match(await page.textContent('#acc-mc-progress-label'), /^\d+ of 200000 runs…$/);
    await page.screenshot({
      path: screenshotPath('accuracy-mc-progress'),
      clip: { x: 0, y: 0, width: 1360, height: 900 },
    });
    await page.click('#acc-mc-cancel');
    assert.ok(await page.isHidden('#acc-mc-progress'));
    assert.equal(await page.textContent('#acc-mc-error'), 'Cancelled.');
    assert.equal(await page.textContent('#acc-mc-runs-done'), '100', 'the previous results stay');
    await page.fill('#acc-mc-runs', '50');
    await page.click('#acc-mc-run');
    await idle(page, '#acc-mc-progress');
    assert.equal(await page.textContent('#acc-mc-runs-done'), '50');
    assert.equal(await page.textContent('#acc-mc-error'), '');
    await page.fill('#acc-mc-runs', '2.5');
    await page.click('#acc-mc-run');
    assert.equal(await page.textContent('#acc-mc-error'), 'Runs: must be a whole number ≥ 1, got "2.5".');
  });

  it('is keyboard reachable: the tab by arrow keys, every control by Tab', async () => {
    await page.focus('#tab-profile');
    await page.keyboard.press('End');
    assert.equal(await page.evaluate(() => document.activeElement.id), 'tab-accuracy');
    assert.ok(await page.isVisible('#acc-view'));
    const seen = new Set();
    for (let i = 0; i < 8; i++) {
      await page.keyboard.press('Tab');
      seen.add(await page.evaluate(() => document.activeElement.id || document.activeElement.textContent));
    }
    for (const id of ['acc-dip-field', 'acc-noise-g', 'acc-noise-h', 'Compute', 'acc-mc-runs', 'acc-mc-run'])
      assert.ok(seen.has(id), `Tab reaches ${id}: ${[...seen]}`);
    const unlabelled = await page.$$eval('#acc-view input, #acc-view button', (els) =>
      els
        .filter((e) => !(e.labels?.length || e.getAttribute('aria-label') || e.textContent.trim()))
        .map((e) => e.id || e.outerHTML),
    );
    assert.deepEqual(unlabelled, []);
  });

  it('requested nothing outside its own origin and logged no errors', async () => {
    assert.deepEqual(foreignRequests(chrome.requests, new URL(server.url).origin), []);
    assert.deepEqual(problems, []);
  });
});

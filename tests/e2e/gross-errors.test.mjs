// Gross errors in the Calibrate view: the simulated dual-profile run with 0.05 added to gx
// of CSV line 10 (tests/e2e/fixtures/bumped-gx.csv). The core leaves that row out; the page
// lists it, rings it in the charts (a legend entry and words too), plots every row's residual
// against the limit (about 5 σ: 5.1 for these 23 rows), and with the toggle unchecked
// keeps it with the core's warning.
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, before, describe, it } from 'node:test';
import { assertDrew, axe, chartData, pointsOf, settled, warningCodes } from './calibrate-helpers.mjs';
import { FIXTURES, foreignRequests, screenshotPath, startPage, stopPage } from './helpers.mjs';

const BUMPED = join(FIXTURES, 'bumped-gx.csv');
const RING = 'left out of the fit ○';
const KEPT = 'suspect kept in the fit ◆';
let server, chrome, page, problems;

before(async () => ({ server, chrome, page, problems } = await startPage('#calibrate')));
after(() => stopPage({ server, chrome }));

const excludedTable = () =>
  page.$$eval('#cal-excluded-rows tbody tr', (trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent)));
const labels = (c) => c.series.map((s) => s.label);

describe('gross errors', () => {
  it('leaves the bumped reading out: the table of left-out rows, the source line and the quality figures say so', async () => {
    assert.ok(await page.isChecked('#cal-outliers'), 'leaving them out is the default');
    await page.setInputFiles('#cal-file', BUMPED);
    await settled(page);
    assert.equal(await page.textContent('#cal-error'), '');
    assert.match(
      await page.textContent('#cal-source'),
      /^bumped-gx\.csv — 24 rows, 23 used in the fit \(1 left out as a suspected gross error\) with table angles/,
    );
    assert.ok(await page.isVisible('#cal-excluded-rows'));
    const rows = await excludedTable();
    assert.equal(rows.length, 1);
    assert.deepEqual(rows[0].slice(0, 2), ['10', 'accelerometer']);
    assert.match(rows[0][2], /^\d+\.\d\sσ$/);
    assert.ok(parseFloat(rows[0][2]) > 5, rows[0][2]);
    assert.deepEqual(await warningCodes(page), ['gross_error']);
    assert.match(
      await page.textContent('#cal-warnings'),
      /line 10: left out as a suspected gross error .* accelerometer residual is \d+\.\d robust σ \(limit 5\.\d\)/,
    );
    assert.match(await page.textContent('#cal-quality'), /Rows used in the fit23 of 24 \(1 left out\)/);
  });

  it('marks the row in the charts: a ring series in each legend, the residual chart with its limit, and in words', async () => {
    const residual = await chartData(page, 'cal-chart-residual');
    assert.deepEqual(labels(residual), ['largest residual of the row', RING]);
    const all = pointsOf(residual, 'largest residual of the row');
    assert.equal(all.length, 24, 'every row has a residual');
    const ring = pointsOf(residual, RING);
    assert.deepEqual(
      ring.map(([x]) => x),
      [10],
    );
    assert.deepEqual(
      all.filter(([, v]) => v > 5).map(([x]) => x),
      [10],
      'only line 10 beyond 5 σ',
    );
    assert.equal(ring[0][1], all.find(([x]) => x === 10)[1]);
    for (const id of ['cal-chart-modulus', 'cal-chart-dip']) {
      const c = await chartData(page, id);
      assert.ok(labels(c).includes(RING), `${id}: ${labels(c)}`);
      assert.deepEqual(
        pointsOf(c, RING).map(([x]) => x),
        [10],
        id,
      );
    }
    // the legends show the ring's entry; the notes name the row (colour is not the only carrier)
    for (const id of ['cal-chart-modulus', 'cal-chart-residual', 'cal-chart-dip']) {
      assert.match(await page.textContent(`#${id} .u-legend`), /left out of the fit ○/, id);
    }
    for (const id of ['cal-note-modulus', 'cal-note-residual', 'cal-note-dip']) {
      assert.match(
        await page.textContent(`#${id}`),
        /○ left out of the fit: line 10 \(accelerometer, \d+\.\d\sσ\)/,
        id,
      );
    }
    assert.match(await page.textContent('#cal-note-residual'), /Dashed red: the 5\.\d\sσ limit/);
    assert.deepEqual(await assertDrew(page, '#cal-view'), [
      'cal-chart-dip',
      'cal-chart-modulus',
      'cal-chart-residual',
      'cal-chart-roll',
    ]);
    await page.screenshot({ path: screenshotPath('gross-errors-left-out'), fullPage: true });
  });

  it('has no serious or critical axe violations with the rows left out shown', async () => {
    assert.deepEqual(await axe(page), []);
  });

  it("keeps every row when the toggle is unchecked: runs again, with the core's gross_errors_kept warning", async () => {
    await page.uncheck('#cal-outliers');
    await page.waitForSelector('#cal-warnings [data-code="gross_errors_kept"]', { timeout: 30000 });
    await settled(page);
    assert.match(await page.textContent('#cal-source'), /^bumped-gx\.csv — 24 rows with table angles/);
    assert.ok(await page.isHidden('#cal-excluded'));
    assert.match(
      await page.textContent('#cal-warnings'),
      /suspected gross errors kept in the fit \(residuals beyond 5\.\d robust σ\) at line 10/,
    );
    assert.match(await page.textContent('#cal-quality'), /Rows used in the fit24 of 24/);
    const residual = await chartData(page, 'cal-chart-residual');
    assert.deepEqual(labels(residual), ['largest residual of the row', KEPT]);
    assert.deepEqual(
      pointsOf(residual, KEPT).map(([x]) => x),
      [10],
    );
    assert.ok(!labels(await chartData(page, 'cal-chart-modulus')).includes(RING));
    assert.match(await page.textContent('#cal-note-residual'), /◆ beyond the limit but kept .*: line 10\./);
    await page.locator('#cal-view .plots').screenshot({ path: screenshotPath('gross-errors-kept') });

    await page.check('#cal-outliers');
    await page.waitForSelector('#cal-warnings [data-code="gross_error"]', { timeout: 30000 });
    await settled(page);
    assert.equal((await excludedTable()).length, 1);
  });

  it('requested nothing outside its own origin and logged no errors', async () => {
    assert.deepEqual(foreignRequests(chrome.requests, new URL(server.url).origin), []);
    assert.deepEqual(problems, []);
  });
});

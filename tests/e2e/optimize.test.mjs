// The optimized common profile in the Profile view: list, side-by-side candidates, the
// worst-case chart over dips (worker, progress), CSV and print.
import assert from 'node:assert/strict';
import { after, before, describe, it } from 'node:test';
import { canvasStats, enterDip, foreignRequests, idle, screenshotPath, startPage, stopPage } from './helpers.mjs';

let server, chrome, page, problems;

before(async () => ({ server, chrome, page, problems } = await startPage()));
after(() => stopPage({ server, chrome }));

const num = (s) => parseFloat(String(s).replace('\u2212', '-'));

describe('optimized profile', () => {
  it('is off by default and shows nothing of it', async () => {
    assert.equal(await page.isChecked('#opt-on'), false);
    assert.ok(await page.isHidden('#opt-section'));
    assert.ok(await page.isHidden('.list[data-profile="optimized"]'));
  });

  it('optimizes 3 stations × 4 rolls at dip 73: 12 orientations, worst sensor-frame σ ≤ 0.75', async (t) => {
    await enterDip(page, '73');
    await page.check('#opt-on');
    await page.waitForFunction(() => document.querySelectorAll('#opt-list tbody tr').length > 0);
    assert.equal(await page.$$eval('#opt-list tbody tr', (r) => r.length), 12);
    const stations = await page.$$eval('#opt-list tbody tr', (r) => r.map((tr) => tr.cells[1].textContent));
    assert.deepEqual(stations, ['1', '1', '1', '1', '2', '2', '2', '2', '3', '3', '3', '3']);
    assert.match(await page.textContent('#opt-count'), /^12 orientations · \d+:\d\d \(min:s\) at 30 s dwell, 10 °\/s$/);
    for (const s of ['g', 'h']) {
      const w = num(await page.textContent(`#opt-worst [data-worst="${s}"]`));
      assert.ok(w > 0 && w <= 0.75, `worst ${s} ${w}`);
    }
    assert.match(await page.textContent('#opt-label'), /^3 stations × 4 rolls$/);
    t.diagnostic(`optimize: ${await page.textContent('#opt-subtitle')}`);
  });

  it('compares optimized, dual and common side by side, times in min:s', async () => {
    const rows = await page.$$eval('#opt-cand-table tbody tr', (trs) =>
      trs.map((tr) => ({
        name: tr.dataset.candidate,
        n: tr.cells[1].textContent,
        dwell: tr.querySelector('[data-col="worst-dwell"]').textContent,
        time: tr.querySelector('[data-col="worst-time"]').textContent,
        t: tr.querySelector('[data-col="time"]').textContent,
        match: tr.querySelector('[data-col="match"]').textContent,
      })),
    );
    assert.deepEqual(
      rows.map((r) => r.name),
      ['optimized', 'dual', 'common'],
      'at 73 the paper’s common list is the common list',
    );
    assert.deepEqual(
      rows.map((r) => r.n),
      ['12', '24', '12'],
    );
    for (const r of rows) for (const k of ['t', 'match']) assert.match(r[k], /^\d+:\d\d$/, `${r.name} ${k}`);
    const [opt, dual, common] = rows;
    assert.equal(dual.t, '17:49');
    assert.equal(common.t, '8:51');
    assert.ok(
      num(opt.time) < num(dual.time) && num(opt.time) < num(common.time),
      'optimized is the most accurate at equal total time',
    );
    assert.equal(opt.match, opt.t);
  });

  it('draws the worst-case σ over dips −90…90 for the three profiles (worker, progress)', async (t) => {
    await idle(page, '#opt-progress');
    const [s] = await canvasStats(page, '#opt-chart');
    assert.ok(s && s.width > 300 && s.height > 150 && s.painted > 500 && s.colours > 5, JSON.stringify(s));
    const legend = await page.$$eval('#opt-chart .u-legend .u-series', (x) =>
      x.map((e) => e.textContent.trim()).filter(Boolean),
    );
    assert.deepEqual(legend, ['optimized 3×4', 'dual', 'common']);
    const note = await page.textContent('#opt-chart .chart-note');
    assert.match(note, /^37 dips in /);
    t.diagnostic(`worst-case chart: ${note}`);
    await (await page.$('#opt-section')).scrollIntoViewIfNeeded();
    await page.screenshot({ path: screenshotPath('profile-optimized'), fullPage: true });
  });

  it('keeps the chart when only the dip changes, and redraws the mark', async () => {
    await enterDip(page, '60');
    await page.waitForFunction(() => /δ = 60\.00°/.test(document.querySelector('#opt-subtitle').textContent));
    assert.ok(await page.isHidden('#opt-progress'), 'no recomputation of the 37 dips');
    assert.equal(await page.$$eval('#opt-list tbody tr', (r) => r.length), 12);
    await enterDip(page, '73');
    await page.waitForFunction(() => /δ = 73\.00°/.test(document.querySelector('#opt-subtitle').textContent));
  });

  it('downloads the optimized list as CSV with its roll stations as groups', async () => {
    const [dl] = await Promise.all([page.waitForEvent('download'), page.click('[data-download="optimized"]')]);
    assert.equal(dl.suggestedFilename(), 'drillcal-optimized-3x4-dip73.00.csv');
    const chunks = [];
    for await (const c of await dl.createReadStream()) chunks.push(c);
    const lines = Buffer.concat(chunks).toString('utf8').trim().split('\n');
    assert.equal(lines[0], 'ai,am,ao,group');
    assert.equal(lines.length, 13);
    assert.match(lines[1], /^[\d.]+,[\d.]+,[\d.]+,station 1$/);
    assert.match(lines[12], /,station 3$/);
  });

  it('prints the optimized list with the others, still on one page', async () => {
    for (const format of ['A4', 'Letter']) {
      const pdf = (await page.pdf({ format })).toString('latin1');
      const pages = pdf.match(/\/Type\s*\/Page(?![s\w])/g)?.length;
      assert.equal(pages, 1, `${format}: ${pages} pages`);
    }
    await page.emulateMedia({ media: 'print' });
    await page.setViewportSize({ width: 718, height: 1000 });
    assert.ok(await page.isVisible('#opt-list'));
    assert.ok((await page.isVisible('#prof-list-dual')) && (await page.isVisible('#prof-list-common')));
    await page.screenshot({ path: screenshotPath('profile-print-optimized'), fullPage: true });
    await page.emulateMedia({ media: null });
    await page.setViewportSize({ width: 1360, height: 900 });
  });

  it('says what is wrong with S or R and keeps the last optimized list', async () => {
    await page.fill('#opt-s', '1');
    await page.waitForFunction(() => document.querySelector('#opt-error').textContent !== '');
    assert.match(
      await page.textContent('#opt-error'),
      /^Optimize: stations: must be between 2 and 8, got 1\. The optimized results below are still for δ = 73\.00°, 3 × 4\.$/,
    );
    assert.equal(await page.$$eval('#opt-list tbody tr', (r) => r.length), 12);
    await page.fill('#opt-s', '2.5');
    await page.waitForFunction(() => /whole number/.test(document.querySelector('#opt-error').textContent));
    await page.fill('#opt-s', '3');
    await page.waitForFunction(() => document.querySelector('#opt-error').textContent === '');
    await page.uncheck('#opt-on');
    assert.ok(await page.isHidden('#opt-section'));
  });

  it('requested nothing outside its own origin and logged no errors', async () => {
    assert.deepEqual(foreignRequests(chrome.requests, new URL(server.url).origin), []);
    assert.deepEqual(problems, []);
  });
});

// Calibrate view over http: file upload, drop, example, errors, progress, responsiveness.
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, before, describe, it } from 'node:test';
import {
  browser,
  callCore,
  canvasStats,
  FIXTURES,
  foreignRequests,
  openPage,
  screenshotPath,
  serve,
} from './helpers.mjs';

const BB = join(FIXTURES, 'sap6-BB.csv');
let server, chrome, page, requests, problems, scratch;

before(async () => {
  scratch = mkdtempSync(join(tmpdir(), 'drillcal-e2e-files-'));
  server = await serve();
  chrome = await browser();
  ({ page, requests, problems } = await openPage(chrome.context, `${server.url}#calibrate`));
});
after(async () => {
  await chrome?.close();
  server?.close();
  rmSync(scratch, { recursive: true, force: true });
});

const done = () => page.waitForFunction(() => document.querySelector('#cal-progress').hidden, null, { timeout: 60000 });
async function setOptions({ dip = '', g = '1', h = '1', gAxes = '', hAxes = '' } = {}) {
  await page.fill('#cal-dip', dip);
  await page.fill('#cal-g', g);
  await page.fill('#cal-h', h);
  await page.fill('#cal-g-axes', gAxes);
  await page.fill('#cal-h-axes', hAxes);
}
// a download the click starts: { name, text }
async function read(sel) {
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click(sel)]);
  const chunks = [];
  for await (const c of await dl.createReadStream()) chunks.push(c);
  return { name: dl.suggestedFilename(), text: Buffer.concat(chunks).toString('utf8') };
}
const warningCodes = (p) => p.$$eval('#cal-warnings li', (li) => li.map((x) => x.dataset.code ?? ''));
const cell = (sensor, name) =>
  page.textContent(`#cal-table tbody tr:has([data-param="${name}"]) td:nth-child(${sensor === 'g' ? 2 : 3})`);
const num = (s) => parseFloat(String(s).replace('\u2212', '-'));

async function assertPlotsDrew() {
  const stats = await canvasStats(page, '#cal-view');
  assert.deepEqual(stats.map((s) => s.id).sort(), [
    'cal-chart-dip',
    'cal-chart-modulus',
    'cal-chart-residual',
    'cal-chart-roll',
  ]);
  for (const s of stats) {
    assert.ok(s.width > 200 && s.height > 100, `${s.id} has size ${s.width}x${s.height}`);
    assert.ok(s.painted > 300 && s.colours > 5, `${s.id} looks blank: ${JSON.stringify(s)}`);
  }
}

describe('calibrate view', () => {
  it('calibrates the example (simulated, common profile, dip 73) in the worker', async () => {
    await page.click('#cal-load-example');
    await done();
    assert.equal(await page.textContent('#cal-error'), '');
    assert.match(
      await page.textContent('#cal-source'),
      /example \(simulated\) — 12 rows with table angles; steps run sf za xa; dip used 72\.\d\d°/,
    );
    for (const s of ['g', 'h']) {
      for (const name of ['m_xx', 'm_yz', 'b_x', 'phi', 'psi'])
        assert.match(await cell(s, name), /^−?\d+\.\d+°? ± \d+\.\d+°?/, `${s} ${name}`);
    }
    assert.ok(Math.abs(num(await cell('g', 'm_xx')) - 1.017) < 0.003);
    assert.match(await page.textContent('#cal-quality'), /Dip from data73\.0\d° ± 0\.\d\d° \(1σ\)/);
    // the verdict, above the numbers: an MWD-grade module on the common profile passes
    assert.equal(await page.getAttribute('#cal-verdict', 'data-status'), 'pass');
    assert.match(await page.textContent('#cal-verdict'), /^✓ PASS — no reason found to doubt this calibration/);
    await assertPlotsDrew();
    await page.screenshot({ path: screenshotPath('calibrate-example'), fullPage: true });
  });

  it('names the unit of the field beside the modulus figures: nT for H = 51000, relative to H = 1', async () => {
    const axes = () =>
      page.evaluate(async () => {
        const { chartOf } = await import('./lib/chart.js');
        return chartOf('cal-chart-modulus').axes.map((a) => a.label ?? '');
      });
    await setOptions({ h: '51000' });
    await page.click('#cal-load-example');
    await done();
    let q = await page.textContent('#cal-quality');
    assert.match(q, /\|h\| − H, RMS \(nT\)/);
    assert.match(q, /\|g\| − G, RMS \(g\)/);
    assert.deepEqual((await axes()).slice(1), ['|g| − G (g)', '|h| − H (nT)']);
    await setOptions();
    await page.click('#cal-load-example');
    await done();
    q = await page.textContent('#cal-quality');
    assert.match(q, /\|h\| − H, RMS \(relative to H = 1\)/);
    assert.doesNotMatch(q, /units of/);
    assert.deepEqual((await axes()).slice(1), ['|g| − G (g)', '|h| − H (relative to H = 1)']);
  });

  it('downloads the calibration JSON and the corrected CSV', async () => {
    const json = await read('#cal-download-json');
    assert.equal(json.name, 'drillcal-example-calibration.json');
    const report = JSON.parse(json.text);
    for (const k of ['accelerometer', 'magnetometer', 'steps_run', 'warnings', 'quality']) assert.ok(k in report, k);
    assert.equal(report.corrected_csv, undefined);
    assert.equal(report.accelerometer.matrix.length, 3);
    const csv = await read('#cal-download-corrected');
    assert.equal(csv.name, 'drillcal-example-corrected.csv');
    assert.match(csv.text.split('\n')[0], /gx,gy,gz,hx,hy,hz/);
    assert.equal(csv.text.trim().split('\n').length, 13);
  });

  it('sends the calibration file fields as meta: in the JSON and the coefficients CSV', async () => {
    assert.match(await page.inputValue('#cal-date'), /^\d{4}-\d\d-\d\d$/, 'the date defaults to today');
    const meta = { module: 'SN-4711', operator: 'A. Driller', place: 'Bay 3', date: '2025-03-14', profile: 'common' };
    for (const k of ['module', 'operator', 'place', 'date']) await page.fill(`#cal-${k}`, meta[k]);
    await page.selectOption('#cal-profile', 'common');
    await page.click('#cal-load-example');
    await done();
    assert.deepEqual(JSON.parse((await read('#cal-download-json')).text).meta, meta);
    const coef = await read('#cal-download-coefficients');
    assert.equal(coef.name, 'drillcal-example-coefficients.csv');
    const lines = coef.text.split('\n');
    assert.match(lines[0], /^# drillcal calibration coefficients/);
    for (const [k, v] of Object.entries(meta))
      assert.ok(lines.includes(`# meta ${k}: ${v}`), `${k} in ${lines.slice(0, 8)}`);
    assert.ok(
      lines.some((l) => l.startsWith('accelerometer,m_xx,')) && lines.some((l) => l.startsWith('magnetometer,b_z,')),
    );
    for (const k of ['module', 'operator', 'place']) await page.fill(`#cal-${k}`, '');
    await page.selectOption('#cal-profile', '');
  });

  it('calibrates a real file uploaded through the file input (SAP6, axis mappings)', async () => {
    await setOptions({ g: '9.80665', gAxes: '-Y+Z-X', hAxes: '+X-Z+Y' });
    await page.setInputFiles('#cal-file', BB);
    await done();
    assert.equal(await page.textContent('#cal-error'), '');
    const source = await page.textContent('#cal-source');
    assert.match(source, /sap6-BB\.csv — 24 rows, no table angles; steps run sf za relative/);
    const dip = num((await page.textContent('#cal-quality')).match(/Dip from data(\S+)°/)[1]);
    assert.ok(dip > 66 && dip < 70, `SAP6 dip ${dip}`);
    assert.ok(Math.abs(num(await cell('g', 'm_xx')) - 1) < 0.05);
    assert.match(await cell('g', 'psi'), /not estimated/);
    const groups = await page.$$eval('#cal-roll-groups tbody tr', (trs) =>
      trs.map((tr) => [...tr.cells].map((c) => c.textContent)),
    );
    assert.deepEqual(
      groups.map((g) => g.slice(0, 2)),
      [
        ['roll1', '8'],
        ['roll2', '8'],
      ],
    );
    for (const g of groups) for (const spread of g.slice(2)) assert.match(spread, /^0\.\d\d°$/);
    assert.equal(
      await page.$$eval('#cal-chart-roll .u-legend .u-series', (s) => s.length),
      4,
      'roll1 and roll2, G and H',
    );
    await assertPlotsDrew();
    await page.screenshot({ path: screenshotPath('calibrate-sap6'), fullPage: true });
  });

  it('shows the core warnings prominently (SAP6 without axis mappings)', async () => {
    await setOptions({ g: '9.80665' });
    await page.click('#cal-recalibrate');
    await done();
    const warnings = await page.textContent('#cal-warnings');
    assert.match(warnings, /warnings/);
    assert.match(warnings, /check the axis mapping/);
    assert.ok(await page.isVisible('#cal-warnings'));
    await page.locator('#cal-warnings').screenshot({ path: screenshotPath('calibrate-warnings') });
  });

  it("renders structured warnings: the page's words for a suggested mapping, and Apply", async () => {
    const r = await page.evaluate(async () => {
      const { renderWarnings } = await import('./lib/warnings.js');
      const el = document.createElement('div');
      const applied = [];
      renderWarnings(
        el,
        [
          { code: 'untestable', message: 'lines 7–8: cannot be checked for gross errors', lines: [7, 8] },
          {
            code: 'axes_mirrored',
            message: 'accelerometer: the triad is mirrored',
            sensor: 'accelerometer',
            mapping: '-X-Y-Z',
            lines: [4, 5],
          },
          { code: 'ignored_columns', message: 'columns ignored: temp' },
        ],
        { onApply: (a) => applied.push(a) },
      );
      el.querySelector('button[data-apply]').click();
      return {
        text: el.textContent,
        items: el.querySelectorAll('li').length,
        buttons: el.querySelectorAll('button').length,
        applied,
      };
    });
    assert.equal(r.items, 3);
    assert.equal(r.buttons, 1, 'Apply only where the core suggests a mapping');
    assert.match(r.text, /^⚠ 3 warnings/);
    assert.match(
      r.text,
      /accelerometer: the triad is mirrored \(CSV lines 4, 5\) — set Accelerometer axes to -X-Y-Z\. Apply/,
    );
    assert.match(
      r.text,
      /lines 7–8: cannot be checked for gross errors(?! \(CSV)/,
      'a code whose message lists its lines',
    );
    assert.deepEqual(r.applied, [{ sensor: 'g', mapping: '-X-Y-Z' }]);
  });

  it('applies a mapping the core suggests and calibrates again', async (t) => {
    const apply = await page.$('#cal-warnings button[data-apply]');
    if (!apply) return t.skip('the core gives its warnings as strings (no suggested mapping to apply)');
    const { apply: sensor, mapping } = await apply.evaluate((b) => ({ ...b.dataset }));
    await apply.click();
    await done();
    assert.equal(await page.inputValue(sensor === 'g' ? '#cal-g-axes' : '#cal-h-axes'), mapping);
    assert.equal(await page.textContent('#cal-error'), '');
    assert.match(await page.textContent('#cal-source'), /^sap6-BB\.csv — 24 rows/);
  });

  it("follows the core's suggested mappings, one Apply at a time, to a calibration without warnings", async () => {
    const other = await browser({ serviceWorkers: 'block' });
    try {
      const { page: p, problems: pp } = await openPage(other.context, `${server.url}#calibrate`);
      await p.fill('#cal-g', '9.80665');
      await p.setInputFiles('#cal-file', BB);
      const settled = () =>
        p.waitForFunction(() => document.querySelector('#cal-progress').hidden, null, { timeout: 60000 });
      await settled();
      // both triads roll about an axis that is not their z: each warning has its own Apply
      assert.deepEqual(
        await p.$$eval('#cal-warnings button[data-apply]', (b) => b.map((x) => x.dataset.apply).sort()),
        ['g', 'h', 'h'],
      );
      assert.match(
        await p.textContent('#cal-warnings'),
        /check the axis mapping — set Accelerometer axes to [+-][XYZ][+-][XYZ][+-][XYZ]\. Apply/,
      );
      const g = await p.$eval('#cal-warnings button[data-apply="g"]', (b) => b.dataset.mapping);
      await p.click('#cal-warnings button[data-apply="g"]');
      await settled();
      assert.equal(await p.inputValue('#cal-g-axes'), g);
      // the magnetometer's two warnings now agree on one mapping
      const h = await p.$$eval('#cal-warnings button[data-apply="h"]', (b) => [
        ...new Set(b.map((x) => x.dataset.mapping)),
      ]);
      assert.equal(h.length, 1, `one magnetometer mapping, got ${h}`);
      await p.click('#cal-warnings button[data-apply="h"]');
      await settled();
      assert.equal(await p.inputValue('#cal-h-axes'), h[0]);
      // no axis warning left; the core says that two shots cannot be tested for gross errors
      assert.deepEqual(await warningCodes(p), ['untestable']);
      assert.match(
        await p.textContent('#cal-source'),
        /^sap6-BB\.csv — 24 rows, no table angles; steps run sf za relative/,
      );
      assert.deepEqual(pp, []);
    } finally {
      await other.close();
    }
  });

  it('takes a dropped file', async () => {
    const text = readFileSync(BB, 'utf8');
    await setOptions({ g: '9.80665', gAxes: '-Y+Z-X', hAxes: '+X-Z+Y' });
    await page.evaluate((t) => {
      const dt = new DataTransfer();
      dt.items.add(new File([t], 'dropped.csv', { type: 'text/csv' }));
      document
        .querySelector('#cal-drop')
        .dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
    }, text);
    await done();
    assert.match(await page.textContent('#cal-source'), /^dropped\.csv — 24 rows/);
    assert.deepEqual(await warningCodes(page), ['untestable']);
  });

  it('shows err.message for a malformed CSV, keeping the inputs and the previous results', async () => {
    const before = await page.textContent('#cal-table tbody');
    await page.setInputFiles('#cal-file', {
      name: 'broken.csv',
      mimeType: 'text/csv',
      buffer: Buffer.from('gx,gy,gz\n0.1,0.2,0.9\n0.1,oops,0.9\n'),
    });
    await done();
    const msg = await page.textContent('#cal-error');
    assert.match(msg, /^line 3, column 2 \(gy\): "oops" is not a number/);
    assert.match(msg, /results below are from the previous run/);
    assert.ok(await page.isVisible('[role="alert"]#cal-error'));
    assert.equal(await page.textContent('#cal-table tbody'), before);
    assert.equal(await page.inputValue('#cal-g-axes'), '-Y+Z-X');
    assert.equal(await page.inputValue('#cal-g'), '9.80665');
    await page.screenshot({ path: screenshotPath('calibrate-error'), clip: { x: 0, y: 0, width: 1360, height: 520 } });

    await page.setInputFiles('#cal-file', { name: 'empty.csv', mimeType: 'text/csv', buffer: Buffer.alloc(0) });
    await done();
    assert.match(await page.textContent('#cal-error'), /^line 1: the file is empty/);
  });

  it('reports bad options (dip, axis mapping) as messages', async () => {
    await setOptions({ dip: '95', g: '9.80665', gAxes: '-Y+Z-X', hAxes: '+X-Z+Y' });
    await page.setInputFiles('#cal-file', BB);
    await done();
    assert.match(await page.textContent('#cal-error'), /^dip: must be between -90° and 90°/);
    await setOptions({ g: '9.80665', gAxes: '-Y+Q-X', hAxes: '+X-Z+Y' });
    await page.click('#cal-recalibrate');
    await done();
    assert.match(await page.textContent('#cal-error'), /axes|mapping/i);
  });

  it('stays responsive on a large file, with progress through the stages', async () => {
    // 150 000 rows of the example, repeated: about 12 MB
    const example = (
      await callCore(page, 'simulate', { dip: '73', profile: 'dual', seed: 3, noise_g: 0.001, noise_h: 0.001 })
    ).csv;
    const lines = example.split('\n').filter((l) => l && !l.startsWith('#'));
    const rows = [];
    for (let i = 0; rows.length < 150000; i++) rows.push(lines[1 + (i % (lines.length - 1))]);
    const file = join(scratch, 'large.csv');
    writeFileSync(file, `${lines[0]}\n${rows.join('\n')}\n`);
    await setOptions();

    // watch the main thread (longest gap between 10 ms timers) while the worker reads and
    // calibrates — not while the test itself takes a screenshot or switches tabs (which
    // redraws the profile's plots), nor once the results are drawn — and the stages shown
    await page.evaluate(() => {
      const w = {
        maxGap: 0,
        stages: new Set(),
        last: performance.now(),
        on: true,
        paused: false,
        wasBusy: false,
      };
      window.__watch = w;
      const tick = () => {
        const now = performance.now();
        const active = document.querySelector('#cal-progress:not([hidden]) .stages .active');
        if (active) w.stages.add(active.dataset.stage);
        // a gap counts when it began and ended while the worker was reading or calibrating
        // (not the one that ends with the result received and drawn)
        const busy = ['reading', 'calibrating'].includes(active?.dataset.stage);
        if (!w.paused && busy && w.wasBusy) w.maxGap = Math.max(w.maxGap, now - w.last);
        w.wasBusy = busy;
        w.last = now;
        if (w.on) setTimeout(tick, 10);
      };
      tick();
    });
    const pause = (paused) =>
      page.evaluate((p) => {
        window.__watch.paused = p;
        window.__watch.last = performance.now();
      }, paused);
    await page.setInputFiles('#cal-file', file);
    await page.waitForFunction(
      () => document.querySelector('#cal-progress-label').textContent.startsWith('Calibrating'),
      null,
      { timeout: 30000 },
    );
    await pause(true);
    await page.screenshot({
      path: screenshotPath('calibrate-progress'),
      clip: { x: 0, y: 0, width: 1360, height: 420 },
    });
    // while the worker parses and calibrates, the page answers and still computes a profile
    const t0 = Date.now();
    await page.evaluate(() => document.querySelector('#tab-profile').click());
    assert.ok(Date.now() - t0 < 500, 'the page answered a click while calibrating');
    await page.evaluate(() => document.querySelector('#tab-calibrate').click());
    await pause(false);
    await done();
    const calibratingGap = await page.evaluate(() => window.__watch.maxGap);
    const watch = await page.evaluate(() => {
      window.__watch.on = false;
      return { maxGap: window.__watch.maxGap, stages: [...window.__watch.stages] };
    });
    assert.equal(await page.textContent('#cal-error'), '');
    assert.match(await page.textContent('#cal-source'), /large\.csv — 150000 rows/);
    assert.deepEqual(
      watch.stages.filter((s) => s !== 'reading'),
      ['calibrating', 'drawing'],
    );
    assert.ok(calibratingGap < 250, `main thread blocked ${calibratingGap.toFixed(0)} ms while reading/calibrating`);
    await assertPlotsDrew();
    // a file this long comes without its corrected CSV; the button writes it when asked
    const report = await read('#cal-download-json');
    assert.equal(JSON.parse(report.text).corrected_csv, undefined);
    const csv = await read('#cal-download-corrected');
    assert.equal(csv.name, 'large-corrected.csv');
    const out = csv.text.trim().split('\n');
    assert.match(out[0], /^line,ai,am,ao,gx,gy,gz,hx,hy,hz$/);
    assert.equal(out.length, 150001);
    assert.equal(out[150000].split(',')[0], '150001'); // the file's last line
    assert.equal(await page.textContent('#cal-download-corrected'), 'Download corrected CSV');
  });

  it('cancels a running calibration and keeps working', async () => {
    const file = join(scratch, 'large.csv');
    await page.setInputFiles('#cal-file', file);
    await page.waitForSelector('#cal-progress:not([hidden])');
    await page.click('#cal-cancel');
    assert.ok(await page.isHidden('#cal-progress'));
    assert.equal(await page.textContent('#cal-error'), 'Cancelled.');
    await page.click('#cal-load-example');
    await done();
    assert.equal(await page.textContent('#cal-error'), '');
    assert.match(await page.textContent('#cal-source'), /^example \(simulated\)/);
  });

  it('requested nothing outside its own origin and logged no errors', async () => {
    assert.deepEqual(foreignRequests(chrome.requests, new URL(server.url).origin), []);
    assert.ok(requests.some((u) => u.endsWith('/worker.js')));
    assert.deepEqual(problems, []);
  });
});

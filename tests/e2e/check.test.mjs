// Check view over http: the example (apply in the worker, plots with limit bands, the
// comparison), the calibration just made, references typed and from the World Magnetic
// Model, the core's messages for a bad file and bad limits, keyboard and labels.
import assert from 'node:assert/strict';
import { after, before, describe, it } from 'node:test';
import { callCore, canvasStats, foreignRequests, screenshotPath, startPage, stopPage } from './helpers.mjs';

let server, chrome, page, problems;

before(async () => ({ server, chrome, page, problems } = await startPage()));
after(() => stopPage({ server, chrome }));

// the core in the page (pkg's copy of the page's core): the figures to expect
const core = (fn, ...args) => callCore(page, fn, ...args);
const applied = () =>
  page.waitForFunction(
    () =>
      document.querySelector('#chk-progress').hidden &&
      (!document.querySelector('#chk-results').hidden || document.querySelector('#chk-error').textContent !== ''),
    null,
    { timeout: 60000 },
  );
const shots = () =>
  page.$$eval('#chk-table tbody tr', (trs) =>
    trs.map((tr) => ({
      line: Number(tr.dataset.line),
      cls: tr.className,
      result: tr.querySelector('td.result').textContent.trim(),
      resultCls: tr.querySelector('td.result').className,
    })),
  );
const summary = async (key) =>
  page.$$eval(
    '#chk-summary > div',
    (ds, k) => ds.find((d) => d.querySelector('dt').textContent === k)?.querySelector('dd').textContent,
    key,
  );
const nT = (v) => `${Math.round(v).toLocaleString('en-US').replace(/,/g, '\u2009')}\u00a0nT`;

async function loadExample() {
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
}

// pixels of the limit band's fill (rgba(0, 158, 115, 0.14): unpremultiplied in getImageData)
const bandPixels = (id) =>
  page.evaluate((sel) => {
    const c = document.querySelector(`${sel} .uplot canvas`);
    const { data } = c.getContext('2d').getImageData(0, 0, c.width, c.height);
    let n = 0;
    for (let i = 0; i < data.length; i += 4)
      if (
        data[i] < 30 &&
        Math.abs(data[i + 1] - 158) < 30 &&
        Math.abs(data[i + 2] - 115) < 30 &&
        data[i + 3] > 20 &&
        data[i + 3] < 60
      )
        n++;
    return n;
  }, `#${id}`);

describe('check view', () => {
  it('has the Check tab after Calibrate, reached with the arrow keys', async () => {
    const tabs = await page.$$eval('[role="tab"]', (t) => t.map((x) => x.id));
    assert.equal(tabs.indexOf('tab-check'), tabs.indexOf('tab-calibrate') + 1, tabs.join(' '));
    await page.focus('#tab-calibrate');
    await page.keyboard.press('ArrowRight');
    assert.equal(await page.evaluate(() => document.activeElement.id), 'tab-check');
    assert.ok(await page.isVisible('#chk-view'));
    assert.ok(await page.isDisabled('#chk-cal-made'), 'no calibration made yet');
    assert.match(await page.textContent('#chk-cal-made-hint'), /None yet/);
    assert.ok(await page.isDisabled('#chk-print'));
  });

  it('applies the example in the worker: exactly lines 10, 22 and 36 fail (text and colour class)', async () => {
    await loadExample();
    assert.equal(await page.textContent('#chk-error'), '');
    const ex = await core('checkExample', 1);
    const want = await core('applyCsv', ex.calibration, ex.survey_csv, {});
    assert.deepEqual(want.qc.failed_lines, [10, 22, 36]);
    const rows = await shots();
    assert.equal(rows.length, 40);
    const failed = rows.filter((r) => r.cls === 'fail');
    assert.deepEqual(
      failed.map((r) => r.line),
      [10, 22, 36],
    );
    for (const r of failed) {
      assert.equal(r.result, '✗ fail: Btotal, dip');
      assert.match(r.resultCls, /\bfail\b/);
    }
    for (const r of rows.filter((x) => x.cls !== 'fail')) {
      assert.equal(r.cls, 'pass');
      assert.equal(r.result, '✓ pass');
    }
    assert.match(await page.textContent('#chk-verdict'), /^✗ FAIL: 3 of 40 shots outside a limit \(37 pass\)\.$/);
    assert.equal(await summary('Failed lines'), '10, 22, 36');
    assert.match(
      await summary('Reference'),
      /field 50\u2009000\u00a0nT \(from the calibration\) · dip 73\.00° \(from the calibration\)/,
    );
    assert.match(
      await summary('Limits'),
      /\|ΔBtotal\| ≤ 300\u00a0nT · \|Δdip\| ≤ 0\.25° · \|ΔGtotal\| ≤ 0\.003\u00a0g/,
    );
    // the failing cells carry the class too, and the core's figure
    const cell = await page.$eval('#chk-table tr[data-line="22"]', (tr) =>
      [...tr.querySelectorAll('td.bad')].map((td) => td.textContent),
    );
    assert.equal(cell.length, 2);
    assert.equal(cell[0], String(Math.round(want.rows[19].b_total_diff)));
  });

  it('draws the three error plots with shaded limit bands and the failed shots marked', async () => {
    const stats = await canvasStats(page, '#chk-results'); // the correction's chart is its own test's
    assert.deepEqual(stats.map((s) => s.id).sort(), ['chk-chart-b', 'chk-chart-dip', 'chk-chart-g']);
    for (const s of stats) {
      assert.ok(s.width > 200 && s.height > 100, `${s.id} has size ${s.width}x${s.height}`);
      assert.ok(s.painted > 300 && s.colours > 5, `${s.id} looks blank: ${JSON.stringify(s)}`);
      assert.ok((await bandPixels(s.id)) > 2000, `${s.id} has its limit band shaded`);
    }
    const legend = await page.$$eval('#chk-chart-b .u-legend .u-series', (s) => s.map((x) => x.textContent.trim()));
    assert.ok(
      legend.some((l) => l.startsWith('limit +300\u00a0nT')),
      legend.join(' | '),
    );
    assert.match(await page.textContent('#chk-chart-b .chart-note'), /◆ 3 failed shots/);
    assert.match(await page.textContent('#chk-chart-g .chart-note'), /shaded: \|error\| ≤ 0\.003\u00a0g/);
    await page.screenshot({ path: screenshotPath('check-example'), fullPage: true });
  });

  it("compares with the previous calibration: magnetometer b_x flagged, the core's summary", async () => {
    const ex = await core('checkExample', 1);
    const c = await core('compareCalibrations', ex.previous, ex.calibration);
    const flagged = await page.$$eval('#chk-compare-table tbody tr.flagged', (trs) =>
      trs.map((tr) => `${tr.dataset.sensor} ${tr.dataset.param} ${tr.querySelector('.flag').textContent}`),
    );
    assert.deepEqual(flagged, ['magnetometer b_x ⚑ flagged']);
    assert.equal(await page.$$eval('#chk-compare-table tbody tr', (t) => t.length), c.parameters.length);
    assert.equal(
      await page.textContent('#chk-compare-summary'),
      `⚑ ${c.compared} parameters compared, ${c.flagged} flagged (|z| > 3); largest |z| ${c.max_abs_z.toFixed(2)}.`,
    );
    const bx = await page.$$eval('#chk-compare-table tr[data-sensor="magnetometer"][data-param="b_x"] td', (t) =>
      t.map((x) => x.textContent),
    );
    assert.deepEqual([bx[0], bx[1], bx[3], bx[6]], ['Magnetometer', '−599.121\u00a0nT', '609\u00a0nT', '⚑ flagged']);
    assert.equal(bx[5], c.parameters.find((p) => p.sensor === 'magnetometer' && p.name === 'b_x').z.toFixed(2));
    const box = await page.$('#chk-compare');
    await box.screenshot({ path: screenshotPath('check-compare') });
  });

  it('lists only the failed shots on request', async () => {
    await page.check('#chk-only-failed');
    assert.deepEqual(
      (await shots()).map((r) => r.line),
      [10, 22, 36],
    );
    assert.match(await page.textContent('#chk-shots-hint'), /^40 shots, 3 failed/);
    await page.uncheck('#chk-only-failed');
    assert.equal((await shots()).length, 40);
  });

  it("takes the reference from a location and date (World Magnetic Model) and shows the model's figures", async () => {
    await page.check('#chk-ref-wmm');
    assert.ok(await page.isVisible('#chk-lat'));
    await page.fill('#chk-lat', '47.93');
    await page.fill('#chk-lon', '-97.03');
    await page.fill('#chk-height', '250');
    await page.fill('#chk-date', '2026-06-01');
    const f = await core('fieldAt', 47.93, -97.03, 250, '2026-06-01');
    assert.match(
      await page.textContent('#chk-wmm-info'),
      new RegExp(`^${f.model}: total field ${nT(f.total_field_nt)}, dip ${f.dip_deg.toFixed(2)}° ± 0\\.20°`),
    );
    await page.click('#chk-apply');
    await page.waitForFunction(
      () => /World Magnetic Model/.test(document.querySelector('#chk-summary')?.textContent ?? ''),
      null,
      { timeout: 30000 },
    );
    const ex = await core('checkExample', 1);
    const want = await core('applyCsv', ex.calibration, ex.survey_csv, {
      place: { lat_deg: 47.93, lon_deg: -97.03, height_m: 250, date: '2026-06-01' },
    });
    assert.match(
      await summary('Reference'),
      new RegExp(
        `field ${nT(want.qc.reference.field)} \\(World Magnetic Model\\) · dip ${want.qc.reference.dip_deg.toFixed(2)}° \\(World Magnetic Model\\)`,
      ),
    );
    assert.match(await summary('Model'), /^WMM\d{4} at 47\.93° N, 97\.03° W, 250\u00a0m, 2026-06-01: total field /);
    assert.match(
      await page.textContent('#chk-verdict'),
      new RegExp(`${want.qc.rows_failed} of 40 shots outside a limit`),
    );
    assert.deepEqual(
      (await shots()).filter((r) => r.cls === 'fail').map((r) => r.line),
      want.qc.failed_lines,
    );
  });

  it('takes a typed reference (field with its unit, dip)', async () => {
    await page.check('#chk-ref-typed');
    assert.ok(!(await page.isVisible('#chk-lat')));
    await page.fill('#chk-ref-field', '50');
    await page.selectOption('#chk-ref-unit', 'uT');
    await page.fill('#chk-ref-dip', '73');
    await page.click('#chk-apply');
    await page.waitForFunction(() => /given/.test(document.querySelector('#chk-summary')?.textContent ?? ''), null, {
      timeout: 30000,
    });
    assert.match(await summary('Reference'), /field 50\u2009000\u00a0nT \(given\) · dip 73\.00° \(given\)/);
    assert.deepEqual(
      (await shots()).filter((r) => r.cls === 'fail').map((r) => r.line),
      [10, 22, 36],
    );
    await page.check('#chk-ref-cal');
  });

  it("shows the core's message for bad limits, keeping the previous results", async () => {
    await page.fill('#chk-lim-b', 'abc');
    await page.click('#chk-apply');
    await page.waitForFunction(() => document.querySelector('#chk-error').textContent !== '', null, { timeout: 30000 });
    assert.match(
      await page.textContent('#chk-error'),
      /^limits b: cannot read "abc" as a number .* The results below are from the previous run\.$/,
    );
    assert.ok(await page.isVisible('#chk-table'));
    await page.fill('#chk-lim-b', '300');
    await page.click('#chk-apply');
    await applied();
    assert.equal(await page.textContent('#chk-error'), '');
  });

  it('shows the core\'s message for a calibration JSON without "schema"', async () => {
    const ex = await core('checkExample', 1);
    const { schema, ...old } = ex.calibration;
    await page.setInputFiles('#chk-cal-file', {
      name: 'old-cal.json',
      mimeType: 'application/json',
      buffer: Buffer.from(JSON.stringify(old)),
    });
    await page.waitForFunction(() => document.querySelector('#chk-error').textContent !== '', null, { timeout: 30000 });
    const msg = await page.textContent('#chk-error');
    assert.match(
      msg,
      /the file has no "schema": it was written by an older drillcal; calibrate the run again with this version/,
    );
    assert.match(await page.textContent('#chk-cal-info'), /old-cal\.json: not usable/);
    assert.ok(await page.isDisabled('#chk-print'));
    assert.ok(await page.isDisabled('#chk-apply'));
    assert.ok(await page.isHidden('#chk-results'));
  });

  it("applies the calibration just made (the Calibrate view's example) to its own example CSV", async () => {
    await page.click('#tab-calibrate');
    await page.click('#cal-load-example');
    await page.waitForFunction(
      () => document.querySelector('#cal-progress').hidden && !document.querySelector('#cal-results').hidden,
      null,
      { timeout: 30000 },
    );
    const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#cal-download-example')]);
    const chunks = [];
    for await (const c of await dl.createReadStream()) chunks.push(c);
    const csv = Buffer.concat(chunks);
    await page.click('#tab-check');
    assert.ok(!(await page.isDisabled('#chk-cal-made')));
    assert.match(await page.textContent('#chk-cal-made-hint'), /From the Calibrate view: 12 rows, steps sf za xa/);
    await page.check('#chk-cal-made');
    await page.waitForFunction(() => !document.querySelector('#chk-print').disabled, null, { timeout: 30000 });
    await page.check('#chk-correct-none'); // the Check example turned the axial correction on
    await page.setInputFiles('#chk-survey-file', { name: 'example-input.csv', mimeType: 'text/csv', buffer: csv });
    await applied();
    // a normalized calibration (field 1) has no unit for the 300 nT rule: the core says how to give one
    assert.match(await page.textContent('#chk-error'), /limits b: 300 field units is .* it checks nothing/);
    // the fields to change, named from the error's detail (its parameter) where the core gives one
    const detailed = await page.evaluate(async () => {
      const c = await import('./pkg/drillcal.js');
      await c.default();
      try {
        c.parseDip('not a dip');
      } catch (err) {
        return err?.detail != null;
      }
      return false;
    });
    const hint = /\(the Magnetometer unit, the Typed reference or the Limits fields\)/;
    if (detailed) assert.match(await page.textContent('#chk-error'), hint);
    else assert.doesNotMatch(await page.textContent('#chk-error'), hint, 'no detail: the message alone');
    await page.fill('#chk-lim-b', '0.6%');
    await page.click('#chk-apply');
    await page.waitForFunction(
      () => !document.querySelector('#chk-results').hidden && document.querySelector('#chk-progress').hidden,
      null,
      { timeout: 30000 },
    );
    assert.equal(await page.textContent('#chk-error'), '');
    const sim = await core('simulate', { dip: '73', profile: 'common', seed: 1, noise_g: 1e-4, noise_h: 1e-4 }); // the Calibrate view's example
    const report = await core('calibrateCsv', sim.csv, {});
    const want = await core('applyCsv', report, sim.csv, { limits: 'g=0.003,b=0.6%,dip=0.25' });
    const rows = await shots();
    assert.equal(rows.length, 12);
    assert.deepEqual(
      rows.filter((r) => r.cls === 'fail').map((r) => r.line),
      want.qc.failed_lines,
    );
    assert.match(await summary('Run'), /^the calibration just made applied to example-input\.csv: 12 shots/);
    assert.match(
      await summary('Against the table'),
      new RegExp(`^inclination RMS ${want.table_errors.inclination_rms_deg.toFixed(3)}°`),
    );
    assert.match(await summary('Limits'), /\|ΔBtotal\| ≤ 0\.006\u00a0field units/);
    await page.fill('#chk-lim-b', '300');
  });

  it("names the fields to change from an error's detail, carried across the worker", async () => {
    const r = await page.evaluate(async () => {
      const { WorkerClient } = await import('./lib/worker-client.js');
      const { error } = await import('./views/check-run.js');
      const detail = { kind: 'input', parameter: 'limits_b', message: '300 field units checks nothing' };
      // a worker answering every task as worker.js answers a core error: {message, detail}
      const worker = {
        postMessage(m) {
          const data = { id: m.id, type: 'error', message: 'limits b: 300 field units checks nothing', detail };
          if (m.type === 'task') setTimeout(() => this.onmessage({ data }));
        },
        terminate() {},
      };
      const err = await new WorkerClient({ startWorker: () => worker }).run('apply').catch((e) => e);
      const text = () => document.querySelector('#chk-error').textContent;
      error(err);
      const withDetail = text();
      error(new Error(err.message)); // a core without details
      const without = text();
      error('');
      return { isError: err instanceof Error, detail: err.detail, withDetail, without };
    });
    assert.ok(r.isError);
    assert.deepEqual(r.detail, { kind: 'input', parameter: 'limits_b', message: '300 field units checks nothing' });
    assert.equal(
      r.withDetail,
      'limits b: 300 field units checks nothing (the Magnetometer unit, the Typed reference or the Limits fields).',
    );
    assert.equal(r.without, 'limits b: 300 field units checks nothing.');
  });

  it('is keyboard reachable: every control is focusable and labelled', async () => {
    const unlabelled = await page.$$eval('#chk-view input, #chk-view button, #chk-view select', (els) =>
      els
        .filter((e) => !(e.labels?.length || e.getAttribute('aria-label') || e.textContent.trim()))
        .map((e) => e.id || e.outerHTML),
    );
    assert.deepEqual(unlabelled, []);
    const seen = new Set();
    await page.focus('#tab-check');
    for (let i = 0; i < 24; i++) {
      await page.keyboard.press('Tab');
      seen.add(await page.evaluate(() => document.activeElement.id));
    }
    for (const id of [
      'chk-cal-file',
      'chk-survey-file',
      'chk-prev-file',
      'chk-example',
      'chk-h-units',
      'chk-lim-b',
      'chk-lim-dip',
      'chk-lim-g',
      'chk-apply',
      'chk-print',
    ]) {
      assert.ok(seen.has(id), `Tab reaches ${id}: ${[...seen]}`);
    }
  });

  it('requested nothing outside its own origin and logged no errors', async () => {
    assert.deepEqual(foreignRequests(chrome.requests, new URL(server.url).origin), []);
    assert.deepEqual(problems, []);
  });
});

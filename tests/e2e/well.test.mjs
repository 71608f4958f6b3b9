// The Well panel over http: ISCWSA example well #1 on first open under the generic Rev5
// model, then with the Check example's calibration this module's model beside it — the
// ratio at TD in words, both models along MD, the plan view with its ellipses drawn, the
// model (JSON, IPM) and the table (CSV) downloaded as the core wrote them; a bad survey
// is the core's message. The Check view's "Use in Well tab" hands its corrected survey (the
// core's stations) over; without a declination the Well tab names its place and date
// fields, and with them gives the core's figures for those stations. The reference model
// and the correction give the module's model of that OWSG family beside the generic one;
// the ratio is the core's, named, and not a pass when worse; the charts leave no empty
// column at 1280 px; a loaded file replaces the paste box's text; a loaded calibration
// file is the module model's origin (its name and the SHA-256 of its text).
import assert from 'node:assert/strict';
import { after, before, describe, it } from 'node:test';
import { callCore, canvasStats, screenshotPath, startPage, stopPage } from './helpers.mjs';

let server, chrome, page, problems;

before(async () => ({ server, chrome, page, problems } = await startPage('#well')));
after(() => stopPage({ server, chrome }));

const core = (fn, ...args) => callCore(page, fn, ...args);
async function read(sel) {
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click(sel)]);
  const chunks = [];
  for await (const c of await dl.createReadStream()) chunks.push(c);
  return { name: dl.suggestedFilename(), text: Buffer.concat(chunks).toString('utf8') };
}
const plan = () =>
  page.evaluate(async () => {
    const u = (await import('./lib/chart.js')).chartOf('well-chart-plan');
    return u.marks.paths.map((p) => ({ n: p.x.length, color: p.color, dash: !!p.dash }));
  });

describe('Well panel', () => {
  it('shows the example well under the generic model on first open', async () => {
    await page.waitForFunction(() => !document.querySelector('#well-results').hidden, null, { timeout: 30000 });
    const want = await core('wellSideBySide', await core('exampleWell'), null, null, { sigma: 2 });
    const td = want.generic.stations.at(-1);
    assert.equal(td.md, 8000);
    const text = await page.textContent('#well-ratio');
    assert.ok(text.startsWith('Generic ISCWSA MWD Rev5: semi-major axis'), text);
    assert.ok(text.includes('at 8,000\u00a0m (2σ)'), text);
    const paths = await plan();
    assert.equal(paths.length, 1 + want.generic_plan.ellipses.length);
    assert.ok(paths.length >= 6, `${paths.length} paths`);
    assert.ok(await page.isDisabled('#well-model-module'), 'no calibration yet');
  });

  it('compares this module’s model with the generic one at TD, in words', async () => {
    await page.click('#tab-check');
    await page.click('#chk-example');
    await page.waitForFunction(() => !document.querySelector('#chk-results').hidden, null, { timeout: 60000 });
    await page.click('#tab-well');
    await page.waitForFunction(() => /^This module/.test(document.querySelector('#well-ratio').textContent), null, {
      timeout: 30000,
    });
    const ex = await core('checkExample', 1);
    const want = await core('wellSideBySide', await core('exampleWell'), ex.calibration, ex.previous, {
      sigma: 2,
      units: {},
    });
    const r = want.at_td.semi_major_ratio;
    // the example module drifted 600 nT in x bias in a year: its own model is wider than Rev5's
    assert.ok(Math.abs(r - want.at_td.module_semi_major / want.at_td.generic_semi_major) < 1e-12 && r > 1, `${r}`);
    const text = await page.textContent('#well-ratio');
    // the core's ratio, the models and the drift allowance named (the certificate's computation)
    assert.equal(want.ratio.ratio, r);
    assert.ok(text.startsWith(`This module (${want.ratio.module_model}): ${want.ratio.text}, at 8,000\u00a0m`), text);
    assert.match(want.ratio.text, /^\d\.\d\d× the generic ISCWSA MWD Rev5 ellipse \(with drift allowance/);
    // worse than generic: not in a pass-style box
    assert.ok(want.ratio.worse && text.includes('worse than generic'), text);
    const cls = await page.getAttribute('#well-ratio', 'class');
    assert.ok(cls.includes('worse') && !cls.includes('pass'), cls);
    // lengths at one precision: every "… m" figure of the ratio and summary has one decimal
    const lengths = `${text} ${await page.textContent('#well-summary')}`.match(/\d[\d,]*(\.\d+)?\u00a0m\b/g) ?? [];
    for (const l of lengths) assert.ok(/^[\d,]+(\.\d)?\u00a0m$/.test(l), `${l} in ${lengths}`);
    assert.ok(await page.isChecked('#well-model-module'));
    // the plan: the path, the module's ellipses solid, the generic ones dashed over them
    const paths = await plan();
    const n = want.module_plan.ellipses.length;
    assert.equal(paths.length, 1 + 2 * n);
    assert.equal(paths.filter((p) => p.dash).length, n);
    assert.ok(paths.every((p) => p.n >= 2));
    const drawn = await canvasStats(page, '#well-view');
    assert.equal(drawn.length, 3, JSON.stringify(drawn));
    for (const c of drawn) assert.ok(c.colours > 3 && c.painted > 100, `${c.id} drawn: ${JSON.stringify(c)}`);
    // both models along MD: four series on the σ chart, two on the semi-major one
    const series = await page.evaluate(async () => {
      const { chartOf } = await import('./lib/chart.js');
      return ['well-chart-major', 'well-chart-hla'].map((id) => chartOf(id).series.length - 1);
    });
    assert.deepEqual(series, [2, 4]);
    for (const width of [390, 1280]) {
      await page.setViewportSize({ width, height: 900 });
      await page.waitForTimeout(200);
      await page.screenshot({ path: screenshotPath(`well-${width}`), fullPage: true });
      // the two charts side by side (one above the other on a phone), the plan view under them
      // as wide as the grid: no empty column
      const box = (id) => page.$eval(id, (e) => e.closest('figure').getBoundingClientRect().toJSON());
      const [major, hla, planBox, grid] = await Promise.all([
        box('#well-chart-major'),
        box('#well-chart-hla'),
        box('#well-chart-plan'),
        page.$eval('#well-results .chart-grid', (e) => e.getBoundingClientRect().toJSON()),
      ]);
      if (width === 1280) {
        assert.ok(Math.abs(major.top - hla.top) < 2 && hla.left > major.right, JSON.stringify({ major, hla }));
        assert.ok(Math.abs(hla.right - grid.right) < 2, `the σ chart ends at ${hla.right}, the grid at ${grid.right}`);
      } else assert.ok(hla.top >= major.bottom, JSON.stringify({ major, hla }));
      assert.ok(planBox.top >= Math.max(major.bottom, hla.bottom) && Math.abs(planBox.width - grid.width) < 2);
    }
    await page.setViewportSize({ width: 1280, height: 900 });
  });

  it('downloads the model as JSON and IPM and the table as CSV, as the core wrote them', async () => {
    const ex = await core('checkExample', 1);
    const want = await core('wellSideBySide', await core('exampleWell'), ex.calibration, ex.previous, {
      sigma: 2,
      units: {},
    });
    const json = await read('#well-model-json');
    assert.deepEqual(JSON.parse(json.text), want.module_model.json);
    const ipm = await read('#well-model-ipm');
    assert.equal(ipm.text, want.module_model.ipm);
    assert.match(ipm.name, /\.ipm$/);
    const csv = await read('#well-table-csv');
    assert.equal(csv.text, want.module_csv);
    assert.ok(csv.text.startsWith('md,inc,azi,north,east,tvd'));
    const xml = await read('#well-table-witsml');
    assert.equal(xml.text, want.module_witsml);
    assert.match(xml.name, /\.xml$/);
    await page.check('#well-model-rev5');
    assert.equal((await read('#well-model-ipm')).text, want.generic_model.ipm);
  });

  it('gives the module’s model of the reference × correction family beside the generic OWSG one', async () => {
    const ex = await core('checkExample', 1);
    await page.check('#well-model-module');
    await page.selectOption('#well-reference', 'ifr1');
    await page.selectOption('#well-correction', 'axial');
    await page.waitForFunction(() => /MWD\+IFR1\+AX/.test(document.querySelector('#well-summary').textContent), null, {
      timeout: 30000,
    });
    const options = { sigma: 2, units: {}, generic: 'rev5', reference: 'ifr1', correction: 'axial' };
    const want = await core('wellSideBySide', await core('exampleWell'), ex.calibration, ex.previous, options);
    assert.equal(want.generic.model, 'MWD+IFR1+AX');
    assert.match(want.module.model, /^drillcal MWD\+IFR1\+AX /);
    assert.ok(await page.isDisabled('#well-generic'), 'the family sets the generic model');
    await page.screenshot({ path: screenshotPath('well-ifr1-ax-1280'), fullPage: true });
    const text = await page.textContent('#well-ratio');
    assert.ok(text.includes(want.ratio.text), text);
    assert.ok(want.ratio.text.includes('the generic MWD+IFR1+AX ellipse'), want.ratio.text);
    // well 1 turns near horizontal magnetic east: the axial models' exclusion is said
    assert.ok(want.warnings.length > 0 && want.warnings[0].includes('horizontal magnetic east/west'), want.warnings);
    assert.ok((await page.textContent('#well-notes')).includes(want.warnings[0]));
    // the downloads: the core's ISCWSA model JSON, IPM (the axial family's rows too) and WITSML
    const json = await read('#well-model-json');
    assert.deepEqual(JSON.parse(json.text), want.module_model.json);
    assert.equal(JSON.parse(json.text).libraries[0].id, 'iscwsa:rev5');
    assert.ok(JSON.parse(json.text).terms.some((t) => t.term === 'ABIXY-TI1S'));
    assert.equal((await read('#well-table-witsml')).text, want.module_witsml);
    const ipm = await read('#well-model-ipm');
    assert.equal(ipm.text, want.module_model.ipm);
    assert.match(ipm.text, /\nMBIXY-TI1S\ta\ts\tnt\t/);
    await page.selectOption('#well-reference', '');
    await page.selectOption('#well-correction', 'none');
    await page.waitForFunction(() => !document.querySelector('#well-generic').disabled);
    assert.deepEqual(problems, []);
  });

  it('shows a loaded file’s text in the paste box, not the example’s', async () => {
    const text = 'total field,50000\ndip,72\ndeclination,-4\nmd,inc,azi\n0,0,0\n300,10,40\n600,20,45\n';
    await page.setInputFiles('#well-file', { name: 'short.csv', mimeType: 'text/csv', buffer: Buffer.from(text) });
    await page.waitForFunction(() => document.querySelector('#well-meta').textContent === 'short.csv', null, {
      timeout: 10000,
    });
    assert.equal(await page.inputValue('#well-text'), text);
    await page.click('#well-example');
    await page.waitForFunction(() => document.querySelector('#well-meta').textContent === 'ISCWSA example well #1');
  });

  it('reads a pasted WITSML trajectory as its survey', async () => {
    const want = await core('wellSideBySide', await core('exampleWell'), null, null, { sigma: 2, units: {} });
    await page.check('#well-model-rev5');
    await page.$eval(
      '#well-text',
      (t, text) => {
        t.value = text;
        t.dispatchEvent(new Event('input'));
      },
      want.generic_witsml,
    );
    await page.waitForFunction(() => document.querySelector('#well-meta').textContent === 'pasted survey', null, {
      timeout: 5000,
    });
    assert.equal(await page.textContent('#well-error'), '');
    assert.equal((await read('#well-table-csv')).text, want.generic_csv);
    assert.equal((await read('#well-table-witsml')).text, want.generic_witsml);
  });

  it('says what is wrong with a pasted survey, in the core’s words', async () => {
    await page.fill('#well-text', 'total field,50000\ndip,72\ndeclination,-4\nmd,inc,azi\n0,0,0\n100,5,10\n90,6,10\n');
    await page.waitForFunction(() => document.querySelector('#well-error').textContent !== '', null, { timeout: 5000 });
    assert.match(await page.textContent('#well-error'), /line 7.*md must increase: 90 after 100/);
    assert.ok(await page.$eval('#well-results', (e) => e.classList.contains('stale')));
    await page.click('#well-example');
    await page.waitForFunction(() => document.querySelector('#well-error').textContent === '');
    assert.deepEqual(problems, []);
  });

  it('takes the Check view’s corrected survey with one action, and the place and date for the WMM', async () => {
    const ex = await core('checkExample', 1);
    // the example's shots with md, 300 m and every 28.5 m after
    const lines = ex.survey_csv.trim().split('\n');
    const head = lines.findIndex((l) => l.startsWith('gx'));
    const text = [
      ...lines.slice(0, head),
      `md,${lines[head]}`,
      ...lines.slice(head + 1).map((l, k) => `${300 + 28.5 * k},${l}`),
    ].join('\n');
    await page.click('#tab-check');
    await page.check('#chk-correct-msa');
    await page.setInputFiles('#chk-survey-file', {
      name: 'shots-md.csv',
      mimeType: 'text/csv',
      buffer: Buffer.from(text),
    });
    await page.waitForFunction(() => !document.querySelector('#chk-use-in-well').disabled, null, { timeout: 60000 });
    const hint = await page.textContent('#chk-use-in-well-hint');
    assert.match(hint, /^40 stations: md, inclination and the MSA-corrected azimuths \(magnetic/, hint);
    await page.click('#chk-use-in-well');
    await page.waitForFunction(() => !document.querySelector('#well-view').hidden);
    assert.match(await page.textContent('#well-info'), /shots-md\.csv \(Check view\), 40 stations/);
    // no declination yet: the message names the tab's fields
    await page.waitForFunction(() => document.querySelector('#well-error').textContent !== '', null, { timeout: 5000 });
    const message = await page.textContent('#well-error');
    assert.match(message, /declination/, message);
    assert.match(message, /Latitude, Longitude and Date/, message);
    await page.fill('#well-lat', '57.1');
    await page.fill('#well-lon', '2.1');
    await page.fill('#well-date', '2026-06-01');
    await page.dispatchEvent('#well-date', 'change');
    await page.waitForFunction(() => document.querySelector('#well-error').textContent === '', null, {
      timeout: 10000,
    });
    // the core's figures for the core's stations: those the Check view holds, with the place
    const report = await core('applyCsv', ex.calibration, text, { correct: 'msa', limits: {} });
    assert.equal(report.survey.stations.length, 40);
    assert.equal(report.survey.stations[5].shot.correction, 'msa');
    const place = { lat_deg: 57.1, lon_deg: 2.1, date: '2026-06-01' };
    const want = await core('wellSideBySide', report.survey, ex.calibration, ex.previous, {
      sigma: 2,
      units: {},
      header: { place },
    });
    assert.equal(want.generic.stations.at(-1).md, 300 + 28.5 * 39);
    const ratio = await page.textContent('#well-ratio');
    assert.ok(ratio.includes(`${want.ratio.text}, at 1,41`), ratio);
    assert.match(await page.textContent('#well-summary'), /declination/);
    // the survey was MSA-corrected: with a reference model the module's model is the MS family's,
    // its resolved magnetometer terms from the Check view's MSA run
    assert.equal(await page.inputValue('#well-correction'), 'msa');
    assert.equal(await page.inputValue('#well-text'), '');
    await page.selectOption('#well-reference', 'ifr1');
    await page.waitForFunction(() => /MWD\+IFR1\+MS/.test(document.querySelector('#well-summary').textContent), null, {
      timeout: 30000,
    });
    const ms = await core('wellSideBySide', report.survey, ex.calibration, ex.previous, {
      sigma: 2,
      units: {},
      header: { place },
      reference: 'ifr1',
      correction: 'msa',
      msa_report: report,
    });
    assert.equal(ms.generic.model, 'MWD+IFR1+MS');
    assert.ok(
      ms.module_model.notes.some((n) => /MSA r(eport|un)/.test(n)),
      JSON.stringify(ms.module_model.notes),
    );
    assert.ok((await page.textContent('#well-ratio')).includes(ms.ratio.text));
    assert.deepEqual(problems, []);
  });

  it('names a loaded calibration file, and the SHA-256 of its text, as the module model’s origin', async () => {
    const ex = await core('checkExample', 1);
    const text = typeof ex.calibration === 'string' ? ex.calibration : JSON.stringify(ex.calibration);
    await page.click('#tab-check');
    await page.setInputFiles('#chk-cal-file', {
      name: 'module-7.json',
      mimeType: 'application/json',
      buffer: Buffer.from(text),
    });
    await page.waitForFunction(() => /module-7\.json/.test(document.querySelector('#chk-cal-info').textContent), null, {
      timeout: 30000,
    });
    await page.click('#tab-well');
    await page.selectOption('#well-reference', '');
    await page.check('#well-model-module');
    await page.waitForFunction(() => /^This module/.test(document.querySelector('#well-ratio').textContent), null, {
      timeout: 30000,
    });
    const json = JSON.parse((await read('#well-model-json')).text);
    const { createHash } = await import('node:crypto');
    assert.deepEqual(json.origin, { file: 'module-7.json', sha256: createHash('sha256').update(text).digest('hex') });
    assert.deepEqual(problems, []);
  });
});

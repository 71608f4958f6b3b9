// The Check view's survey correction over http: the example corrected per shot (azimuth
// before and after with its σ, weak shots marked, ΔBz), by MSA (the terms with prior and
// posterior σ), QC before and after, the corrected survey as the core's CSV and JSON, and
// its printed summary. Every figure is compared with the core's own answer.
import assert from 'node:assert/strict';
import { after, before, describe, it } from 'node:test';
import { callCore, canvasStats, screenshotPath, startPage, stopPage } from './helpers.mjs';

let server, chrome, page, problems;

before(async () => ({ server, chrome, page, problems } = await startPage('#check')));
after(() => stopPage({ server, chrome }));

const core = (fn, ...args) => callCore(page, fn, ...args);
const corrected = (mode) =>
  page.waitForFunction(
    (m) =>
      document.querySelector('#chk-progress').hidden &&
      !document.querySelector('#chk-correction').hidden &&
      document.querySelector('#chk-correction-meta').textContent.includes(m),
    mode,
    { timeout: 60000 },
  );
const SIGMA = { f: '130', dip: '0.20', f_random: '60', dip_random: '0.08' };
const deg = (v, d) => `${v.toFixed(d).replace('-', '\u2212')}°`;
async function read(sel) {
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click(sel)]);
  const chunks = [];
  for await (const c of await dl.createReadStream()) chunks.push(c);
  return { name: dl.suggestedFilename(), text: Buffer.concat(chunks).toString('utf8') };
}
const rows = () =>
  page.$$eval('#chk-correction-table tbody tr', (trs) =>
    trs.map((tr) => ({
      line: Number(tr.dataset.line),
      weak: tr.classList.contains('weak'),
      cells: [...tr.querySelectorAll('td')].map((td) => td.textContent.trim()),
    })),
  );

describe('survey correction in the Check view', () => {
  let ex;
  it('corrects the example per shot: azimuth before and after with σ, ΔBz, weak shots marked', async () => {
    await page.click('#chk-example');
    await corrected('axial');
    ex = await core('checkExample', 1);
    const want = await core('applyCsv', ex.calibration, ex.survey_csv, {
      correct: 'axial',
      reference_sigma: SIGMA,
      weak_azimuth_deg: 1,
    });
    const head = await page.$$eval('#chk-correction-table thead th', (ths) => ths.map((t) => t.textContent));
    for (const h of [
      'Az. before (°)',
      'σ before',
      'Az. after (°)',
      'σ after',
      'ΔBz (nT)',
      'Weak',
      'QC before',
      'QC after',
    ])
      assert.ok(head.includes(h), `column ${h} in ${head}`);
    const got = await rows();
    assert.equal(got.length, want.rows.length);
    const at = (h) => head.indexOf(h) - 1; // the line is the row's th
    for (const [i, w] of want.rows.entries()) {
      assert.equal(got[i].line, w.line);
      assert.equal(got[i].cells[at('Az. before (°)')], deg(w.azimuth_deg, 2), `line ${w.line} before`);
      assert.equal(got[i].cells[at('Az. after (°)')], deg(w.corrected.azimuth_deg, 2), `line ${w.line} after`);
      assert.equal(got[i].weak, w.corrected.weak, `line ${w.line} weak`);
      assert.equal(got[i].cells[at('Weak')], w.corrected.weak ? '⚠ weak' : '');
    }
    const q = want.correction.qc;
    assert.equal(got.filter((r) => r.weak).length, q.weak);
    assert.ok(q.weak >= 1, 'the example has a weak shot to mark');
    // the shots near the magnetized tool fail before and pass after: QC before and after
    const failedBefore = want.rows.filter((w) => !w.pass).map((w) => w.line);
    assert.deepEqual(failedBefore, want.qc.failed_lines);
    const summary = await page.textContent('#chk-correction-summary');
    assert.ok(summary.includes(`QC before${want.qc.rows_passed} of ${want.rows.length} shots pass`), summary);
    assert.ok(summary.includes(`QC after${q.shots_passed} of ${want.rows.length} shots pass; ${q.weak} weak`), summary);
    assert.ok(q.shots_passed > want.qc.rows_passed, `after ${q.shots_passed} > before ${want.qc.rows_passed}`);
    const drawn = (await canvasStats(page, '#chk-correction')).filter((c) => c.id === 'chk-chart-az-std');
    assert.ok(drawn.length && drawn[0].colours > 3, `the σ chart is drawn: ${JSON.stringify(drawn)}`);
    for (const width of [390, 1280]) {
      await page.setViewportSize({ width, height: 900 });
      await page.waitForTimeout(150);
      await page.locator('#chk-correction').screenshot({ path: screenshotPath(`correction-axial-${width}`) });
    }
  });

  it('runs MSA: the terms with estimate, posterior and prior σ, resolved', async () => {
    await page.check('#chk-correct-msa');
    await corrected('MSA');
    const want = await core('applyCsv', ex.calibration, ex.survey_csv, { correct: 'msa', reference_sigma: SIGMA });
    assert.ok(await page.isVisible('#chk-msa'));
    const terms = await page.$$eval('#chk-msa-table tbody tr', (trs) =>
      trs.map((tr) => ({ name: tr.dataset.term, resolved: tr.lastElementChild.textContent })),
    );
    const wantTerms = want.correction.runs.flatMap((r) => r.terms);
    assert.deepEqual(
      terms.map((t) => t.name),
      ['b_x', 'b_y', 'b_z', 's_x', 's_y', 's_z', 'delta_f', 'delta_dip_deg'],
    );
    assert.deepEqual(
      terms.map((t) => t.resolved.startsWith('✓')),
      wantTerms.map((t) => t.resolved),
    );
    const bz = wantTerms.find((t) => t.name === 'b_z');
    const row = await page.$eval('#chk-msa-table tr[data-term="b_z"]', (tr) => [...tr.cells].map((c) => c.textContent));
    assert.equal(row[2], `${bz.estimate.toFixed(1).replace('-', '\u2212')}\u00a0nT`);
    assert.equal(row[4], `${bz.prior_std.toFixed(1)}\u00a0nT`);
    const head = await page.$$eval('#chk-correction-table thead th', (ths) => ths.map((t) => t.textContent));
    assert.ok(head.includes('Az. after (°)') && !head.some((h) => h.startsWith('ΔBz')), `no ΔBz in MSA: ${head}`);
    await page.setViewportSize({ width: 1280, height: 900 });
    await page.locator('#chk-correction').screenshot({ path: screenshotPath('correction-msa-1280') });
  });

  it('downloads the corrected survey as the core’s CSV and JSON, and prints its summary', async () => {
    const want = await core('applyCsv', ex.calibration, ex.survey_csv, {
      correct: 'msa',
      reference_sigma: SIGMA,
      weak_azimuth_deg: 1,
      csv: true,
      witsml: true,
    });
    const csv = await read('#chk-corrected-csv');
    assert.match(csv.name, /corrected-msa\.csv$/);
    assert.equal(csv.text, want.csv);
    assert.ok(csv.text.split('\n')[2].includes('corrected_azimuth_deg,corrected_azimuth_std_deg'));
    // the example's shots have no md: no WITSML trajectory, and no button for one
    assert.equal(want.witsml, undefined);
    assert.ok(await page.$eval('#chk-corrected-witsml', (b) => b.hidden));
    const json = JSON.parse((await read('#chk-corrected-json')).text);
    assert.equal(json.witsml, undefined);
    assert.equal(json.correction.mode, 'msa');
    assert.deepEqual(json.correction.qc, want.correction.qc);
    await page.evaluate(() => {
      window.print = () => {
        window.printed = document.body.className;
      };
    });
    await page.click('#chk-corrected-print');
    assert.match(await page.evaluate(() => window.printed), /print-survey/);
    const printed = await page.textContent('#survey-print');
    assert.ok(printed.includes('Corrected survey') && printed.includes('MSA terms'), printed.slice(0, 200));
    assert.equal(await page.$$eval('#survey-print tbody tr', (t) => t.length), want.rows.length + 8);
    await page.emulateMedia({ media: 'print' });
    await page.screenshot({ path: screenshotPath('correction-print'), fullPage: true });
    await page.emulateMedia({ media: 'screen' });
  });

  it('says why a reference σ cannot be read, naming it', async () => {
    await page.fill('#chk-sig-f', 'abc');
    await page.dispatchEvent('#chk-sig-f', 'change');
    await page.waitForFunction(() => document.querySelector('#chk-error').textContent !== '', null, { timeout: 30000 });
    assert.match(await page.textContent('#chk-error'), /"abc" is not a number/);
    await page.fill('#chk-sig-f', '130');
    await page.dispatchEvent('#chk-sig-f', 'change');
    assert.deepEqual(problems, []);
  });

  it('takes the reference model for the correction’s σ, as the core’s table gives it', async () => {
    await page.waitForFunction(() => document.querySelector('#chk-error').textContent === '', null, { timeout: 30000 });
    await page.selectOption('#chk-reference', 'ifr1');
    await page.waitForFunction(
      () => document.querySelector('#chk-correction-summary').textContent.includes('Reference σ (IFR1)'),
      null,
      { timeout: 60000 },
    );
    // the σ fields are emptied: the model's σ, not the typed ones, reach the core
    for (const id of ['#chk-sig-f', '#chk-sig-dip', '#chk-sig-f-random', '#chk-sig-dip-random'])
      assert.equal(await page.inputValue(id), '', id);
    const want = await core('applyCsv', ex.calibration, ex.survey_csv, {
      correct: 'msa',
      reference_model: 'ifr1',
      weak_azimuth_deg: 1,
    });
    const typed = await core('applyCsv', ex.calibration, ex.survey_csv, { correct: 'msa', reference_sigma: SIGMA });
    assert.equal(want.reference_model, 'ifr1');
    assert.notDeepEqual(want.correction.reference_sigma, typed.correction.reference_sigma);
    const q = want.correction.qc;
    const summary = await page.textContent('#chk-correction-summary');
    assert.ok(summary.includes(`QC after${q.shots_passed} of ${want.rows.length} shots pass; ${q.weak} weak`), summary);
    const json = JSON.parse((await read('#chk-corrected-json')).text);
    assert.equal(json.reference_model, 'ifr1');
    assert.deepEqual(json.correction.reference_sigma, want.correction.reference_sigma);
    // HDGM has no field and dip σ in the OWSG models: the core says so
    await page.selectOption('#chk-reference', 'hdgm');
    await page.waitForFunction(() => document.querySelector('#chk-error').textContent !== '', null, { timeout: 30000 });
    assert.match(await page.textContent('#chk-error'), /no total field and dip σ for hdgm/);
    // none again: the typed σ are back
    await page.selectOption('#chk-reference', '');
    await page.waitForFunction(() => document.querySelector('#chk-error').textContent === '', null, { timeout: 30000 });
    assert.equal(await page.inputValue('#chk-sig-f'), '130');
    assert.deepEqual(problems, []);
  });
});

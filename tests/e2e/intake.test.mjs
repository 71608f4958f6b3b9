// Real files in the Calibrate view: a logger's Gx…Bz file and a spreadsheet's decimal-comma
// export are read by the core's rules (streamed in chunks by the worker), both triads are
// calibrated, and the interpretations are said with the other warnings.
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, before, describe, it } from 'node:test';
import { assertDrew, cell, dropFile, settled, warningCodes } from './calibrate-helpers.mjs';
import { FIXTURES, foreignRequests, screenshotPath, startPage, stopPage } from './helpers.mjs';

const LOGGER = join(FIXTURES, 'logger-Bx.csv');
const EXCEL = join(FIXTURES, 'excel-decimal-comma.csv');
let server, chrome, page, problems, scratch;

before(async () => {
  scratch = mkdtempSync(join(tmpdir(), 'drillcal-e2e-intake-'));
  ({ server, chrome, page, problems } = await startPage('#calibrate'));
});
after(async () => {
  await stopPage({ server, chrome });
  rmSync(scratch, { recursive: true, force: true });
});

const VALUE = /^−?\d+\.\d+ ± \d+\.\d+/;
async function bothTriads() {
  for (const s of ['g', 'h'])
    for (const name of ['m_xx', 'm_yz', 'm_zz', 'b_x', 'b_z'])
      assert.match(await cell(page, s, name), VALUE, `${s} ${name}`);
}

describe('real files (intake)', () => {
  it('takes a dropped logger file (preamble, time column, Gx…Bz): both triads, the interpretations said', async () => {
    await dropFile(page, LOGGER);
    await settled(page);
    assert.equal(await page.textContent('#cal-error'), '');
    assert.match(
      await page.textContent('#cal-source'),
      /^logger-Bx\.csv — 24 rows, no table angles; steps run sf relative/,
    );
    await bothTriads();
    assert.deepEqual(await warningCodes(page), ['preamble', 'columns_read_as', 'ignored_columns']);
    const w = await page.textContent('#cal-warnings');
    assert.match(w, /line 3: Bx, By, Bz read as the magnetometer \(hx, hy, hz\)/);
    assert.match(w, /lines 1–2 above the header skipped/);
    assert.match(w, /columns kept and ignored: Time \[s\]/);
    assert.doesNotMatch(w, /\(CSV lines? /, 'a message naming its lines gets no second list');
    assert.ok(await page.isVisible('#cal-warnings'));
    assert.deepEqual(await assertDrew(page, '#cal-view'), ['cal-chart-dip', 'cal-chart-modulus', 'cal-chart-residual']);
    await page.screenshot({ path: screenshotPath('intake-logger-Bx'), fullPage: true });
  });

  it('takes a spreadsheet export (BOM, ";", decimal commas, CRLF) and reads the numbers as the plain file has them', async () => {
    await page.setInputFiles('#cal-file', EXCEL);
    await settled(page);
    assert.equal(await page.textContent('#cal-error'), '');
    assert.match(
      await page.textContent('#cal-source'),
      /^excel-decimal-comma\.csv — 24 rows with table angles; steps run sf za xa/,
    );
    await bothTriads();
    assert.deepEqual(await warningCodes(page), ['decimal_comma']);
    assert.match(
      await page.textContent('#cal-warnings'),
      /numbers with a decimal comma read as decimals \(columns separated by ';'\), from line 2/,
    );
    await page.screenshot({ path: screenshotPath('intake-decimal-comma'), fullPage: true });
    const table = await page.textContent('#cal-table tbody');

    // the same run as the simulator writes it: the same parameters to the last digit shown
    const text = readFileSync(EXCEL, 'utf8')
      .replace(/^\ufeff/, '')
      .replace(/,/g, '.')
      .replace(/;/g, ',')
      .replace(/\r\n/g, '\n')
      .replace(/^,+\n/m, '');
    const plain = join(scratch, 'plain.csv');
    writeFileSync(plain, text);
    await page.setInputFiles('#cal-file', plain);
    await settled(page);
    assert.match(await page.textContent('#cal-source'), /^plain\.csv — 24 rows/);
    assert.deepEqual(await warningCodes(page), []);
    assert.equal(await page.textContent('#cal-table tbody'), table);
  });

  it('streams a file in chunks: a bad row far down is named by its line and column', async () => {
    const lines = readFileSync(join(FIXTURES, 'bumped-gx.csv'), 'utf8')
      .split('\n')
      .filter((l) => l && !l.startsWith('#'));
    const rows = [];
    for (let i = 0; rows.length < 60000; i++) rows.push(lines[1 + (i % (lines.length - 1))]);
    rows[50000] = rows[50000].replace(/^([^,]*,[^,]*,[^,]*,)[^,]*/, '$1oops'); // gx of CSV line 50 002
    const file = join(scratch, 'bad-far-down.csv');
    writeFileSync(file, `${lines[0]}\n${rows.join('\n')}\n`);
    await page.setInputFiles('#cal-file', file);
    await settled(page);
    assert.match(await page.textContent('#cal-error'), /^line 50002, column 4 \(gx\): "oops" is not a number/);
  });

  it('requested nothing outside its own origin and logged no errors', async () => {
    assert.deepEqual(foreignRequests(chrome.requests, new URL(server.url).origin), []);
    assert.deepEqual(problems, []);
  });
});

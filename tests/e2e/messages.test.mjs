// What the page says for what a user meets: the dip with a decimal comma, Table 1's notes
// at 73° only, the steps the cross-axis list serves, a binary file, a foreign JSON, a
// constant temperature column, a reversed job range, and greyed results after a refusal.
import assert from 'node:assert/strict';
import { after, before, describe, it } from 'node:test';
import { enterDip, startPage, stopPage } from './helpers.mjs';

let ctx;
before(async () => {
  ctx = await startPage();
});
after(() => stopPage(ctx));

const PNG = [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0, 0, 0, 0x0d, 0x49, 0x48, 0x44, 0x52, 0, 0, 1, 0];
const drop = (page, sel, name, bytes) =>
  page.evaluate(
    ({ sel, name, bytes }) => {
      const dt = new DataTransfer();
      dt.items.add(new File([new Uint8Array(bytes)], name));
      document
        .querySelector(sel)
        .dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
    },
    { sel, name, bytes },
  );
const calibrated = (page) =>
  page.waitForFunction(
    () =>
      document.querySelector('#cal-progress').hidden &&
      (!document.querySelector('#cal-results').hidden || document.querySelector('#cal-error').textContent),
    null,
    { timeout: 60000 },
  );

describe('messages and words', () => {
  it('reads a dip with a decimal comma, as the CSV intake does', async () => {
    const { page } = ctx;
    await enterDip(page, '73,5');
    assert.equal(await page.textContent('#prof-error'), '');
    assert.equal(await page.textContent('#prof-dip-shown'), '73.50°');
  });

  it("quotes the paper's Table 1 notes at its dip only", async () => {
    const { page } = ctx;
    await enterDip(page, '73');
    assert.match(await page.textContent('#prof-params-table'), /differs from the paper's Table 1/);
    await enterDip(page, '0');
    assert.doesNotMatch(await page.textContent('#prof-params-table'), /Table 1/);
  });

  it('lists every parameter the cross-axis common list serves, at −35°', async () => {
    const { page } = ctx;
    await enterDip(page, '-35');
    const serves = await page.$$eval('#prof-list-common tbody td.serves', (tds) =>
      tds.map((t) => t.textContent).join(' '),
    );
    const steps = await page.$$eval('#prof-list-common tbody tr td:nth-child(5)', (tds) =>
      tds.map((t) => t.textContent).join(' '),
    );
    for (const p of ['mzz', 'bz', 'ψ']) assert.ok(serves.includes(p), `${p} in ${serves}`);
    assert.match(steps, /xa/);
    await enterDip(page, '73');
  });

  it('calls a PNG dropped as a calibration run not a text file, and greys the results shown', async () => {
    const { page } = ctx;
    await page.click('#tab-calibrate');
    await page.click('#cal-load-example');
    await calibrated(page);
    assert.ok(!(await page.$eval('#cal-results', (e) => e.classList.contains('stale'))));
    // the scaled condition number first, the raw one in its tooltip
    const cond = await page.$eval('#cal-table tr.stat:has(th:text-is("condition number (scaled)")) td span', (s) => [
      s.textContent,
      s.title,
    ]);
    assert.match(cond[1], /^raw \(unscaled columns\): /);
    await drop(page, '#cal-drop', 'photo.png', PNG);
    await calibrated(page);
    const msg = await page.textContent('#cal-error');
    assert.match(msg, /not a text file: a PNG image/);
    assert.match(msg, /The results below are from the previous run\./);
    assert.ok(await page.$eval('#cal-results', (e) => e.classList.contains('stale')), 'greyed');
  });

  it('says a constant temperature column was read, with no panel', async () => {
    const { page } = ctx;
    const csv = await page.evaluate(async () => {
      const core = await import('./pkg/drillcal.js');
      await core.default();
      const text = core.simulate({ dip: '73', profile: 'common', seed: 1, noise_g: 0.001, noise_h: 0.001 }).csv;
      const lines = text.split('\n').filter((l) => l && !l.startsWith('#'));
      return `${lines[0]},temp_C\n${lines
        .slice(1)
        .map((l) => `${l},25.1`)
        .join('\n')}\n`;
    });
    await drop(page, '#cal-drop', 'constant-temp.csv', [...Buffer.from(csv)]);
    await page.waitForFunction(() => document.querySelector('#cal-source').textContent.startsWith('constant-temp.csv'));
    assert.match(await page.textContent('#cal-warnings'), /temperature 25\.1 °C throughout: no temperature model/);
    assert.ok(await page.isHidden('#temp-panel'), 'no temperature panel');
  });

  it('refuses a job range whose low end is above its high end', async () => {
    const { page } = ctx;
    await page.selectOption('#cal-example-kind', 'oven');
    await page.click('#cal-load-example');
    await calibrated(page);
    await page.fill('#temp-job-low', '120');
    await page.fill('#temp-job-high', '30');
    await page.waitForFunction(() => /above the high end/.test(document.querySelector('#temp-coverage').textContent));
    assert.doesNotMatch(await page.textContent('#temp-coverage'), /inside the calibrated range/);
    await page.selectOption('#cal-example-kind', 'table');
  });

  it('calls a foreign JSON what it is, with one prefix', async () => {
    const { page } = ctx;
    await page.click('#tab-check');
    await drop(page, '#chk-cal-drop', 'hello.json', [...Buffer.from('{"hello":1}')]);
    await page.waitForFunction(() => document.querySelector('#chk-error').textContent !== '');
    const msg = await page.textContent('#chk-error');
    assert.match(msg, /^calibration: not a drillcal calibration file: .*\(its keys: hello\)/);
    assert.doesNotMatch(msg, /calibration: calibration:/);
  });
});

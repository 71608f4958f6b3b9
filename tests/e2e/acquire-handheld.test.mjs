// The Acquire view's hand-held mode, driven from the keyboard at 390 px and 1280 px: the
// Demo device plays the core's hand-held stream (an instrument held still at random
// attitudes, seed 4); the view says where to point next, fills the coverage cells and
// the roll sectors as shots are taken, names a repeated shot, and the session says
// enough by itself with a pass verdict; the export has no table angles and the core
// calibrates it. Screenshots: tests/e2e/screenshots/acquire-handheld-*.png.
import assert from 'node:assert/strict';
import { after, before, describe, it } from 'node:test';
import { browser, callCore, openPage, screenshotPath, serve } from './helpers.mjs';

let server;
before(async () => {
  server = await serve();
});
after(() => server?.close());

const rows = (page) => page.$$eval('#acq-stations tbody tr', (trs) => trs.length);
const overflow = (page) => page.evaluate(() => document.scrollingElement.scrollWidth - window.innerWidth);

for (const width of [390, 1280]) {
  describe(`Acquire view, hand-held, at ${width} px`, () => {
    let chrome, page, problems;
    before(async () => {
      chrome = await browser({ viewport: { width, height: 900 } });
      ({ page, problems } = await openPage(chrome.context, server.url));
    });
    after(() => chrome?.close());

    it('guides the shots by coverage and stops by itself with enough', async () => {
      await page.click('#tab-acquire');
      await page.focus('#acq-profile');
      await page.selectOption('#acq-profile', 'handheld');
      await page.focus('#acq-source-demo');
      await page.keyboard.press('Space');
      await page.fill('#acq-seed', '4');
      // no table to set wrong in hand-held mode: the demo's wrong-orientation field is hidden
      assert.equal(await page.isVisible('#acq-seed'), true);
      assert.equal(await page.isVisible('#acq-wrong'), false);
      await page.selectOption('#acq-speed', '10'); // a shot every ~0.45 s: each one rendered
      await page.evaluate(() => {
        window.__said = [];
        const el = document.getElementById('acq-wrong-note');
        new MutationObserver(() => window.__said.push(el.textContent)).observe(el, {
          childList: true,
          characterData: true,
          subtree: true,
        });
      });
      await page.focus('#acq-connect');
      await page.keyboard.press('Enter');
      await page.waitForFunction(() => document.querySelectorAll('#acq-stations tbody tr').length >= 6, null, {
        timeout: 60000,
      });
      assert.equal(await page.textContent('#acq-next-title'), 'Next shot');
      assert.match(await page.textContent('#acq-next'), /^Point the nose .* and roll to \d+°/);
      assert.match(await page.textContent('#acq-missing'), /^Still needed: coverage: g \d+ of 24 cells \(18 needed\)/);
      assert.equal(await page.isVisible('#acq-table'), false, 'no table dials in hand-held mode');
      await page.screenshot({ path: screenshotPath(`acquire-handheld-shots-${width}`), fullPage: true });
      await page
        .locator('.acq-coverage-box')
        .screenshot({ path: screenshotPath(`acquire-handheld-coverage-${width}`) });
      await page.waitForFunction(
        () => /^Enough after \d+ stations/.test(document.querySelector('#acq-next').textContent),
        null,
        {
          timeout: 90000,
        },
      );
      await page.waitForTimeout(200); // the last render
      const n = await rows(page);
      assert.ok(n >= 20 && n < 80, `${n} stations to enough`);
      assert.match(await page.textContent('#acq-verdict'), /^Pass: worst σ \S+ against the target \S+/);
      assert.equal(await page.textContent('#acq-missing'), 'Enough: coverage, verdict and σ all met.');
      const hit = await page.$$eval('#acq-coverage path.cell.hit', (p) => p.length);
      assert.ok(hit >= 18 + 18 + 6, `cells filled: ${hit}`);
      assert.equal(await page.$$eval('#acq-coverage path.cell', (p) => p.length), 24 + 24 + 8);
      assert.match(
        await page.textContent('#acq-coverage-text'),
        /^Cells hit: g (1[89]|2\d) of 24, h (1[89]|2\d) of 24/,
      );
      const said = await page.evaluate(() => window.__said);
      assert.ok(
        said.some((s) => /^Not taken: this shot repeats station \d+/.test(s)),
        `a repeated shot was named: ${said.join(' | ')}`,
      );
      assert.ok((await overflow(page)) <= 0, `sideways scroll at ${width} px`);
      await page.screenshot({ path: screenshotPath(`acquire-handheld-done-${width}`), fullPage: true });
      await page.setViewportSize({ width, height: 1400 });
      await page.locator('.acq-next-box').scrollIntoViewIfNeeded();
      await page.screenshot({ path: screenshotPath(`acquire-handheld-done-view-${width}`) });
      assert.deepEqual(problems, []);
    });

    it('exports the shots without table angles, and the core calibrates them', async () => {
      if (await page.isEnabled('#acq-disconnect')) await page.click('#acq-disconnect');
      const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#acq-export-csv')]);
      const { readFileSync } = await import('node:fs');
      const csv = readFileSync(await dl.path(), 'utf8');
      assert.match(csv.split('\n')[0], /^gx,gy,gz,hx,hy,hz,count/);
      const report = await callCore(page, 'calibrateCsv', csv);
      assert.ok(report && typeof report === 'object', 'calibrate reads the session CSV');
    });
  });
}

// Adaptive mode through the page's Demo device: the simulated operator follows the
// session's proposed next orientation (the core's DemoDevice in the worker, handed each
// next orientation as an operator reads it off the screen) and the session runs to its
// stop rule by itself, in fewer stations than the dual profile's 24, every 4th first set
// wrong and named. At 1280 px the session is disconnected midway and Reconnect goes on
// where the operator stopped (the orientations asked are kept with the session); then a
// reload resumes it from storage with the same stations. Screenshots:
// tests/e2e/screenshots/acquire-adaptive-*.png.
import assert from 'node:assert/strict';
import { after, before, describe, it } from 'node:test';
import { browser, openPage, screenshotPath, serve } from './helpers.mjs';

let server;
before(async () => {
  server = await serve();
});
after(() => server?.close());

const rows = (page) => page.$$eval('#acq-stations tbody tr', (trs) => trs.length);
const status = (page) => page.textContent('#acq-status');
const overflow = (page) => page.evaluate(() => document.scrollingElement.scrollWidth - window.innerWidth);

async function start(page, speed) {
  await page.click('#tab-acquire');
  await page.selectOption('#acq-profile', 'adaptive');
  await page.fill('#acq-dip', '73');
  await page.check('#acq-source-demo');
  await page.selectOption('#acq-speed', speed);
  await page.fill('#acq-seed', '5');
  await page.fill('#acq-wrong', '4');
  await page.evaluate(() => {
    window.__wrong = 0;
    const el = document.getElementById('acq-wrong-note');
    new MutationObserver(() => {
      if (/^Wrong orientation, not taken/.test(el.textContent)) window.__wrong += 1;
    }).observe(el, { childList: true, characterData: true, subtree: true });
  });
  await page.click('#acq-connect');
}

const finished = (page) =>
  page.waitForFunction(() => /whole stream/.test(document.querySelector('#acq-status').textContent), null, {
    timeout: 90000,
  });

async function checkDone(page, width) {
  await page.waitForTimeout(200); // the last render
  const n = await rows(page);
  assert.ok(n >= 9 && n < 24, `adaptive mode took ${n} stations`);
  assert.match(await page.textContent('#acq-next'), new RegExp(`^All ${n} stations taken`));
  const verdict = await page.textContent('#acq-verdict');
  const m = verdict.match(/worst σ (\S+) against the target (\S+) \(session done\)/);
  assert.ok(m, verdict);
  // the stop rule is the σ on screen: the worst σ is at or below the target shown
  const num = (s) => Number(s.replace(/\u2212/g, '-').replace(/[\s\u00a0\u202f]/g, ''));
  assert.ok(num(m[1]) <= num(m[2]), `worst σ ${m[1]} against the target ${m[2]}`);
  assert.ok((await page.evaluate(() => window.__wrong)) >= 1, 'a wrong orientation was named');
  assert.ok((await overflow(page)) <= 0, `sideways scroll at ${width} px`);
  return n;
}

for (const width of [390, 1280]) {
  describe(`Adaptive mode through the Demo device at ${width} px`, () => {
    let chrome, page, problems;
    before(async () => {
      chrome = await browser({ viewport: { width, height: 900 } });
      ({ page, problems } = await openPage(chrome.context, server.url));
    });
    after(() => chrome?.close());

    it('the operator follows the proposals and the session stops by itself', async () => {
      // 10× real time: each wrong dwell stays on screen long enough to be read
      if (width === 390) {
        await start(page, '10');
        await finished(page);
      } else {
        await start(page, '10');
        await page.waitForFunction(() => document.querySelectorAll('#acq-stations tbody tr').length >= 3, null, {
          timeout: 60000,
        });
        await page.click('#acq-disconnect');
        await page.waitForFunction(() => /^Disconnected/.test(document.querySelector('#acq-status').textContent));
        const kept = await rows(page);
        assert.ok(kept >= 3 && kept < 9, `stations before the disconnect: ${kept}`);
        await page.screenshot({ path: screenshotPath('acquire-adaptive-disconnected-1280'), fullPage: true });
        await page.click('#acq-connect'); // Reconnect: the operator goes on where it stopped
        await finished(page);
      }
      const n = await checkDone(page, width);
      await page.screenshot({ path: screenshotPath(`acquire-adaptive-done-${width}`), fullPage: true });
      if (width === 1280) {
        const before = await page.textContent('#acq-stations tbody');
        await page.reload();
        await page.waitForSelector('html[data-ready="true"]');
        await page.click('#tab-acquire');
        assert.match(await page.textContent('#acq-resume-text'), /profile adaptive, dip 73°/);
        await page.click('#acq-resume-go');
        await page.waitForFunction((k) => document.querySelectorAll('#acq-stations tbody tr').length === k, n);
        assert.equal(await page.textContent('#acq-stations tbody'), before);
        assert.match(await status(page), new RegExp(`^Resumed from the stored log: ${n} stations`));
      }
      assert.deepEqual(problems, []);
    });
  });
}

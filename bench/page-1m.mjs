#!/usr/bin/env node
// scratch: drops a file into the page's Calibrate view and logs when each progress stage starts
import { browser, openPage, serve } from '../tests/e2e/helpers.mjs';
const file = process.argv[2];
const server = await serve();
const chrome = await browser();
try {
  const { page } = await openPage(chrome.context, server.url);
  await page.click('#tab-calibrate');
  for (let run = 0; run < 2; run++) {
    await page.evaluate(() => {
      window.__log = [];
      const t0 = performance.now();
      window.__t0 = null;
      const obs = new MutationObserver(() => {
        const l = document.querySelector('#progress-label').textContent.replace(/\d+\s?%/, '');
        const last = window.__log.at(-1);
        if (!last || last[0] !== l) window.__log.push([l, performance.now()]);
      });
      obs.observe(document.querySelector('#progress'), { subtree: true, childList: true, characterData: true, attributes: true });
      window.__obs = obs;
    });
    await page.setInputFiles('#file', file);
    await page.waitForFunction(() => document.querySelector('#progress').hidden && window.__log.length > 0, null, { timeout: 120000, polling: 20 });
    const log = await page.evaluate(() => { window.__obs.disconnect(); const t0 = window.__log[0][1]; return [...window.__log.map(([l, t]) => [l, Math.round(t - t0)]), ['done', Math.round(performance.now() - t0)], ['source', document.querySelector('#calib-source')?.textContent]]; });
    console.log(JSON.stringify(log));
  }
} finally {
  await chrome.close();
  server.close();
}

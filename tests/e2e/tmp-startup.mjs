import { browser, serve } from './helpers.mjs';
const server = await serve();
const chrome = await browser();
try {
  for (let i = 0; i < 6; i++) {
    const page = await chrome.context.newPage();
    await page.goto(server.url);
    await page.waitForSelector('html[data-ready="true"]');
    const r = await page.evaluate(() => {
      const m = (n) => performance.getEntriesByName(n)[0]?.startTime;
      const nav = performance.getEntriesByType('navigation')[0];
      const res = performance.getEntriesByType('resource').map((e) => [e.name.split('/').pop(), Math.round(e.startTime), Math.round(e.responseEnd), e.transferSize]);
      return { core: m('drillcal:core-ready'), table: m('drillcal:first-table'), dcl: nav.domContentLoadedEventEnd, resp: nav.responseEnd, res };
    });
    console.log(JSON.stringify(r));
    await page.close();
  }
} finally { await chrome.close(); server.close(); }

#!/usr/bin/env node
// Serves www/, opens it in headless Chromium and times the wasm core in the page.
// Prints one JSON line. Needs www/pkg built (bash scripts/build-web.sh).
//   node bench/wasm-bench.mjs
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { gzipSync } from 'node:zlib';
import { browser, DIST_HTML, openPage, serve, WWW } from '../tests/e2e/helpers.mjs';

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};
const round = (x, d = 3) => +x.toFixed(d);

const wasm = readFileSync(join(WWW, 'pkg', 'drillcal_bg.wasm'));
const server = await serve();
const chrome = await browser();
try {
  // time to the first results table: performance mark set by main.js, relative to navigation start
  async function firstTable(cache) {
    const times = [];
    for (let i = 0; i < 5; i++) {
      const page = await chrome.context.newPage();
      const cdp = await chrome.context.newCDPSession(page);
      await cdp.send('Network.setCacheDisabled', { cacheDisabled: !cache });
      await page.goto(server.url);
      await page.waitForSelector('html[data-ready="true"]');
      times.push(
        await page.evaluate(() =>
          ['drillcal:core-ready', 'drillcal:first-table'].map((m) => performance.getEntriesByName(m)[0].startTime),
        ),
      );
      await page.close();
    }
    return times;
  }
  const cold = await firstTable(false);
  const warm = await firstTable(true);
  // the single file from disk (dist/drillcal.html, node scripts/single-file.mjs), where built
  const fromFile = [];
  for (let i = 0; existsSync(DIST_HTML) && i < 5; i++) {
    const page = await chrome.context.newPage();
    await page.goto(pathToFileURL(DIST_HTML).href);
    await page.waitForSelector('html[data-ready="true"]');
    fromFile.push(
      await page.evaluate(() =>
        ['drillcal:core-ready', 'drillcal:first-table'].map((m) => performance.getEntriesByName(m)[0].startTime),
      ),
    );
    await page.close();
  }

  const { page } = await openPage(chrome.context, server.url);
  const inPage = await page.evaluate(async () => {
    const core = await import('./pkg/drillcal.js'); // pkg's own copy (the page's is in app.js)
    await core.default();
    // the first profile() of a fresh instance: what the page's first table waits for
    const module = await WebAssembly.compileStreaming(fetch('./pkg/drillcal_bg.wasm'));
    const firstCall = [];
    for (let i = 0; i < 5; i++) {
      const fresh = await import(`./pkg/drillcal.js?fresh=${i}`);
      fresh.initSync({ module });
      const t0 = performance.now();
      fresh.profile('73', { dwell_s: 30, move_rate_deg_s: 10 }, 361);
      firstCall.push(performance.now() - t0);
    }
    const time = (n, f) => {
      f(); // warm-up
      const t = [];
      for (let i = 0; i < n; i++) {
        const t0 = performance.now();
        f();
        t.push(performance.now() - t0);
      }
      return t;
    };
    const out = {
      firstCall,
      profile: time(50, () => core.profile('73', { dwell_s: 30, move_rate_deg_s: 10 }, 361)),
      sweep: time(10, () => core.dilutionSweep(181)),
    };
    if (core.calibrateCsv && core.simulate) {
      const example = core.simulate({ dip: '73', profile: 'common', seed: 1, noise_g: 0.001, noise_h: 0.001 }).csv;
      out.calibrateExample = time(20, () => core.calibrateCsv(example, { corrected_csv: true }));
      const lines = core
        .simulate({ dip: '73', profile: 'dual', seed: 2, noise_g: 0.001, noise_h: 0.001 })
        .csv.split('\n')
        .filter((l) => l && !l.startsWith('#'));
      const rows = [];
      for (let i = 0; rows.length < 100000; i++) rows.push(lines[1 + (i % (lines.length - 1))]);
      const big = `${lines[0]}\n${rows.join('\n')}\n`;
      out.calibrate100k = time(3, () => core.calibrateCsv(big, { corrected_csv: false }));
      out.bigBytes = big.length;
      // end to end through the page: worker read + calibrate + post + draw
      const e2e = [];
      const file = new File([big], 'big.csv', { type: 'text/csv' });
      document.querySelector('#tab-calibrate').click();
      for (let i = 0; i < 3; i++) {
        const t0 = performance.now();
        const dt = new DataTransfer();
        dt.items.add(file);
        document
          .querySelector('#cal-drop')
          .dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
        await new Promise((r) => requestAnimationFrame(r));
        while (!document.querySelector('#cal-progress').hidden) await new Promise((r) => setTimeout(r, 5));
        e2e.push(performance.now() - t0);
      }
      out.pageCalibrate100k = e2e;
    }
    if (core.AcquireSession && core.DemoDevice) {
      // the live session's update after the 24th station (issue 31: ≤ 15 ms in the page): an
      // adaptive session that never stops (target 10⁻¹²), fed by the Demo device's operator
      // one line at a time; the push whose line completes the 24th dwell is the update (the
      // station, the calibration of 24 stations, the next proposal over the candidates, the
      // events to JS). Then the 24th is retaken and taken again, 11 times.
      out.live24 = {};
      for (const candidates of ['profiles', 'grid15']) {
        const options = { profile: 'adaptive', dip_deg: 73, seed: 1, candidates, target: 1e-12 };
        const session = new core.AcquireSession(options);
        const device = new core.DemoDevice(options);
        session.push(device.start());
        const ask = () => {
          const snap = session.snapshot();
          return device.go(snap.stations.length, snap.next.ai, snap.next.am, snap.next.ao);
        };
        const station = () => {
          for (const line of ask().split(/(?<=\n)/)) {
            const t0 = performance.now();
            const events = session.push(line);
            const dt = performance.now() - t0;
            if (events.some((e) => e.kind === 'station')) return dt;
          }
          throw new Error(`the Demo device's operator made no station (${candidates})`);
        };
        while (session.snapshot().stations.length < 23) station();
        const times = [];
        for (let i = 0; i < 11; i++) {
          times.push(station());
          if (session.snapshot().stations.length !== 24) throw new Error('the live bench did not reach 24 stations');
          ask(); // the operator turns to the 25th proposal (not read), then back for the retake
          session.retake(23);
        }
        session.free();
        device.free();
        out.live24[candidates] = times;
      }
    }
    return out;
  });

  // the benchmark's 1,000,008-row file (scripts/bench.sh writes it) dropped into the page, in
  // a fresh page each time (a fresh worker: its first calibration): from the file chosen to
  // the results drawn, and when the calibration stage began (the file read and parsed)
  const big = join(WWW, '..', 'bench', 'out', 'dual1m.csv');
  const page1m = [];
  for (let i = 0; existsSync(big) && i < 3; i++) {
    const { page: p } = await openPage(chrome.context, server.url);
    await p.click('#tab-calibrate');
    await p.evaluate(() => {
      const log = [];
      window.__stages = log;
      new MutationObserver(() => {
        const label = document.querySelector('#cal-progress-label').textContent.replace(/[\d\s]+%$/, '');
        if (log.at(-1)?.[0] !== label) log.push([label, performance.now()]);
      }).observe(document.querySelector('#cal-progress'), {
        subtree: true,
        childList: true,
        characterData: true,
        attributes: true,
      });
    });
    await p.setInputFiles('#cal-file', big);
    await p.waitForFunction(() => document.querySelector('#cal-progress').hidden && window.__stages.length > 0, null, {
      timeout: 120000,
      polling: 10,
    });
    page1m.push(
      await p.evaluate(() => {
        const [t0, calibrating] = [
          window.__stages[0][1],
          window.__stages.find(([l]) => l.startsWith('Calibrating'))?.[1],
        ];
        return {
          total: performance.now() - t0,
          read: calibrating - t0,
          rows: document.querySelector('#cal-source').textContent,
        };
      }),
    );
    await p.close();
  }

  const result = {
    bench: 'drillcal-wasm',
    chromium: chrome.context.browser()?.version() ?? null,
    wasm_bytes: wasm.length,
    wasm_gzip_bytes: gzipSync(wasm, { level: 9 }).length,
    profile_73_361_ms_median50: round(median(inPage.profile)),
    profile_73_first_call_ms_median5: round(median(inPage.firstCall), 1),
    dilution_sweep_181_ms_median10: round(median(inPage.sweep)),
    first_table_ms_median5_no_cache: round(median(cold.map((t) => t[1])), 1),
    first_table_ms_median5_cached: round(median(warm.map((t) => t[1])), 1),
    // of which: until the core is loaded (modules, wasm compiled and instantiated)
    first_table_core_ready_ms_median5_cached: round(median(warm.map((t) => t[0])), 1),
  };
  if (fromFile.length) {
    Object.assign(result, {
      first_table_ms_median5_file: round(median(fromFile.map((t) => t[1])), 1),
      first_table_core_ready_ms_median5_file: round(median(fromFile.map((t) => t[0])), 1),
    });
  }
  if (inPage.calibrateExample) {
    Object.assign(result, {
      calibrate_example_12_rows_ms_median20: round(median(inPage.calibrateExample)),
      calibrate_100k_rows_ms_median3: round(median(inPage.calibrate100k), 1),
      calibrate_100k_rows_bytes: inPage.bigBytes,
      page_calibrate_100k_rows_ms_median3: round(median(inPage.pageCalibrate100k), 1),
    });
  }
  if (inPage.live24) {
    Object.assign(result, {
      live_24_update_profiles_ms_median11: round(median(inPage.live24.profiles)),
      live_24_update_grid15_ms_median11: round(median(inPage.live24.grid15)),
    });
  }
  if (page1m.length) {
    if (!/1000008 rows/.test(page1m[0].rows))
      throw new Error(`the 1M-row page run did not calibrate: ${page1m[0].rows}`);
    Object.assign(result, {
      page_calibrate_1m_rows_ms_median3: round(median(page1m.map((r) => r.total)), 1),
      page_calibrate_1m_rows_read_parse_ms_median3: round(median(page1m.map((r) => r.read)), 1),
    });
  }
  console.log(JSON.stringify(result));
} finally {
  await chrome.close();
  server.close();
}

// Shared e2e plumbing: a static server for www/, headless Chromium, DOM readers.
import { spawn } from 'node:child_process';
import { mkdirSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

export const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
export const WWW = join(ROOT, 'www');
export const DIST_HTML = join(ROOT, 'dist', 'drillcal.html');
export const SHOTS = join(ROOT, 'tests', 'e2e', 'screenshots');
export const FIXTURES = join(ROOT, 'tests', 'e2e', 'fixtures');

/** Serves `dir` on an ephemeral port; resolves { url, close }. */
export function serve(dir = WWW) {
  return new Promise((ok, fail) => {
    const proc = spawn('python3', ['-m', 'http.server', '0', '--bind', '127.0.0.1', '--directory', dir], {
      env: { ...process.env, PYTHONUNBUFFERED: '1' },
      stdio: ['ignore', 'pipe', 'pipe'],
    });
    let out = '';
    const timer = setTimeout(() => fail(new Error(`http.server did not start: ${out}`)), 10000);
    proc.stdout.on('data', (chunk) => {
      out += chunk;
      const m = out.match(/port (\d+)/);
      if (m) {
        clearTimeout(timer);
        ok({ url: `http://127.0.0.1:${m[1]}/`, close: () => proc.kill() });
      }
    });
    proc.stderr.resume(); // request log
    proc.on('error', fail);
  });
}

export const CHROMIUM_ARGS = [
  '--headless',
  '--no-sandbox',
  '--disable-gpu',
  '--disable-quic',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
];

/**
 * A persistent headless Chromium context in a fresh profile; close() also removes the profile.
 * `requests` records every request of every page and worker of the context.
 */
export async function browser(options = {}) {
  const profile = mkdtempSync(join(tmpdir(), 'drillcal-e2e-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: '/usr/bin/chromium',
    headless: true,
    args: CHROMIUM_ARGS,
    viewport: { width: 1360, height: 900 },
    acceptDownloads: true,
    ...options,
  });
  const requests = [];
  context.on('request', (r) => requests.push(r.url()));
  return {
    context,
    requests,
    close: async () => {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

/**
 * Calls the core's `fn` in the page: pkg/drillcal.js initialised there (the page runs its
 * own copy, bundled into app.js; both load the same wasm).
 */
export const callCore = (page, fn, ...args) =>
  page.evaluate(
    async ({ fn, args }) => {
      const core = await import('./pkg/drillcal.js');
      await core.default();
      return core[fn](...args);
    },
    { fn, args },
  );

/** The requests that left `origin` (a page's own blob: and data: URLs stay inside). */
export function foreignRequests(requests, origin) {
  const own = origin === 'file://' ? ['file://', 'blob:null/', 'data:'] : [`${origin}/`, `blob:${origin}/`, 'data:'];
  return requests.filter((u) => !own.some((p) => u.startsWith(p)));
}

/** Opens a page that records every request and every console error / page error. */
export async function openPage(context, url) {
  const page = await context.newPage();
  const requests = [];
  const problems = [];
  page.on('request', (r) => requests.push(r.url()));
  page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(`console: ${m.text()}`);
  });
  await page.goto(url);
  await page.waitForSelector('html[data-ready="true"]', { timeout: 20000 });
  return { page, requests, problems };
}

export function screenshotPath(name) {
  mkdirSync(SHOTS, { recursive: true });
  return join(SHOTS, `${name}.png`);
}

const num = (s) => parseFloat(String(s).replace('\u2212', '-'));

/** The profile results table and group maxima, as numbers. */
export async function readProfile(page) {
  const raw = await page.evaluate(() => ({
    dip: document.querySelector('#prof-dip-shown').textContent,
    rows: [...document.querySelectorAll('#prof-params-table tbody tr')].map((tr) => ({
      name: tr.dataset.param,
      common: tr.querySelector('[data-col="common"]').textContent,
      dilution: tr.querySelector('[data-col="dilution"]').textContent,
      tie: !!tr.querySelector('.tie-mark'),
    })),
    maxima: Object.fromEntries(
      ['scale', 'misalignment', 'bias', 'alignment'].map((g) => [
        g,
        document.querySelector(`#prof-max-${g}`).firstChild.textContent,
      ]),
    ),
  }));
  return {
    dip: num(raw.dip),
    common: Object.fromEntries(raw.rows.map((r) => [r.name, num(r.common)])),
    dilution: Object.fromEntries(raw.rows.map((r) => [r.name, num(r.dilution)])),
    ties: raw.rows.filter((r) => r.tie).map((r) => r.name),
    maxima: Object.fromEntries(Object.entries(raw.maxima).map(([k, v]) => [k, num(v)])),
    text: raw,
  };
}

/** fetch(url) from the page: how it ended and the CSP violation it raised, if any. */
export function fetchBlocked(page, url) {
  return page.evaluate(async (u) => {
    const violations = [];
    document.addEventListener('securitypolicyviolation', (e) =>
      violations.push({ directive: e.effectiveDirective, blocked: e.blockedURI }),
    );
    let outcome;
    try {
      await fetch(u);
      outcome = 'fetched';
    } catch (err) {
      outcome = `rejected: ${err.name}`;
    }
    await new Promise((r) => setTimeout(r, 100)); // the event is queued as a task
    return { outcome, violations };
  }, url);
}

/** Waits until the background task behind a progress box is done (the box hidden again). */
export const idle = (page, selector, timeout = 60000) =>
  page.waitForFunction((sel) => document.querySelector(sel).hidden, selector, { timeout });

/** Sets the dip field and waits until the table shows that dip (or an error appears). */
export async function enterDip(page, text) {
  const before = await page.textContent('#prof-params-table tbody');
  await page.fill('#prof-dip', text);
  await page.press('#prof-dip', 'Enter');
  await page
    .waitForFunction(
      (b) =>
        document.querySelector('#prof-params-table tbody').textContent !== b ||
        document.querySelector('#prof-error').textContent !== '',
      before,
      { timeout: 5000 },
    )
    .catch(() => {});
}

/**
 * For every uPlot canvas under `selector`: its size and whether it has drawn pixels
 * (more than a few distinct colours, not a blank or single-colour canvas).
 */
export function canvasStats(page, selector) {
  return page.evaluate(
    (sel) =>
      [...document.querySelectorAll(`${sel} .uplot canvas`)].map((c) => {
        const ctx = c.getContext('2d');
        const { data } = ctx.getImageData(0, 0, c.width, c.height);
        let painted = 0;
        const colours = new Set();
        for (let i = 0; i < data.length; i += 16) {
          if (data[i + 3] > 0) {
            painted++;
            if (colours.size < 50) colours.add((data[i] << 16) | (data[i + 1] << 8) | data[i + 2]);
          }
        }
        return { id: c.closest('.chart')?.id, width: c.width, height: c.height, painted, colours: colours.size };
      }),
    selector,
  );
}

export const EXPECTED_73 = {
  common: {
    m_xx: 98.5,
    m_xy: 98.5,
    m_yy: 98.5,
    b_x: 98.5,
    b_y: 98.5,
    phi: 98.5,
    theta: 98.5,
    psi: 98.5,
    m_xz: 53.5,
    m_yz: 53.5,
    m_zz: 8.5,
    b_z: 8.5,
  },
  maxima: { scale: 2.2, misalignment: 4.4, bias: 1.1, alignment: 1.1 },
};

/** Serves www/, starts Chromium and opens the page: `{ server, chrome, page, problems }`. */
export async function startPage(hash = '') {
  const server = await serve();
  const chrome = await browser();
  const { page, problems } = await openPage(chrome.context, `${server.url}${hash}`);
  return { server, chrome, page, problems };
}

/** Closes what `startPage` opened. */
export async function stopPage({ server, chrome } = {}) {
  await chrome?.close();
  server?.close();
}

// Offline and locked down: the service worker's copy serves the page with no
// network after the first visit; the CSP lets the page talk to nothing but its own origin.
import assert from 'node:assert/strict';
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { after, before, describe, it } from 'node:test';
import { build } from 'esbuild';
import {
  EXPECTED_73,
  fetchBlocked,
  foreignRequests,
  ROOT,
  readProfile,
  screenshotPath,
  startPage,
  stopPage,
  WWW,
} from './helpers.mjs';

let server, chrome, page, problems;

before(async () => ({ server, chrome, page, problems } = await startPage()));
after(() => stopPage({ server, chrome }));

describe('offline and CSP', () => {
  it('declares a Content-Security-Policy of its own origin only', async () => {
    const csp = await page.getAttribute('meta[http-equiv="Content-Security-Policy"]', 'content');
    assert.ok(csp, 'the CSP meta is present');
    const d = Object.fromEntries(
      csp
        .split(';')
        .map((x) => x.trim().split(/\s+/))
        .map(([k, ...v]) => [k, v]),
    );
    assert.deepEqual(d['default-src'], ["'self'"]);
    assert.deepEqual(d['script-src'], ["'self'", "'wasm-unsafe-eval'"]);
    assert.deepEqual(d['connect-src'], ["'self'"]);
    assert.deepEqual(d['style-src'], ["'self'"]);
    assert.doesNotMatch(csp, /unsafe-inline|'unsafe-eval'|https?:|\*/);
  });

  it('works with no network after the first visit (service worker)', async () => {
    await page.evaluate(() => navigator.serviceWorker.ready);
    await page.waitForFunction(() => navigator.serviceWorker.controller?.state === 'activated');
    const cached = await page.evaluate(async () =>
      (await (await caches.open((await caches.keys())[0])).keys()).map((r) => new URL(r.url).pathname),
    );
    for (const f of [
      '/',
      '/index.html',
      '/app.js',
      '/worker.js',
      '/style.css',
      '/vendor/uPlot.min.css',
      '/pkg/drillcal.js',
      '/pkg/drillcal_bg.wasm',
    ]) {
      assert.ok(cached.includes(f), `${f} is precached: ${cached}`);
    }
    // no network at all: the browser offline and the server gone
    await chrome.context.setOffline(true);
    server.close();
    const fromCache = [];
    const onResponse = (r) => fromCache.push([new URL(r.url()).pathname, r.fromServiceWorker()]);
    page.on('response', onResponse);
    await page.reload();
    await page.waitForSelector('html[data-ready="true"]', { timeout: 20000 });
    const p = await readProfile(page);
    assert.equal(p.dip, 73);
    assert.deepEqual(p.common, EXPECTED_73.common);
    assert.ok(
      fromCache.some(([path, sw]) => path === '/app.js' && sw),
      JSON.stringify(fromCache),
    );
    // the worker (module script + its import of the core) comes from the cache as well
    await page.click('#tab-calibrate');
    await page.click('#cal-load-example');
    await page.waitForFunction(
      () => document.querySelector('#cal-progress').hidden && !document.querySelector('#cal-results').hidden,
      null,
      { timeout: 30000 },
    );
    assert.equal(await page.textContent('#cal-error'), '');
    assert.match(await page.textContent('#cal-source'), /^example \(simulated\) — 12 rows with table angles/);
    await page.screenshot({
      path: screenshotPath('offline-calibrate'),
      clip: { x: 0, y: 0, width: 1360, height: 900 },
    });
    page.off('response', onResponse);
    await chrome.context.setOffline(false);
  });

  it('precaches what the page loads and not the sources bundled into it (the list the build writes)', async () => {
    const cached = await page.evaluate(async () =>
      (await (await caches.open((await caches.keys())[0])).keys()).map((r) => new URL(r.url).pathname),
    );
    const sources = ['main.js', ...['lib', 'views'].flatMap((d) => readdirSync(join(WWW, d)).map((f) => `${d}/${f}`))];
    assert.ok(sources.length >= 10, sources.join(' '));
    assert.deepEqual(
      sources.filter((m) => cached.includes(`/${m}`)),
      [],
    );
    const loaded = await page.evaluate(() =>
      performance.getEntriesByType('resource').map((e) => new URL(e.name).pathname),
    );
    assert.deepEqual(
      loaded.filter((p) => !cached.includes(p)),
      [],
      'every file the page fetched is precached',
    );
    assert.equal((await page.evaluate(() => caches.keys())).length, 1, "one cache: an older build's is dropped");
  });

  it('loads main.js and every module it imports as one script, and preloads the wasm', async () => {
    const html = readFileSync(join(WWW, 'index.html'), 'utf8');
    assert.deepEqual(
      [...html.matchAll(/<script[^>]*src="([^"]+)"/g)].map((m) => m[1]),
      ['app.js'],
    );
    assert.doesNotMatch(html, /modulepreload/);
    const { metafile } = await build({
      entryPoints: [join(WWW, 'main.js')],
      absWorkingDir: ROOT,
      bundle: true,
      write: false,
      metafile: true,
      format: 'esm',
      logLevel: 'silent',
    });
    const imported = Object.keys(metafile.inputs);
    assert.ok(imported.length >= 10, imported.join(' '));
    // a bundle built before a module was added or renamed fails here (esbuild marks each module)
    const app = readFileSync(join(WWW, 'app.js'), 'utf8');
    assert.deepEqual(
      imported.filter((f) => !app.includes(`// ${f}\n`)),
      [],
    );
    const scripts = await page.evaluate(() =>
      performance
        .getEntriesByType('resource')
        .map((e) => new URL(e.name).pathname)
        .filter((p) => p.endsWith('.js')),
    );
    // the page's one script, and the workers' (worker.js and the glue it imports)
    assert.deepEqual([...new Set(scripts)].sort(), ['/app.js', '/pkg/drillcal.js', '/worker.js']);
    assert.match(
      html,
      /<link rel="preload" href="pkg\/drillcal_bg.wasm" as="fetch" type="application\/wasm" crossorigin>/,
    );
    // the core's own fetch is the preloaded one (a mismatch would fetch it twice)
    const fetched = await page.evaluate(
      () => performance.getEntriesByType('resource').filter((e) => e.name.endsWith('/pkg/drillcal_bg.wasm')).length,
    );
    assert.equal(fetched, 1);
  });

  it('a page from an older copy offers a reload when the new build takes over', async () => {
    assert.ok(await page.isHidden('#update-note'));
    await page.evaluate(() => navigator.serviceWorker.dispatchEvent(new Event('controllerchange')));
    assert.ok(await page.isVisible('#update-note'), 'the note shows');
    assert.match(await page.textContent('#update-note'), /newer drillcal was installed/);
  });

  it('requested nothing outside its own origin and logged no errors', async () => {
    assert.deepEqual(foreignRequests(chrome.requests, new URL(server.url).origin), []);
    assert.deepEqual(
      problems.filter((m) => !/ERR_INTERNET_DISCONNECTED|ERR_CONNECTION_REFUSED/.test(m)),
      [],
    );
  });

  it('blocks a fetch to another origin by its CSP (securitypolicyviolation)', async () => {
    const r = await fetchBlocked(page, 'https://example.com/');
    assert.equal(r.outcome, 'rejected: TypeError');
    assert.deepEqual(r.violations, [{ directive: 'connect-src', blocked: 'https://example.com/' }]);
    assert.deepEqual(
      foreignRequests(chrome.requests, new URL(server.url).origin),
      [],
      'the blocked fetch never became a request',
    );
  });
});

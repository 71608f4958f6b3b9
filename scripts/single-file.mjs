#!/usr/bin/env node
// Builds dist/drillcal.html: www/ in one file that works opened from file:// (no server).
// CSS, uPlot and main.js are inlined; the wasm-bindgen glue and the worker (glue + worker.js
// as one classic script) travel as text blocks that main.js turns into Blob URLs; the wasm is
// base64 in an octet-stream block and reaches the worker as bytes. The page's CSP becomes
// one for this file: its inline scripts and styles by hash, blob: for the glue and the
// worker, no connections at all.
import { createHash } from 'node:crypto';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join, relative, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { gzipSync } from 'node:zlib';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const www = (p) => join(root, 'www', p);
const read = (p) => readFileSync(www(p), 'utf8');

// Text inside <script>/<style> ends at the first "</script" / "</style": escape it.
// "<\/" means the same as "</" in JS strings and regexes; CSS never needs it.
function embed(text, tag) {
  if (/<!--/.test(text) && tag === 'script') throw new Error('cannot inline a script containing "<!--"');
  return text.replace(new RegExp(`</(${tag})`, 'gi'), '<\\/$1');
}

function replaceOnce(html, needle, replacement) {
  const at = html.indexOf(needle);
  if (at < 0 || html.indexOf(needle, at + 1) >= 0) throw new Error(`single-file: expected exactly one ${needle} in www/index.html`);
  return html.slice(0, at) + replacement + html.slice(at + needle.length);
}

// Chromium refuses module workers (and import()) from blob: URLs of a file:// page, but
// runs classic ones: so the worker becomes one classic script, the glue's exports gathered
// into the `core` object that worker.js otherwise imports.
function classicWorker(glue, worker) {
  if (/^\s*import\s/m.test(glue)) throw new Error('single-file: the wasm-bindgen glue imports other modules');
  const names = [];
  let body = glue.replace(/^export\s+(?:async\s+)?(function\*?|class|const|let)\s+([A-Za-z_$][\w$]*)/gm, (m, kind, name) => {
    names.push(`${name}: ${name}`);
    return m.replace(/^export\s+/, '');
  });
  body = body.replace(/^export\s*\{([^}]*)\};?\s*$/gm, (m, list) => {
    for (const item of list.split(',').map((x) => x.trim()).filter(Boolean)) {
      const [local, as = local] = item.split(/\s+as\s+/);
      names.push(`${JSON.stringify(as)}: ${local}`);
    }
    return '';
  });
  if (/^\s*export\s/m.test(body)) throw new Error('single-file: an export form the worker build does not handle');
  body = body.replaceAll('import.meta.url', 'self.location.href'); // unused: the page posts the wasm bytes
  const importLine = "import * as core from './pkg/drillcal.js';";
  if (!worker.includes(importLine)) throw new Error(`single-file: worker.js must start with ${importLine}`);
  return `const core = (() => {\n${body}\nreturn { ${names.join(', ')} };\n})();\n${worker.replace(importLine, '')}`;
}

// The inline blocks that run, kept to hash them for the CSP.
const hashes = { script: [], style: [] };
function inline(tag, text, attrs = '') {
  const body = embed(text, tag);
  if (tag === 'style' || !/type="(text\/plain|application\/octet-stream)"/.test(attrs)) {
    hashes[tag].push(`'sha256-${createHash('sha256').update(body, 'utf8').digest('base64')}'`);
  }
  return `<${tag}${attrs}>${body}</${tag}>`;
}

const wasm = readFileSync(www('pkg/drillcal_bg.wasm'));
let html = read('index.html');
html = replaceOnce(html, '<link rel="stylesheet" href="vendor/uPlot.min.css">', inline('style', read('vendor/uPlot.min.css')));
html = replaceOnce(html, '<link rel="stylesheet" href="style.css">', inline('style', `\n${read('style.css')}`));
html = replaceOnce(html, '<script src="vendor/uPlot.iife.min.js"></script>', inline('script', read('vendor/uPlot.iife.min.js')));
html = replaceOnce(html, '<script type="module" src="main.js"></script>', [
  inline('script', `\n${read('pkg/drillcal.js')}`, ' type="text/plain" id="drillcal-glue"'),
  inline('script', `\n${classicWorker(read('pkg/drillcal.js'), read('worker.js'))}`, ' type="text/plain" id="drillcal-worker"'),
  `<script type="application/octet-stream" id="drillcal-wasm">${wasm.toString('base64')}</script>`,
  inline('script', `\n${read('main.js')}`, ' type="module"'),
].join('\n'));
const csp = html.match(/<meta http-equiv="Content-Security-Policy" content="[^"]*">/g);
if (csp?.length !== 1) throw new Error('single-file: expected exactly one Content-Security-Policy meta in www/index.html');
html = html.replace(csp[0], `<meta http-equiv="Content-Security-Policy" content="${[
  "default-src 'none'",
  `script-src ${hashes.script.join(' ')} blob: 'wasm-unsafe-eval'`, // blob: the glue module and the worker
  `style-src ${hashes.style.join(' ')}`,
  'img-src data:', 'worker-src blob:', "connect-src 'none'", "object-src 'none'", "base-uri 'none'", "form-action 'none'",
].join('; ')}">`);

const out = join(root, 'dist', 'drillcal.html');
mkdirSync(dirname(out), { recursive: true });
writeFileSync(out, html);
const kb = (n) => `${(n / 1024).toFixed(0)} KiB`;
console.log(`[single-file] ${relative(root, out)}: ${kb(Buffer.byteLength(html))} (${kb(gzipSync(html).length)} gzipped), wasm ${kb(wasm.length)}`);

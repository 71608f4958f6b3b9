#!/usr/bin/env node
// The served page: www/index.html, www/page.html with each `<!-- include views/NAME.html -->`
// line replaced by that view's markup, and www/app.js, main.js with every module it imports
// and the wasm-bindgen glue in one esbuild bundle (one request instead of ~35, each of which
// the service worker would answer in turn). Both are git-ignored; scripts/build-web.sh runs
// this. scripts/single-file.mjs imports pageHtml() and bundle() for dist/drillcal.html.
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { build } from 'esbuild';

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const WWW = join(ROOT, 'www');
const VIEW = /^<!-- include (views\/[a-z-]+\.html) -->$/gm;

/**
 * `entry` (relative to www/) with everything it imports as one script of `format` ('esm' or
 * 'iife'); each module's code follows a `// www/PATH` comment. Not minified: a stack trace
 * from the page names readable code.
 */
export async function bundle(entry, format, define = {}) {
  const r = await build({
    entryPoints: [join(WWW, entry)],
    bundle: true,
    format,
    define,
    write: false,
    absWorkingDir: ROOT, // the bundle's file comments name paths relative to the repository
    charset: 'utf8',
    legalComments: 'inline',
    logLevel: 'warning',
  });
  return r.outputFiles[0].text;
}

/** The assembled page; throws when an include names no file or a view is included twice. */
export async function pageHtml() {
  const shell = readFileSync(join(WWW, 'page.html'), 'utf8');
  const seen = new Set();
  const html = shell.replace(VIEW, (_, file) => {
    if (seen.has(file)) throw new Error(`page-html: ${file} is included twice`);
    seen.add(file);
    const path = join(WWW, file);
    if (!existsSync(path)) throw new Error(`page-html: www/page.html includes ${file}, which does not exist`);
    return readFileSync(path, 'utf8').replace(/\n$/, '');
  });
  if (!seen.size) throw new Error('page-html: www/page.html includes no view');
  return html;
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const html = await pageHtml();
  writeFileSync(join(WWW, 'index.html'), html);
  const app = await bundle('main.js', 'esm');
  writeFileSync(join(WWW, 'app.js'), app);
  console.log(
    `[page-html] www/index.html: ${html.split('\n').length} lines from www/page.html and its views; ` +
      `www/app.js: ${(app.length / 1024).toFixed(0)} KiB, main.js and its modules`,
  );
}

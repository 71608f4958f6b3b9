#!/usr/bin/env node
// The page's HTML: www/page.html with each `<!-- include views/NAME.html -->` line replaced
// by that view's markup, and `<!-- include modulepreloads -->` by a modulepreload link for
// every module main.js imports (esbuild's import graph), so that the list cannot drift. Run
// as a script it writes www/index.html (git-ignored, what the server serves;
// scripts/build-web.sh runs it); scripts/single-file.mjs imports pageHtml().
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { build } from 'esbuild';

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const WWW = join(ROOT, 'www');
const VIEW = /^<!-- include (views\/[a-z-]+\.html) -->$/gm;
const PRELOADS = '<!-- include modulepreloads -->';

/** The modules main.js loads, relative to www/ (main.js first, then in path order). */
export async function pageModules() {
  const { metafile } = await build({
    entryPoints: [join(WWW, 'main.js')],
    absWorkingDir: ROOT,
    bundle: true,
    write: false,
    metafile: true,
    format: 'esm',
    logLevel: 'silent',
  });
  const files = Object.keys(metafile.inputs).map((f) => f.replace(/^www\//, ''));
  return ['main.js', ...files.filter((f) => f !== 'main.js').sort()];
}

/** The assembled page; throws when an include names no file or a view is included twice. */
export async function pageHtml() {
  const shell = readFileSync(join(WWW, 'page.html'), 'utf8');
  const seen = new Set();
  let html = shell.replace(VIEW, (_, file) => {
    if (seen.has(file)) throw new Error(`page-html: ${file} is included twice`);
    seen.add(file);
    const path = join(WWW, file);
    if (!existsSync(path)) throw new Error(`page-html: www/page.html includes ${file}, which does not exist`);
    return readFileSync(path, 'utf8').replace(/\n$/, '');
  });
  if (!seen.size) throw new Error('page-html: www/page.html includes no view');
  if (html.split(PRELOADS).length !== 2) throw new Error(`page-html: expected one ${PRELOADS} in www/page.html`);
  const links = (await pageModules()).map((f) => `<link rel="modulepreload" href="${f}">`);
  html = html.replace(PRELOADS, links.join('\n'));
  return html;
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const html = await pageHtml();
  writeFileSync(join(WWW, 'index.html'), html);
  console.log(`[page-html] www/index.html: ${html.split('\n').length} lines from www/page.html and its views`);
}

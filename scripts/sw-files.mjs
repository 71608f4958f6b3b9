#!/usr/bin/env node
// Writes www/sw-files.js (git-ignored), which www/sw.js imports: the files of the page to
// precache, and a cache name from their content, so that a new build replaces the old copy.
import { createHash } from 'node:crypto';
import { readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join, relative, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';

const www = resolve(dirname(fileURLToPath(import.meta.url)), '..', 'www');
const OUT = 'sw-files.js';
const SHIPPED = /\.(html|js|css|wasm|svg|png|ico|woff2)$/;
const NOT_PRECACHED = new Set([OUT, 'sw.js']); // the worker's own scripts: the browser checks them itself
// the sources of index.html and app.js (scripts/page-html.mjs): inside them, never fetched
const SOURCE = (f) => f === 'page.html' || f === 'main.js' || /^(lib|views)\//.test(f);

const files = readdirSync(www, { recursive: true, withFileTypes: true })
  .filter((e) => e.isFile())
  .map((e) =>
    relative(www, join(e.parentPath ?? e.path, e.name))
      .split(sep)
      .join('/'),
  )
  .filter(
    (f) => SHIPPED.test(f) && !f.split('/').some((part) => part.startsWith('.')) && !NOT_PRECACHED.has(f) && !SOURCE(f),
  )
  .sort();

const hash = createHash('sha256');
for (const f of [...files, 'sw.js'])
  hash
    .update(`${f}\0`)
    .update(readFileSync(join(www, f)))
    .update('\0');
const cache = `drillcal-${hash.digest('hex').slice(0, 12)}`;

writeFileSync(
  join(www, OUT),
  `// Written by scripts/sw-files.mjs (scripts/build-web.sh runs it): what sw.js precaches.
self.DRILLCAL_CACHE = ${JSON.stringify(cache)};
self.DRILLCAL_FILES = ${JSON.stringify(files, null, 1)};
`,
);
console.log(`[sw-files] www/${OUT}: ${files.length} files, cache ${cache}`);

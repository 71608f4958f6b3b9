#!/usr/bin/env node
// Shows that the page's type check bites: copies a view beside itself with a wrong field
// name planted on a core result (the calibration report's `warnings` read as `warningss`),
// runs tsc on it (tsconfig.json's options) and fails unless tsc reports that very line.
// Run by scripts/test.sh after the type check itself; if the view no longer reads that
// field, point VIEW / FIELD at another result field a view reads.
import { spawnSync } from 'node:child_process';
import { readFileSync, rmSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const VIEW = 'www/views/calibrate-report.js';
const FIELD = /\br\.warnings\b/; // `r` is the CalibrationReport (renderReport's JSDoc)
const PLANTED = 'r.warningss';

const lines = readFileSync(join(root, VIEW), 'utf8').split('\n');
const at = lines.findIndex((l) => FIELD.test(l));
if (at < 0) {
  console.error(`types-bite: ${VIEW} no longer reads ${FIELD}: choose another field to plant`);
  process.exit(1);
}
lines[at] = lines[at].replace(FIELD, PLANTED);
const copy = VIEW.replace(/([^/]+)\.js$/, '.planted-$1.js'); // beside it: its imports resolve
const config = `.tsconfig-planted-${process.pid}.json`;
writeFileSync(join(root, copy), lines.join('\n'));
writeFileSync(
  join(root, config),
  JSON.stringify({ extends: './tsconfig.json', include: [copy, 'www/lib/page.d.ts'], exclude: [] }),
);
let out;
try {
  const tsc = join(root, 'node_modules/.bin/tsc');
  out = spawnSync(tsc, ['-p', config, '--pretty', 'false'], { cwd: root, encoding: 'utf8' });
} finally {
  rmSync(join(root, copy), { force: true });
  rmSync(join(root, config), { force: true });
}
const said = `${out.stdout ?? ''}${out.stderr ?? ''}`;
const where = `${copy}(${at + 1},`;
if (out.status !== 0 && said.split('\n').some((l) => l.startsWith(where) && l.includes("'warningss'"))) {
  console.log(`types-bite: tsc reports the planted ${PLANTED} at ${VIEW}:${at + 1}`);
} else {
  console.error(`types-bite: tsc did not report the planted ${PLANTED} at ${VIEW}:${at + 1}\n${said}`);
  process.exit(1);
}

#!/usr/bin/env node
// Checks the declarations in www/types against what the core really writes: the CLI's JSON
// (the same serde types the page gets) of the test fixtures — calibrations, a survey
// applied with and without its correction, a comparison, a profile, a well's uncertainty —
// each written as `const x: Type = <json>` and checked by tsc (strict: a field the
// declaration lacks or wrongly requires, a wrong type, a null where none is declared).
// The binary: $DRILLCAL, else target/release/drillcal (scripts/test.sh's native tests build it).
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const bin = process.env.DRILLCAL ?? join(root, 'target/release/drillcal');
if (!existsSync(bin)) {
  console.error(`types-json: no ${bin} (build it, or set DRILLCAL)`);
  process.exit(1);
}
const dir = mkdtempSync(join(tmpdir(), 'drillcal-types-'));
const cli = (...args) => spawnSync(bin, args, { cwd: dir, encoding: 'utf8', maxBuffer: 1 << 28 }).stdout;
const checks = []; // [name, type, json]
const add = (name, type, json) => {
  if (!json.trimStart().startsWith('{')) throw new Error(`types-json: ${name} wrote no JSON`);
  checks.push([name, type, json]);
};
try {
  const csvs = [
    ...readdirSync(join(root, 'tests/e2e/fixtures')).map((f) => join(root, 'tests/e2e/fixtures', f)),
    ...readdirSync(join(root, 'tests/data')).map((f) => join(root, 'tests/data', f)),
  ].filter((f) => f.endsWith('.csv'));
  for (const f of csvs)
    add(`calibrate ${f.slice(root.length + 1)}`, 'Report', cli('calibrate', f, '--dip', '73', '--format', 'json'));
  writeFileSync(
    join(dir, 'cal.json'),
    cli('calibrate', join(root, 'tests/data/sim-73-dual.csv'), '--dip', '73', '--h', '51000', '--format', 'json'),
  );
  writeFileSync(
    join(dir, 'old.json'),
    cli('calibrate', join(root, 'tests/data/sim-73-common.csv'), '--dip', '73', '--h', '51000', '--format', 'json'),
  );
  execFileSync(
    bin,
    ['simulate', '--dip', '73', '--seed', '7', '--survey', '--shots', '30', '--axial', '800', '--out', 'survey.csv'],
    { cwd: dir },
  );
  add('apply', 'ApplyReport', cli('apply', 'cal.json', 'survey.csv', '--format', 'json'));
  add(
    'apply --correct axial',
    'ApplyReport',
    cli('apply', 'cal.json', 'survey.csv', '--correct', 'axial', '--format', 'json'),
  );
  add(
    'apply --correct msa',
    'ApplyReport',
    cli('apply', 'cal.json', 'survey.csv', '--correct', 'msa', '--format', 'json'),
  );
  add('compare', 'CalibrationChange', cli('compare', 'old.json', 'cal.json', '--format', 'json'));
  add('profile', 'Profile', cli('profile', '--dip', '73', '--format', 'json'));
  const well = join(root, 'src/field/well/reference_well1.csv');
  add('uncertainty', 'Uncertainty', cli('uncertainty', well, '--model', 'rev5', '--format', 'json'));
  const files = checks.map(([, type, json], i) => {
    const f = join(dir, `check${i}.ts`);
    writeFileSync(
      f,
      `import type { ${type} } from '${join(root, 'www/types', type)}';\nexport const x: ${type} = ${json};\n`,
    );
    return f;
  });
  const tsc = join(root, 'node_modules/.bin/tsc');
  const args = ['--noEmit', '--strict', '--skipLibCheck', '--target', 'es2022', '--module', 'esnext'];
  const out = spawnSync(tsc, [...args, '--moduleResolution', 'bundler', '--pretty', 'false', ...files], {
    encoding: 'utf8',
  });
  if (out.status !== 0) {
    const said = `${out.stdout}${out.stderr}`.split('\n').filter((l) => l.includes('error TS'));
    for (const l of said.slice(0, 20)) {
      const i = Number(/check(\d+)\.ts/.exec(l)?.[1]);
      console.error(`${checks[i]?.[0] ?? '?'}: ${l.replace(/^.*error /, 'error ')}`);
    }
    console.error(`types-json: the core's JSON does not match www/types (${said.length} errors)`);
    process.exit(1);
  }
  console.log(`types-json: ${checks.length} JSON outputs of the core match www/types`);
} finally {
  rmSync(dir, { recursive: true, force: true });
}

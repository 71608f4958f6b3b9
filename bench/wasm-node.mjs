#!/usr/bin/env node
// Times the wasm core in node through its JS exports (the same calls the page makes).
// Needs a nodejs build of the package (scripts/bench.sh makes one in a temp dir):
//   wasm-pack build --target nodejs --release --out-dir PKG --no-typescript
//   node bench/wasm-node.mjs PKG DATA_DIR    # DATA_DIR has dual24.csv and dual1m.csv
// Prints one JSON line: median times in ms (and every sample).
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join, resolve } from 'node:path';
import { performance } from 'node:perf_hooks';

const [pkgDir, dataDir] = process.argv.slice(2);
if (!pkgDir || !dataDir) {
  console.error('usage: node bench/wasm-node.mjs PKG_DIR DATA_DIR');
  process.exit(2);
}
const core = createRequire(import.meta.url)(join(resolve(pkgDir), 'drillcal.js'));

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};
// warm-up calls (V8 tiers wasm up from Liftoff to TurboFan on hot functions), then n timed calls
function time(n, f, warm = Math.min(n, 20)) {
  for (let i = 0; i < warm; i++) f();
  const t = [];
  for (let i = 0; i < n; i++) {
    const t0 = performance.now();
    f();
    t.push(performance.now() - t0);
  }
  return { median_ms: median(t), min_ms: Math.min(...t), n, samples_ms: n <= 10 ? t : undefined };
}

const small = readFileSync(join(dataDir, 'dual24.csv'), 'utf8');
const opts = { dip: '73', corrected_csv: false };
const out = { bench: 'drillcal-wasm-node', node: process.version, v8: process.versions.v8 };
out.wasm_bytes = readFileSync(join(resolve(pkgDir), 'drillcal_bg.wasm')).length;

out.profile_73_curves361 = time(200, () => core.profile('73', { dwell_s: 30, move_rate_deg_s: 10 }, 361));
out.dilution_sweep_181 = time(10, () => core.dilutionSweep(181), 2);
const r24 = core.calibrateCsv(small, opts);
if (r24.rows !== 24 || r24.steps_run.join() !== 'sf,za,xa')
  throw new Error(`unexpected 24-row result: ${r24.rows} rows, steps ${r24.steps_run}`);
out.calibrate_24 = time(2000, () => core.calibrateCsv(small, opts), 200);
out.calibrate_24_residual_rms = { g: r24.accelerometer.residual_rms, h: r24.magnetometer.residual_rms };

if (core.accuracy && core.monteCarloChunk) {
  out.accuracy_73 = time(50, () => core.accuracy('73', {}), 5);
  out.monte_carlo_100 = time(20, () => core.monteCarloChunk(73, {}, 0, 100), 2);
}

// temperature: 5 set-points × 24 rows, order 2 (the core's own simulator writes the text)
const oven = core.simulate({ dip: '73', profile: 'dual', seed: 1, temps: [25, 60, 95, 130, 165] }).csv;
const ro = core.calibrateCsv(oven, { ...opts, temp_order: 2 });
if (ro.rows !== 120 || ro.accelerometer.temperature?.order !== 2)
  throw new Error(`unexpected oven result: ${ro.rows} rows`);
out.temperature_5x24 = time(200, () => core.calibrateCsv(oven, { ...opts, temp_order: 2 }), 20);

// position uncertainty of a 1,000-station survey by ISCWSA MWD Rev5 (the survey of the
// native bench: vertical to 600 m, built to 60° at 2°/station, turned from 75° to 220°)
if (core.uncertaintyCsv) {
  const lines = ['total field,50000', 'dip,72', 'declination,-4', 'latitude,60', 'md,inc,azi'];
  for (let k = 0; k < 1000; k++) {
    const inc = k <= 20 ? 0 : Math.min(2 * (k - 20), 60);
    const azi = k <= 80 ? 75 : Math.min(75 + 1.5 * (k - 80), 220);
    lines.push(`${30 * k},${inc},${azi}`);
  }
  const survey = lines.join('\n');
  const u = core.uncertaintyCsv(survey, 'rev5', { sigma: 2 });
  if (u.stations.length !== 1000) throw new Error(`unexpected uncertainty result: ${u.stations.length} stations`);
  out.uncertainty_1000 = time(50, () => core.uncertaintyCsv(survey, 'rev5', { sigma: 2 }), 5);
}

// 1,000,008 rows: the file is read once (not timed); each call passes the text to wasm,
// parses, calibrates and converts the report to JS objects (as the page does)
if (!process.env.SKIP_1M) {
  const t0 = performance.now();
  const big = readFileSync(join(dataDir, 'dual1m.csv'), 'utf8');
  out.read_1m_ms = performance.now() - t0;
  out.bytes_1m = big.length;
  let r;
  const samples = [];
  for (let i = 0; i < 3; i++) {
    const t1 = performance.now();
    r = core.calibrateCsv(big, opts);
    samples.push(performance.now() - t1);
    r = i < 2 ? null : r;
  }
  out.calibrate_1m = { median_ms: median(samples), min_ms: Math.min(...samples), n: 3, samples_ms: samples };
  out.calibrate_1m_rows = r.rows;
  out.calibrate_1m_residual_rms = { g: r.accelerometer.residual_rms, h: r.magnetometer.residual_rms };
  r = null;
  // a 1,000,008-row cooling record (175 → 20 °C), order 3
  const cool = core.simulate({ dip: '73', profile: 'dual', seed: 1, cooling: [175, 20], repeats: 41667 }).csv;
  const cs = [];
  for (let i = 0; i < 2; i++) {
    const t1 = performance.now();
    const rc = core.calibrateCsv(cool, { ...opts, temp_order: 3 });
    cs.push(performance.now() - t1);
    if (rc.rows !== 1000008 || rc.accelerometer.temperature?.order !== 3) throw new Error('unexpected cooling result');
  }
  out.temperature_1m = { median_ms: median(cs), min_ms: Math.min(...cs), n: 2, samples_ms: cs };
}
out.heap_used_mb = Math.round(process.memoryUsage().heapUsed / 1048576);
out.rss_mb = Math.round(process.memoryUsage().rss / 1048576);
console.log(JSON.stringify(out));

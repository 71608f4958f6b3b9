// What the Calibrate view's e2e files share: waiting for a run, downloads, dropping a
// file, the warnings' codes, the data a chart was given, canvases that drew, axe.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { basename } from 'node:path';
import { canvasStats } from './helpers.mjs';

const axeSource = readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');

/** Waits until the running calibration is done (its progress box hidden). */
export const settled = (page) =>
  page.waitForFunction(() => document.querySelector('#cal-progress').hidden, null, { timeout: 60000 });

/** The download a click on `sel` starts: { name, text }. */
export async function readDownload(page, sel) {
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click(sel)]);
  const chunks = [];
  for await (const c of await dl.createReadStream()) chunks.push(c);
  return { name: dl.suggestedFilename(), text: Buffer.concat(chunks).toString('utf8') };
}

/** Drops the file at `path` (its bytes as they are) on the drop zone. */
export async function dropFile(page, path, name = basename(path)) {
  const bytes = [...readFileSync(path)];
  await page.evaluate(
    ({ bytes, name }) => {
      const dt = new DataTransfer();
      dt.items.add(new File([new Uint8Array(bytes)], name, { type: 'text/csv' }));
      document
        .querySelector('#cal-drop')
        .dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
    },
    { bytes, name },
  );
}

/** The codes of the warnings shown, in order. */
export const warningCodes = (page) => page.$$eval('#cal-warnings li', (li) => li.map((x) => x.dataset.code ?? ''));

/** A parameter's cell of the parameters table: sensor 'g' or 'h'. */
export const cell = (page, sensor, name) =>
  page.textContent(`#cal-table tbody tr:has([data-param="${name}"]) td:nth-child(${sensor === 'g' ? 2 : 3})`);

/** What uPlot in element `id` was given: x, and per series its label and values. */
export function chartData(page, id) {
  return page.evaluate(async (id) => {
    const { chartOf } = await import('./lib/chart.js'); // reads the chart off its element: the page's
    const u = chartOf(id);
    if (!u) return null;
    return {
      x: u.data[0],
      series: u.series.slice(1).map((s, i) => ({ label: s.label, values: u.data[i + 1] })),
      bands: (u.bands ?? []).map((b) => b.series),
    };
  }, id);
}

/** The series labelled `label` of chartData `c`: its points that have a value, as [x, y]. */
export function pointsOf(c, label) {
  const s = c.series.find((x) => x.label === label);
  assert.ok(s, `no series "${label}" in ${c.series.map((x) => x.label)}`);
  return s.values.map((v, i) => [c.x[i], v]).filter(([, v]) => v != null);
}

/** Every uPlot under `selector` has a size and drew pixels; returns the charts' ids. */
export async function assertDrew(page, selector) {
  const stats = await canvasStats(page, selector);
  for (const s of stats) {
    assert.ok(s.width > 200 && s.height > 100, `${s.id} has size ${s.width}x${s.height}`);
    assert.ok(s.painted > 300 && s.colours > 5, `${s.id} looks blank: ${JSON.stringify(s)}`);
  }
  return stats.map((s) => s.id).sort();
}

/** Serious and critical axe violations in `selector`, as lines. */
export async function axe(page, selector = 'body') {
  if (!(await page.evaluate(() => !!window.axe))) await page.evaluate(axeSource);
  const result = await page.evaluate((sel) => window.axe.run(sel, { resultTypes: ['violations'] }), selector);
  return result.violations
    .filter((v) => ['serious', 'critical'].includes(v.impact))
    .map(
      (v) =>
        `${v.id}: ${v.help} — ${v.nodes
          .map((n) => n.target.join(' '))
          .slice(0, 3)
          .join(', ')}`,
    );
}

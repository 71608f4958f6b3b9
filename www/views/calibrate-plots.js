// The Calibrate view's checks: field modulus error per row, the roll tests, dip per row.
import { COLORS, drawChart, emptyChart } from '../lib/chart.js';
import { $$ } from '../lib/dom.js';
import { deg, sig } from '../lib/format.js';

const ROLL_COLORS = [COLORS[0], COLORS[1], COLORS[2], '#8a5ac2', '#d08a1e', '#3a9ca6'];
const LINE_INCRS = [1, 2, 5, 10, 20, 50, 100, 200, 500, 1e3, 2e3, 5e3, 1e4, 2e4, 5e4, 1e5, 2e5, 5e5, 1e6];

// TODO(core): until the report has quality.g_modulus_error_raw_rms / h_modulus_error_raw_rms
const rmsOf = (v) => Math.sqrt(v.reduce((a, x) => a + x * x, 0) / Math.max(1, v.length));

/** Draws the three check charts of report `r`. */
export function drawQuality(r) {
  const q = r.quality ?? {};
  const rows = q.rows ?? [];
  const dots = (size) => ({ show: rows.length <= 2000, size }); // per-point markers cost too much on big files
  const lines = rows.map((w, i) => w.line ?? i + 1);
  const col = (k) => rows.map((w) => w[k] ?? null);
  const has = (k) => rows.some((w) => w[k] != null);
  const xRow = { label: 'CSV line', name: 'line', incrs: LINE_INCRS, fmt: (v) => `${v}` };
  const val = (d) => (u, v) => (v == null ? '—' : sig(v, d));

  // field modulus error, raw vs corrected, on one linear scale (hide "before" in the legend to zoom)
  const s = [], d = [lines];
  const add = (k, label, color, width, dash) => {
    if (!has(k)) return;
    const v = col(k);
    const rms = q[`${k}_rms`] ?? rmsOf(v.filter((x) => x != null)); // the core's: over every row, not only those listed
    s.push({ label: `${label} (RMS ${sig(rms, 2)})`, stroke: color, width, dash, points: dots(4), value: val(3) });
    d.push(v);
  };
  add('g_modulus_error_raw', 'g before', '#8fb5da', 1.2, [4, 3]);
  add('g_modulus_error', 'g after', COLORS[0], 2.2);
  add('h_modulus_error_raw', 'h before', '#efb27f', 1.2, [4, 3]);
  add('h_modulus_error', 'h after', COLORS[1], 2.2);
  if (s.length && rows.length) {
    drawChart('chart-modulus', {
      series: s, data: d, marks: { hlines: [{ y: 0, color: '#888' }] },
      x: xRow, y: { label: '|field| − modulus (file units)', fmt: (v) => sig(v, 2) },
    });
  } else emptyChart('chart-modulus', 'No modulus errors in the report.');

  drawRoll(q, rows, lines, dots);

  if (has('dip_deg')) {
    const hl = [];
    if (q.dip_mean_deg != null) hl.push({ y: q.dip_mean_deg, color: COLORS[2], dash: [6, 4], width: 1.5 });
    if (r.dip_used_deg != null) hl.push({ y: r.dip_used_deg, color: '#555', width: 1 });
    drawChart('chart-dip', {
      series: [{ label: 'dip per row', stroke: COLORS[2], width: 2, points: dots(5), value: (u, v) => (v == null ? '—' : deg(v, 3)) }],
      data: [lines, col('dip_deg')], marks: { hlines: hl },
      x: xRow, y: { label: 'dip (°)', fmt: (v) => sig(v, 3) },
    });
    document.getElementById('chart-dip').insertAdjacentHTML('beforeend', `<p class="chart-note"><span class="key-line dashed"></span>mean ${deg(q.dip_mean_deg, 2)} <span class="key-line"></span>used ${deg(r.dip_used_deg, 2)}</p>`);
    const [mean, used] = $$('#chart-dip .key-line');
    mean.style.borderColor = COLORS[2]; // CSSOM, not a style attribute: the CSP allows no inline styles
    used.style.borderColor = '#555';
  } else emptyChart('chart-dip', 'The dip needs both sensors in the file.');
}

// roll tests: inclination minus each group's mean, per shot of the group
function drawRoll(q, rows, lines, dots) {
  const byLine = new Map(rows.map((w, i) => [lines[i], w]));
  const groups = q.roll_groups ?? [];
  if (!groups.length) return emptyChart('chart-roll', 'No roll groups in this file (a group column marks roll tests).');
  const n = Math.max(...groups.map((g) => g.lines.length));
  const rs = [], rd = [Array.from({ length: n }, (_, i) => i + 1)];
  const sensors = [
    ['roll_inclination_dev_deg', 'inclination_deg', 'G', 'g_inclination_spread_deg', undefined],
    ['roll_inclination_h_dev_deg', 'inclination_h_deg', 'H', 'h_inclination_spread_deg', [6, 4]],
  ];
  groups.forEach((g, gi) => {
    const color = ROLL_COLORS[gi % ROLL_COLORS.length];
    for (const [devKey, incKey, sensor, spreadKey, dash] of sensors) {
      const shots = g.lines.map((l) => byLine.get(l));
      let dev = shots.map((w) => w?.[devKey] ?? null);
      if (!shots.some((w) => w?.[devKey] !== undefined)) {
        // TODO(core): until the report has roll_inclination_dev_deg / roll_inclination_h_dev_deg
        const v = shots.map((w) => w?.[incKey] ?? null);
        const ok = v.filter((x) => x != null);
        const mean = ok.reduce((a, b) => a + b, 0) / ok.length;
        dev = v.map((x) => (x == null ? null : x - mean));
      }
      if (!dev.some((x) => x != null)) continue;
      rs.push({ label: `${g.label} ${sensor} (spread ${deg(g[spreadKey], 2)})`, stroke: color, width: 2, dash, points: dots(5), value: (u, x) => (x == null ? '—' : deg(x, 3)) });
      rd.push(Array.from({ length: n }, (_, i) => dev[i] ?? null));
    }
  });
  if (!rs.length) return emptyChart('chart-roll', 'The roll groups have no inclinations.');
  drawChart('chart-roll', {
    series: rs, data: rd, marks: { hlines: [{ y: 0, color: '#888' }] },
    x: { label: 'shot in the roll group', name: 'shot', incrs: [1, 2, 5, 10], fmt: (v) => `${v}` },
    y: { label: 'inclination − mean (°)', fmt: (v) => sig(v, 2) },
  });
}

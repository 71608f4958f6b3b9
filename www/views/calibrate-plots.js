// The Calibrate view's checks: field modulus error per row, the residual per row in robust
// σ, the roll tests, dip per row. Rows left out of the fit get a ring (a series of its own,
// in the legend) and are named under the chart.
import { COLORS, drawChart, emptyChart } from '../lib/chart.js';
import { $, $$ } from '../lib/dom.js';
import { deg, esc, fieldUnitLabel, fixed, NB, sig } from '../lib/format.js';

const ROLL_COLORS = [COLORS[0], COLORS[1], COLORS[2], '#8a5ac2', '#d08a1e', '#3a9ca6'];
const LINE_INCRS = [1, 2, 5, 10, 20, 50, 100, 200, 500, 1e3, 2e3, 5e3, 1e4, 2e4, 5e4, 1e5, 2e5, 5e5, 1e6];
// the core's gross-error limit (robust σ): said in its messages, not a report key
const OUT = { label: 'left out of the fit ○', stroke: '#111', fill: 'rgba(255,255,255,0)' };
const KEPT = { label: 'suspect kept in the fit ◆', stroke: '#111', fill: '#e0a800' };

// a points-only series (no line) for the marked rows
const markers = (m, size, format) => ({
  label: m.label,
  stroke: m.stroke,
  width: 0,
  paths: () => null,
  value: format,
  points: { show: true, size, width: 2.5, stroke: m.stroke, fill: m.fill },
  marked: true, // every row drawn, however long the file (lib/chart.js)
});

/**
 * Draws the check charts of report `r`; `units`: what each triad's field is in (the
 * worker's, from the core's fieldUnit), for the modulus chart's axes.
 * @param {import('./calibrate-report.js').Units} [units]
 */
export function drawQuality(r, units) {
  const q = r.quality ?? {};
  const rows = q.rows ?? [];
  const dots = (size) => ({ show: rows.length <= 2000, size }); // per-point markers cost too much on big files
  const lines = rows.map((w, i) => w.line ?? i + 1);
  const col = (k) => rows.map((w) => w[k] ?? null);
  const has = (k) => rows.some((w) => w[k] != null);
  const xRow = { label: 'CSV line', name: 'line', incrs: LINE_INCRS, fmt: (v) => `${v}` };
  const out = rows.some((w) => w.excluded);
  // at a left-out row, the value of column k (else nothing): the ring's place
  const atOut = (k) => rows.map((w) => (w.excluded ? (w[k] ?? null) : null));

  drawModulus(r, q, rows, lines, dots, xRow, units);
  drawResidual(r, q, rows, lines, dots, xRow);
  drawRoll(q, rows, lines);

  if (has('dip_deg')) {
    const hl = [];
    if (q.dip_mean_deg != null) hl.push({ y: q.dip_mean_deg, color: COLORS[2], dash: [6, 4], width: 1.5 });
    if (r.dip_used_deg != null) hl.push({ y: r.dip_used_deg, color: '#555', width: 1 });
    const dipText = (_u, v) => (v == null ? '—' : deg(v, 3));
    const series = [{ label: 'dip per row', stroke: COLORS[2], width: 2, points: dots(5), value: dipText }];
    const data = [lines, col('dip_deg')];
    if (out) {
      series.push(markers(OUT, 13, dipText));
      data.push(atOut('dip_deg'));
    }
    drawChart('cal-chart-dip', {
      series,
      data,
      marks: { hlines: hl },
      x: xRow,
      y: { label: 'dip (°)' },
    });
    document
      .getElementById('cal-chart-dip')
      .insertAdjacentHTML(
        'beforeend',
        `<p class="chart-note"><span class="key-line dashed"></span>mean ${deg(q.dip_mean_deg, 2)} <span class="key-line"></span>used ${deg(r.dip_used_deg, 2)}</p>`,
      );
    const [mean, used] = $$('#cal-chart-dip .key-line');
    mean.style.borderColor = COLORS[2]; // CSSOM, not a style attribute: the CSP allows no inline styles
    used.style.borderColor = '#555';
  } else emptyChart('cal-chart-dip', 'The dip needs both sensors in the file.');
  note('#cal-note-dip', r);
}

// the rows left out, in words: the chart's marks are not the only carrier
function note(sel, r, how = '') {
  const out = r.excluded_rows ?? [];
  const list = out
    .slice(0, 8)
    .map((e) => `line ${e.line} (${esc(e.triad)}, ${fixed(e.residual_sigma, 1)}${NB}σ)`)
    .join(', ');
  $(sel).innerHTML = out.length
    ? `○ left out of the fit: ${list}${out.length > 8 ? `, and ${out.length - 8} more` : ''}${how ? ` — ${how}` : ''}.`
    : '';
}

// every row's largest residual in robust σ against the limit the core tests with
function drawResidual(r, _q, rows, lines, dots, xRow) {
  if (!rows.some((w) => w.residual_sigma != null)) {
    emptyChart('cal-chart-residual', 'The report has no per-row residuals.');
    $('#cal-note-residual').textContent = '';
    return;
  }
  const limit = r.gross_error_limit_sigma; // the core's limit for this file (5, higher in long files)
  const sigmaText = (_u, v) => (v == null ? '—' : `${fixed(v, 1)}${NB}σ`);
  const kept = new Set((r.warnings ?? []).filter((w) => w.code === 'gross_errors_kept').flatMap((w) => w.lines ?? []));
  const series = [
    { label: 'largest residual of the row', stroke: '#4a5868', width: 1.5, points: dots(5), value: sigmaText },
  ];
  const data = [lines, rows.map((w) => w.residual_sigma ?? null)];
  if (rows.some((w) => w.excluded)) {
    series.push(markers(OUT, 13, sigmaText));
    data.push(rows.map((w) => (w.excluded ? (w.residual_sigma ?? null) : null)));
  }
  if (kept.size) {
    series.push(markers(KEPT, 10, sigmaText));
    data.push(rows.map((w) => (kept.has(w.line) ? (w.residual_sigma ?? null) : null)));
  }
  drawChart('cal-chart-residual', {
    series,
    data,
    marks: {
      hlines:
        limit == null
          ? []
          : [{ y: limit, color: '#a4262c', dash: [6, 4], width: 1.5, label: `limit ${fixed(limit, 1)}${NB}σ` }],
    },
    x: xRow,
    y: {
      label: 'residual (robust σ)',
      // room above the limit for its label (drawn above the line, clear of the rows under it)
      range: (_u, _lo, hi) => [0, Math.max(hi * 1.08, (limit ?? 0) * 1.18)],
      fmt: (v) => sig(v, 2),
    },
  });
  const untested = rows.filter((w) => w.residual_sigma == null).length;
  const keptText = kept.size
    ? ` ◆ beyond the limit but kept (“Leave suspected gross errors out” unchecked): line${kept.size > 1 ? 's' : ''} ${[...kept].slice(0, 8).join(', ')}.`
    : '';
  note('#cal-note-residual', r);
  $('#cal-note-residual').insertAdjacentHTML(
    'beforeend',
    `${keptText}${untested ? ` ${untested} row${untested > 1 ? 's' : ''} without a residual (the fit rests on ${untested > 1 ? 'them' : 'it'} alone: untestable).` : ''}${limit == null ? '' : ` Dashed red: the ${fixed(limit, 1)}${NB}σ limit.`}`,
  );
}

// roll tests: inclination minus each group's mean (the core's), per shot of the group
function drawRoll(q, rows, lines) {
  const byLine = new Map(rows.map((w, i) => [lines[i], w]));
  const groups = q.roll_groups ?? [];
  if (!groups.length)
    return emptyChart('cal-chart-roll', 'No roll groups in this file (a group column marks roll tests).');
  const n = Math.max(...groups.map((g) => g.lines.length));
  const rs = [];
  const rd = [Array.from({ length: n }, (_, i) => i + 1)];
  /** @type {[string, string, string, number[] | undefined][]} */
  const sensors = [
    ['roll_inclination_dev_deg', 'G', 'g_inclination_spread_deg', undefined],
    ['roll_inclination_h_dev_deg', 'H', 'h_inclination_spread_deg', [6, 4]],
  ];
  const degText = (_u, x) => (x == null ? '—' : deg(x, 3));
  const rings = []; // per group: the ring series of its rows left out of the fit
  for (const [gi, g] of groups.entries()) {
    const color = ROLL_COLORS[gi % ROLL_COLORS.length];
    for (const [devKey, sensor, spreadKey, dash] of sensors) {
      // a long file reports some of its rows only: the line runs across the others
      const dev = g.lines.map((l) => byLine.get(l)?.[devKey] ?? null);
      const shown = dev.filter((x) => x != null).length;
      if (!shown) continue;
      const label = `${g.label} ${sensor} (spread ${deg(g[spreadKey], 2)})`;
      const points = { show: shown <= 2000, size: 5 };
      rs.push({ label, stroke: color, width: 2, dash, points, spanGaps: true, value: degText });
      rd.push(Array.from({ length: n }, (_, i) => dev[i] ?? null));
      const out = Array.from({ length: n }, (_, i) => (byLine.get(g.lines[i])?.excluded ? (dev[i] ?? null) : null));
      if (out.some((v) => v != null)) rings.push(out);
    }
  }
  if (!rs.length) return emptyChart('cal-chart-roll', 'The roll groups have no inclinations.');
  for (const out of rings) {
    rs.push(markers(OUT, 13, degText));
    rd.push(out);
  }
  drawChart('cal-chart-roll', {
    series: rs,
    data: rd,
    marks: { hlines: [{ y: 0, color: '#888' }] },
    x: {
      label: 'shot in the roll group',
      name: 'shot',
      incrs: [1, 2, 5, 10, 20, 50, 100, 200, 500],
      fmt: (v) => `${v}`,
    },
    y: { label: 'inclination − mean (°)' },
  });
}

// field modulus error per row, raw vs corrected: g against the left axis (in G's unit), h
// against the right one (in H's), so that each has its own scale
function drawModulus(r, q, rows, lines, dots, xRow, units) {
  const val = (_u, v) => (v == null ? '—' : sig(v, 3));
  const has = (k) => rows.some((w) => w[k] != null);
  const s = [];
  const d = [lines];
  // "before" starts hidden (a click on its legend entry shows it): its errors are orders
  // larger and would flatten "after" on the shared axis
  const add = (k, label, color, width, dash, scale) => {
    if (!has(k)) return;
    const rms = sig(q[`${k}_rms`], 2);
    const show = !label.endsWith('before');
    s.push({ label: `${label} (RMS ${rms})`, stroke: color, width, dash, points: dots(4), value: val, scale, show });
    d.push(rows.map((w) => w[k] ?? null));
  };
  const [g, h] = [has('g_modulus_error'), has('h_modulus_error')];
  // one triad alone keeps the left axis
  const hScale = g ? 'y2' : 'y';
  add('g_modulus_error_raw', 'g before', '#8fb5da', 1.2, [4, 3], 'y');
  add('g_modulus_error', 'g after', COLORS[0], 2.2, undefined, 'y');
  add('h_modulus_error_raw', 'h before', '#efb27f', 1.2, [4, 3], hScale);
  add('h_modulus_error', 'h after', COLORS[1], 2.2, undefined, hScale);
  if (!s.length || !rows.length) {
    emptyChart('cal-chart-modulus', 'No modulus errors in the report.');
    return note('#cal-note-modulus', r);
  }
  // the ring sits on the corrected modulus of the triad the row was left out for
  const triadOf = new Map((r.excluded_rows ?? []).map((e) => [e.line, e.triad]));
  const ring = (triad, key, scale, label) => {
    const at = rows.map((w) =>
      w.excluded && (triadOf.get(w.line) ?? 'accelerometer') === triad ? (w[key] ?? null) : null,
    );
    if (!at.some((v) => v != null)) return;
    s.push({ ...markers(OUT, 13, val), label, scale });
    d.push(at);
  };
  ring('accelerometer', 'g_modulus_error', 'y', OUT.label);
  ring('magnetometer', 'h_modulus_error', hScale, `${OUT.label} (h)`);
  const gUnit = fieldUnitLabel(units?.g, 'G', r.accelerometer?.field);
  const hUnit = fieldUnitLabel(units?.h, 'H', r.magnetometer?.field);
  const axes = {
    y: { label: g ? `|g| − G (${gUnit})` : `|h| − H (${hUnit})` },
    ...(g && h ? { y2: { label: `|h| − H (${hUnit})` } } : {}),
  };
  drawChart('cal-chart-modulus', {
    series: s,
    data: d,
    marks: { hlines: [{ y: 0, color: '#888' }, ...(g && h ? [{ y: 0, color: '#888', scale: 'y2' }] : [])] },
    x: xRow,
    ...axes,
  });
  const sides = `${g && h ? ' g against the left axis, h against the right;' : ''} “before” hidden: its legend entry shows it.`;
  note('#cal-note-modulus', r, 'ring on the corrected modulus error of the triad it was left out for');
  $('#cal-note-modulus').insertAdjacentText('beforeend', sides);
}

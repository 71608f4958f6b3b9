// The Calibrate view's report as text: source line, parameters ± standard error, quality
// figures, the rows left out of the fit, roll groups and matrices. Formatting only.
import { $ } from '../lib/dom.js';
import { deg, esc, fieldUnitLabel, fixed, NB, paramHtml, sig, withErr } from '../lib/format.js';
import { renderWarnings } from '../lib/warnings.js';

const SENSORS = ['accelerometer', 'magnetometer'];
// where the dip used by the X-axis step came from, in words (the core's dip_source)
const DIP_SOURCE = {
  given: 'typed',
  row_mean: "mean of the rows' dips after the sensor-frame step",
  user: 'typed',
  'mean of (24) over the rows': "mean of the rows' dips after the sensor-frame step",
  WMM: 'World Magnetic Model',
  calibration: 'from the calibration',
  none: 'none (one sensor only)',
};
export const dipSource = (s) => DIP_SOURCE[s] ?? s;
const M_NAMES = ['m_xx', 'm_xy', 'm_xz', 'm_yy', 'm_yz', 'm_zz'];

function triadCell(t, name) {
  if (!t) return '<td class="muted">—</td>';
  const se = t.std_err ?? {};
  let v,
    s,
    unit = '';
  if (name.startsWith('m_')) [v, s] = [t.m?.[name], se[name]];
  else if (name.startsWith('b_')) [v, s] = [t.bias?.['xyz'.indexOf(name[2])], se[name]];
  else [v, s, unit] = [t[`${name}_deg`], se[`${name}_deg`], '°'];
  const unobs = (t.unobservable ?? []).some((u) => u === name || u === `${name}_deg`);
  const tag = unobs
    ? ' <span class="badge warn">unobservable</span>'
    : s == null
      ? ' <span class="muted small">not estimated</span>'
      : '';
  return `<td data-param="${name}">${withErr(v, s, unit)}${tag}</td>`;
}

function sourceLine(r, source, ms) {
  const steps = (r.steps_run ?? []).map((s) => `<span class="badge">${esc(s)}</span>`).join(' ');
  const exampleLink = source.exampleCsv
    ? ' <button type="button" class="linkish" id="cal-download-example">download the example input</button>'
    : '';
  const out = r.excluded_rows?.length ?? 0;
  const used =
    r.rows_used != null && r.rows_used !== r.rows
      ? `, ${r.rows_used} used in the fit (${out} left out${out > 1 ? ' as suspected gross errors' : out ? ' as a suspected gross error' : ''})`
      : '';
  $('#cal-source').innerHTML =
    `<strong>${esc(source.name)}</strong> — ${r.rows} rows${used}${r.has_angles ? ' with table angles' : ', no table angles'}; steps run ${steps || '<span class="muted">none</span>'}; dip used ${deg(r.dip_used_deg, 2)}; ${(ms / 1000).toFixed(2)}${NB}s.${exampleLink}`;
}

function parameters(r) {
  const [acc, mag] = [r.accelerometer, r.magnetometer];
  const row = (label, name) => `<tr><th scope="row">${label}</th>${triadCell(acc, name)}${triadCell(mag, name)}</tr>`;
  const stat = (label, f) =>
    `<tr class="stat"><th scope="row">${label}</th>${[acc, mag].map((t) => `<td>${t ? f(t) : '—'}</td>`).join('')}</tr>`;
  const ref = [acc, mag].map((t) => t?.temperature?.ref_c).find((v) => v != null);
  const at = ref == null ? '' : ` <span class="muted small">(at T<sub>ref</sub> = ${fixed(ref, 1)}${NB}°C)</span>`;
  $('#cal-table tbody').innerHTML =
    `<tr class="sub"><th colspan="3">scale and misalignment M (field units per raw unit)${at}</th></tr>` +
    M_NAMES.map((n) => row(paramHtml(n), n)).join('') +
    `<tr class="sub"><th colspan="3">bias b (raw units)${at}</th></tr>` +
    ['b_x', 'b_y', 'b_z'].map((n) => row(paramHtml(n), n)).join('') +
    `<tr class="sub"><th colspan="3">alignment angles</th></tr>` +
    ['phi', 'theta', 'psi'].map((n) => row(paramHtml(n), n)).join('') +
    `<tr class="sub"><th colspan="3">fit</th></tr>` +
    stat('residual RMS (field units)', (t) => sig(t.residual_rms, 3)) +
    stat('residual max (field units)', (t) => sig(t.residual_max, 3)) +
    stat(
      'condition number (scaled)',
      (t) =>
        `<span title="raw (unscaled columns): ${esc(sig(t.condition_number, 3))}">${sig(t.condition_number_scaled, 3)}</span>`,
    ) +
    stat('solver', (t) =>
      t.termination
        ? `${esc(t.termination.replace(/_/g, ' '))}${t.iterations != null ? `, ${t.iterations} it.` : ''}`
        : '—',
    ) +
    stat('axes', (t) => esc(t.axes ?? '—')) +
    stat('temperature model', (t) => (t.temperature ? `order ${t.temperature.order}` : 'none')) +
    stat('unobservable', (t) => (t.unobservable?.length ? t.unobservable.map(esc).join(', ') : 'none'));
}

/** @typedef {{g: import('../lib/core.js').FieldUnit | null, h: import('../lib/core.js').FieldUnit | null}} Units */

/** @param {Units} [units] what each triad's field is in */
function quality(r, units) {
  const q = r.quality ?? {};
  const gUnit = fieldUnitLabel(units?.g, 'G', r.accelerometer?.field);
  const hUnit = fieldUnitLabel(units?.h, 'H', r.magnetometer?.field);
  const out = r.excluded_rows ?? [];
  const kv = [
    ['Rows', r.rows],
    [
      'Rows used in the fit',
      r.rows_used == null ? '—' : `${r.rows_used} of ${r.rows}${out.length ? ` (${out.length} left out)` : ''}`,
    ],
    ['Dip used', deg(r.dip_used_deg, 2)],
    ['Dip from data', q.dip_mean_deg == null ? '—' : `${deg(q.dip_mean_deg, 2)} ± ${fixed(q.dip_std_deg, 2)}° (1σ)`],
    [
      `|g| − G, RMS (${esc(gUnit)})`,
      `${sig(q.g_modulus_error_rms, 3)} <span class="muted small">before calibration ${sig(q.g_modulus_error_raw_rms, 3)}</span>`,
    ],
    [
      `|h| − H, RMS (${esc(hUnit)})`,
      `${sig(q.h_modulus_error_rms, 3)} <span class="muted small">before calibration ${sig(q.h_modulus_error_raw_rms, 3)}</span>`,
    ],
    ['Roll-test inclination spread, max', deg(q.roll_inclination_spread_deg_max, 2)],
    ['Roll groups', String((q.roll_groups ?? []).length || 'none')],
  ];
  if (r.dip_source) kv.splice(3, 0, ['Dip source', esc(dipSource(r.dip_source))]);
  if (r.dip_used_deg != null && q.dip_mean_deg != null) {
    const why = ['user', 'given'].includes(r.dip_source)
      ? 'dip used: the one typed; dip from data: the mean of the rows’ dips after the whole calibration'
      : 'dip used: the rows’ mean after the sensor frame only (the X-axis step needs it); dip from data: after the whole calibration';
    kv.splice(kv.findIndex(([k]) => k === 'Dip from data') + 1, 0, ['', `<span class="muted small">${why}</span>`]);
  }
  if (r.has_angles) {
    kv.push(
      ['Inclination error RMS', deg(q.inclination_error_rms_deg, 3)],
      ['Tool-face error RMS', deg(q.toolface_error_rms_deg, 3)],
      ['Azimuth error RMS', deg(q.azimuth_error_rms_deg, 3)],
    );
  }
  $('#cal-quality').innerHTML = kv.map(([k, v]) => `<div><dt>${k}</dt><dd>${v}</dd></div>`).join('');
}

// the rows left out of the fit, the roll groups and the matrices
function tables(r) {
  const q = r.quality ?? {};
  const out = r.excluded_rows ?? [];
  $('#cal-excluded').hidden = !out.length;
  $('#cal-excluded-rows tbody').innerHTML = out
    .map(
      (e) =>
        `<tr data-line="${e.line}"><td>${e.line}</td><td>${esc(e.triad)}</td><td>${fixed(e.residual_sigma, 1)}${NB}σ</td></tr>`,
    )
    .join('');

  const groups = q.roll_groups ?? [];
  $('#cal-roll-groups').innerHTML = groups.length
    ? `<thead><tr><th scope="col">Roll group</th><th scope="col">rows</th><th scope="col" class="key">G spread</th><th scope="col" class="key">H spread</th></tr></thead><tbody>${groups
        .map(
          (g) =>
            `<tr><td>${esc(g.label)}</td><td>${g.lines.length}</td><td>${deg(g.g_inclination_spread_deg, 2)}</td><td>${deg(g.h_inclination_spread_deg, 2)}</td></tr>`,
        )
        .join('')}</tbody>`
    : '';
  $('#cal-matrices').innerHTML = SENSORS.map((s) =>
    r[s]?.matrix
      ? `<p>${s}</p><table class="data matrix">${r[s].matrix.map((rw) => `<tr>${rw.map((v) => `<td>${sig(v, 6)}</td>`).join('')}</tr>`).join('')}</table>`
      : '',
  ).join('');
}

/**
 * Shows report `r` of `source` (run in `ms`); onApply takes a warning's suggested mapping.
 * @param {import('../lib/core.js').CalibrationReport} r
 * @param {{name: string, exampleCsv?: string}} source
 * @param {number} ms
 * @param {{onApply?: (fix: {sensor: string, mapping: string}) => void, units?: Units}} [how]
 *   units: what each triad's field is in (the worker's, from the core's fieldUnit)
 */
export function renderReport(r, source, ms, { onApply, units } = {}) {
  sourceLine(r, source, ms);
  renderWarnings($('#cal-warnings'), r.warnings ?? [], { onApply });
  parameters(r);
  quality(r, units);
  tables(r);
}

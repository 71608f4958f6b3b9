// The Check view's survey correction: the choice and the reference σ as the core takes them,
// and its result — QC before and after, per shot the azimuth before and after with its σ
// (weak shots marked, ΔBz in axial mode), the MSA terms with prior and posterior σ, the
// corrected survey as CSV / JSON (the core's) and a printable summary (check-survey-print.js).
import { COLORS, drawChart, emptyChart } from '../lib/chart.js';
import { $ } from '../lib/dom.js';
import { download } from '../lib/download.js';
import { deg, esc, fixed, NB, plain, sig } from '../lib/format.js';
import { CHECK_NAMES } from './check-text.js';

export const MODE_NAMES = { axial: 'axial (single-station)', msa: 'multi-station analysis (MSA)' };
const SIGMA_KEYS = [
  ['f', '#chk-sig-f'],
  ['dip', '#chk-sig-dip'],
  ['f_random', '#chk-sig-f-random'],
  ['dip_random', '#chk-sig-dip-random'],
];

/**
 * A reference model chosen: its σ come from the core's table, so the σ fields are emptied (a
 * value typed then replaces the model's); none chosen: the fields' own values again.
 */
export function referenceModelChanged() {
  const model = /** @type {HTMLSelectElement} */ ($('#chk-reference')).value;
  for (const [, id] of SIGMA_KEYS) {
    const input = /** @type {HTMLInputElement} */ ($(id));
    input.value = model ? '' : input.defaultValue;
    input.placeholder = model ? 'model' : '';
  }
}

/** The correction options of the controls: {} for none, else `correct`, `reference_model`, `reference_sigma`, `weak_azimuth_deg`. */
export function correctionOptions() {
  const mode = /** @type {HTMLInputElement} */ (document.querySelector('input[name="chk-correct"]:checked'))?.value;
  $('#chk-sigma-fields').hidden = !mode;
  if (!mode) return {};
  const reference_model = /** @type {HTMLSelectElement} */ ($('#chk-reference')).value;
  const reference_sigma = {};
  for (const [k, id] of SIGMA_KEYS) {
    const v = $(id).value.trim();
    if (v !== '') reference_sigma[k] = v; // as typed: the core reads the unit or the share
  }
  const weak = $('#chk-weak').value.trim();
  return {
    correct: mode,
    ...(reference_model ? { reference_model } : {}),
    // none typed: the model's σ (or the default), and HDGM, which has none, is refused by the core
    ...(Object.keys(reference_sigma).length ? { reference_sigma } : {}),
    ...(weak === '' ? {} : { weak_azimuth_deg: Number(weak) }),
    csv: true,
    witsml: true,
  };
}

const qcText = (pass, failed) =>
  pass ? '✓ pass' : `✗ ${(failed ?? []).map((f) => CHECK_NAMES[f] ?? f.replace(/_/g, ' ')).join(', ')}`;
const sd = (v) => (v == null ? 'unbounded' : deg(v, 3));

/** One row's cells before and after (shared with the printed summary). */
export function shotCells(w, hUnit) {
  const c = w.corrected ?? {};
  const nT = hUnit === 'nT';
  return {
    md: w.md_m == null ? '—' : fixed(w.md_m, 1),
    run: w.run ?? '—',
    before: deg(w.azimuth_deg, 2),
    beforeSd: w.azimuth_std_deg == null ? '—' : deg(w.azimuth_std_deg, 3),
    after: deg(c.azimuth_deg, 2),
    afterSd: c.azimuth_deg == null ? '—' : sd(c.azimuth_std_deg),
    dbz: c.delta_bz == null ? '—' : nT ? fixed(c.delta_bz, 0) : sig(c.delta_bz, 3),
    weak: c.weak,
    qcBefore: qcText(w.pass, w.failed),
    qcAfter: qcText(c.pass, c.failed),
  };
}

/** A term's value in its unit: field units for b and delta_f, a fraction for s, degrees for the dip. */
export function termValue(name, v, hUnit) {
  if (v == null) return '—';
  if (name === 'delta_dip_deg') return deg(v, 3);
  if (name.startsWith('s_')) return sig(v, 3);
  return `${hUnit === 'nT' ? fixed(v, 1) : sig(v, 3)}${NB}${esc(hUnit)}`;
}

function table(r) {
  const hUnit = r.units?.h_output ?? 'field units';
  const axial = r.correction.mode === 'axial';
  const t = $('#chk-correction-table');
  // md and run only where the survey has them
  const md = r.rows.some((w) => w.md_m != null);
  const run = r.rows.some((w) => w.run != null);
  // key: what a phone shows first (lib/stack.js)
  const head = [
    'Line',
    ...(md ? ['md (m)'] : []),
    ...(run ? ['Run'] : []),
    'Az. before (°)',
    'σ before',
    'key:Az. after (°)',
    'key:σ after',
  ];
  if (axial) head.push(`key:ΔBz (${esc(hUnit)})`);
  head.push('key:Weak', 'QC before', 'key:QC after');
  t.tHead.innerHTML = `<tr>${head.map((h) => (h.startsWith('key:') ? `<th scope="col" class="key">${h.slice(4)}</th>` : `<th scope="col">${h}</th>`)).join('')}</tr>`;
  t.tBodies[0].innerHTML = r.rows
    .map((w) => {
      const s = shotCells(w, hUnit);
      const cls = [s.weak ? 'weak' : '', w.corrected?.pass ? '' : 'fail'].join(' ').trim();
      return (
        `<tr class="${cls}" data-line="${w.line}"><th scope="row">${w.line}</th>${md ? `<td>${s.md}</td>` : ''}${run ? `<td>${esc(s.run)}</td>` : ''}` +
        `<td>${s.before}</td><td class="pred">${s.beforeSd}</td><td>${s.after}</td><td class="pred">${s.afterSd}</td>` +
        (axial ? `<td>${s.dbz}</td>` : '') +
        `<td class="weak-cell">${s.weak ? '⚠ weak' : ''}</td><td>${esc(s.qcBefore)}</td><td>${esc(s.qcAfter)}</td></tr>`
      );
    })
    .join('');
}

function terms(r) {
  const hUnit = r.units?.h_output ?? 'field units';
  const runs = r.correction.runs.filter((run) => run.terms.length);
  $('#chk-msa').hidden = !runs.length;
  $('#chk-msa-table tbody').innerHTML = runs
    .flatMap((run) =>
      run.terms.map(
        (t, i) =>
          `<tr class="${t.resolved ? 'resolved' : 'unresolved'}" data-term="${esc(t.name)}">` +
          `<th scope="row">${i === 0 ? `${esc(run.run)} <span class="muted">(${run.shots} shots, χ²/dof ${fixed(run.chi2_dof, 2)})</span>` : ''}</th>` +
          `<td>${esc(t.name)}</td><td>${termValue(t.name, t.estimate, hUnit)}</td><td>${termValue(t.name, t.std, hUnit)}</td>` +
          `<td>${termValue(t.name, t.prior_std, hUnit)}</td><td>${t.resolved ? '✓ yes' : 'no: the prior decides'}</td></tr>`,
      ),
    )
    .join('');
}

function sigmaChart(r) {
  const rows = r.rows;
  const c = r.correction;
  if (!rows.some((w) => w.corrected?.azimuth_std_deg != null))
    return emptyChart('chk-chart-az-std', 'No corrected azimuth has a bounded σ.');
  const value = (_u, v) => (v == null ? '—' : deg(v, 3));
  drawChart('chk-chart-az-std', {
    series: [
      { label: 'σ before', stroke: COLORS[0], width: 1.5, points: { show: true, size: 4 }, value },
      { label: 'σ after', stroke: COLORS[1], width: 1.5, points: { show: true, size: 4 }, value },
    ],
    data: [
      rows.map((w) => w.line),
      rows.map((w) => w.azimuth_std_deg ?? null),
      rows.map((w) => w.corrected?.azimuth_std_deg ?? null),
    ],
    marks: {
      hlines: [
        { y: c.weak_azimuth_deg, color: '#c8102e', dash: [5, 3], label: `weak above ${plain(c.weak_azimuth_deg)}°` },
      ],
      points: rows
        .filter((w) => w.corrected?.weak && w.corrected?.azimuth_std_deg != null)
        .map((w) => ({ x: w.line, y: w.corrected.azimuth_std_deg, color: '#c8102e', shape: 'diamond' })),
    },
    x: { label: 'CSV line (shot)', name: 'line', fmt: (v) => `${v}` },
    // log: a weak shot's σ is tens of degrees, the others tenths
    y: {
      label: 'azimuth 1σ (°, log)',
      scale: { distr: 3, log: 10 },
      range: (_u, lo, hi) => [10 ** Math.floor(Math.log10(lo)), 10 ** Math.ceil(Math.log10(hi))],
      fmt: (v) => plain(v),
    },
  });
}

/** Shows the correction of apply report `r` (hidden without one); `names` {calibration, survey}. */
export function renderCorrection(r, names) {
  const c = r.correction;
  $('#chk-correction').hidden = !c;
  if (!c) return;
  $('#chk-corrected-witsml').hidden = !r.witsml; // only for shots with md
  const q = c.qc;
  const n = r.rows.length;
  $('#chk-correction-meta').textContent = `${MODE_NAMES[c.mode] ?? c.mode}: ${names.survey}`;
  const v = $('#chk-correction-verdict');
  v.className = `verdict ${q.pass ? 'pass' : 'fail'}`;
  v.textContent = q.pass
    ? `✓ After correction all ${q.shots_passed} of ${n} shots pass, none weak.`
    : `${q.shots_failed ? '✗' : '⚠'} After correction ${q.shots_passed} of ${n} shots pass` +
      `${q.shots_failed ? ` (failed: lines ${q.failed_lines.join(', ')})` : ''}; ${q.weak} weak${q.weak ? ` (lines ${q.weak_lines.join(', ')})` : ''}.`;
  const s = c.reference_sigma;
  const hUnit = r.units?.h_output ?? 'field units';
  const pairs = [
    [
      'QC before',
      `${r.qc.rows_passed} of ${n} shots pass${r.qc.failed_lines.length ? ` (failed: lines ${r.qc.failed_lines.join(', ')})` : ''}`,
    ],
    ['QC after', `${q.shots_passed} of ${n} shots pass; ${q.weak} weak (σ above ${plain(c.weak_azimuth_deg)}°)`],
    [
      r.reference_model ? `Reference σ (${r.reference_model.toUpperCase()})` : 'Reference σ',
      `field ${termValue('f', s.f, hUnit)} per run, ${termValue('f', s.f_random, hUnit)} per shot; dip ${deg(s.dip_deg, 2)} per run, ${deg(s.dip_random_deg, 2)} per shot`,
    ],
    ['Runs', c.runs.map((run) => `${esc(run.run)}: ${run.shots} shots, χ²/dof ${fixed(run.chi2_dof, 2)}`).join(' · ')],
  ];
  $('#chk-correction-summary').innerHTML = pairs.map(([k, x]) => `<div><dt>${k}</dt><dd>${x}</dd></div>`).join('');
  $('#chk-correction-warnings').innerHTML = c.warnings.map((w) => `<p>⚠ ${esc(w.message)}</p>`).join('');
  $('#chk-correction-notes').innerHTML = c.notes.map((x) => `<li>${esc(x)}</li>`).join('');
  table(r);
  terms(r);
  sigmaChart(r);
}

const fileBase = (r) => `${(r.meta?.module ?? 'drillcal').replace(/[^\w.-]+/g, '_')}-corrected-${r.correction.mode}`;

/** Wires the downloads (the core's CSV and JSON of the last report) and the print button. */
export function wireCorrection(view, print) {
  $('#chk-corrected-csv').addEventListener('click', () => {
    if (view.report?.csv) download(`${fileBase(view.report)}.csv`, view.report.csv);
  });
  $('#chk-corrected-json').addEventListener('click', () => {
    if (!view.report?.correction) return;
    const { csv, survey, survey_error, witsml, ...report } = view.report; // the report, as apply --format json writes it
    download(`${fileBase(view.report)}.json`, `${JSON.stringify(report, null, 2)}\n`, 'application/json');
  });
  $('#chk-corrected-witsml').addEventListener('click', () => {
    if (view.report?.witsml) download(`${fileBase(view.report)}.xml`, view.report.witsml, 'application/xml');
  });
  $('#chk-corrected-print').addEventListener('click', () => view.report?.correction && print(view));
}

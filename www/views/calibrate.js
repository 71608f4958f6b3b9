// Calibrate view: a CSV (chosen, dropped, or the simulated example) → the calibration in
// its worker (progress through reading / calibrating / drawing, Cancel) → the report:
// parameters ± standard error, quality figures, warnings, downloads and the check charts.
import { $, $$, showAlert } from '../lib/dom.js';
import { download } from '../lib/download.js';
import { NB, deg, esc, fixed, paramHtml, sig, withErr } from '../lib/format.js';
import { renderWarnings } from '../lib/warnings.js';
import { drawQuality } from './calibrate-plots.js';

const EXAMPLE = { dip: '73', profile: 'common', seed: 1, noise_g: 0.001, noise_h: 0.001 };
const STAGES = ['reading', 'calibrating', 'drawing'];
const SENSORS = ['accelerometer', 'magnetometer'];
const M_NAMES = ['m_xx', 'm_xy', 'm_xz', 'm_yy', 'm_yz', 'm_zz'];

function triadCell(t, name) {
  if (!t) return '<td class="muted">—</td>';
  const se = t.std_err ?? {};
  let v, s, unit = '';
  if (name.startsWith('m_')) [v, s] = [t.m?.[name], se[name]];
  else if (name.startsWith('b_')) [v, s] = [t.bias?.['xyz'.indexOf(name[2])], se[name]];
  else [v, s, unit] = [t[`${name}_deg`], se[`${name}_deg`], '°'];
  const unobs = (t.unobservable ?? []).some((u) => u === name || u === `${name}_deg`);
  const tag = unobs ? ' <span class="badge warn">unobservable</span>' : s == null ? ' <span class="muted small">not estimated</span>' : '';
  return `<td data-param="${name}">${withErr(v, s, unit)}${tag}</td>`;
}

function options() {
  const text = (id) => $(id).value.trim() || undefined;
  const num = (id) => ($(id).value.trim() === '' ? 1 : Number($(id).value));
  return { dip: text('#c-dip'), g: num('#c-g'), h: num('#c-h'), g_axes: text('#c-g-axes'), h_axes: text('#c-h-axes'), corrected_csv: true };
}

/** Mounts the view; calibrations run in `start`'s worker client. Each report is published
 * as the shared `calibration` (the Check view applies it). */
export function calibrateView({ state } = {}) {
  const view = {
    worker: null,
    job: null, // { promise, source, t0 } of the running calibration
    lastSource: null,
    lastReport: null,
  };

  function setProgress(stage, fraction) {
    $('#progress').hidden = false;
    const k = STAGES.indexOf(stage);
    $$('#progress [data-stage]').forEach((li, i) => {
      li.classList.toggle('done', i < k);
      li.classList.toggle('active', i === k);
    });
    const bar = $('#progress-bar');
    const name = view.job?.source.name ?? '';
    if (stage === 'reading') {
      bar.value = 0.4 * (fraction ?? 0);
      $('#progress-label').textContent = `Reading ${name}… ${Math.round(100 * (fraction ?? 0))}${NB}%`;
    } else if (stage === 'calibrating') {
      bar.removeAttribute('value'); // indeterminate: one call into the core
      $('#progress-label').textContent = view.job?.source.kind === 'example' ? 'Simulating and calibrating…' : 'Parsing + calibrating…';
    } else {
      bar.value = 0.9;
      $('#progress-label').textContent = 'Drawing…';
    }
  }

  function run(source) {
    if (!view.worker) return showAlert($('#calib-error'), 'The calculation core is not loaded (yet).');
    view.job?.promise.cancel(); // a newer request replaces a running one
    const job = { source, t0: performance.now() };
    view.job = job;
    view.lastSource = source;
    showAlert($('#calib-error'), '');
    setProgress('reading', 0);
    const args = { options: options(), ...(source.kind === 'example' ? { simulate: EXAMPLE } : { file: source.file, text: source.text }) };
    job.promise = view.worker.run('calibrate', args, {
      cancel: 'terminate', // one long call into the core: only a new worker stops it
      progress: (fraction, stage) => view.job === job && setProgress(stage, fraction),
    });
    job.promise.then(async ({ result }) => {
      if (view.job !== job) return;
      if (result.csv) source.exampleCsv = result.csv;
      setProgress('drawing');
      await new Promise((r) => requestAnimationFrame(() => setTimeout(r, 0)));
      if (view.job !== job) return;
      try {
        renderReport(result.report, source, performance.now() - job.t0);
      } catch (err) {
        return fail(`Cannot show the report: ${err.message}`);
      }
      view.job = null;
      $('#progress').hidden = true;
      $('#recalibrate').disabled = false;
    }, (err) => {
      if (view.job === job && !err.cancelled) fail(err.message);
    });
  }

  function fail(message) {
    view.job = null;
    $('#progress').hidden = true;
    const keep = view.lastReport ? ' The results below are from the previous run.' : '';
    showAlert($('#calib-error'), message + keep);
    $('#recalibrate').disabled = !view.lastSource;
  }

  // an axis mapping the core suggests, taken from its warning
  function applyMapping({ sensor, mapping }) {
    $(sensor === 'g' ? '#c-g-axes' : '#c-h-axes').value = mapping;
    if (view.lastSource) run(view.lastSource);
  }

  function renderReport(r, source, ms) {
    view.lastReport = r;
    state?.set('calibration', r, 'calibrate');
    $('#calib-results').hidden = false;
    const steps = (r.steps_run ?? []).map((s) => `<span class="badge">${esc(s)}</span>`).join(' ');
    const exampleLink = source.exampleCsv ? ' <button type="button" class="linkish" id="download-example">download the example input</button>' : '';
    $('#calib-source').innerHTML = `<strong>${esc(source.name)}</strong> — ${r.rows} rows${r.has_angles ? ' with table angles' : ', no table angles'}; steps run ${steps || '<span class="muted">none</span>'}; dip used ${deg(r.dip_used_deg, 2)}; ${(ms / 1000).toFixed(2)}${NB}s.${exampleLink}`;
    $('#download-example')?.addEventListener('click', () => download('drillcal-example.csv', source.exampleCsv));
    $('#download-corrected').disabled = typeof r.corrected_csv !== 'string';
    renderWarnings($('#calib-warnings'), r.warnings ?? [], { onApply: applyMapping });

    const [acc, mag] = [r.accelerometer, r.magnetometer];
    const row = (label, name) => `<tr><th scope="row">${label}</th>${triadCell(acc, name)}${triadCell(mag, name)}</tr>`;
    const stat = (label, f) => `<tr class="stat"><th scope="row">${label}</th>${[acc, mag].map((t) => `<td>${t ? f(t) : '—'}</td>`).join('')}</tr>`;
    $('#calib-table tbody').innerHTML =
      `<tr class="sub"><th colspan="3">scale and misalignment M</th></tr>` + M_NAMES.map((n) => row(paramHtml(n), n)).join('') +
      `<tr class="sub"><th colspan="3">bias b (file units)</th></tr>` + ['b_x', 'b_y', 'b_z'].map((n) => row(paramHtml(n), n)).join('') +
      `<tr class="sub"><th colspan="3">alignment angles</th></tr>` + ['phi', 'theta', 'psi'].map((n) => row(paramHtml(n), n)).join('') +
      `<tr class="sub"><th colspan="3">fit</th></tr>` +
      stat('residual RMS', (t) => sig(t.residual_rms, 3)) + stat('residual max', (t) => sig(t.residual_max, 3)) +
      stat('condition number', (t) => sig(t.condition_number, 3)) +
      stat('solver', (t) => (t.termination ? `${esc(t.termination.replace(/_/g, ' '))}${t.iterations != null ? `, ${t.iterations} it.` : ''}` : '—')) +
      stat('axes', (t) => esc(t.axes ?? '—')) +
      stat('unobservable', (t) => (t.unobservable?.length ? t.unobservable.map(esc).join(', ') : 'none'));

    const q = r.quality ?? {};
    const kv = [
      ['Rows', r.rows],
      ['Dip used', deg(r.dip_used_deg, 2)],
      ['Dip from data', q.dip_mean_deg == null ? '—' : `${deg(q.dip_mean_deg, 2)} ± ${fixed(q.dip_std_deg, 2)}° (1σ)`],
      ['|g| error RMS', sig(q.g_modulus_error_rms, 3)],
      ['|h| error RMS', sig(q.h_modulus_error_rms, 3)],
      ['Roll-test inclination spread, max', deg(q.roll_inclination_spread_deg_max, 2)],
      ['Roll groups', String((q.roll_groups ?? []).length || 'none')],
    ];
    if (r.dip_source) kv.splice(2, 0, ['Dip source', esc(r.dip_source)]);
    if (r.has_angles) {
      kv.push(['Inclination error RMS', deg(q.inclination_error_rms_deg, 3)], ['Tool-face error RMS', deg(q.toolface_error_rms_deg, 3)], ['Azimuth error RMS', deg(q.azimuth_error_rms_deg, 3)]);
    }
    $('#quality').innerHTML = kv.map(([k, v]) => `<div><dt>${k}</dt><dd>${v}</dd></div>`).join('');
    const groups = q.roll_groups ?? [];
    $('#roll-groups').innerHTML = groups.length ? `<thead><tr><th scope="col">Roll group</th><th scope="col">rows</th><th scope="col">G spread</th><th scope="col">H spread</th></tr></thead><tbody>${groups.map((g) =>
      `<tr><td>${esc(g.label)}</td><td>${g.lines.length}</td><td>${deg(g.g_inclination_spread_deg, 2)}</td><td>${deg(g.h_inclination_spread_deg, 2)}</td></tr>`).join('')}</tbody>` : '';
    $('#matrices').innerHTML = SENSORS.map((s) => r[s]?.matrix ? `<p>${s}</p><table class="data matrix">${r[s].matrix.map((rw) => `<tr>${rw.map((v) => `<td>${sig(v, 6)}</td>`).join('')}</tr>`).join('')}</table>` : '').join('');

    drawQuality(r);
  }

  const baseName = () => (view.lastSource?.kind === 'file' ? view.lastSource.name.replace(/\.[^.]*$/, '') : 'drillcal-example');
  const input = $('#file');
  input.addEventListener('change', () => {
    const file = input.files[0];
    if (file) run({ kind: 'file', file, name: file.name });
    input.value = ''; // choosing the same file again still triggers a run
  });
  const drop = $('#drop');
  drop.addEventListener('dragover', (e) => { e.preventDefault(); drop.classList.add('over'); });
  drop.addEventListener('dragleave', () => drop.classList.remove('over'));
  drop.addEventListener('drop', (e) => {
    e.preventDefault();
    drop.classList.remove('over');
    const file = e.dataTransfer.files[0];
    if (file) run({ kind: 'file', file, name: file.name });
  });
  // a file dropped elsewhere must not navigate away (and lose the inputs)
  window.addEventListener('dragover', (e) => e.preventDefault());
  window.addEventListener('drop', (e) => e.preventDefault());
  $('#load-example').addEventListener('click', () => run({ kind: 'example', name: 'example (simulated)' }));
  $('#recalibrate').addEventListener('click', () => view.lastSource && run(view.lastSource));
  $('#cancel').addEventListener('click', () => {
    const job = view.job;
    view.job = null;
    job?.promise.cancel();
    $('#progress').hidden = true;
    showAlert($('#calib-error'), 'Cancelled.');
  });
  $('#download-json').addEventListener('click', () => {
    if (!view.lastReport) return;
    const { corrected_csv, ...report } = view.lastReport;
    download(`${baseName()}-calibration.json`, JSON.stringify(report, null, 2) + '\n', 'application/json');
  });
  $('#download-corrected').addEventListener('click', () => view.lastReport?.corrected_csv && download(`${baseName()}-corrected.csv`, view.lastReport.corrected_csv));

  return {
    /** The core is loaded: `worker` (a WorkerClient of its own) runs the calibrations; `limits` for the hint. */
    start(worker, limits) {
      view.worker = worker;
      if (limits) $('#drop .hint').append(` — up to ${Math.round(limits.max_bytes / 1048576)} MiB, ${limits.max_rows.toLocaleString('en-US')} rows`);
    },
  };
}

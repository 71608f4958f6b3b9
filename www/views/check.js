// Check view: a calibration (the one just made, or a loaded JSON) applied to a survey or
// acceptance CSV in the worker → QC against the reference (summary, plots, shots); a
// previous calibration → the comparison; the certificate printed from the core's numbers.
import { $, $$, numberIn, showAlert } from '../lib/dom.js';
import { download } from '../lib/download.js';
import { NB, esc, sentence } from '../lib/format.js';
import { renderWarnings } from '../lib/warnings.js';
import { fillCertificate, printCertificate } from './certificate.js';
import { clearComparison, renderComparison } from './check-compare.js';
import { drawChecks, renderShots } from './check-plots.js';
import { CHECK_NAMES, flagsHint, limitsText, referenceText, tableErrorsText, unitOf, unitsText, wmmText } from './check-text.js';

const EXAMPLE_SEED = 1;
const withoutCsv = ({ corrected_csv, ...report }) => report; // the corrected CSV is no part of a calibration

/** Mounts the view; follows the shared `calibration` (the Calibrate view's last report). */
export function checkView({ state }) {
  const view = {
    core: null,
    worker: null,
    loaded: null, // { calibration (object or JSON text), name } from a file or the example
    previous: null, // { calibration, name }
    survey: null, // { file } or { text }, with name
    cal: null, // the chosen { calibration, name, kind: 'made' | 'loaded' }
    cert: null, // certificate() of the chosen calibration alone: validates it, gives its units
    report: null, // the last apply report
    applied: null, // { survey, options } of that report: the certificate's QC
    job: null, // the running apply
    seq: { cal: 0, apply: 0, compare: 0 }, // the latest request of each kind: an older answer is dropped
  };

  const refKind = () => $('input[name="chk-ref"]:checked').value;
  const calKind = () => $('input[name="chk-cal"]:checked')?.value;
  const hUnits = () => $('#chk-h-units').value.trim() || undefined;

  function options() {
    const lim = (id) => $(id).value.trim();
    const o = { limits: `g=${lim('#chk-lim-g')},b=${lim('#chk-lim-b')},dip=${lim('#chk-lim-dip')}`, h_units: hUnits() };
    if (refKind() === 'typed') {
      const f = $('#chk-ref-field').value.trim(), d = $('#chk-ref-dip').value.trim();
      if (!f && !d) throw new Error('typed reference: give the total field, the dip or both');
      if (f) o.reference_field = `${f}${$('#chk-ref-unit').value}`;
      if (d) o.reference_dip_deg = numberIn('#chk-ref-dip');
    } else if (refKind() === 'wmm') {
      o.place = { lat_deg: numberIn('#chk-lat'), lon_deg: numberIn('#chk-lon'), date: $('#chk-date').value };
      if ($('#chk-height').value.trim() !== '') o.place.height_m = numberIn('#chk-height');
    }
    return o;
  }

  const surveyArgs = (s) => (s.file ? { file: s.file } : { text: s.text });
  const error = (message) => showAlert($('#chk-error'), message ? sentence(message) + (flagsHint([message]) ? ` (${flagsHint([message])})` : '') : '');

  function buttons() {
    const ok = !!view.cert;
    $('#chk-apply').disabled = !(ok && view.survey);
    $('#chk-print').disabled = !ok;
    $('#chk-coeffs').disabled = !ok;
  }

  // the calibration the radio buttons say, checked by the core (certificate() without a survey)
  async function choose() {
    const kind = calKind();
    const made = state.get('calibration');
    view.cal = kind === 'made' && made ? { calibration: withoutCsv(made), name: 'the calibration just made', kind }
      : kind === 'loaded' && view.loaded ? { ...view.loaded, kind } : null;
    view.cert = null;
    view.report = null;
    view.applied = null;
    $('#chk-results').hidden = true;
    clearComparison();
    buttons();
    view.job?.cancel();
    view.seq.apply++;
    view.seq.compare++;
    if (!view.cal || !view.worker) return;
    const req = ++view.seq.cal;
    const info = $('#chk-cal-info');
    info.textContent = `Checking ${view.cal.name}…`;
    try {
      const { result } = await view.worker.run('certificate', { calibration: view.cal.calibration, certificate: { h_units: hUnits() } });
      if (req !== view.seq.cal) return;
      view.cert = result;
      const m = result.meta ?? {};
      const units = result.triads.map((t) => `${t.sensor} in ${t.unit?.name ?? 'field units'}`).join(', ');
      info.innerHTML = `<strong>${esc(view.cal.name)}</strong>: ${m.module ? `module ${esc(m.module)}` : 'no module recorded'}${m.date ? `, ${esc(m.date)}` : ''}; ` +
        `steps ${(result.steps_run ?? []).map(esc).join(' ') || 'none'}; ${esc(units)}.`;
      error('');
    } catch (err) {
      if (req !== view.seq.cal) return;
      info.innerHTML = `<strong>${esc(view.cal.name)}</strong>: not usable (see the message below).`;
      error(err.message);
      return buttons();
    }
    buttons();
    if (view.survey) await apply();
    if (view.previous) await compare();
  }

  async function apply() {
    if (!view.cert || !view.survey) return;
    let o;
    try {
      o = options();
    } catch (err) {
      return error(err.message);
    }
    view.job?.cancel();
    const req = ++view.seq.apply;
    const survey = view.survey;
    error('');
    progress(`Applying ${view.cal.name} to ${survey.name}…`, 0);
    const job = view.worker.run('apply', { calibration: view.cal.calibration, ...surveyArgs(survey), options: o }, {
      cancel: 'terminate', // one long call into the core: only a new worker stops it
      progress: (f, stage) => req === view.seq.apply && progress(stage === 'reading' ? `Reading ${survey.name}… ${Math.round(100 * f)}${NB}%` : `Applying to ${survey.name}…`, stage === 'reading' ? f : undefined),
    });
    view.job = job;
    try {
      const { result, ms } = await job;
      if (req !== view.seq.apply) return;
      view.report = result;
      view.applied = { survey, options: o };
      render(result, ms);
    } catch (err) {
      if (req !== view.seq.apply || err.cancelled) return;
      error(view.report ? `${sentence(err.message)} The results below are from the previous run` : err.message);
      $('#chk-results').classList.toggle('stale', !!view.report);
    } finally {
      if (view.job === job) {
        view.job = null;
        $('#chk-progress').hidden = true;
      }
    }
  }

  function progress(label, fraction) {
    $('#chk-progress').hidden = false;
    $('#chk-progress-label').textContent = label;
    const bar = $('#chk-progress-bar');
    if (fraction == null) bar.removeAttribute('value');
    else bar.value = fraction;
  }

  async function compare() {
    if (!view.cert || !view.previous) return;
    const req = ++view.seq.compare;
    try {
      const { result } = await view.worker.run('compare', { previous: view.previous.calibration, calibration: view.cal.calibration });
      if (req !== view.seq.compare) return;
      const units = Object.fromEntries(view.cert.triads.map((t) => [t.sensor, t.unit?.name ?? 'field units']));
      renderComparison(result, units, { previous: view.previous.name, current: view.cal.name });
    } catch (err) {
      if (req !== view.seq.compare) return;
      clearComparison();
      error(`Previous calibration: ${err.message}`);
    }
  }

  function render(r, ms) {
    const qc = r.qc;
    const gUnit = unitOf(r.units, 'g');
    $('#chk-results').hidden = false;
    $('#chk-results').classList.remove('stale');
    const n = r.rows.length;
    const verdict = $('#chk-verdict');
    verdict.className = `verdict ${qc.pass ? 'pass' : 'fail'}`;
    verdict.textContent = qc.pass ? `✓ PASS: all ${qc.rows_passed} of ${n} shots within the limits.` : `✗ FAIL: ${qc.rows_failed} of ${n} shots outside a limit (${qc.rows_passed} pass).`;
    const by = Object.entries(qc.failed_by ?? {}).map(([k, v]) => `${CHECK_NAMES[k] ?? k} ${v}`).join(', ');
    const pairs = [
      ['Failed lines', qc.failed_lines.length ? qc.failed_lines.join(', ') : 'none'],
      ['Failed by', `${by} <span class="muted">(shots; a shot may fail more than one)</span>`],
      ['Reference', referenceText(qc.reference, gUnit)],
      ...(qc.reference?.wmm ? [['Model', wmmText(qc.reference.wmm)]] : []),
      ['Limits', limitsText(qc.limits, gUnit)],
      ['Units', unitsText(r.units)],
      ...(r.table_errors ? [['Against the table', tableErrorsText(r.table_errors)]] : []),
      ['Run', `${esc(view.cal.name)} applied to ${esc(view.applied.survey.name)}: ${n} shots in ${(ms / 1000).toFixed(2)}${NB}s`],
    ];
    $('#chk-summary').innerHTML = pairs.map(([k, v]) => `<div><dt>${k}</dt><dd>${v}</dd></div>`).join('');
    renderWarnings($('#chk-warnings'), r.warnings ?? []);
    const notes = r.notes ?? [];
    const hint = flagsHint([...notes, ...(r.warnings ?? []).map((w) => w.message ?? w)]);
    $('#chk-notes').innerHTML = notes.map((t) => `<li>${esc(t)}</li>`).join('') + (hint ? `<li class="muted">${esc(hint)}</li>` : '');
    shots();
    drawChecks(r);
  }

  const shots = () => view.report && ($('#chk-shots-hint').textContent = renderShots(view.report, $('#chk-only-failed').checked));

  // the model's figures for the typed place and date, as soon as they are typed
  function wmmPreview() {
    const info = $('#chk-wmm-info');
    if (refKind() !== 'wmm' || !view.core) return void (info.textContent = '');
    try {
      info.innerHTML = wmmText(view.core.wasm.fieldAt(numberIn('#chk-lat'), numberIn('#chk-lon'), $('#chk-height').value.trim() === '' ? 0 : numberIn('#chk-height'), $('#chk-date').value));
    } catch (err) {
      info.innerHTML = `<span class="warn-text">⚠ ${esc(sentence(err.message))}</span>`;
    }
  }

  function refFields() {
    $('#chk-ref-typed-fields').hidden = refKind() !== 'typed';
    $('#chk-ref-wmm-fields').hidden = refKind() !== 'wmm';
    wmmPreview();
  }

  function madeChanged(report) {
    const radio = $('#chk-cal-made');
    radio.disabled = !report;
    $('#chk-cal-made-hint').textContent = report
      ? `From the Calibrate view: ${report.rows} rows, steps ${(report.steps_run ?? []).join(' ') || 'none'}.`
      : 'None yet: calibrate a run in the Calibrate view first.';
    if (report && (!calKind() || calKind() === 'made')) {
      radio.checked = true;
      choose();
    }
  }

  async function readJson(file, what) {
    try {
      return { calibration: await file.text(), name: file.name };
    } catch (err) {
      error(`${what}: cannot read ${file.name}: ${err.message}`);
      return null;
    }
  }

  async function loadCalibration(file) {
    const c = await readJson(file, 'calibration');
    if (!c) return;
    view.loaded = c;
    $('#chk-cal-loaded').disabled = false;
    $('#chk-cal-loaded').checked = true;
    choose();
  }

  async function loadPrevious(file) {
    const c = await readJson(file, 'previous calibration');
    if (!c) return;
    view.previous = c;
    $('#chk-prev-info').textContent = `Previous: ${c.name}`;
    if (!view.cert) return error('Previous calibration: choose the current calibration first');
    compare();
  }

  function loadSurvey(survey) {
    view.survey = survey;
    $('#chk-survey-info').textContent = `Survey: ${survey.name}${survey.file ? ` (${(survey.file.size / 1024).toFixed(1)}${NB}KiB)` : ''}`;
    buttons();
    apply();
  }

  async function example() {
    error('');
    progress('Simulating the example…');
    try {
      const { result: ex } = await view.worker.run('checkExample', { seed: EXAMPLE_SEED });
      view.loaded = { calibration: ex.calibration, name: `example calibration (${ex.calibration.meta?.module ?? 'simulated'})` };
      view.previous = { calibration: ex.previous, name: 'the same module a year earlier' };
      view.survey = { text: ex.survey_csv, name: `example survey (${ex.interference_shots.length} of its shots near a magnetized tool)` };
      $('#chk-prev-info').textContent = `Previous: ${view.previous.name}`;
      $('#chk-survey-info').textContent = `Survey: ${view.survey.name}`;
      $('#chk-cal-loaded').disabled = false;
      $('#chk-cal-loaded').checked = true;
      $('#chk-ref-cal').checked = true;
      refFields();
      $('#chk-progress').hidden = true;
      await choose();
    } catch (err) {
      $('#chk-progress').hidden = true;
      error(`Example: ${err.message}`);
    }
  }

  async function certificate() {
    if (!view.cert) return;
    const a = view.applied;
    try {
      const args = { calibration: view.cal.calibration, certificate: { h_units: hUnits() }, ...(a ? { ...surveyArgs(a.survey), options: a.options } : {}) };
      const { result } = await view.worker.run('certificate', args);
      fillCertificate(result, { calibration: view.cal.name, survey: a?.survey.name });
      printCertificate();
    } catch (err) {
      error(`Certificate: ${err.message}`);
    }
  }

  function dropZone(zone, input, onFile) {
    input.addEventListener('change', () => {
      if (input.files[0]) onFile(input.files[0]);
      input.value = ''; // the same file chosen again is read again
    });
    $(zone).addEventListener('dragover', (e) => { e.preventDefault(); $(zone).classList.add('over'); });
    $(zone).addEventListener('dragleave', () => $(zone).classList.remove('over'));
    $(zone).addEventListener('drop', (e) => {
      e.preventDefault();
      $(zone).classList.remove('over');
      if (e.dataTransfer.files[0]) onFile(e.dataTransfer.files[0]);
    });
  }

  dropZone('#chk-cal-drop', $('#chk-cal-file'), loadCalibration);
  dropZone('#chk-prev-drop', $('#chk-prev-file'), loadPrevious);
  dropZone('#chk-survey-drop', $('#chk-survey-file'), (file) => loadSurvey({ file, name: file.name }));
  $$('input[name="chk-cal"]').forEach((r) => r.addEventListener('change', choose));
  $$('input[name="chk-ref"]').forEach((r) => r.addEventListener('change', refFields));
  for (const id of ['#chk-lat', '#chk-lon', '#chk-height', '#chk-date']) $(id).addEventListener('input', wmmPreview);
  $('#chk-h-units').addEventListener('change', () => view.cal && choose()); // the unit changes the certificate's ratios too
  $('#chk-apply').addEventListener('click', apply);
  $('#chk-example').addEventListener('click', example);
  $('#chk-print').addEventListener('click', certificate);
  $('#chk-only-failed').addEventListener('change', shots);
  $('#chk-cancel').addEventListener('click', () => {
    view.seq.apply++;
    view.job?.cancel();
    view.job = null;
    $('#chk-progress').hidden = true;
    error('Cancelled');
  });
  $('#chk-coeffs').addEventListener('click', () => {
    try {
      const module = view.cert?.meta?.module;
      download(`${module ? module.replace(/[^\w.-]+/g, '_') : 'drillcal'}-coefficients.csv`, view.core.wasm.coefficientsCsv(view.cal.calibration));
    } catch (err) {
      error(`Coefficient CSV: ${err.message}`);
    }
  });
  state.subscribe('calibration', madeChanged, 'check');
  const today = new Date();
  $('#chk-date').value = `${today.getFullYear()}-${String(today.getMonth() + 1).padStart(2, '0')}-${String(today.getDate()).padStart(2, '0')}`;
  refFields();

  return {
    /** The core is loaded: `worker` (a WorkerClient of its own) applies, compares and certifies. */
    start(core, worker) {
      view.core = core;
      view.worker = worker;
      madeChanged(state.get('calibration'));
      wmmPreview();
    },
  };
}

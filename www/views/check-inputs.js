// The Check view's controls: the drop zones (calibration, previous calibration, survey), the
// example, the reference choice, Apply / Print / Cancel and the coefficient CSV.
import { $, $$ } from '../lib/dom.js';
import { download, verdictTag } from '../lib/download.js';
import { NB, today } from '../lib/format.js';
import { wireJumps } from '../lib/nav.js';
import { fillCertificate, printCertificate } from './certificate.js';
import { correctionOptions, referenceModelChanged, wireCorrection } from './check-correct.js';
import {
  apply,
  buttons,
  choose,
  compare,
  error,
  hUnits,
  progress,
  refKind,
  shots,
  surveyArgs,
  useInWell,
  wmmPreview,
} from './check-run.js';
import { printCorrectedSurvey } from './check-survey-print.js';

const EXAMPLE_SEED = 1;

async function readJson(file, what) {
  try {
    return { calibration: await file.text(), name: file.name, file: file.name };
  } catch (err) {
    error(`${what}: cannot read ${file.name}: ${err.message}`);
    return null;
  }
}

async function loadCalibration(view, file) {
  const c = await readJson(file, 'calibration');
  if (!c) return;
  view.loaded = c;
  $('#chk-cal-loaded').disabled = false;
  $('#chk-cal-loaded').checked = true;
  choose(view);
}

async function loadPrevious(view, file) {
  const c = await readJson(file, 'previous calibration');
  if (!c) return;
  view.previous = c;
  $('#chk-prev-info').textContent = `Previous: ${c.name}`;
  if (!view.cert) return error('Previous calibration: choose the current calibration first');
  compare(view);
  const cur = view.state.get('check-calibration');
  if (cur) view.state.set('check-calibration', { ...cur, previous: c.calibration }, 'check');
}

function loadSurvey(view, survey) {
  view.survey = survey;
  view.reveal = true; // its QC result is brought into view (check-run.js)
  const size = survey.file ? ` (${(survey.file.size / 1024).toFixed(1)}${NB}KiB)` : '';
  $('#chk-survey-info').textContent = `Survey: ${survey.name}${size}`;
  buttons(view);
  apply(view);
}

function refFields(view) {
  $('#chk-ref-typed-fields').hidden = refKind() !== 'typed';
  $('#chk-ref-wmm-fields').hidden = refKind() !== 'wmm';
  wmmPreview(view);
}

async function example(view) {
  error('');
  progress('Simulating the example…');
  try {
    const { result: ex } = await view.worker.run('checkExample', { seed: EXAMPLE_SEED });
    const module = ex.calibration.meta?.module ?? 'simulated';
    view.loaded = { calibration: ex.calibration, name: `example calibration (${module})` };
    view.previous = { calibration: ex.previous, name: 'the same module a year earlier' };
    const near = ex.interference_shots.length;
    view.survey = { text: ex.survey_csv, name: `example survey (${near} of its shots near a magnetized tool)` };
    $('#chk-prev-info').textContent = `Previous: ${view.previous.name}`;
    $('#chk-survey-info').textContent = `Survey: ${view.survey.name}`;
    $('#chk-cal-loaded').disabled = false;
    $('#chk-cal-loaded').checked = true;
    $('#chk-ref-cal').checked = true;
    refFields(view);
    // the example's shots near the magnetized tool: corrected per shot, against the calibration's field
    if (!correctionOptions().correct) $('#chk-correct-axial').checked = true;
    correctionOptions();
    $('#chk-progress').hidden = true;
    view.reveal = true;
    await choose(view);
  } catch (err) {
    $('#chk-progress').hidden = true;
    error(`Example: ${err.message}`);
  }
}

async function certificate(view) {
  if (!view.cert) return;
  const a = view.applied;
  try {
    const args = {
      calibration: view.cal.calibration,
      certificate: { h_units: hUnits() },
      // the certificate is the calibration's: its QC is the run before any survey correction
      ...(a ? { ...surveyArgs(a.survey), options: { ...a.options, correct: undefined, csv: undefined } } : {}),
    };
    const { result } = await view.worker.run('certificate', args);
    fillCertificate(result, { calibration: view.cal.name, survey: a?.survey.name });
    printCertificate();
  } catch (err) {
    error(`Certificate: ${err.message}`);
  }
}

function coefficients(view) {
  try {
    const module = view.cert?.meta?.module;
    const tag = verdictTag(view.cert?.verdict?.status);
    const name = `${module ? module.replace(/[^\w.-]+/g, '_') : 'drillcal'}${tag}-coefficients.csv`;
    download(name, view.core.wasm.coefficientsCsv(view.cal.calibration));
  } catch (err) {
    error(`Coefficient CSV: ${err.message}`);
  }
}

function dropZone(zone, input, onFile) {
  input.addEventListener('change', () => {
    if (input.files[0]) onFile(input.files[0]);
    input.value = ''; // the same file chosen again is read again
  });
  $(zone).addEventListener('dragover', (e) => {
    e.preventDefault();
    $(zone).classList.add('over');
  });
  $(zone).addEventListener('dragleave', () => $(zone).classList.remove('over'));
  $(zone).addEventListener('drop', (e) => {
    e.preventDefault();
    $(zone).classList.remove('over');
    if (e.dataTransfer.files[0]) onFile(e.dataTransfer.files[0]);
  });
}

/** Wires the view's controls to `view` (check.js's state). */
export function wireInputs(view) {
  dropZone('#chk-cal-drop', $('#chk-cal-file'), (file) => loadCalibration(view, file));
  dropZone('#chk-prev-drop', $('#chk-prev-file'), (file) => loadPrevious(view, file));
  dropZone('#chk-survey-drop', $('#chk-survey-file'), (file) => loadSurvey(view, { file, name: file.name }));
  for (const r of $$('input[name="chk-cal"]')) r.addEventListener('change', () => choose(view));
  for (const r of $$('input[name="chk-ref"]')) r.addEventListener('change', () => refFields(view));
  for (const r of $$('input[name="chk-correct"]')) r.addEventListener('change', () => apply(view));
  $('#chk-reference').addEventListener('change', () => {
    referenceModelChanged();
    apply(view);
  });
  for (const id of ['#chk-sig-f', '#chk-sig-dip', '#chk-sig-f-random', '#chk-sig-dip-random', '#chk-weak']) {
    $(id).addEventListener('change', () => apply(view));
  }
  wireCorrection(view, printCorrectedSurvey);
  wireJumps($('#chk-jumps'));
  for (const id of ['#chk-lat', '#chk-lon', '#chk-height', '#chk-date']) {
    $(id).addEventListener('input', () => wmmPreview(view));
  }
  // the unit changes the certificate's ratios too
  $('#chk-h-units').addEventListener('change', () => view.cal && choose(view));
  $('#chk-apply').addEventListener('click', () => apply(view));
  $('#chk-example').addEventListener('click', () => example(view));
  $('#chk-print').addEventListener('click', () => certificate(view));
  $('#chk-only-failed').addEventListener('change', () => shots(view));
  $('#chk-cancel').addEventListener('click', () => {
    view.seq.apply++;
    view.job?.cancel();
    view.job = null;
    $('#chk-progress').hidden = true;
    error('Cancelled');
  });
  $('#chk-coeffs').addEventListener('click', () => coefficients(view));
  $('#chk-use-in-well').addEventListener('click', () => useInWell(view));
  $('#chk-date').value = today();
  refFields(view);
  correctionOptions(); // the σ fields follow the choice
}

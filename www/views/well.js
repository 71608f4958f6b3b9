// Well panel: a survey (dropped, pasted, or the built-in ISCWSA example well #1) → its
// position uncertainty under the generic Rev5 model and, with the Check view's
// calibration, under this module's own model, from one core call: the ratio at TD in
// words, both models along MD, the plan view with ellipses, and the downloads.
import { $, $$, debounce, numberIn, showAlert } from '../lib/dom.js';
import { download } from '../lib/download.js';
import { esc, fixed, NB, plain, sentence } from '../lib/format.js';
import { drawWell } from './well-plots.js';

const model = () => $('input[name="well-model"]:checked').value;
const thousands = (v, d = 0) => fixed(v, d).replace(/\B(?=(\d{3})+(?!\d))/g, ',');

// lengths in metres (or the survey's unit) at one precision everywhere on this tab
const len = (v) => fixed(v, 1);

function ratioText(r) {
  const a = r.at_td;
  const unit = r.generic.header.depth_unit;
  if (!a || !r.ratio) {
    const td = r.generic.stations.at(-1);
    return `Generic ${r.generic.model}: semi-major axis ${len(td.ellipse.semi_major)}${NB}m at ${thousands(td.md)}${NB}${unit} (${plain(r.generic.sigma)}σ). Choose a calibration in the Check view to compare this module's.`;
  }
  // the core's ratio, with the models and the drift allowance named (the certificate's computation)
  return `This module (${r.ratio.module_model}): ${r.ratio.text}, at ${thousands(a.md)}${NB}${unit} (semi-major ${len(a.module_semi_major)}${NB}m against ${len(a.generic_semi_major)}${NB}m at ${plain(a.sigma)}σ).`;
}

function summary(r) {
  const a = r.at_td;
  const rows = [
    [
      'Survey',
      `${r.generic.stations.length} stations to ${thousands(r.generic.stations.at(-1).md)}${NB}${r.generic.header.depth_unit}`,
    ],
    [
      'Reference',
      `total field ${thousands(r.generic.header.total_field_nt)}${NB}nT, dip ${plain(r.generic.header.dip_deg)}°, declination ${plain(r.generic.header.declination_deg)}°`,
    ],
  ];
  rows.push(['Generic model', esc(r.generic.model)]);
  if (a) {
    rows.push(
      [
        'σ lateral at TD',
        `${fixed(a.lateral_ratio, 2)}× (${len(a.module_sigma_lateral)}${NB}m against ${len(a.generic_sigma_lateral)}${NB}m)`,
      ],
      [
        'σ high side at TD',
        `${fixed(a.high_side_ratio, 2)}× (${len(a.module_sigma_high_side)}${NB}m against ${len(a.generic_sigma_high_side)}${NB}m)`,
      ],
      ['Module model', esc(r.module.model)],
    );
  }
  $('#well-summary').innerHTML = rows.map(([k, v]) => `<div><dt>${k}</dt><dd>${v}</dd></div>`).join('');
  const warnings = (r.warnings ?? []).map((w) => `<li class="warn">Warning: ${esc(w)}.</li>`);
  $('#well-notes').innerHTML = [...(r.survey_notes ?? []), ...(r.module_model?.notes ?? [])]
    .map((n) => `<li>${esc(n)}</li>`)
    .concat(warnings)
    .join('');
}

// the place and date typed, for the World Magnetic Model (all three, or none)
function place() {
  const [lat, lon, date] = ['#well-lat', '#well-lon', '#well-date'].map((id) => $(id).value.trim());
  if (!lat || !lon || !date) return undefined;
  return { lat_deg: numberIn('#well-lat'), lon_deg: numberIn('#well-lon'), date };
}

// the fields of this tab that give what an error names, by the core's `detail.parameter`
const ERROR_FIELDS = {
  declination: 'give the Latitude, Longitude and Date below (World Magnetic Model)',
  survey_header: 'or give the Latitude, Longitude and Date below (World Magnetic Model)',
};

function compute(view) {
  if (!view.core || !view.survey) return;
  const cal = view.state.get('check-calibration');
  const module = model() === 'module' && cal;
  let r;
  try {
    const options = {
      sigma: numberIn('#well-sigma'),
      units: cal?.units ?? {},
      header: { place: place() },
      generic: $('#well-generic').value,
      reference: $('#well-reference').value || undefined,
      correction: $('#well-correction').value,
      msa_report: $('#well-correction').value === 'msa' ? (view.survey.report ?? undefined) : undefined,
      // a loaded file's name: the module model's origin names it and hashes its text
      calibration_file: cal?.file,
    };
    const survey = view.survey.stations ?? view.survey.text;
    r = view.core.wasm.wellSideBySide(survey, cal?.calibration ?? null, cal?.previous ?? null, options);
  } catch (err) {
    const fields = ERROR_FIELDS[err?.detail?.parameter];
    showAlert($('#well-error'), sentence(fields ? `${err.message}: ${fields}` : err.message));
    $('#well-results').classList.toggle('stale', !!view.result);
    return;
  }
  showAlert($('#well-error'), '');
  view.result = r;
  $('#well-results').hidden = false;
  $('#well-results').classList.remove('stale');
  $('#well-meta').textContent = view.survey.name;
  // a module worse than generic is not a pass
  $('#well-ratio').className = r.ratio?.worse ? 'verdict worse' : 'verdict pass';
  $('#well-ratio').textContent = ratioText(r);
  $('#well-generic').disabled = !!$('#well-reference').value;
  summary(r);
  drawWell(r, module ? 'module' : 'generic');
  for (const id of ['#well-model-json', '#well-table-csv', '#well-table-witsml']) $(id).disabled = false;
  const shown = files(view).model;
  $('#well-model-ipm').disabled = !shown?.ipm;
  $('#well-model-ipm').title = shown?.ipm_error ?? '';
}

// the generic model's file names: iscwsa-mwd-rev5, owsg-mwd-ifr1-ax, …
function genericBase(r) {
  const v = $('#well-reference').value ? r.generic.model : $('#well-generic').value;
  return v === 'rev5' ? 'iscwsa-mwd-rev5' : `owsg-${v.toLowerCase().replace(/\+/g, '-')}`;
}

// the generic model's choice: Rev5 and the OWSG models the core has, by short name
function fillGeneric(core) {
  const select = $('#well-generic');
  if (select.options.length > 1) return;
  for (const name of core.wasm.owsgModels()) select.add(new Option(`OWSG ${name}`, name));
}

// the chosen model's files (the core's text)
function files(view) {
  const r = view.result;
  const mine = model() === 'module' && r?.module_model;
  return {
    model: mine ? r.module_model : r?.generic_model,
    csv: mine ? r.module_csv : r?.generic_csv,
    witsml: mine ? r.module_witsml : r?.generic_witsml,
    base: mine ? 'drillcal-module-model' : r && genericBase(r),
  };
}

function moduleChanged(view, cal) {
  const radio = $('#well-model-module');
  radio.disabled = !cal;
  $('#well-module-hint').textContent = cal
    ? `From the Check view: ${cal.name}${cal.previous ? ', with the previous calibration for the drift' : ' (bench only: no previous calibration)'}.`
    : 'Choose a calibration in the Check view first (its Load example gives one).';
  if (cal && model() === 'rev5' && !view.userChose) radio.checked = true;
  if (!cal) $('#well-model-rev5').checked = true;
  compute(view);
}

async function readFile(view, file) {
  try {
    const text = await file.text();
    view.survey = { text, name: file.name };
    // the paste box shows what is computed: the file's text (a short one), never the example's
    $('#well-text').value = text.length <= 200_000 ? text : '';
    $('#well-info').textContent = `Survey: ${file.name}`;
    compute(view);
  } catch (err) {
    showAlert($('#well-error'), `Survey: cannot read ${file.name}: ${err.message}.`);
  }
}

function wire(view) {
  const input = $('#well-file');
  input.addEventListener('change', () => {
    if (input.files[0]) readFile(view, input.files[0]);
    input.value = '';
  });
  const drop = $('#well-drop');
  drop.addEventListener('dragover', (e) => e.preventDefault());
  drop.addEventListener('drop', (e) => {
    e.preventDefault();
    if (e.dataTransfer.files[0]) readFile(view, e.dataTransfer.files[0]);
  });
  const pasted = debounce(() => {
    view.survey = { text: $('#well-text').value, name: 'pasted survey' };
    $('#well-info').textContent = 'Survey: pasted';
    compute(view);
  }, 300);
  $('#well-text').addEventListener('input', pasted);
  $('#well-example').addEventListener('click', () => example(view));
  for (const r of $$('input[name="well-model"]')) {
    r.addEventListener('change', () => {
      view.userChose = true;
      compute(view);
    });
  }
  $('#well-sigma').addEventListener('change', () => compute(view));
  for (const id of ['#well-generic', '#well-reference', '#well-correction'])
    $(id).addEventListener('change', () => compute(view));
  for (const id of ['#well-lat', '#well-lon', '#well-date']) $(id).addEventListener('change', () => compute(view));
  const save = (ext, pick, type) => () => {
    const f = files(view);
    if (f.model) download(`${f.base}.${ext}`, pick(f), type);
  };
  $('#well-model-json').addEventListener(
    'click',
    save('json', (f) => `${JSON.stringify(f.model.json, null, 2)}\n`, 'application/json'),
  );
  $('#well-model-ipm').addEventListener(
    'click',
    save('ipm', (f) => f.model.ipm, 'text/plain'),
  );
  $('#well-table-csv').addEventListener('click', () => {
    const f = files(view);
    if (f.csv) download(`${f.base}-uncertainty.csv`, f.csv);
  });
  $('#well-table-witsml').addEventListener('click', () => {
    const f = files(view);
    if (f.witsml) download(`${f.base}-trajectory.xml`, f.witsml, 'application/xml');
  });
}

function example(view) {
  if (!view.core) return;
  const text = view.core.wasm.exampleWell();
  $('#well-text').value = text;
  view.survey = { text, name: 'ISCWSA example well #1' };
  $('#well-info').textContent = 'Survey: ISCWSA example well #1 (the Rev5 example workbook)';
  compute(view);
}

/** Mounts the panel; follows state 'check-calibration' (the Check view's chosen calibration). */
export function wellView({ state }) {
  const view = {
    state,
    core: /** @type {import('../lib/core.js').Core} */ (null),
    survey: null,
    result: null,
    userChose: false,
  };
  wire(view);
  state.subscribe('check-calibration', (cal) => moduleChanged(view, cal), 'well');
  // the Check view's "Use in Well tab": the core's stations, not text
  state.subscribe(
    'well-survey',
    (s) => {
      view.survey = s;
      $('#well-text').value = '';
      // the survey as corrected: its correction (and MSA run) sets the module's model
      if (s.report?.correction?.mode) $('#well-correction').value = s.report.correction.mode;
      $('#well-info').textContent = `Survey: ${s.name}, ${s.stations.stations.length} stations`;
      compute(view);
    },
    'well',
  );
  return {
    /** The core is loaded: the example survey is shown on first open. */
    start(core) {
      view.core = core;
      fillGeneric(core);
      if (!view.survey) example(view);
    },
    show() {
      if (view.result) drawWell(view.result, model() === 'module' && view.result.module ? 'module' : 'generic');
    },
  };
}

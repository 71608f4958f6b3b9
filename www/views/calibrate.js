// Calibrate view: a CSV (chosen, dropped, or a simulated example) → the calibration in
// its worker (progress through reading + parsing / calibrating / drawing, Cancel) → the
// report (calibrate-report.js), its check charts (calibrate-plots.js) and, when the file
// has temperatures, the temperature panel (temperature.js). Every number is the core's.
import { $, $$, showAlert } from '../lib/dom.js';
import { download } from '../lib/download.js';
import { NB, sentence, today } from '../lib/format.js';
import { reveal, updateJumps, wireJumps } from '../lib/nav.js';
import { stackTables } from '../lib/stack.js';
import { markDownloads, wireDownloads } from './calibrate-downloads.js';
import { drawQuality } from './calibrate-plots.js';
import { renderReport } from './calibrate-report.js';
import { showTemperature, wireTemperature } from './temperature.js';
import { renderVerdict, verdictBox } from './verdict.js';

const NOISE = { dip: '73', profile: 'common', seed: 1, noise_g: 0.001, noise_h: 0.001 };
const EXAMPLES = {
  // an MWD-grade module (10⁻⁴ of the field per reading): one the verdict can pass; at 0.001
  // its standard errors alone exceed the ISCWSA MWD terms
  table: {
    simulate: { ...NOISE, noise_g: 1e-4, noise_h: 1e-4 },
    name: 'example (simulated)',
    file: 'drillcal-example',
  },
  oven: {
    simulate: { ...NOISE, temps: [25, 60, 95, 130, 165] },
    name: 'oven example (simulated, 5 set-points)',
    file: 'drillcal-oven-example',
  },
};

/** What an example simulates, in words: from the options it is simulated with. */
export function exampleHint({ simulate: s }) {
  const temps = s.temps?.length ? ` at ${s.temps.slice(0, -1).join(', ')} and ${s.temps.at(-1)} °C` : '';
  const noise = s.noise_g === s.noise_h ? `${s.noise_g}` : `${s.noise_g} (accelerometer), ${s.noise_h} (magnetometer)`;
  return `simulated module, ${s.profile} profile at δ = ${s.dip}°${temps}, noise ${noise}`;
}
const STAGES = ['reading', 'calibrating', 'drawing'];

// Up to this size the corrected CSV comes with the calibration; for a longer file it is
// written only when asked for (a second pass over the file: for a million rows it is a
// 100 MB text that would otherwise double the time and the memory of every calibration).
const INLINE_CORRECTED_BYTES = 4 * 1048576;

function options() {
  const text = (id) => $(id).value.trim() || undefined;
  const num = (id) => ($(id).value.trim() === '' ? 1 : Number($(id).value));
  const meta = Object.fromEntries(
    ['module', 'operator', 'place', 'date', 'profile']
      .map((k) => [k, $(`#cal-${k}`).value.trim()])
      .filter(([, v]) => v),
  );
  const order = $('#cal-temp-order').value;
  const o = {
    dip: text('#cal-dip'),
    g: num('#cal-g'),
    h: num('#cal-h'),
    g_axes: text('#cal-g-axes'),
    h_axes: text('#cal-h-axes'),
    corrected_csv: true,
    meta,
    temp_order: order === '' ? null : Number(order), // null: the core chooses
    temp_ref_c: $('#cal-temp-ref').value.trim() === '' ? undefined : Number($('#cal-temp-ref').value),
    outliers: $('#cal-outliers').checked ? 'exclude' : 'keep',
  };
  // the core's Options as data: what is not given is left out (its default)
  return Object.fromEntries(Object.entries(o).filter(([, v]) => v !== undefined));
}

// the file input, the drop zone and the examples start a run
function wireInputs(view) {
  const input = $('#cal-file');
  input.addEventListener('change', () => {
    const file = input.files[0];
    if (file) run(view, { kind: 'file', file, name: file.name, reveal: true });
    input.value = ''; // choosing the same file again still triggers a run
  });
  const drop = $('#cal-drop');
  drop.addEventListener('dragover', (e) => {
    e.preventDefault();
    drop.classList.add('over');
  });
  drop.addEventListener('dragleave', () => drop.classList.remove('over'));
  drop.addEventListener('drop', (e) => {
    e.preventDefault();
    drop.classList.remove('over');
    const file = e.dataTransfer.files[0];
    if (file) run(view, { kind: 'file', file, name: file.name, reveal: true });
  });
  // a file dropped elsewhere must not navigate away (and lose the inputs)
  window.addEventListener('dragover', (e) => e.preventDefault());
  window.addEventListener('drop', (e) => e.preventDefault());
  const hint = () => ($('#cal-example-hint').textContent = exampleHint(EXAMPLES[$('#cal-example-kind').value]));
  hint(); // the select's choice on load (a browser may restore another than the markup's)
  $('#cal-example-kind').addEventListener('change', hint);
  $('#cal-load-example').addEventListener('click', () => {
    const example = $('#cal-example-kind').value;
    run(view, { kind: 'example', example, name: EXAMPLES[example].name, reveal: true });
  });
}

function setProgress(view, stage, fraction) {
  $('#cal-progress').hidden = false;
  const k = STAGES.indexOf(stage);
  $$('#cal-progress [data-stage]').forEach((li, i) => {
    li.classList.toggle('done', i < k);
    li.classList.toggle('active', i === k);
  });
  const bar = $('#cal-progress-bar');
  const name = view.job?.source.name ?? '';
  if (stage === 'reading') {
    bar.value = 0.4 * (fraction ?? 0);
    $('#cal-progress-label').textContent = `Reading + parsing ${name}… ${Math.round(100 * (fraction ?? 0))}${NB}%`;
  } else if (stage === 'calibrating') {
    bar.removeAttribute('value'); // indeterminate: one call into the core
    $('#cal-progress-label').textContent =
      view.job?.source.kind === 'example' ? 'Simulating and calibrating…' : 'Calibrating…';
  } else {
    bar.value = 0.9;
    $('#cal-progress-label').textContent = 'Drawing…';
  }
}

/** Calibrates `source` (a file or an example) in the worker; a newer run replaces a running one. */
function run(view, source) {
  if (!view.worker) return showAlert($('#cal-error'), 'The calculation core is not loaded (yet).');
  view.job?.promise.cancel();
  const job = { source, t0: performance.now() };
  view.job = job;
  view.lastSource = source;
  showAlert($('#cal-error'), '');
  setProgress(view, 'reading', 0);
  job.options = {
    ...options(),
    corrected_csv: source.kind === 'example' || source.file.size <= INLINE_CORRECTED_BYTES,
  };
  const args = {
    options: job.options,
    ...(source.kind === 'example' ? { simulate: EXAMPLES[source.example].simulate } : { file: source.file }),
  };
  job.promise = view.worker.run('calibrate', args, {
    cancel: 'terminate', // one long call into the core: only a new worker stops it
    progress: (fraction, stage) => view.job === job && setProgress(view, stage, fraction),
  });
  job.promise.then(
    ({ result }) => finish(view, job, result),
    (err) => view.job === job && !err.cancelled && fail(view, err.message),
  );
}

// the worker's answer to `job`, drawn unless a newer run replaced it
async function finish(view, job, result) {
  if (view.job !== job) return;
  const source = job.source;
  if (result.csv) source.exampleCsv = result.csv;
  [view.reportOptions, view.reportSource] = [job.options, source]; // what the report shown came from
  setProgress(view, 'drawing');
  await new Promise((r) => requestAnimationFrame(() => setTimeout(r, 0)));
  if (view.job !== job) return;
  try {
    show(view, result.report, source, performance.now() - job.t0, result.units);
  } catch (err) {
    return fail(view, `Cannot show the report: ${err.message}`);
  }
  view.job = null;
  $('#cal-progress').hidden = true;
  $('#cal-recalibrate').disabled = false;
}

function fail(view, message) {
  view.job = null;
  $('#cal-progress').hidden = true;
  const keep = view.lastReport ? ' The results below are from the previous run.' : '';
  showAlert($('#cal-error'), sentence(message) + keep);
  // a file just chosen: what went wrong in sight, as its verdict would be
  if (view.lastSource?.reveal) reveal($('#cal-error'));
  if (view.lastSource) view.lastSource.reveal = false;
  $('#cal-results').classList.toggle('stale', !!view.lastReport); // greyed: not what was asked for
  $('#cal-recalibrate').disabled = !view.lastSource;
}

// an axis mapping the core suggests, taken from its warning
function applyMapping(view, { sensor, mapping }) {
  $(sensor === 'g' ? '#cal-g-axes' : '#cal-h-axes').value = mapping;
  if (view.lastSource) run(view, view.lastSource);
}

function show(view, r, source, ms, units) {
  view.lastReport = r;
  view.state?.set('calibration', r, 'calibrate');
  $('#cal-results').hidden = false;
  $('#cal-results').classList.remove('stale');
  const onApply = (suggested) => applyMapping(view, suggested);
  renderReport(r, source, ms, { onApply, units });
  renderVerdict(verdictBox(), r.verdict, { onApply });
  $('#cal-download-example')?.addEventListener('click', () => download(`${baseName(view)}.csv`, source.exampleCsv));
  $('#cal-download-corrected').disabled = typeof r.corrected_csv !== 'string' && source.kind !== 'file';
  drawQuality(r, units);
  showTemperature(view, r);
  markDownloads(r);
  updateJumps($('#cal-jumps'));
  // a file just chosen: its verdict in sight (once: a recalibration keeps the place)
  if (source.reveal) reveal(verdictBox());
  source.reveal = false;
}

/** The name the downloads start with: the file's, or the example's. */
function baseName(view) {
  const s = view.lastSource;
  return s?.kind === 'file' ? s.name.replace(/\.[^.]*$/, '') : EXAMPLES[s?.example ?? 'table'].file;
}

function cancel(view) {
  const job = view.job;
  view.job = null;
  job?.promise.cancel();
  $('#cal-progress').hidden = true;
  showAlert($('#cal-error'), 'Cancelled.');
}

function wire(view) {
  wireInputs(view);
  const again = () => view.lastSource && run(view, view.lastSource);
  $('#cal-recalibrate').addEventListener('click', again);
  // a choice (not a typed number) takes effect at once on the last file
  for (const id of ['#cal-outliers', '#cal-temp-order']) $(id).addEventListener('change', again);
  $('#cal-cancel').addEventListener('click', () => cancel(view));
  wireDownloads(view, () => baseName(view));
  wireTemperature(view);
  wireJumps($('#cal-jumps'));
  $('#cal-date').value = today();
}

/** Mounts the view; calibrations run in `start`'s worker client. Each report is published
 * as the shared `calibration` (the Check view applies it). */
/** @param {{state?: ReturnType<typeof import('../lib/state.js').createState>}} [deps] */
export function calibrateView({ state } = {}) {
  const view = {
    state,
    core: /** @type {import('../lib/core.js').Core} */ (null),
    worker: /** @type {import('../lib/worker-client.js').WorkerClient} */ (null),
    job: null, // { promise, source, t0, options } of the running calibration
    lastSource: null,
    lastReport: null,
    reportOptions: null, // the options and source of the report shown
    reportSource: null,
    temperature: { report: null, charts: [] }, // the temperature panel's (temperature.js)
  };
  wire(view);
  stackTables($('#cal-view')); // its tables as cards on a phone (the temperature panel's too)
  return {
    /** The core is loaded: `worker` (a WorkerClient of its own) runs the calibrations. */
    start(core, worker) {
      view.core = core;
      view.worker = worker;
      const limits = core.wasm.limits();
      $('#cal-drop .hint').append(
        ` — up to ${Math.round(limits.max_bytes / 1048576)} MiB, ${limits.max_rows.toLocaleString('en-US')} rows`,
      );
    },
  };
}

// Calibrate view: a CSV (chosen, dropped, or a simulated example) → the calibration in
// its worker (progress through reading + parsing / calibrating / drawing, Cancel) → the
// report (calibrate-report.js), its check charts (calibrate-plots.js) and, when the file
// has temperatures, the temperature panel (temperature.js). Every number is the core's.
import { $, $$, showAlert } from '../lib/dom.js';
import { download } from '../lib/download.js';
import { NB, sentence, today } from '../lib/format.js';
import { wireDownloads } from './calibrate-downloads.js';
import { drawQuality } from './calibrate-plots.js';
import { renderReport } from './calibrate-report.js';
import { temperaturePanel } from './temperature.js';
import { renderVerdict, verdictBox } from './verdict.js';

const NOISE = { dip: '73', profile: 'common', seed: 1, noise_g: 0.001, noise_h: 0.001 };
const EXAMPLES = {
  // an MWD-grade module (10⁻⁴ of the field per reading): one the verdict can pass; at 0.001
  // its standard errors alone exceed the ISCWSA MWD terms
  table: {
    simulate: { ...NOISE, noise_g: 1e-4, noise_h: 1e-4 },
    name: 'example (simulated)',
    file: 'drillcal-example',
    hint: 'simulated module, common profile at δ = 73°, noise 0.0001',
  },
  oven: {
    simulate: { ...NOISE, temps: [25, 60, 95, 130, 165] },
    name: 'oven example (simulated, 5 set-points)',
    file: 'drillcal-oven-example',
    hint: 'simulated module, common profile at δ = 73° at 25, 60, 95, 130 and 165 °C, noise 0.001',
  },
};
const STAGES = ['reading', 'calibrating', 'drawing'];

// Up to this size the corrected CSV comes with the calibration; for a longer file it is
// written only when asked for (a second pass over the file: for a million rows it is a
// 100 MB text that would otherwise double the time and the memory of every calibration).
const INLINE_CORRECTED_BYTES = 4 * 1048576;

function options() {
  const text = (id) => $(id).value.trim() || undefined;
  const num = (id) => ($(id).value.trim() === '' ? 1 : Number($(id).value));
  const meta = Object.fromEntries(
    ['module', 'operator', 'place', 'date', 'profile'].map((k) => [k, $(`#c-${k}`).value.trim()]).filter(([, v]) => v),
  );
  const order = $('#c-temp-order').value;
  const o = {
    dip: text('#c-dip'),
    g: num('#c-g'),
    h: num('#c-h'),
    g_axes: text('#c-g-axes'),
    h_axes: text('#c-h-axes'),
    corrected_csv: true,
    meta,
    temp_order: order === '' ? null : Number(order), // null: the core chooses
    temp_ref_c: $('#c-temp-ref').value.trim() === '' ? undefined : Number($('#c-temp-ref').value),
    outliers: $('#c-outliers').checked ? 'exclude' : 'keep',
  };
  // the core's Options as data: what is not given is left out (its default)
  return Object.fromEntries(Object.entries(o).filter(([, v]) => v !== undefined));
}

// the file input, the drop zone and the examples start a run
function wireInputs(run) {
  const input = $('#file');
  input.addEventListener('change', () => {
    const file = input.files[0];
    if (file) run({ kind: 'file', file, name: file.name });
    input.value = ''; // choosing the same file again still triggers a run
  });
  const drop = $('#drop');
  drop.addEventListener('dragover', (e) => {
    e.preventDefault();
    drop.classList.add('over');
  });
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
  $('#example-kind').addEventListener('change', () => {
    $('#example-hint').textContent = EXAMPLES[$('#example-kind').value].hint;
  });
  $('#load-example').addEventListener('click', () => {
    const example = $('#example-kind').value;
    run({ kind: 'example', example, name: EXAMPLES[example].name });
  });
}

/** Mounts the view; calibrations run in `start`'s worker client. Each report is published
 * as the shared `calibration` (the Check view applies it). */
/** @param {{state?: ReturnType<typeof import('../lib/state.js').createState>}} [deps] */
export function calibrateView({ state } = {}) {
  const view = {
    worker: /** @type {import('../lib/worker-client.js').WorkerClient} */ (null),
    job: null, // { promise, source, t0 } of the running calibration
    lastSource: null,
    lastReport: null,
    temperature: {}, // the temperature panel's (temperature.js)
  };
  const temperature = temperaturePanel(view);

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
      $('#progress-label').textContent = `Reading + parsing ${name}… ${Math.round(100 * (fraction ?? 0))}${NB}%`;
    } else if (stage === 'calibrating') {
      bar.removeAttribute('value'); // indeterminate: one call into the core
      $('#progress-label').textContent =
        view.job?.source.kind === 'example' ? 'Simulating and calibrating…' : 'Calibrating…';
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
    const opts = {
      ...options(),
      corrected_csv: source.kind === 'example' || source.file.size <= INLINE_CORRECTED_BYTES,
    };
    const args = {
      options: opts,
      ...(source.kind === 'example' ? { simulate: EXAMPLES[source.example].simulate } : { file: source.file }),
    };
    job.options = opts;
    job.promise = view.worker.run('calibrate', args, {
      cancel: 'terminate', // one long call into the core: only a new worker stops it
      progress: (fraction, stage) => view.job === job && setProgress(stage, fraction),
    });
    job.promise.then(
      async ({ result }) => {
        if (view.job !== job) return;
        if (result.csv) source.exampleCsv = result.csv;
        [view.reportOptions, view.reportSource] = [job.options, source]; // what the report shown came from
        setProgress('drawing');
        await new Promise((r) => requestAnimationFrame(() => setTimeout(r, 0)));
        if (view.job !== job) return;
        try {
          show(result.report, source, performance.now() - job.t0);
        } catch (err) {
          return fail(`Cannot show the report: ${err.message}`);
        }
        view.job = null;
        $('#progress').hidden = true;
        $('#recalibrate').disabled = false;
      },
      (err) => {
        if (view.job === job && !err.cancelled) fail(err.message);
      },
    );
  }

  function fail(message) {
    view.job = null;
    $('#progress').hidden = true;
    const keep = view.lastReport ? ' The results below are from the previous run.' : '';
    showAlert($('#calib-error'), sentence(message) + keep);
    $('#calib-results').classList.toggle('stale', !!view.lastReport); // greyed: not what was asked for
    $('#recalibrate').disabled = !view.lastSource;
  }

  // an axis mapping the core suggests, taken from its warning
  function applyMapping({ sensor, mapping }) {
    $(sensor === 'g' ? '#c-g-axes' : '#c-h-axes').value = mapping;
    if (view.lastSource) run(view.lastSource);
  }

  function show(r, source, ms) {
    view.lastReport = r;
    state?.set('calibration', r, 'calibrate');
    $('#calib-results').hidden = false;
    $('#calib-results').classList.remove('stale');
    renderReport(r, source, ms, { onApply: applyMapping });
    renderVerdict(verdictBox(), r.verdict, { onApply: applyMapping });
    $('#download-example')?.addEventListener('click', () => download(`${baseName()}.csv`, source.exampleCsv));
    $('#download-corrected').disabled = typeof r.corrected_csv !== 'string' && source.kind !== 'file';
    drawQuality(r);
    temperature.show(r);
  }

  const baseName = () => {
    const s = view.lastSource;
    return s?.kind === 'file' ? s.name.replace(/\.[^.]*$/, '') : EXAMPLES[s?.example ?? 'table'].file;
  };
  wireInputs(run);
  $('#recalibrate').addEventListener('click', () => view.lastSource && run(view.lastSource));
  // a choice (not a typed number) takes effect at once on the last file
  for (const id of ['#c-outliers', '#c-temp-order'])
    $(id).addEventListener('change', () => view.lastSource && run(view.lastSource));
  $('#cancel').addEventListener('click', () => {
    const job = view.job;
    view.job = null;
    job?.promise.cancel();
    $('#progress').hidden = true;
    showAlert($('#calib-error'), 'Cancelled.');
  });
  wireDownloads(view, baseName);
  $('#c-date').value = today();

  return {
    /** The core is loaded: `worker` (a WorkerClient of its own) runs the calibrations; `limits` for the hint. */
    start(worker, limits) {
      view.worker = worker;
      $('#drop .hint').append(
        ` — up to ${Math.round(limits.max_bytes / 1048576)} MiB, ${limits.max_rows.toLocaleString('en-US')} rows`,
      );
    },
  };
}

// The Accuracy view's Monte Carlo check: N simulated modules calibrated in the worker
// (chunked, cancellable), their observed RMS errors next to the predicted σ and the ratio
// the core gives, marked where it is further from 1 than the core's tolerance.
import { $, numberIn, showAlert } from '../lib/dom.js';
import { deg, esc, fixed, paramHtml, pct, plain, seconds, sentence, sig } from '../lib/format.js';

/** What a prediction was made for: dip and noise (a Monte Carlo of another is greyed). */
export const accKey = (a) => `${a.c.dip_deg}/${a.options.noise_g}/${a.options.noise_h}`;
export const noiseText = (o) => `σ_g = ${plain(o.noise_g)}, σ_h = ${plain(o.noise_h)}`;

/** The dip (the shared state's) and the noise the fields say. */
export const inputs = (view) => ({
  dip: view.state.get('dip'),
  options: { noise_g: numberIn('#acc-noise-g'), noise_h: numberIn('#acc-noise-h') },
});

export function runMonteCarlo(view) {
  const { dip, options } = inputs(view);
  const raw = $('#acc-mc-runs').value.trim();
  const runs = raw === '' ? NaN : Number(raw);
  showAlert($('#acc-mc-error'), '');
  if (!(Number.isInteger(runs) && runs >= 1))
    return showAlert($('#acc-mc-error'), `Runs: must be a whole number ≥ 1, got "${raw}".`);
  let dipDeg;
  try {
    dipDeg = view.core.wasm.parseDip(dip);
  } catch (err) {
    return showAlert($('#acc-mc-error'), sentence(err.message));
  }
  view.mcTask?.cancel();
  const bar = $('#acc-mc-progress-bar');
  const label = $('#acc-mc-progress-label');
  $('#acc-mc-progress').hidden = false;
  $('#acc-mc-run').disabled = true;
  bar.value = 0;
  label.textContent = `0 of ${runs} runs…`;
  const task = view.tasks.run(
    'monteCarlo',
    { dip: dipDeg, options, runs, chunk: 25 }, // read once: every chunk gets the degrees
    {
      progress: (f) => {
        bar.value = f;
        label.textContent = `${Math.round(f * runs)} of ${runs} runs…`;
      },
    },
  );
  view.mcTask = task;
  task
    .then(
      ({ result, ms }) => {
        if (view.mcTask !== task) return;
        view.lastMc = { r: result, ms, dipDeg, options, key: `${dipDeg}/${options.noise_g}/${options.noise_h}` };
        renderMonteCarlo(view);
      },
      (err) => {
        if (view.mcTask !== task) return;
        showAlert($('#acc-mc-error'), err.cancelled ? 'Cancelled.' : sentence(err.message));
      },
    )
    .finally(() => {
      if (view.mcTask !== task) return;
      view.mcTask = null;
      $('#acc-mc-progress').hidden = true;
      $('#acc-mc-run').disabled = false;
    });
}

function renderMonteCarlo(view) {
  const { r, ms, dipDeg, options } = view.lastMc;
  const names = view.last?.c.parameters ?? [];
  const attitudes = view.last?.c.attitudes ?? [];
  $('#acc-mc-empty').hidden = true;
  $('#acc-mc-results').hidden = false;
  $('#acc-mc-results').classList.toggle('stale', !!view.last && view.lastMc.key !== accKey(view.last));
  $('#acc-mc-summary').innerHTML =
    `<strong id="acc-mc-runs-done">${r.runs}</strong> runs at δ = ${deg(dipDeg, 2)}, ${noiseText(options)} in ${seconds(ms)}. ` +
    `Worst |observed / predicted − 1| over the 48 parameter values: <strong id="acc-mc-worst">${pct(100 * r.worst_relative_deviation)}</strong> ` +
    `<span class="hint">(sampling scatter of one ratio ≈ 1/√(2N) = ${pct(100 * r.ratio_scatter)})</span>`;
  const off = `more than ${pct(100 * r.ratio_tolerance)} from the prediction`;
  const ratio = (q, isOff) => (isOff ? `<span class="off" title="${off}">${fixed(q, 2)} ≠</span>` : fixed(q, 2));
  const rows = [];
  for (const [s, sensor] of [
    [0, 'accelerometer'],
    [1, 'magnetometer'],
  ]) {
    rows.push(`<tr class="sub"><th colspan="7" scope="colgroup">${sensor}</th></tr>`);
    names.forEach((name, k) => {
      const f = (v) => (k >= 9 ? `${sig(v, 3)}°` : sig(v, 3));
      const cells = [0, 1]
        .map((p) => {
          const [o, w, q, isOff] = [r.observed_rms, r.predicted_std, r.ratio, r.ratio_off].map((a) => a[p][s][k]);
          return `<td class="sep">${f(o)}</td><td>${f(w)}</td><td data-col="ratio-${p ? 'common' : 'dual'}"${isOff ? ' class="off-cell"' : ''}>${ratio(q, isOff)}</td>`;
        })
        .join('');
      rows.push(
        `<tr data-param="${esc(name)}" data-sensor="${sensor}"><th scope="row">${paramHtml(name)}</th>${cells}</tr>`,
      );
    });
  }
  $('#acc-mc-table tbody').innerHTML = rows.join('');
  const surveyCell = (p, i, j) => {
    const [o, q, isOff] = [r.survey_observed_rms_deg, r.survey_ratio, r.survey_ratio_off].map((a) => a[p][i][j]);
    return `<td${j === 0 ? ' class="sep"' : ''}${isOff ? ' class="off-cell"' : ''}>${sig(o, 3)}° <small>(${ratio(q, isOff)})</small></td>`;
  };
  $('#acc-mc-survey-table tbody').innerHTML = attitudes
    .map((a, i) => {
      const cells = [0, 1].map((p) => [0, 1, 2].map((j) => surveyCell(p, i, j)).join('')).join('');
      return `<tr><th scope="row">${fixed(a.inclination_deg, 0)}° / ${fixed(a.azimuth_deg, 0)}° / ${fixed(a.toolface_deg, 0)}°</th>${cells}</tr>`;
    })
    .join('');
}

// The optimized common profile, inside the Profile view: S stations × R rolls for the
// profile's dip (worker task), side by side with the dual and common profiles, and the
// worst σ of all three over 37 dips (a longer worker task, with progress, kept per S × R).
import { COLORS, drawChart, emptyChart } from '../lib/chart.js';
import { $, debounce, showAlert } from '../lib/dom.js';
import { listButtons } from '../lib/download.js';
import { deg, esc, minSec, plain, seconds, sentence, sig } from '../lib/format.js';
import { duration } from './profile.js';

const WORST_DIPS = Array.from({ length: 37 }, (_, i) => -90 + 5 * i);

function wholeNumber(id, what) {
  const raw = $(id).value.trim();
  const v = raw === '' ? NaN : Number(raw);
  if (!Number.isInteger(v)) throw new Error(`${what}: must be a whole number, got "${raw}"`);
  return v;
}

function optimizedCsv(list) {
  const n = (v) => String(+v.toFixed(4));
  return (
    'ai,am,ao,group\n' +
    list.map((s) => `${n(s.alpha_i_deg)},${n(s.alpha_m_deg)},${n(s.alpha_o_deg)},station ${s.station}`).join('\n') +
    '\n'
  );
}

// the worst σ of the three profiles versus dip, at `dip` a mark
function drawWorstChart(dip, { sweep: w, ms }, key) {
  const value = (_u, v) => (v == null ? 'not observable' : sig(v, 3));
  drawChart('chart-opt', {
    series: [
      { label: `optimized ${key}`, stroke: COLORS[2], width: 2.5, points: { show: true, size: 5 }, value },
      { label: 'dual', stroke: COLORS[0], width: 2, value },
      { label: 'common', stroke: COLORS[1], width: 2, dash: [7, 4], value },
    ],
    data: [w.dip_deg, w.optimized, w.dual, w.common],
    height: 250,
    marks: {
      vlines: dip == null ? [] : [{ x: dip, color: '#222', width: 1.5, dash: [5, 3], label: `δ = ${deg(dip, 2)}` }],
    },
    x: { label: 'dip δ (°)', name: 'δ', range: [-90, 90], incrs: [15, 30, 45], fmt: (v) => `${v}°` },
    // log scale: the common profile nearly loses observability at some dips
    y: {
      label: 'worst σ per unit noise (log)',
      scale: { distr: 3, log: 2 },
      range: (_u, _lo, hi) => [0.5, Math.max(2, 2 ** Math.ceil(Math.log2(hi)))],
      fmt: (v) => plain(v),
    },
  });
  const gaps = [w.optimized, w.dual, w.common].some((v) => v.includes(null)) ? '; gaps: not observable there' : '';
  $('#chart-opt').insertAdjacentHTML(
    'beforeend',
    `<p class="chart-note">${w.dip_deg.length} dips in ${seconds(ms)}${gaps}</p>`,
  );
}

// the optimized list and its figures
function render({ c, ms }, p) {
  const o = c.optimized;
  const sr = `${o.stations} stations × ${o.rolls} rolls`;
  const cand = Object.fromEntries(c.candidates.map((x) => [x.name, x]));
  $('#opt-label').textContent = sr;
  $('#opt-subtitle').textContent = `δ = ${deg(c.dip_deg, 2)}, ${sr}, optimized in ${seconds(ms)}`;
  $('#count-optimized').textContent =
    `${o.orientations.length} orientations · ${minSec(cand.optimized?.time_s)} (min:s) at ${plain(p.timing.dwell_s)} s dwell, ${plain(p.timing.move_rate_deg_s)} °/s`;
  $('#optimized-hint').textContent =
    `${o.stations} roll stations × ${o.rolls} rolls, α_I spaced ${plain(o.roll_spacing_deg)}°; every orientation serves all steps`;
  const oven = p.timing.setpoints > 1 && cand.optimized?.oven_s != null;
  $('#oven-optimized-item').hidden = !oven;
  if (oven) $('#oven-optimized').textContent = duration(cand.optimized.oven_s);
  $('#opt-worst').innerHTML =
    `Worst σ at equal total time, per unit reading noise: sensor frame <strong data-worst="g">${sig(o.worst_sf_std_g, 3)}</strong> (accelerometer), <strong data-worst="h">${sig(o.worst_sf_std_h, 3)}</strong> (magnetometer); alignment <strong>${sig(o.worst_alignment_std_deg, 3)}°</strong>.`;
  $('#list-optimized tbody').innerHTML = o.orientations
    .map(
      (s, i) =>
        `<tr class="${i > 0 && s.station !== o.orientations[i - 1].station ? 'new-station' : ''}"><td>${i + 1}</td><td>${s.station}</td><td>${deg(s.alpha_i_deg, 2)}</td><td>${deg(s.alpha_m_deg, 2)}</td><td>${deg(s.alpha_o_deg, 2)}</td></tr>`,
    )
    .join('');
  candidates(c, p);
}

// the candidates' table: optimized, dual, common (and the paper's, where it differs)
function candidates(c, p) {
  const o = c.optimized;
  const cand = Object.fromEntries(c.candidates.map((x) => [x.name, x]));
  // the paper's common list is the common list whenever the same-axis pairing is in use
  const same = (a, b) =>
    a && b && a.orientations === b.orientations && a.worst_equal_dwell === b.worst_equal_dwell && a.time_s === b.time_s;
  const rows = c.candidates.filter((x) => !(x.name === 'paper common' && same(x, cand.common)));
  const label = (x) =>
    ({
      optimized: `Optimized <span class="hint">${o.stations} stations × ${o.rolls} rolls</span>`,
      dual: 'Dual',
      common: `Common${p.pairing ? ` <span class="hint">${p.pairing}${same(cand['paper common'], x) ? ', the paper’s' : ''}</span>` : ''}`,
      'paper common': 'Common <span class="hint">the paper’s same-axis</span>',
    })[x.name] ?? esc(x.name);
  $('#cand-table tbody').innerHTML =
    rows
      .map(
        (x) => `<tr data-candidate="${esc(x.name)}"${x.name === 'optimized' ? ' class="strong"' : ''}>
    <th scope="row">${label(x)}</th><td>${x.orientations}</td>
    <td data-col="worst-dwell">${sig(x.worst_equal_dwell, 3)}</td><td data-col="worst-time">${sig(x.worst_equal_time, 3)}</td>
    <td data-col="time">${minSec(x.time_s)}</td><td data-col="match">${minSec(x.time_to_match_s)}</td></tr>`,
      )
      .join('') +
    (cand['paper common'] || !cand.common
      ? ''
      : `<tr class="absent"><th scope="row">Common <span class="hint">the paper’s same-axis</span></th><td colspan="5">not observable at this dip</td></tr>`);
}

/** Mounts the optimizer; it follows state 'profile' (dip and timing) while switched on. */
export function optimizeView({ state }) {
  const view = {
    tasks: /** @type {import('../lib/worker-client.js').WorkerClient} */ (null),
    last: null, // { c: optimize() result, ms, options }
    req: 0,
    worstSweeps: new Map(), // "S×R" → { sweep, ms }
    worstTask: null, // { key, promise }
  };
  const profile = () => state.get('profile');
  const stale = (on) => {
    $('#opt-section').classList.toggle('stale', on);
    $('.list[data-profile="optimized"]').classList.toggle('stale', on);
  };

  function show(on) {
    $('#opt-section').hidden = !on;
    $('.list[data-profile="optimized"]').hidden = !on;
    $('#profile-results').classList.toggle('with-optimized', on);
    if (!on) $('#oven-optimized-item').hidden = true;
  }

  async function compute() {
    const on = $('#opt-on').checked;
    show(on);
    const p = profile();
    if (!on || !view.tasks || !p) {
      view.worstTask?.promise.cancel();
      return;
    }
    let options;
    try {
      options = { stations: wholeNumber('#opt-s', 'stations'), rolls: wholeNumber('#opt-r', 'rolls') };
    } catch (err) {
      failed(err.message);
      return;
    }
    const req = ++view.req;
    try {
      // the profile's own dip (degrees) and timing, as the core returned them
      const { result, ms } = await view.tasks.run('optimize', { dip: p.dip_deg, options, timing: p.timing });
      if (req !== view.req) return;
      view.last = { c: result, ms, options };
      showAlert($('#opt-error'), '');
      stale(false);
      render(view.last, profile());
    } catch (err) {
      if (req !== view.req || err.cancelled) return;
      failed(err.message);
      return;
    }
    drawWorst(options);
  }

  function failed(message) {
    const l = view.last;
    const keep = l
      ? ` The optimized results below are still for δ = ${deg(l.c.dip_deg, 2)}, ${l.options.stations} × ${l.options.rolls}.`
      : '';
    showAlert($('#opt-error'), sentence(`Optimize: ${message}`) + keep);
    stale(!!l);
  }

  function drawWorst(options) {
    const key = `${options.stations}×${options.rolls}`;
    $('#opt-chart-sr').textContent = `${options.stations} stations × ${options.rolls} rolls`;
    const done = view.worstSweeps.get(key);
    if (done) return drawWorstChart(profile()?.dip_deg, done, key);
    if (view.worstTask?.key === key) return; // running: it draws when done
    view.worstTask?.promise.cancel();
    emptyChart('chart-opt', `Computing the ${key} profile at ${WORST_DIPS.length} dips…`);
    const bar = $('#opt-progress-bar');
    const label = $('#opt-progress-label');
    $('#opt-progress').hidden = false;
    bar.value = 0;
    label.textContent = `0 of ${WORST_DIPS.length} dips`;
    const promise = view.tasks.run(
      'worstSweep',
      { dips: WORST_DIPS, options },
      {
        progress: (f) => {
          bar.value = f;
          label.textContent = `${Math.round(f * WORST_DIPS.length)} of ${WORST_DIPS.length} dips`;
        },
      },
    );
    view.worstTask = { key, promise };
    promise
      .then(
        ({ result, ms }) => {
          view.worstSweeps.set(key, { sweep: result, ms });
          const l = view.last;
          if (l && `${l.options.stations}×${l.options.rolls}` === key)
            drawWorstChart(profile()?.dip_deg, view.worstSweeps.get(key), key);
        },
        (err) => {
          if (!err.cancelled) emptyChart('chart-opt', `Cannot compute the chart: ${err.message}`);
        },
      )
      .finally(() => {
        if (view.worstTask?.promise !== promise) return;
        view.worstTask = null;
        $('#opt-progress').hidden = true;
      });
  }

  $('#opt-on').addEventListener('change', compute);
  const later = debounce(compute, 300);
  for (const id of ['#opt-s', '#opt-r']) {
    $(id).addEventListener('input', () => {
      $('#opt-label').textContent = `${$('#opt-s').value || 'S'} stations × ${$('#opt-r').value || 'R'} rolls`;
      if ($('#opt-on').checked) later();
    });
  }
  state.subscribe('profile', () => $('#opt-on').checked && compute(), 'optimize');
  listButtons(
    'optimized',
    () =>
      view.last && {
        rows: view.last.c.optimized.orientations.length,
        csv: optimizedCsv(view.last.c.optimized.orientations),
        filename: `drillcal-optimized-${view.last.options.stations}x${view.last.options.rolls}-dip${view.last.c.dip_deg.toFixed(2)}.csv`,
      },
  );

  return {
    /** Worker tasks are available: the optimizer may run. */
    start(tasks) {
      view.tasks = tasks;
      compute();
    },
  };
}

// Profile view: dip (typed or from a location) → the per-parameter table, the group
// maxima, the sensitivity curves, the dilution-versus-dip chart and the orientation lists.
import { COLORS, GROUP_COLORS, drawChart, mergeEqual } from '../lib/chart.js';
import { $, $$, debounce, numberIn, showAlert } from '../lib/dom.js';
import { listButtons } from '../lib/download.js';
import { MINUS, NB, deg, esc, fixed, minSec, paramHtml, paramText, pct, plain, sentence } from '../lib/format.js';

const GROUPS = ['scale', 'misalignment', 'bias', 'alignment'];
const GROUP_NAMES = { scale: 'scale factors', misalignment: 'misalignments', bias: 'biases', alignment: 'alignment' };

// the oven inputs as the core takes them; a fractional set-point count is refused here in words
function ovenOptions() {
  const raw = $('#setpoints').value.trim();
  const setpoints = raw === '' ? NaN : Number(raw);
  if (!Number.isInteger(setpoints)) throw new Error(`oven set-points: must be a whole number, got "${raw}"`);
  return { setpoints, settle_min: numberIn('#settle') };
}

// a duration with its unit: h:mm:ss from an hour on, min:s below
export const duration = (s) => `${minSec(s)}${NB}${s >= 3599.5 ? 'h:mm:ss' : 'min:s'}`;

function stationsCsv(list) {
  const n = (v) => String(+v.toFixed(4));
  return 'ai,am,ao,steps\n' + list.map((s) => `${n(s.alpha_i_deg)},${n(s.alpha_m_deg)},${n(s.alpha_o_deg)},${s.steps.join(' ')}`).join('\n') + '\n';
}

/** Mounts the view; publishes state 'profile' (the last profile()) and follows state 'dip'. */
export function profileView({ state }) {
  const view = { core: null, sweep: null, last: null, firstTable: true };

  function compute() {
    if (!view.core) return; // still loading
    let p;
    try {
      p = view.core.wasm.profile($('#dip').value, numberIn('#dwell'), numberIn('#rate'), 361, ovenOptions());
    } catch (err) {
      const keep = view.last ? ` The results below are still for δ = ${deg(view.last.dip_deg, 2)}.` : '';
      showAlert($('#profile-error'), sentence(err.message) + keep);
      $('#profile-results').classList.toggle('stale', !!view.last);
      return;
    }
    showAlert($('#profile-error'), '');
    $('#profile-results').classList.remove('stale');
    view.last = p;
    render(p);
    state.set('profile', p, 'profile');
  }

  function render(p) {
    // the paired columns and card lines only say something when they differ from the midpoint rule's
    const differs = (a, b, f) => a != null && f(a) !== f(b);
    const paired = p.parameters.some((q) => differs(q.alpha_m_paired_deg, q.alpha_m_common_deg, deg) || differs(q.dilution_paired_pct, q.dilution_pct, pct));
    $('#dip-shown').textContent = deg(p.dip_deg, 2);
    for (const g of GROUPS) {
      const dd = $(`#max-${g}`);
      dd.textContent = pct(p.dilution_pct_max[g]);
      if (differs(p.dilution_paired_pct_max?.[g], p.dilution_pct_max[g], pct)) {
        dd.insertAdjacentHTML('beforeend', `<small>paired ${esc(pct(p.dilution_paired_pct_max[g]))}</small>`);
      }
    }
    const info = $('#pairing-info');
    info.hidden = !p.pairing;
    if (p.pairing) {
      // TODO(core): the worst dilution of the other pairing over all groups
      const other = p.dilution_other_pairing_pct_max ? Math.max(...GROUPS.map((g) => p.dilution_other_pairing_pct_max[g])) : null;
      info.textContent = p.pairing === 'same-axis'
        ? `The common list uses the same-axis pairing (the paper's rule), ${p.times.common_count} orientations` + (other != null ? `; the cross-axis pairing would dilute up to ${pct(other)} here.` : '.')
        : `The common list uses the cross-axis pairing, ${p.times.common_count} orientations (“paired” on the cards and in the table)` +
          (other != null ? `; the paper's same-axis list${p.paper_common_count ? ` (${p.paper_common_count} orientations)` : ''} would dilute up to ${pct(other)} here.` : '.');
    }

    $('#time-dual').textContent = `${p.times.dual_count} orientations · ${minSec(p.times.dual_s)}`;
    $('#time-common').textContent = `${p.times.common_count} orientations · ${minSec(p.times.common_s)}`;
    $('#time-saving').textContent = `${minSec(p.times.saving_s)} (${pct(p.times.saving_pct)})`;
    const oven = p.times.oven;
    $('#oven-times').hidden = !(oven?.setpoints > 1);
    if (oven?.setpoints > 1) {
      $('#oven-title').textContent = `Table + oven time: ${oven.setpoints} set-points × ${plain(oven.settle_min)} min settling`;
      $('#oven-dual').textContent = duration(oven.dual_s);
      $('#oven-common').textContent = duration(oven.common_s);
      $('#oven-saving').textContent = duration(oven.saving_s);
    }

    $$('.paired-col').forEach((th) => (th.hidden = !paired));
    $('#params-table tbody').innerHTML = p.parameters.map((q) => {
      const tie = q.tie ? ' <span class="tie-mark" title="peaks exactly half a period apart: both crossovers are equally good">tie</span>' : '';
      const pairedCells = paired ? `<td data-col="paired-common">${deg(q.alpha_m_paired_deg)}</td><td data-col="paired-dilution">${pct(q.dilution_paired_pct)}</td>` : '';
      return `<tr data-param="${esc(q.name)}" data-group="${esc(q.group)}">
        <th scope="row">${paramHtml(q.name)}</th><td>${esc(q.step)}</td>
        <td data-col="ai">${q.roll_invariant ? MINUS : deg(q.alpha_i_deg)}</td>
        <td data-col="g">${deg(q.alpha_m_g_deg)}</td><td data-col="h">${deg(q.alpha_m_h_deg)}</td>
        <td data-col="common" class="strong">${deg(q.alpha_m_common_deg)}${tie}</td>
        <td data-col="dilution">${pct(q.dilution_pct)}</td>${pairedCells}
        <td class="note">${q.table1_note ? `<span class="note-tag">differs from the paper's Table 1:</span> ${esc(q.table1_note)}` : ''}</td></tr>`;
    }).join('');
    if (view.firstTable) {
      view.firstTable = false;
      performance.mark('drillcal:first-table');
    }

    for (const kind of ['dual', 'common']) {
      const list = p.profiles[kind];
      const total = kind === 'dual' ? p.times.dual_s : p.times.common_s;
      $(`#count-${kind}`).textContent = `${list.length} orientations · ${minSec(total)} (min:s) at ${plain(p.timing.dwell_s)} s dwell, ${plain(p.timing.move_rate_deg_s)} °/s`;
      $(`#list-${kind} tbody`).innerHTML = list.map((s, i) => `<tr><td>${i + 1}</td><td>${deg(s.alpha_i_deg)}</td><td>${deg(s.alpha_m_deg)}</td><td>${deg(s.alpha_o_deg)}</td><td>${s.steps.map(esc).join(' ')}</td><td class="serves">${s.serves.map(paramHtml).join(' ')}</td></tr>`).join('');
    }
    $('#print-title').textContent = `drillcal calibration profile — δ = ${deg(p.dip_deg, 2)} — dwell ${plain(p.timing.dwell_s)} s, move rate ${plain(p.timing.move_rate_deg_s)} °/s — ${new Date().toISOString().slice(0, 10)}`;

    for (const g of GROUPS) drawCurves(g, p);
    if (view.sweep) drawSweep(p);
  }

  function drawCurves(group, p) {
    const params = p.parameters.filter((q) => q.group === group);
    const curveOf = Object.fromEntries(p.curves.map((c) => [c.name, c]));
    const merged = mergeEqual(params, (q) => [curveOf[q.name].g_norm, curveOf[q.name].h_norm]);
    const series = [];
    const points = [];
    const vlines = [];
    const data = [curveOf[params[0].name].alpha_m_deg];
    merged.forEach(({ items }) => {
      const q = items[0];
      const color = COLORS[params.indexOf(q) % COLORS.length];
      const label = items.map((x) => paramText(x.name)).join(' = ');
      const value = (u, v) => (v == null ? '—' : v.toFixed(3));
      series.push({ label: `${label} G`, stroke: color, width: 2, value });
      series.push({ label: `${label} H`, stroke: color, width: 2, dash: [7, 4], value });
      data.push(curveOf[q.name].g_norm, curveOf[q.name].h_norm);
      // the marks repeat with the curve's period across the 0–360° axis
      const P = q.period_deg || 180;
      for (let k = -4; k <= 4; k++) {
        points.push({ x: q.alpha_m_g_deg + k * P, y: 1, color, shape: 'dot' });
        points.push({ x: q.alpha_m_h_deg + k * P, y: 1, color, shape: 'ring' });
        // TODO(core): the normalized sensitivity of the worse sensor at the common angle
        points.push({ x: q.alpha_m_common_deg + k * P, y: Math.min(q.norm_g_at_common, q.norm_h_at_common), color, shape: 'diamond' });
        vlines.push({ x: q.alpha_m_common_deg + k * P, color: color + '80', width: 1, dash: [2, 3] });
      }
    });
    drawChart(`chart-${group}`, {
      series, data, marks: { vlines, points },
      x: { label: 'middle angle α_M (°)', name: 'α_M', range: [0, 360], incrs: [15, 30, 45, 90], fmt: (v) => `${v}°` },
      y: { label: 'normalized sensitivity', range: [0, 1.08], incrs: [0.2, 0.5], fmt: (v) => (+v).toFixed(1) },
    });
  }

  function drawSweep(p) {
    const { sweep } = view;
    const value = (u, v) => (v == null ? '—' : pct(v));
    const series = [];
    const data = [sweep.dip_deg];
    for (const suffix of ['', '_cross']) {
      const present = GROUPS.filter((g) => Array.isArray(sweep[g + suffix]));
      for (const { items } of mergeEqual(present, (g) => [sweep[g + suffix]])) {
        const label = items.map((g) => GROUP_NAMES[g]).join(' = ') + (suffix ? ' (cross-axis pairing)' : ' (paper)');
        series.push({ label, stroke: GROUP_COLORS[items[0]], width: suffix ? 1.5 : 2.5, dash: suffix ? [8, 4] : undefined, value });
        data.push(sweep[items[0] + suffix]);
      }
    }
    const points = GROUPS.map((g) => ({ x: p.dip_deg, y: p.dilution_pct_max[g], color: GROUP_COLORS[g], shape: 'dot' }));
    drawChart('chart-sweep', {
      series, data, height: 250,
      marks: { vlines: [{ x: p.dip_deg, color: '#222', width: 1.5, dash: [5, 3], label: `δ = ${deg(p.dip_deg, 2)}` }], points },
      x: { label: 'dip δ (°)', name: 'δ', range: [-90, 90], incrs: [15, 30, 45], fmt: (v) => `${v}°` },
      y: { label: 'worst dilution (%)', range: (u, lo, hi) => [0, Math.max(5, Math.ceil(hi / 10) * 10)], fmt: (v) => `${v}` },
    });
  }

  function useLocation() {
    const info = $('#field-info');
    try {
      const f = view.core.wasm.fieldAt(numberIn('#lat'), numberIn('#lon'), numberIn('#height'), $('#date').value);
      $('#dip').value = f.dip_deg.toFixed(2);
      state.set('dip', $('#dip').value, 'profile');
      const nT = (v) => `${Math.round(v).toLocaleString('en-US').replace(/,/g, '\u2009')}${NB}nT`;
      const dec = `${fixed(Math.abs(f.declination_deg), 2)}° ${f.declination_deg < 0 ? 'W' : 'E'}`;
      info.innerHTML = `<strong>${esc(f.model)}</strong> (valid ${esc(f.valid_from)} to ${esc(f.valid_to)}): dip ${deg(f.dip_deg, 2)} ± ${fixed(f.dip_uncertainty_deg, 2)}°, total field ${nT(f.total_field_nt)}, horizontal ${nT(f.horizontal_field_nt)}, declination ${dec}` +
        (f.warning ? `<br><span class="warn-text">⚠ ${esc(f.warning)}</span>` : '');
      compute();
    } catch (err) {
      showAlert($('#profile-error'), `Location: ${err.message}`);
    }
  }

  const today = new Date();
  $('#date').value = `${today.getFullYear()}-${String(today.getMonth() + 1).padStart(2, '0')}-${String(today.getDate()).padStart(2, '0')}`;
  const later = debounce(compute, 300);
  $('#profile-form').addEventListener('submit', (e) => { e.preventDefault(); compute(); });
  for (const id of ['#dwell', '#rate', '#setpoints', '#settle']) $(id).addEventListener('input', later);
  $('#dip').addEventListener('input', () => {
    state.set('dip', $('#dip').value, 'profile');
    later();
  });
  state.subscribe('dip', (dip) => {
    $('#dip').value = dip;
    later();
  }, 'profile');
  $('#use-location').addEventListener('click', useLocation);
  for (const kind of ['dual', 'common']) {
    listButtons(kind, () => view.last && {
      rows: view.last.profiles[kind].length,
      csv: stationsCsv(view.last.profiles[kind]),
      filename: `drillcal-${kind}-dip${view.last.dip_deg.toFixed(2)}.csv`,
    });
  }

  return {
    /** The core is loaded: compute the profile for the dip in the field. */
    start(core) {
      view.core = core;
      compute();
      // the sweep (the same for every dip, ~50 ms) is drawn once the first table shows
      setTimeout(() => {
        try {
          view.sweep = core.wasm.dilutionSweep(181);
        } catch (err) {
          showAlert($('#profile-error'), `Cannot compute the dilution sweep: ${err.message}`);
          return;
        }
        if (view.last) drawSweep(view.last);
      });
    },
  };
}

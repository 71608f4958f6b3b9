// drillcal page: reads inputs, calls the wasm core, shows err.message on failure, plots.
// Nothing is computed here; calibration runs in worker.js so the page stays responsive.

const $ = (sel, root = document) => root.querySelector(sel);
const $$ = (sel, root = document) => [...root.querySelectorAll(sel)];

// ── formatting ────────────────────────────────────────────────────────────────
const MINUS = '\u2212';
const NB = '\u00a0';
function fixed(v, d) {
  if (v == null || !Number.isFinite(v)) return '—';
  const s = v.toFixed(d);
  return /^-0(\.0*)?$/.test(s) ? s.slice(1) : s.replace('-', MINUS);
}
const deg = (v, d = 1) => (v == null ? '—' : fixed(v, d) + '°');
const pct = (v) => (v == null ? '—' : fixed(v, 1) + NB + '%');
function sig(v, n = 5) {
  if (v == null || !Number.isFinite(v)) return '—';
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 1e6 || a < 1e-5) return v.toExponential(Math.max(0, n - 1)).replace('e+', 'e').replace('-', MINUS);
  const d = Math.max(0, Math.min(10, n - 1 - Math.floor(Math.log10(Math.abs(v)))));
  return fixed(v, d);
}
function minSec(s) {
  if (s == null || !Number.isFinite(s)) return '—';
  const t = Math.round(s), h = Math.floor(t / 3600), m = Math.floor((t % 3600) / 60), sec = t % 60;
  const ss = String(sec).padStart(2, '0');
  return h ? `${h}:${String(m).padStart(2, '0')}:${ss}` : `${m}:${ss}`;
}
// value ± standard error, with the decimals the error supports (two significant digits)
function withErr(v, se, unit = '') {
  if (v == null) return '—';
  if (se == null || !Number.isFinite(se) || se <= 0) return (unit === '°' ? fixed(v, 2) : sig(v, 6)) + unit;
  const d = Math.max(0, Math.min(10, 1 - Math.floor(Math.log10(se))));
  return `${fixed(v, d)}${unit} ± ${fixed(se, d)}${unit}`;
}
const GREEK = { phi: 'φ', theta: 'θ', psi: 'ψ' };
function paramHtml(name) {
  if (GREEK[name]) return GREEK[name];
  const [base, sub] = name.split('_');
  return sub ? `${base}<sub>${sub}</sub>` : base;
}
const plain = (v) => (Number.isFinite(v) ? String(+v.toPrecision(6)).replace('-', MINUS) : '—'); // 30, 2.5
const paramText = (name) => GREEK[name] ?? name;
const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);

function showAlert(el, message) {
  el.textContent = message ?? '';
}
function download(filename, text, type = 'text/csv') {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = Object.assign(document.createElement('a'), { href: url, download: filename });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}
async function copyText(text) {
  try {
    await navigator.clipboard.writeText(text);
  } catch {
    const ta = Object.assign(document.createElement('textarea'), { value: text });
    document.body.append(ta);
    ta.select();
    const ok = document.execCommand('copy');
    ta.remove();
    if (!ok) throw new Error('the browser refused to copy');
  }
}

// ── loading the core (served from pkg/, or inlined by scripts/single-file.mjs) ─
function base64Bytes(b64) {
  const bin = atob(b64.replace(/\s+/g, ''));
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  return bytes;
}
const blobUrl = (text) => URL.createObjectURL(new Blob([text], { type: 'text/javascript' }));

async function loadCore() {
  const inline = document.getElementById('drillcal-wasm');
  if (!inline) {
    const wasm = await import('./pkg/drillcal.js');
    await wasm.default();
    return { wasm, workerUrl: new URL('worker.js', import.meta.url), workerType: 'module' };
  }
  const bytes = base64Bytes(inline.textContent);
  const glueUrl = blobUrl(document.getElementById('drillcal-glue').textContent);
  const wasm = await import(glueUrl);
  await wasm.default({ module_or_path: bytes });
  // a classic worker: file:// pages may not start module workers from blob: URLs
  const workerUrl = blobUrl(document.getElementById('drillcal-worker').textContent);
  return { wasm, workerUrl, workerType: 'classic', wasmBytes: bytes };
}

// ── charts (vendored uPlot) ───────────────────────────────────────────────────
const COLORS = ['#0072b2', '#d55e00', '#009e73']; // Okabe–Ito: distinct for colour-blind readers too
const GROUP_COLORS = { scale: '#1f6fb4', misalignment: '#c8423b', bias: '#2a8a4a', alignment: '#8a5ac2' };
const charts = new Map();
const resizer = new ResizeObserver((entries) => {
  for (const e of entries) {
    const u = charts.get(e.target.id);
    const w = Math.floor(e.contentRect.width);
    if (u && w > 0 && Math.abs(u.width - w) > 1) u.setSize({ width: w, height: u.height });
  }
});

function chartWidth(el) {
  return Math.max(280, Math.floor(el.clientWidth || el.parentElement.clientWidth || 560));
}

// marks: { vlines:[{x,color,dash,label}], hlines:[{y,color,dash,label}], points:[{x,y,color,shape}] }
function markHook(marks) {
  return (u) => {
    const { ctx, bbox } = u;
    const px = devicePixelRatio || 1;
    const [x0, x1] = [u.scales.x.min, u.scales.x.max];
    ctx.save();
    ctx.beginPath();
    ctx.rect(bbox.left, bbox.top, bbox.width, bbox.height);
    ctx.clip();
    ctx.font = `${11 * px}px system-ui, sans-serif`;
    for (const l of marks.vlines ?? []) {
      if (l.x < x0 || l.x > x1) continue;
      const x = u.valToPos(l.x, 'x', true);
      ctx.strokeStyle = l.color;
      ctx.lineWidth = (l.width ?? 1.5) * px;
      ctx.setLineDash((l.dash ?? []).map((d) => d * px));
      ctx.beginPath();
      ctx.moveTo(x, bbox.top);
      ctx.lineTo(x, bbox.top + bbox.height);
      ctx.stroke();
      if (l.label) {
        ctx.fillStyle = l.color;
        const right = x + 4 * px + ctx.measureText(l.label).width < bbox.left + bbox.width;
        ctx.textAlign = right ? 'left' : 'right';
        ctx.fillText(l.label, x + (right ? 4 : -4) * px, bbox.top + 12 * px);
      }
    }
    for (const l of marks.hlines ?? []) {
      const y = u.valToPos(l.y, 'y', true);
      ctx.strokeStyle = l.color;
      ctx.lineWidth = (l.width ?? 1) * px;
      ctx.setLineDash((l.dash ?? []).map((d) => d * px));
      ctx.beginPath();
      ctx.moveTo(bbox.left, y);
      ctx.lineTo(bbox.left + bbox.width, y);
      ctx.stroke();
    }
    ctx.setLineDash([]);
    for (const p of marks.points ?? []) {
      if (p.x < x0 || p.x > x1 || p.y == null) continue;
      const x = u.valToPos(p.x, 'x', true), y = u.valToPos(p.y, 'y', true), r = 4 * px;
      ctx.fillStyle = p.color;
      ctx.strokeStyle = p.color;
      ctx.lineWidth = 1.5 * px;
      ctx.beginPath();
      if (p.shape === 'diamond') {
        ctx.moveTo(x, y - r * 1.3); ctx.lineTo(x + r, y); ctx.lineTo(x, y + r * 1.3); ctx.lineTo(x - r, y); ctx.closePath();
        ctx.fillStyle = '#fff';
        ctx.fill();
        ctx.stroke();
      } else {
        ctx.arc(x, y, r, 0, 2 * Math.PI);
        if (p.shape === 'ring') { ctx.fillStyle = '#fff'; ctx.fill(); ctx.stroke(); } else ctx.fill();
      }
    }
    ctx.restore();
  };
}

function drawChart(id, { series, data, x, y, marks = {}, height = 240 }) {
  const el = document.getElementById(id);
  charts.get(id)?.destroy();
  el.replaceChildren();
  const axis = { stroke: '#444', grid: { stroke: '#e6e8eb', width: 1 }, ticks: { stroke: '#ccd', width: 1 }, font: '11px system-ui, sans-serif', labelFont: '12px system-ui, sans-serif' };
  const opts = {
    width: chartWidth(el),
    height,
    scales: { x: { time: false, ...(x.range ? { range: x.range } : {}) }, y: { ...(y.range ? { range: y.range } : {}), ...(y.scale ?? {}) } },
    axes: [
      { ...axis, label: x.label, ...(x.incrs ? { incrs: x.incrs } : {}), values: (u, vals) => vals.map((v) => x.fmt ? x.fmt(v) : v) },
      { ...axis, label: y.label, size: 56, ...(y.incrs ? { incrs: y.incrs } : {}), values: (u, vals) => vals.map((v) => (y.fmt ? y.fmt(v) : v)) },
    ],
    series: [{ label: x.name ?? 'x', value: (u, v) => (v == null ? '—' : x.fmt ? x.fmt(v) : v) }, ...series],
    cursor: { drag: { x: false, y: false } },
    legend: { live: false },
    hooks: { draw: [markHook(marks)] },
  };
  const u = new uPlot(opts, data, el);
  charts.set(id, u);
  resizer.observe(el);
  return u;
}

function emptyChart(id, message) {
  charts.get(id)?.destroy();
  charts.delete(id);
  const p = Object.assign(document.createElement('p'), { className: 'empty', textContent: message });
  document.getElementById(id).replaceChildren(p);
}

// ── background tasks (accuracy, Monte Carlo, optimizer) ────────────────────────
// A second worker, apart from the calibration's (whose Cancel terminates it): these tasks
// run in chunks, report progress and stop between chunks when cancelled.
let taskWorker = null;
let taskSeq = 0;
const pending = new Map(); // id → { resolve, reject, progress }
const cancelledError = () => Object.assign(new Error('Cancelled.'), { cancelled: true });

function getTaskWorker() {
  if (taskWorker) return taskWorker;
  taskWorker = new Worker(core.workerUrl, { type: core.workerType });
  taskWorker.onmessage = ({ data: m }) => {
    const t = pending.get(m.id);
    if (!t) return; // cancelled
    if (m.type === 'progress') return t.progress?.(m.fraction);
    pending.delete(m.id);
    if (m.type === 'result') t.resolve({ result: m.result, ms: m.ms });
    else if (m.type === 'cancelled') t.reject(cancelledError());
    else {
      if (m.fatal) resetTaskWorker(m.message);
      t.reject(new Error(m.message));
    }
  };
  taskWorker.onerror = (e) => {
    e.preventDefault();
    resetTaskWorker(`The background worker failed${e.message ? `: ${e.message}` : ' to start'}`);
  };
  if (core.wasmBytes) taskWorker.postMessage({ type: 'init', wasm: core.wasmBytes });
  return taskWorker;
}
function resetTaskWorker(message) {
  taskWorker?.terminate();
  taskWorker = null;
  for (const t of pending.values()) t.reject(new Error(message));
  pending.clear();
}

/** Runs TASKS[task] of worker.js; a promise of { result, ms } with a cancel() method. */
function runTask(task, args, progress) {
  const id = ++taskSeq;
  const promise = new Promise((resolve, reject) => {
    pending.set(id, { resolve, reject, progress });
    try {
      getTaskWorker().postMessage({ ...args, type: 'task', task, id });
    } catch (err) {
      pending.delete(id);
      reject(err);
    }
  });
  promise.cancel = () => {
    const t = pending.get(id);
    if (!t) return;
    pending.delete(id);
    taskWorker?.postMessage({ type: 'cancel', id });
    t.reject(cancelledError());
  };
  return promise;
}
const seconds = (ms) => (ms < 1000 ? `${Math.max(1, Math.round(ms))}${NB}ms` : `${(ms / 1000).toFixed(2)}${NB}s`);

// ── Profile view ──────────────────────────────────────────────────────────────
const GROUPS = ['scale', 'misalignment', 'bias', 'alignment'];
const GROUP_NAMES = { scale: 'scale factors', misalignment: 'misalignments', bias: 'biases', alignment: 'alignment' };
let core;
let sweep;
let lastProfile = null;
let firstTable = true;

function stationsCsv(list) {
  const n = (v) => String(+v.toFixed(4));
  return 'ai,am,ao,steps\n' + list.map((s) => `${n(s.alpha_i_deg)},${n(s.alpha_m_deg)},${n(s.alpha_o_deg)},${s.steps.join(' ')}`).join('\n') + '\n';
}

function computeProfile() {
  if (!core) return; // still loading
  const dipText = $('#dip').value;
  const dwell = $('#dwell').value === '' ? NaN : Number($('#dwell').value);
  const rate = $('#rate').value === '' ? NaN : Number($('#rate').value);
  let p;
  try {
    p = core.wasm.profile(dipText, dwell, rate, 361);
  } catch (err) {
    const keep = lastProfile ? ` The results below are still for δ = ${deg(lastProfile.dip_deg, 2)}.` : '';
    showAlert($('#profile-error'), `${err.message}.${keep}`.replace(/\.\./, '.'));
    $('#profile-results').classList.toggle('stale', !!lastProfile);
    return;
  }
  showAlert($('#profile-error'), '');
  $('#profile-results').classList.remove('stale');
  lastProfile = p;
  renderProfile(p);
  accDirty = true;
  if ($('#opt-on').checked) computeOptimize();
}

function renderProfile(p) {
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
    const other = p.dilution_other_pairing_pct_max ? Math.max(...GROUPS.map((g) => p.dilution_other_pairing_pct_max[g])) : null;
    info.textContent = p.pairing === 'same-axis'
      ? `The common list uses the same-axis pairing (the paper's rule), ${p.times.common_count} orientations` + (other != null ? `; the cross-axis pairing would dilute up to ${pct(other)} here.` : '.')
      : `The common list uses the cross-axis pairing, ${p.times.common_count} orientations (“paired” on the cards and in the table)` +
        (other != null ? `; the paper's same-axis list${p.paper_common_count ? ` (${p.paper_common_count} orientations)` : ''} would dilute up to ${pct(other)} here.` : '.');
  }

  $('#time-dual').textContent = `${p.times.dual_count} orientations · ${minSec(p.times.dual_s)}`;
  $('#time-common').textContent = `${p.times.common_count} orientations · ${minSec(p.times.common_s)}`;
  $('#time-saving').textContent = `${minSec(p.times.saving_s)} (${pct(p.times.saving_pct)})`;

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
  if (firstTable) {
    firstTable = false;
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
  drawSweep(p);
}

// Parameters whose curves coincide (m_xx and m_yy, φ θ ψ, …) share one labelled series.
function mergeEqual(items, arraysOf) {
  const same = (a, b) => a.length === b.length && a.every((v, i) => Math.abs(v - b[i]) < 1e-9);
  const merged = [];
  for (const it of items) {
    const twin = merged.find((m) => arraysOf(m.items[0]).every((a, k) => same(a, arraysOf(it)[k])));
    if (twin) twin.items.push(it);
    else merged.push({ items: [it] });
  }
  return merged;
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
    const P = q.period_deg || 180;
    for (let k = -4; k <= 4; k++) {
      points.push({ x: q.alpha_m_g_deg + k * P, y: 1, color, shape: 'dot' });
      points.push({ x: q.alpha_m_h_deg + k * P, y: 1, color, shape: 'ring' });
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

async function useLocation() {
  const num = (id) => ($(id).value === '' ? NaN : Number($(id).value));
  const info = $('#field-info');
  try {
    const f = core.wasm.fieldAt(num('#lat'), num('#lon'), num('#height'), $('#date').value);
    $('#dip').value = $('#a-dip').value = f.dip_deg.toFixed(2);
    const dec = `${fixed(Math.abs(f.declination_deg), 2)}° ${f.declination_deg < 0 ? 'W' : 'E'}`;
    info.innerHTML = `<strong>${esc(f.model)}</strong> (valid ${esc(f.valid_from)} to ${esc(f.valid_to)}): dip ${deg(f.dip_deg, 2)} ± ${fixed(f.dip_uncertainty_deg, 2)}°, total field ${Math.round(f.total_field_nt).toLocaleString('en-US').replace(/,/g, '\u2009')}${NB}nT, horizontal ${Math.round(f.horizontal_field_nt).toLocaleString('en-US').replace(/,/g, '\u2009')}${NB}nT, declination ${dec}` +
      (f.warning ? `<br><span class="warn-text">⚠ ${esc(f.warning)}</span>` : '');
    computeProfile();
  } catch (err) {
    showAlert($('#profile-error'), `Location: ${err.message}`);
  }
}

// ── optimized common profile (in the Profile view) ───────────────────────────
const WORST_DIPS = Array.from({ length: 37 }, (_, i) => -90 + 5 * i);
let lastOpt = null; // { c: optimize() result, ms, options }
let optReq = 0;
const worstSweeps = new Map(); // "S×R" → { sweep, ms }
let worstTask = null; // { key, promise }

function wholeNumber(id, what) {
  const raw = $(id).value.trim();
  const v = raw === '' ? NaN : Number(raw);
  if (!Number.isInteger(v)) throw new Error(`${what}: must be a whole number, got "${raw}"`);
  return v;
}

function optimizedCsv(list) {
  const n = (v) => String(+v.toFixed(4));
  return 'ai,am,ao,group\n' + list.map((s) => `${n(s.alpha_i_deg)},${n(s.alpha_m_deg)},${n(s.alpha_o_deg)},station ${s.station}`).join('\n') + '\n';
}

function showOptimize(on) {
  $('#opt-section').hidden = !on;
  $('.list[data-profile="optimized"]').hidden = !on;
  $('#profile-results').classList.toggle('with-optimized', on);
}

async function computeOptimize() {
  const on = $('#opt-on').checked;
  showOptimize(on);
  if (!on || !core || !lastProfile) {
    worstTask?.promise.cancel();
    return;
  }
  let options;
  try {
    options = { stations: wholeNumber('#opt-s', 'stations'), rolls: wholeNumber('#opt-r', 'rolls') };
  } catch (err) {
    optFailed(err.message);
    return;
  }
  const req = ++optReq;
  const { dwell_s, move_rate_deg_s } = lastProfile.timing;
  try {
    const { result, ms } = await runTask('optimize', { dip: String(lastProfile.dip_deg), options, dwell_s, move_rate_deg_s });
    if (req !== optReq) return;
    lastOpt = { c: result, ms, options };
    showAlert($('#opt-error'), '');
    $('#opt-section').classList.remove('stale');
    $('.list[data-profile="optimized"]').classList.remove('stale');
    renderOptimize();
  } catch (err) {
    if (req !== optReq || err.cancelled) return;
    optFailed(err.message);
    return;
  }
  drawWorst(options);
}

function optFailed(message) {
  const keep = lastOpt ? ` The optimized results below are still for δ = ${deg(lastOpt.c.dip_deg, 2)}, ${lastOpt.options.stations} × ${lastOpt.options.rolls}.` : '';
  showAlert($('#opt-error'), `Optimize: ${message}.${keep}`.replace(/\.\./, '.'));
  $('#opt-section').classList.toggle('stale', !!lastOpt);
  $('.list[data-profile="optimized"]').classList.toggle('stale', !!lastOpt);
}

function renderOptimize() {
  const { c, ms, options } = lastOpt;
  const o = c.optimized;
  const sr = `${o.stations} stations × ${o.rolls} rolls`;
  const cand = Object.fromEntries(c.candidates.map((x) => [x.name, x]));
  $('#opt-label').textContent = sr;
  $('#opt-subtitle').textContent = `δ = ${deg(c.dip_deg, 2)}, ${sr}, optimized in ${seconds(ms)}`;
  const timing = lastProfile.timing;
  $('#count-optimized').textContent = `${o.orientations.length} orientations · ${minSec(cand.optimized?.time_s)} (min:s) at ${plain(timing.dwell_s)} s dwell, ${plain(timing.move_rate_deg_s)} °/s`;
  $('#optimized-hint').textContent = `${o.stations} roll stations × ${o.rolls} rolls, α_I spaced ${plain(360 / o.rolls)}°; every orientation serves all steps`;
  $('#opt-worst').innerHTML = `Worst σ at equal total time, per unit reading noise: sensor frame <strong data-worst="g">${sig(o.worst_sf_std_g, 3)}</strong> (accelerometer), <strong data-worst="h">${sig(o.worst_sf_std_h, 3)}</strong> (magnetometer); alignment <strong>${sig(o.worst_alignment_std_deg, 3)}°</strong>.`;
  $('#list-optimized tbody').innerHTML = o.orientations.map((s, i) =>
    `<tr class="${i > 0 && s.station !== o.orientations[i - 1].station ? 'new-station' : ''}"><td>${i + 1}</td><td>${s.station}</td><td>${deg(s.alpha_i_deg, 2)}</td><td>${deg(s.alpha_m_deg, 2)}</td><td>${deg(s.alpha_o_deg, 2)}</td></tr>`).join('');

  // the paper's common list is the common list whenever the same-axis pairing is in use
  const same = (a, b) => a && b && a.orientations === b.orientations && a.worst_equal_dwell === b.worst_equal_dwell && a.time_s === b.time_s;
  const rows = c.candidates.filter((x) => !(x.name === 'paper common' && same(x, cand.common)));
  const label = (x) => ({
    optimized: `Optimized <span class="hint">${o.stations} stations × ${o.rolls} rolls</span>`,
    dual: 'Dual',
    common: `Common${lastProfile.pairing ? ` <span class="hint">${lastProfile.pairing}${same(cand['paper common'], x) ? ', the paper’s' : ''}</span>` : ''}`,
    'paper common': 'Common <span class="hint">the paper’s same-axis</span>',
  })[x.name] ?? esc(x.name);
  $('#cand-table tbody').innerHTML = rows.map((x) => `<tr data-candidate="${esc(x.name)}"${x.name === 'optimized' ? ' class="strong"' : ''}>
    <th scope="row">${label(x)}</th><td>${x.orientations}</td>
    <td data-col="worst-dwell">${sig(x.worst_equal_dwell, 3)}</td><td data-col="worst-time">${sig(x.worst_equal_time, 3)}</td>
    <td data-col="time">${minSec(x.time_s)}</td><td data-col="match">${minSec(x.time_to_match_s)}</td></tr>`).join('') +
    (cand['paper common'] || !cand.common ? '' : `<tr class="absent"><th scope="row">Common <span class="hint">the paper’s same-axis</span></th><td colspan="5">not observable at this dip</td></tr>`);
}

function drawWorst(options) {
  const key = `${options.stations}×${options.rolls}`;
  $('#opt-chart-sr').textContent = `${options.stations} stations × ${options.rolls} rolls`;
  const done = worstSweeps.get(key);
  if (done) return drawWorstChart(done, key);
  if (worstTask?.key === key) return; // running: it draws when done
  worstTask?.promise.cancel();
  emptyChart('chart-opt', `Computing the ${key} profile at ${WORST_DIPS.length} dips…`);
  const bar = $('#opt-progress-bar');
  const label = $('#opt-progress-label');
  $('#opt-progress').hidden = false;
  bar.value = 0;
  label.textContent = `0 of ${WORST_DIPS.length} dips`;
  const promise = runTask('worstSweep', { dips: WORST_DIPS, options }, (f) => {
    bar.value = f;
    label.textContent = `${Math.round(f * WORST_DIPS.length)} of ${WORST_DIPS.length} dips`;
  });
  worstTask = { key, promise };
  promise.then(({ result, ms }) => {
    worstSweeps.set(key, { sweep: result, ms });
    if (lastOpt && `${lastOpt.options.stations}×${lastOpt.options.rolls}` === key) drawWorstChart(worstSweeps.get(key), key);
  }, (err) => {
    if (!err.cancelled) emptyChart('chart-opt', `Cannot compute the chart: ${err.message}`);
  }).finally(() => {
    if (worstTask?.promise !== promise) return;
    worstTask = null;
    $('#opt-progress').hidden = true;
  });
}

function drawWorstChart({ sweep: w, ms }, key) {
  const value = (u, v) => (v == null ? 'not observable' : sig(v, 3));
  const dip = lastProfile?.dip_deg;
  drawChart('chart-opt', {
    series: [
      { label: `optimized ${key}`, stroke: COLORS[2], width: 2.5, points: { show: true, size: 5 }, value },
      { label: 'dual', stroke: COLORS[0], width: 2, value },
      { label: 'common', stroke: COLORS[1], width: 2, dash: [7, 4], value },
    ],
    data: [w.dip_deg, w.optimized, w.dual, w.common], height: 250,
    marks: { vlines: dip == null ? [] : [{ x: dip, color: '#222', width: 1.5, dash: [5, 3], label: `δ = ${deg(dip, 2)}` }] },
    x: { label: 'dip δ (°)', name: 'δ', range: [-90, 90], incrs: [15, 30, 45], fmt: (v) => `${v}°` },
    // log scale: the common profile nearly loses observability at some dips
    y: { label: 'worst σ per unit noise (log)', scale: { distr: 3, log: 2 }, range: (u, lo, hi) => [0.5, Math.max(2, 2 ** Math.ceil(Math.log2(hi)))], fmt: (v) => plain(v) },
  });
  const gaps = [w.optimized, w.dual, w.common].some((v) => v.includes(null)) ? '; gaps: not observable there' : '';
  $('#chart-opt').insertAdjacentHTML('beforeend', `<p class="chart-note">${w.dip_deg.length} dips in ${seconds(ms)}${gaps}</p>`);
}

function debounce(fn, ms) {
  let t;
  return (...a) => { clearTimeout(t); t = setTimeout(() => fn(...a), ms); };
}

function setupProfile() {
  const today = new Date();
  $('#date').value = `${today.getFullYear()}-${String(today.getMonth() + 1).padStart(2, '0')}-${String(today.getDate()).padStart(2, '0')}`;
  const later = debounce(computeProfile, 300);
  $('#profile-form').addEventListener('submit', (e) => { e.preventDefault(); computeProfile(); });
  for (const id of ['#dip', '#dwell', '#rate']) $(id).addEventListener('input', later);
  $('#dip').addEventListener('input', () => ($('#a-dip').value = $('#dip').value));
  $('#use-location').addEventListener('click', useLocation);
  $('#opt-on').addEventListener('change', computeOptimize);
  const laterOpt = debounce(computeOptimize, 300);
  for (const id of ['#opt-s', '#opt-r']) {
    $(id).addEventListener('input', () => {
      $('#opt-label').textContent = `${$('#opt-s').value || 'S'} stations × ${$('#opt-r').value || 'R'} rolls`;
      if ($('#opt-on').checked) laterOpt();
    });
  }
  // CSV text of each list: [rows, csv] or null while there is none
  const lists = {
    dual: () => lastProfile && [lastProfile.profiles.dual.length, stationsCsv(lastProfile.profiles.dual), lastProfile.dip_deg],
    common: () => lastProfile && [lastProfile.profiles.common.length, stationsCsv(lastProfile.profiles.common), lastProfile.dip_deg],
    optimized: () => lastOpt && [lastOpt.c.optimized.orientations.length, optimizedCsv(lastOpt.c.optimized.orientations), lastOpt.c.dip_deg],
  };
  for (const [kind, get] of Object.entries(lists)) {
    const name = (dip) => `drillcal-${kind}${kind === 'optimized' ? `-${lastOpt.options.stations}x${lastOpt.options.rolls}` : ''}-dip${dip.toFixed(2)}.csv`;
    $(`[data-download="${kind}"]`).addEventListener('click', () => {
      const l = get();
      if (l) download(name(l[2]), l[1]);
    });
    $(`[data-copy="${kind}"]`).addEventListener('click', async () => {
      const l = get();
      if (!l) return;
      try {
        await copyText(l[1]);
        $('#copy-status').textContent = `Copied the ${kind} list (${l[0]} rows, CSV) to the clipboard.`;
      } catch (err) {
        $('#copy-status').textContent = `Copy failed: ${err.message}`;
      }
    });
  }
}

// ── Accuracy view ─────────────────────────────────────────────────────────────
let accDirty = true; // the inputs changed since the last prediction
let lastAcc = null; // { c: accuracy() result, ms, options }
let accReq = 0;
const ratioSweeps = new Map(); // noise key → { result, ms } (or { promise } while running)
let mcTask = null;
let lastMc = null; // { r: monteCarloSummary() result, ms, dipDeg, options, key }

function accInputs() {
  const num = (id) => ($(id).value.trim() === '' ? NaN : Number($(id).value));
  return { dip: $('#dip').value, options: { noise_g: num('#noise-g'), noise_h: num('#noise-h') } };
}

async function computeAccuracy() {
  if (!core) return;
  accDirty = false;
  const { dip, options } = accInputs();
  const req = ++accReq;
  try {
    const { result, ms } = await runTask('accuracy', { dip, options });
    if (req !== accReq) return;
    lastAcc = { c: result, ms, options };
    showAlert($('#acc-error'), '');
    $('#acc-results').hidden = false;
    $('#acc-results').classList.remove('stale');
    renderAccuracy();
    drawRatio(options);
  } catch (err) {
    if (req !== accReq || err.cancelled) return;
    const keep = lastAcc ? ` The results below are still for δ = ${deg(lastAcc.c.dip_deg, 2)}, σ_g = ${plain(lastAcc.options.noise_g)}, σ_h = ${plain(lastAcc.options.noise_h)}.` : '';
    showAlert($('#acc-error'), `${err.message}.${keep}`.replace(/\.\./, '.'));
    $('#acc-results').classList.toggle('stale', !!lastAcc);
  }
}

const ratioCell = (v, col) => `<td data-col="${col}" class="ratio${v > 1 ? ' up' : ''}">${fixed(v, 3)}</td>`;

function renderAccuracy() {
  const { c, ms, options } = lastAcc;
  $('#acc-dip').textContent = deg(c.dip_deg, 2);
  const [nd, nc] = [c.dual.orientations, c.common_equal_dwell.orientations];
  $('#acc-meta').textContent = `σ_g = ${plain(options.noise_g)}, σ_h = ${plain(options.noise_h)}; computed in ${seconds(ms)}`;
  $('#fair-dwell').innerHTML = `The same time per orientation: the common profile (${c.pairing} pairing) takes ${nc} readings, the dual ${nd}, so its σ is larger — about √(${nd}/${nc}) when the dilution is small.`;
  $('#fair-time').innerHTML = `The same total dwell: the common profile dwells ${plain(nd / nc)}× longer per orientation, so its reading noise is σ·√(${nc}/${nd}). Table moves are not counted.`;
  const rows = [];
  c.parameters.forEach((name, k) => {
    if (k === 0) rows.push('<tr class="sub"><th colspan="11" scope="colgroup">sensor frame M, b (field units)</th></tr>');
    if (k === 9) rows.push('<tr class="sub"><th colspan="11" scope="colgroup">alignment angles (degrees)</th></tr>');
    const cells = ['g', 'h'].map((s) => {
      const std = `std_${s}`;
      const f = (v) => (k >= 9 ? sig(v, 3) + '°' : sig(v, 3)); // φ θ ψ in degrees
      return `<td data-col="${s}-dual" class="sep">${f(c.dual[std][k])}</td><td data-col="${s}-dwell">${f(c.common_equal_dwell[std][k])}</td><td data-col="${s}-time">${f(c.common_equal_time[std][k])}</td>` +
        ratioCell(c.ratio_equal_dwell[s][k], `${s}-ratio-dwell`) + ratioCell(c.ratio_equal_time[s][k], `${s}-ratio-time`);
    }).join('');
    rows.push(`<tr data-param="${esc(name)}"><th scope="row">${paramHtml(name)}</th>${cells}</tr>`);
  });
  $('#pred-table tbody').innerHTML = rows.join('');

  const d3 = (v) => (v == null || !Number.isFinite(v) ? '—' : sig(v, 3) + '°');
  const trio = (a, cls = '') => a.map((v, i) => `<td${i === 0 ? ' class="sep"' : ''}${cls}>${d3(v)}</td>`).join('');
  $('#survey-table tbody').innerHTML = c.attitudes.map((a, i) => `<tr data-attitude="${i}">
    <td>${deg(a.inclination_deg, 0)}</td><td>${deg(a.azimuth_deg, 0)}</td><td>${deg(a.toolface_deg, 0)}</td>
    ${trio(c.dual.survey_std_deg[i])}${trio(c.common_equal_dwell.survey_std_deg[i])}${trio(c.common_equal_time.survey_std_deg[i])}</tr>`).join('');
  const ratios = (r) => r.map((v, i) => `<td${i === 0 ? ' class="sep"' : ''}>${fixed(v, 3)}</td>`).join('');
  $('#survey-table tfoot').innerHTML =
    `<tr><th scope="row" colspan="3">RMS over the attitudes</th>${trio(c.dual.survey_rms_deg)}${trio(c.common_equal_dwell.survey_rms_deg)}${trio(c.common_equal_time.survey_rms_deg)}</tr>` +
    `<tr data-row="survey-ratio"><th scope="row" colspan="3">Ratio common / dual (RMS)</th><td class="sep" colspan="3"></td>${ratios(c.ratio_equal_dwell.survey)}${ratios(c.ratio_equal_time.survey)}</tr>`;
  $('#acc-print-title').textContent = `drillcal accuracy — δ = ${deg(c.dip_deg, 2)}, σ_g = ${plain(options.noise_g)}, σ_h = ${plain(options.noise_h)}`;
  $('#mc-results').classList.toggle('stale', !!lastMc && lastMc.key !== accKey(lastAcc));
}
const accKey = (a) => `${a.c.dip_deg}/${a.options.noise_g}/${a.options.noise_h}`;

function drawRatio(options) {
  const key = `${options.noise_g}/${options.noise_h}`;
  const have = ratioSweeps.get(key);
  if (have?.result) return drawRatioChart(have);
  if (have?.promise) return; // running: it draws when done
  emptyChart('chart-ratio', 'Computing the ratio at 37 dips…');
  const promise = runTask('accuracySweep', { n: 37, options });
  ratioSweeps.set(key, { promise });
  promise.then((r) => {
    ratioSweeps.set(key, r);
    if (lastAcc && `${lastAcc.options.noise_g}/${lastAcc.options.noise_h}` === key) drawRatioChart(r);
  }, (err) => {
    ratioSweeps.delete(key);
    emptyChart('chart-ratio', `Cannot compute the sweep: ${err.message}`);
  });
}

function drawRatioChart({ result: w }) {
  const value = (u, v) => (v == null ? '—' : fixed(v, 3));
  const dip = lastAcc.c.dip_deg;
  drawChart('chart-ratio', {
    series: [
      { label: 'accelerometer, worst sensor-frame σ', stroke: COLORS[0], width: 2.5, value },
      { label: 'magnetometer, worst sensor-frame σ', stroke: COLORS[1], width: 2.5, value },
      { label: 'azimuth', stroke: COLORS[2], width: 2, dash: [7, 4], value },
      { label: 'inclination', stroke: '#8a5ac2', width: 1.5, dash: [2, 3], value },
    ],
    // NaN (azimuth at a magnetic pole) is a gap for uPlot
    data: [w.dip_deg, ...[w.g_worst_ratio, w.h_worst_ratio, w.azimuth_ratio, w.inclination_ratio].map((v) => v.map((x) => (Number.isFinite(x) ? x : null)))], height: 260,
    marks: { vlines: [{ x: dip, color: '#222', width: 1.5, dash: [5, 3], label: `δ = ${deg(dip, 2)}` }], hlines: [{ y: 1, color: '#888', width: 1 }] },
    x: { label: 'dip δ (°)', name: 'δ', range: [-90, 90], incrs: [15, 30, 45], fmt: (v) => `${v}°` },
    y: { label: 'common σ / dual σ', range: (u, lo, hi) => [Math.min(0.8, Math.floor(lo * 10) / 10), Math.max(1.2, Math.ceil(hi * 10) / 10)], fmt: (v) => (+v).toFixed(1) },
  });
}

function runMonteCarlo() {
  const { dip, options } = accInputs();
  const raw = $('#mc-runs').value.trim();
  const runs = raw === '' ? NaN : Number(raw);
  showAlert($('#mc-error'), '');
  if (!(Number.isInteger(runs) && runs >= 1)) return showAlert($('#mc-error'), `Runs: must be a whole number ≥ 1, got "${raw}".`);
  let dipDeg;
  try {
    dipDeg = core.wasm.parseDip(dip);
  } catch (err) {
    return showAlert($('#mc-error'), `${err.message}.`.replace(/\.\./, '.'));
  }
  mcTask?.cancel();
  const bar = $('#mc-progress-bar');
  const label = $('#mc-progress-label');
  $('#mc-progress').hidden = false;
  $('#mc-run').disabled = true;
  bar.value = 0;
  label.textContent = `0 of ${runs} runs…`;
  const task = runTask('monteCarlo', { dip, options, runs, chunk: 25 }, (f) => {
    bar.value = f;
    label.textContent = `${Math.round(f * runs)} of ${runs} runs…`;
  });
  mcTask = task;
  task.then(({ result, ms }) => {
    if (mcTask !== task) return;
    lastMc = { r: result, ms, dipDeg, options, key: `${dipDeg}/${options.noise_g}/${options.noise_h}` };
    renderMonteCarlo();
  }, (err) => {
    if (mcTask !== task) return;
    showAlert($('#mc-error'), err.cancelled ? 'Cancelled.' : `${err.message}.`.replace(/\.\./, '.'));
  }).finally(() => {
    if (mcTask !== task) return;
    mcTask = null;
    $('#mc-progress').hidden = true;
    $('#mc-run').disabled = false;
  });
}

function renderMonteCarlo() {
  const { r, ms, dipDeg, options } = lastMc;
  const names = lastAcc?.c.parameters ?? [];
  const attitudes = lastAcc?.c.attitudes ?? [];
  $('#mc-empty').hidden = true;
  $('#mc-results').hidden = false;
  $('#mc-results').classList.toggle('stale', !!lastAcc && lastMc.key !== accKey(lastAcc));
  $('#mc-summary').innerHTML = `<strong id="mc-runs-done">${r.runs}</strong> runs at δ = ${deg(dipDeg, 2)}, σ_g = ${plain(options.noise_g)}, σ_h = ${plain(options.noise_h)} in ${seconds(ms)}. ` +
    `Worst |observed / predicted − 1| over the 48 parameter values: <strong id="mc-worst">${pct(100 * r.worst_relative_deviation)}</strong> ` +
    `<span class="hint">(sampling scatter of one ratio ≈ 1/√(2N) = ${pct(100 / Math.sqrt(2 * r.runs))})</span>`;
  const ratio = (o, p) => {
    const q = o / p;
    const off = Math.abs(q - 1) > 0.1;
    return { q, off, html: off ? `<span class="off" title="more than 10 % from the prediction">${fixed(q, 2)} ≠</span>` : fixed(q, 2) };
  };
  const rows = [];
  for (const [s, sensor] of [[0, 'accelerometer'], [1, 'magnetometer']]) {
    rows.push(`<tr class="sub"><th colspan="7" scope="colgroup">${sensor}</th></tr>`);
    names.forEach((name, k) => {
      const f = (v) => (k >= 9 ? sig(v, 3) + '°' : sig(v, 3));
      const cells = [0, 1].map((p) => {
        const o = r.observed_rms[p][s][k], w = r.predicted_std[p][s][k];
        const q = ratio(o, w);
        return `<td class="sep">${f(o)}</td><td>${f(w)}</td><td data-col="ratio-${p ? 'common' : 'dual'}"${q.off ? ' class="off-cell"' : ''}>${q.html}</td>`;
      }).join('');
      rows.push(`<tr data-param="${esc(name)}" data-sensor="${sensor}"><th scope="row">${paramHtml(name)}</th>${cells}</tr>`);
    });
  }
  $('#mc-table tbody').innerHTML = rows.join('');
  $('#mc-survey-table tbody').innerHTML = attitudes.map((a, i) => {
    const cells = [0, 1].map((p) => [0, 1, 2].map((j) => {
      const o = r.survey_observed_rms_deg[p][i][j], w = r.survey_predicted_std_deg[p][i][j];
      const q = ratio(o, w);
      return `<td${j === 0 ? ' class="sep"' : ''}${q.off ? ' class="off-cell"' : ''}>${sig(o, 3)}° <small>(${q.html})</small></td>`;
    }).join('')).join('');
    return `<tr><th scope="row">${fixed(a.inclination_deg, 0)}° / ${fixed(a.azimuth_deg, 0)}° / ${fixed(a.toolface_deg, 0)}°</th>${cells}</tr>`;
  }).join('');
}

function setupAccuracy() {
  const later = debounce(() => (accDirty = true) && isShown('accuracy') && computeAccuracy(), 300);
  $('#accuracy-form').addEventListener('submit', (e) => {
    e.preventDefault();
    computeAccuracy();
  });
  $('#a-dip').addEventListener('input', () => {
    $('#dip').value = $('#a-dip').value;
    $('#dip').dispatchEvent(new Event('input')); // the Profile view follows (debounced)
    later();
  });
  for (const id of ['#noise-g', '#noise-h']) $(id).addEventListener('input', later);
  $('#mc-run').addEventListener('click', runMonteCarlo);
  $('#mc-cancel').addEventListener('click', () => mcTask?.cancel());
}
const isShown = (name) => !document.getElementById(`view-${name}`).hidden;

// ── tabs ──────────────────────────────────────────────────────────────────────
function selectTab(name, focus = false) {
  for (const tab of $$('[role="tab"]')) {
    const on = tab.id === `tab-${name}`;
    tab.setAttribute('aria-selected', String(on));
    tab.tabIndex = on ? 0 : -1;
    document.getElementById(tab.getAttribute('aria-controls')).hidden = !on;
    if (on && focus) tab.focus();
  }
  if (location.hash !== `#${name}`) history.replaceState(null, '', `#${name}`);
  if (name === 'accuracy' && accDirty) computeAccuracy();
}
function setupTabs() {
  const names = $$('[role="tab"]').map((t) => t.id.slice(4));
  for (const tab of $$('[role="tab"]')) {
    tab.addEventListener('click', () => selectTab(tab.id.slice(4)));
    tab.addEventListener('keydown', (e) => {
      const i = names.indexOf(tab.id.slice(4));
      const next = { ArrowRight: i + 1, ArrowLeft: i - 1, Home: 0, End: names.length - 1 }[e.key];
      if (next === undefined) return;
      e.preventDefault();
      selectTab(names[(next + names.length) % names.length], true);
    });
  }
  const fromHash = () => selectTab(names.includes(location.hash.slice(1)) ? location.hash.slice(1) : 'profile');
  window.addEventListener('hashchange', fromHash);
  fromHash();
}

// ── Calibrate view ────────────────────────────────────────────────────────────
const EXAMPLE = { dip: '73', profile: 'common', seed: 1, noise_g: 0.001, noise_h: 0.001 };
const STAGES = ['reading', 'calibrating', 'drawing'];
let worker = null;
let job = null; // { id, source, t0 }
let jobSeq = 0;
let lastSource = null;
let lastReport = null;

function getWorker() {
  if (worker) return worker;
  worker = new Worker(core.workerUrl, { type: core.workerType });
  worker.onmessage = (e) => onWorkerMessage(e.data);
  worker.onerror = (e) => {
    e.preventDefault();
    failJob(`The calibration worker failed${e.message ? `: ${e.message}` : ' to start'}.`);
    resetWorker();
  };
  if (core.wasmBytes) worker.postMessage({ type: 'init', wasm: core.wasmBytes });
  return worker;
}
function resetWorker() {
  worker?.terminate();
  worker = null;
}

function calibOptions() {
  const text = (id) => $(id).value.trim() || undefined;
  const num = (id) => ($(id).value.trim() === '' ? 1 : Number($(id).value));
  return { dip: text('#c-dip'), g: num('#c-g'), h: num('#c-h'), g_axes: text('#c-g-axes'), h_axes: text('#c-h-axes'), corrected_csv: true };
}

function setProgress(stage, fraction) {
  $('#progress').hidden = false;
  const k = STAGES.indexOf(stage);
  $$('#progress [data-stage]').forEach((li, i) => {
    li.classList.toggle('done', i < k);
    li.classList.toggle('active', i === k);
  });
  const bar = $('#progress-bar');
  const name = job?.source.name ?? '';
  if (stage === 'reading') {
    bar.value = 0.4 * (fraction ?? 0);
    $('#progress-label').textContent = `Reading ${name}… ${Math.round(100 * (fraction ?? 0))}${NB}%`;
  } else if (stage === 'calibrating') {
    bar.removeAttribute('value'); // indeterminate: one call into the core
    $('#progress-label').textContent = job?.source.kind === 'example' ? 'Simulating and calibrating…' : 'Parsing + calibrating…';
  } else {
    bar.value = 0.9;
    $('#progress-label').textContent = 'Drawing…';
  }
}

function runCalibration(source) {
  if (job) resetWorker(); // a newer request replaces a running one
  job = { id: ++jobSeq, source, t0: performance.now() };
  lastSource = source;
  showAlert($('#calib-error'), '');
  setProgress('reading', 0);
  const msg = { id: job.id, options: calibOptions() };
  if (source.kind === 'example') Object.assign(msg, { type: 'example', simulate: EXAMPLE });
  else Object.assign(msg, { type: 'calibrate', file: source.file, text: source.text });
  try {
    getWorker().postMessage(msg);
  } catch (err) {
    failJob(err.message);
  }
}

function failJob(message) {
  job = null;
  $('#progress').hidden = true;
  const keep = lastReport ? ' The results below are from the previous run.' : '';
  showAlert($('#calib-error'), message + keep);
  $('#recalibrate').disabled = !lastSource;
}

async function onWorkerMessage(msg) {
  if (!job || msg.id !== job.id) return; // a cancelled or replaced job
  if (msg.type === 'progress') return setProgress(msg.stage, msg.fraction);
  if (msg.type === 'error') {
    if (msg.fatal) resetWorker();
    return failJob(msg.message);
  }
  if (msg.type === 'result') {
    const { source, t0 } = job;
    if (msg.csv) source.exampleCsv = msg.csv;
    setProgress('drawing');
    await new Promise((r) => requestAnimationFrame(() => setTimeout(r, 0)));
    try {
      renderReport(msg.report, source, performance.now() - t0);
    } catch (err) {
      return failJob(`Cannot show the report: ${err.message}`);
    }
    job = null;
    $('#progress').hidden = true;
    $('#recalibrate').disabled = false;
  }
}

const SENSORS = [['accelerometer', 'g'], ['magnetometer', 'h']];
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

function renderReport(r, source, ms) {
  lastReport = r;
  $('#calib-results').hidden = false;
  const steps = (r.steps_run ?? []).map((s) => `<span class="badge">${esc(s)}</span>`).join(' ');
  const exampleLink = source.exampleCsv ? ' <button type="button" class="linkish" id="download-example">download the example input</button>' : '';
  $('#calib-source').innerHTML = `<strong>${esc(source.name)}</strong> — ${r.rows} rows${r.has_angles ? ' with table angles' : ', no table angles'}; steps run ${steps || '<span class="muted">none</span>'}; dip used ${deg(r.dip_used_deg, 2)}; ${(ms / 1000).toFixed(2)}${NB}s.${exampleLink}`;
  $('#download-example')?.addEventListener('click', () => download('drillcal-example.csv', source.exampleCsv));
  $('#download-corrected').disabled = typeof r.corrected_csv !== 'string';

  const warnings = r.warnings ?? [];
  const flags = warnings.some((w) => /--[gh]-axes/.test(w)) ? '<p class="small">--g-axes and --h-axes are the Accelerometer axes and Magnetometer axes fields above.</p>' : '';
  $('#calib-warnings').innerHTML = warnings.length ? `<strong>⚠ ${warnings.length === 1 ? 'Warning' : `${warnings.length} warnings`}</strong><ul>${warnings.map((w) => `<li>${esc(w)}</li>`).join('')}</ul>${flags}` : '';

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
  $('#matrices').innerHTML = SENSORS.map(([s]) => r[s]?.matrix ? `<p>${s}</p><table class="data matrix">${r[s].matrix.map((rw) => `<tr>${rw.map((v) => `<td>${sig(v, 6)}</td>`).join('')}</tr>`).join('')}</table>` : '').join('');

  drawQuality(r);
}

function drawQuality(r) {
  const rows = r.quality?.rows ?? [];
  const dots = (size) => ({ show: rows.length <= 2000, size }); // per-point markers cost too much on big files
  const lines = rows.map((w, i) => w.line ?? i + 1);
  const col = (k) => rows.map((w) => w[k] ?? null);
  const has = (k) => rows.some((w) => w[k] != null);
  const xRow = { label: 'CSV line', name: 'line', incrs: [1, 2, 5, 10, 20, 50, 100, 200, 500, 1e3, 2e3, 5e3, 1e4, 2e4, 5e4, 1e5, 2e5, 5e5, 1e6], fmt: (v) => `${v}` };
  const val = (d) => (u, v) => (v == null ? '—' : sig(v, d));

  // field modulus error, raw vs corrected, on one linear scale (hide "before" in the legend to zoom)
  const s = [], d = [lines];
  const rms = (v) => Math.sqrt(v.reduce((a, x) => a + x * x, 0) / Math.max(1, v.length));
  const add = (k, label, color, width, dash) => {
    if (!has(k)) return;
    const v = col(k);
    s.push({ label: `${label} (RMS ${sig(rms(v.filter((x) => x != null)), 2)})`, stroke: color, width, dash, points: dots(4), value: val(3) });
    d.push(v);
  };
  add('g_modulus_error_raw', 'g before', '#8fb5da', 1.2, [4, 3]);
  add('g_modulus_error', 'g after', COLORS[0], 2.2);
  add('h_modulus_error_raw', 'h before', '#efb27f', 1.2, [4, 3]);
  add('h_modulus_error', 'h after', COLORS[1], 2.2);
  if (s.length && rows.length) {
    drawChart('chart-modulus', {
      series: s, data: d, marks: { hlines: [{ y: 0, color: '#888' }] },
      x: xRow, y: { label: '|field| − modulus (file units)', fmt: (v) => sig(v, 2) },
    });
  } else emptyChart('chart-modulus', 'No modulus errors in the report.');

  // roll tests: inclination minus each group's mean, per shot of the group
  const byLine = new Map(rows.map((w, i) => [lines[i], w]));
  const groups = r.quality?.roll_groups ?? [];
  if (groups.length) {
    const n = Math.max(...groups.map((g) => g.lines.length));
    const rs = [], rd = [Array.from({ length: n }, (_, i) => i + 1)];
    groups.forEach((g, gi) => {
      const color = [COLORS[0], COLORS[1], COLORS[2], '#8a5ac2', '#d08a1e', '#3a9ca6'][gi % 6];
      for (const [k, sensor, spread, dash] of [['inclination_deg', 'G', g.g_inclination_spread_deg, undefined], ['inclination_h_deg', 'H', g.h_inclination_spread_deg, [6, 4]]]) {
        const v = g.lines.map((l) => byLine.get(l)?.[k] ?? null);
        const ok = v.filter((x) => x != null);
        if (!ok.length) continue;
        const mean = ok.reduce((a, b) => a + b, 0) / ok.length;
        rs.push({ label: `${g.label} ${sensor} (spread ${deg(spread, 2)})`, stroke: color, width: 2, dash, points: dots(5), value: (u, x) => (x == null ? '—' : deg(x, 3)) });
        rd.push(Array.from({ length: n }, (_, i) => (v[i] == null ? null : v[i] - mean)));
      }
    });
    if (rs.length) {
      drawChart('chart-roll', {
        series: rs, data: rd, marks: { hlines: [{ y: 0, color: '#888' }] },
        x: { label: 'shot in the roll group', name: 'shot', incrs: [1, 2, 5, 10], fmt: (v) => `${v}` },
        y: { label: 'inclination − mean (°)', fmt: (v) => sig(v, 2) },
      });
    } else emptyChart('chart-roll', 'The roll groups have no inclinations.');
  } else emptyChart('chart-roll', 'No roll groups in this file (a group column marks roll tests).');

  if (has('dip_deg')) {
    const hl = [];
    if (r.quality.dip_mean_deg != null) hl.push({ y: r.quality.dip_mean_deg, color: COLORS[2], dash: [6, 4], width: 1.5 });
    if (r.dip_used_deg != null) hl.push({ y: r.dip_used_deg, color: '#555', width: 1 });
    drawChart('chart-dip', {
      series: [{ label: 'dip per row', stroke: COLORS[2], width: 2, points: dots(5), value: (u, v) => (v == null ? '—' : deg(v, 3)) }],
      data: [lines, col('dip_deg')], marks: { hlines: hl },
      x: xRow, y: { label: 'dip (°)', fmt: (v) => sig(v, 3) },
    });
    $('#chart-dip').insertAdjacentHTML('beforeend', `<p class="chart-note"><span class="key-line dashed"></span>mean ${deg(r.quality.dip_mean_deg, 2)} <span class="key-line"></span>used ${deg(r.dip_used_deg, 2)}</p>`);
    const [mean, used] = $$('#chart-dip .key-line');
    mean.style.borderColor = COLORS[2]; // CSSOM, not a style attribute: the CSP allows no inline styles
    used.style.borderColor = '#555';
  } else emptyChart('chart-dip', 'The dip needs both sensors in the file.');
}

function setupCalibrate() {
  const input = $('#file');
  input.addEventListener('change', () => {
    const file = input.files[0];
    if (file) runCalibration({ kind: 'file', file, name: file.name });
    input.value = ''; // choosing the same file again still triggers a run
  });
  const drop = $('#drop');
  drop.addEventListener('dragover', (e) => { e.preventDefault(); drop.classList.add('over'); });
  drop.addEventListener('dragleave', () => drop.classList.remove('over'));
  drop.addEventListener('drop', (e) => {
    e.preventDefault();
    drop.classList.remove('over');
    const file = e.dataTransfer.files[0];
    if (file) runCalibration({ kind: 'file', file, name: file.name });
  });
  // a file dropped elsewhere must not navigate away (and lose the inputs)
  window.addEventListener('dragover', (e) => e.preventDefault());
  window.addEventListener('drop', (e) => e.preventDefault());
  $('#load-example').addEventListener('click', () => runCalibration({ kind: 'example', name: 'example (simulated)' }));
  $('#recalibrate').addEventListener('click', () => lastSource && runCalibration(lastSource));
  $('#cancel').addEventListener('click', () => {
    resetWorker();
    job = null;
    $('#progress').hidden = true;
    showAlert($('#calib-error'), 'Cancelled.');
  });
  $('#download-json').addEventListener('click', () => {
    if (!lastReport) return;
    const { corrected_csv, ...report } = lastReport;
    download(`${baseName()}-calibration.json`, JSON.stringify(report, null, 2) + '\n', 'application/json');
  });
  $('#download-corrected').addEventListener('click', () => lastReport?.corrected_csv && download(`${baseName()}-corrected.csv`, lastReport.corrected_csv));
}
const baseName = () => (lastSource?.kind === 'file' ? lastSource.name.replace(/\.[^.]*$/, '') : 'drillcal-example');

// ── start ─────────────────────────────────────────────────────────────────────
// Offline after the first visit (sw.js precaches the page); not for file:// or the single file.
function registerServiceWorker() {
  if (!('serviceWorker' in navigator) || location.protocol === 'file:' || document.getElementById('drillcal-wasm')) return;
  navigator.serviceWorker.register('sw.js').catch((err) => console.warn(`drillcal: no offline copy: ${err.message}`));
}

async function start() {
  setupTabs();
  setupProfile();
  setupCalibrate();
  setupAccuracy();
  try {
    core = await loadCore();
    sweep = core.wasm.dilutionSweep(181);
  } catch (err) {
    showAlert($('#profile-error'), `Cannot start the calculation core: ${err.message}`);
    return;
  }
  computeProfile();
  if (isShown('accuracy')) computeAccuracy();
  registerServiceWorker();
  try {
    const lim = core.wasm.limits?.();
    if (lim) $('#drop .hint').append(` — up to ${Math.round(lim.max_bytes / 1048576)} MiB, ${lim.max_rows.toLocaleString('en-US')} rows`);
  } catch { /* the limits are only a hint */ }
  document.documentElement.dataset.ready = 'true';
}
start();

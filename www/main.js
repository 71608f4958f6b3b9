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
}

function renderProfile(p) {
  const paired = p.parameters.some((q) => q.alpha_m_paired_deg != null || q.dilution_paired_pct != null);
  $('#dip-shown').textContent = deg(p.dip_deg, 2);
  for (const g of GROUPS) {
    const dd = $(`#max-${g}`);
    dd.textContent = pct(p.dilution_pct_max[g]);
    if (p.dilution_paired_pct_max?.[g] != null) {
      dd.insertAdjacentHTML('beforeend', `<small>paired ${esc(pct(p.dilution_paired_pct_max[g]))}</small>`);
    }
  }
  const info = $('#pairing-info');
  info.hidden = !p.pairing;
  if (p.pairing) info.textContent = `Common profile uses ${p.pairing} pairing.`;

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
    $('#dip').value = f.dip_deg.toFixed(2);
    const dec = `${fixed(Math.abs(f.declination_deg), 2)}° ${f.declination_deg < 0 ? 'W' : 'E'}`;
    info.innerHTML = `<strong>${esc(f.model)}</strong> (valid ${esc(f.valid_from)} to ${esc(f.valid_to)}): dip ${deg(f.dip_deg, 2)} ± ${fixed(f.dip_uncertainty_deg, 2)}°, total field ${Math.round(f.total_field_nt).toLocaleString('en-US').replace(/,/g, '\u2009')}${NB}nT, horizontal ${Math.round(f.horizontal_field_nt).toLocaleString('en-US').replace(/,/g, '\u2009')}${NB}nT, declination ${dec}` +
      (f.warning ? `<br><span class="warn-text">⚠ ${esc(f.warning)}</span>` : '');
    computeProfile();
  } catch (err) {
    showAlert($('#profile-error'), `Location: ${err.message}`);
  }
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
  $('#use-location').addEventListener('click', useLocation);
  for (const kind of ['dual', 'common']) {
    const name = () => `drillcal-${kind}-dip${lastProfile.dip_deg.toFixed(2)}.csv`;
    $(`[data-download="${kind}"]`).addEventListener('click', () => lastProfile && download(name(), stationsCsv(lastProfile.profiles[kind])));
    $(`[data-copy="${kind}"]`).addEventListener('click', async () => {
      if (!lastProfile) return;
      try {
        await copyText(stationsCsv(lastProfile.profiles[kind]));
        $('#copy-status').textContent = `Copied the ${kind} list (${lastProfile.profiles[kind].length} rows, CSV) to the clipboard.`;
      } catch (err) {
        $('#copy-status').textContent = `Copy failed: ${err.message}`;
      }
    });
  }
}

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
  const fromHash = () => selectTab(location.hash === '#calibrate' ? 'calibrate' : 'profile');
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
    $('#chart-dip').insertAdjacentHTML('beforeend', `<p class="chart-note"><span class="key-line dashed" style="border-color:${COLORS[2]}"></span>mean ${deg(r.quality.dip_mean_deg, 2)} <span class="key-line" style="border-color:#555"></span>used ${deg(r.dip_used_deg, 2)}</p>`);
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
async function start() {
  setupTabs();
  setupProfile();
  setupCalibrate();
  try {
    core = await loadCore();
    sweep = core.wasm.dilutionSweep(181);
  } catch (err) {
    showAlert($('#profile-error'), `Cannot start the calculation core: ${err.message}`);
    return;
  }
  computeProfile();
  try {
    const lim = core.wasm.limits?.();
    if (lim) $('#drop .hint').append(` — up to ${Math.round(lim.max_bytes / 1048576)} MiB, ${lim.max_rows.toLocaleString('en-US')} rows`);
  } catch { /* the limits are only a hint */ }
  document.documentElement.dataset.ready = 'true';
}
start();

// Charts: the vendored uPlot (a global from vendor/uPlot.iife.min.js), one per element id,
// resized with its box, with marks (lines, peaks) drawn over the series.

export const COLORS = ['#0072b2', '#d55e00', '#009e73']; // Okabe–Ito: distinct for colour-blind readers too
export const GROUP_COLORS = { scale: '#1f6fb4', misalignment: '#c8423b', bias: '#2a8a4a', alignment: '#8a5ac2' };

const charts = new Map(); // element id → its uPlot, so a redraw replaces it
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

// marks: { vlines:[{x,color,dash,label}], hlines:[{y,color,dash,label}], points:[{x,y,color,shape}],
//   errorBars:[{series, lo, hi, color}] (at every x where data[series] has a value, a bar from data[lo] to data[hi]) }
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
      if (l.label) {
        ctx.fillStyle = l.color;
        ctx.textAlign = 'right';
        const above = y - 16 * px > bbox.top; // under the line only where the top would clip it
        ctx.fillText(l.label, bbox.left + bbox.width - 4 * px, y + (above ? -4 : 13) * px);
      }
    }
    ctx.setLineDash([]);
    for (const b of marks.errorBars ?? []) {
      const [xs, ys, lo, hi] = [u.data[0], u.data[b.series], u.data[b.lo], u.data[b.hi]];
      ctx.strokeStyle = b.color;
      ctx.lineWidth = 1.5 * px;
      const cap = 4 * px;
      ctx.beginPath();
      for (let i = 0; i < xs.length; i++) {
        if (ys[i] == null || lo[i] == null || hi[i] == null || xs[i] < x0 || xs[i] > x1) continue;
        const x = u.valToPos(xs[i], 'x', true), y0 = u.valToPos(lo[i], 'y', true), y1 = u.valToPos(hi[i], 'y', true);
        ctx.moveTo(x, y0); ctx.lineTo(x, y1);
        ctx.moveTo(x - cap, y0); ctx.lineTo(x + cap, y0);
        ctx.moveTo(x - cap, y1); ctx.lineTo(x + cap, y1);
      }
      ctx.stroke();
    }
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

/**
 * Draws (or redraws) the chart in element `id`; x / y: { label, name, range, incrs, fmt, scale, size };
 * bands: uPlot's ([{series: [upper, lower], fill}]); legend: false hides it (the page gives a key).
 */
export function drawChart(id, { series, data, x, y, marks = {}, height = 240, bands, legend = true }) {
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
      { ...axis, label: y.label, size: y.size ?? 56, ...(y.incrs ? { incrs: y.incrs } : {}), values: (u, vals) => vals.map((v) => (y.fmt ? y.fmt(v) : v)) },
    ],
    series: [{ label: x.name ?? 'x', value: (u, v) => (v == null ? '—' : x.fmt ? x.fmt(v) : v) }, ...series],
    cursor: { drag: { x: false, y: false } },
    legend: { live: false, show: legend },
    ...(bands ? { bands } : {}),
    hooks: { draw: [markHook(marks)] },
  };
  const u = new uPlot(opts, data, el);
  charts.set(id, u);
  resizer.observe(el);
  return u;
}

/** The uPlot drawn in element `id` (its data and series: what the tests check). */
export const chartOf = (id) => charts.get(id);

/** Replaces the chart in element `id` by a one-line message. */
export function emptyChart(id, message) {
  charts.get(id)?.destroy();
  charts.delete(id);
  const p = Object.assign(document.createElement('p'), { className: 'empty', textContent: message });
  document.getElementById(id).replaceChildren(p);
}

// Items whose curves coincide (m_xx and m_yy, φ θ ψ, …) share one labelled series.
export function mergeEqual(items, arraysOf) {
  const same = (a, b) => a.length === b.length && a.every((v, i) => Math.abs(v - b[i]) < 1e-9);
  const merged = [];
  for (const it of items) {
    const twin = merged.find((m) => arraysOf(m.items[0]).every((a, k) => same(a, arraysOf(it)[k])));
    if (twin) twin.items.push(it);
    else merged.push({ items: [it] });
  }
  return merged;
}

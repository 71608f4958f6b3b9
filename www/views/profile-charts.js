// The Profile view's charts: each group's normalized sensitivity versus α_M (peaks and the
// common angle marked) and the worst dilution per group versus dip.
import { COLORS, drawChart, GROUP_COLORS, mergeEqual } from '../lib/chart.js';
import { deg, paramText, pct } from '../lib/format.js';

export const GROUPS = ['scale', 'misalignment', 'bias', 'alignment'];
const GROUP_NAMES = { scale: 'scale factors', misalignment: 'misalignments', bias: 'biases', alignment: 'alignment' };

/** One group's sensitivity curves of profile `p`. */
export function drawCurves(group, p) {
  const params = p.parameters.filter((q) => q.group === group);
  const curveOf = Object.fromEntries(p.curves.map((c) => [c.name, c]));
  const merged = mergeEqual(params, (q) => [curveOf[q.name].g_norm, curveOf[q.name].h_norm]);
  const series = [];
  const points = [];
  const vlines = [];
  const data = [curveOf[params[0].name].alpha_m_deg];
  for (const { items } of merged) {
    const q = items[0];
    const color = COLORS[params.indexOf(q) % COLORS.length];
    const label = items.map((x) => paramText(x.name)).join(' = ');
    const value = (_u, v) => (v == null ? '—' : v.toFixed(3));
    series.push({ label: `${label} G`, stroke: color, width: 2, value });
    series.push({ label: `${label} H`, stroke: color, width: 2, dash: [7, 4], value });
    data.push(curveOf[q.name].g_norm, curveOf[q.name].h_norm);
    // the marks repeat with the curve's period across the 0–360° axis
    const P = q.period_deg || 180;
    for (let k = -4; k <= 4; k++) {
      points.push({ x: q.alpha_m_g_deg + k * P, y: 1, color, shape: 'dot' });
      points.push({ x: q.alpha_m_h_deg + k * P, y: 1, color, shape: 'ring' });
      points.push({ x: q.alpha_m_common_deg + k * P, y: q.norm_worse_at_common, color, shape: 'diamond' });
      vlines.push({ x: q.alpha_m_common_deg + k * P, color: `${color}80`, width: 1, dash: [2, 3] });
    }
  }
  drawChart(`prof-chart-${group}`, {
    series,
    data,
    marks: { vlines, points },
    x: { label: 'middle angle α_M (°)', name: 'α_M', range: [0, 360], incrs: [15, 30, 45, 90], fmt: (v) => `${v}°` },
    y: { label: 'normalized sensitivity', range: [0, 1.08], incrs: [0.2, 0.5] },
  });
}

/** The worst dilution per group versus dip (`sweep`: dilutionSweep()), profile `p`'s dip marked. */
export function drawSweep(sweep, p) {
  const value = (_u, v) => (v == null ? '—' : pct(v));
  const series = [];
  const data = [sweep.dip_deg];
  for (const suffix of ['', '_cross']) {
    const present = GROUPS.filter((g) => Array.isArray(sweep[g + suffix]));
    for (const { items } of mergeEqual(present, (g) => [sweep[g + suffix]])) {
      const label = items.map((g) => GROUP_NAMES[g]).join(' = ') + (suffix ? ' (cross-axis pairing)' : ' (paper)');
      const dash = suffix ? [8, 4] : undefined;
      series.push({ label, stroke: GROUP_COLORS[items[0]], width: suffix ? 1.5 : 2.5, dash, value });
      data.push(sweep[items[0] + suffix]);
    }
  }
  const points = GROUPS.map((g) => ({ x: p.dip_deg, y: p.dilution_pct_max[g], color: GROUP_COLORS[g], shape: 'dot' }));
  drawChart('prof-chart-sweep', {
    series,
    data,
    height: 250,
    marks: {
      vlines: [{ x: p.dip_deg, color: '#222', width: 1.5, dash: [5, 3], label: `δ = ${deg(p.dip_deg, 2)}` }],
      points,
    },
    x: { label: 'dip δ (°)', name: 'δ', range: [-90, 90], incrs: [15, 30, 45], fmt: (v) => `${v}°` },
    y: { label: 'worst dilution (%)', range: (_u, _lo, hi) => [0, Math.max(5, Math.ceil(hi / 10) * 10)] },
  });
}

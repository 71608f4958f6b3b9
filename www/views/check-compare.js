// The Check view's comparison: every parameter's change since the previous calibration in
// its own standard error (compareCalibrations), flagged rows marked in colour and in words.
import { $ } from '../lib/dom.js';
import { esc, fixed, NB, paramHtml, sig } from '../lib/format.js';

const SENSOR = { accelerometer: 'Accelerometer', magnetometer: 'Magnetometer' };

// a parameter's name and unit: m dimensionless, biases in the triad's raw unit, angles in °
function describe(name, units) {
  const t = /^(.*)_t(\d+)$/.exec(name); // a temperature coefficient: per °C^k
  const base = (t ? t[1] : name).replace(/_deg$/, '');
  const unit = base.startsWith('b_')
    ? units
    : name.includes('_deg') || ['phi', 'theta', 'psi'].includes(base)
      ? '°'
      : '';
  const per = t ? `/°C${t[2] === '1' ? '' : `<sup>${esc(t[2])}</sup>`}` : '';
  return {
    html: `${paramHtml(base)}${t ? ` <span class="muted">T<sup>${esc(t[2])}</sup> coefficient</span>` : ''}`,
    unit: unit + per,
  };
}

const withUnit = (text, unit) =>
  text === '—' || !unit ? text : unit.startsWith('°') ? `${text}${unit}` : `${text}${NB}${unit}`;
const metaText = (m) => [m?.module, m?.date].filter(Boolean).map(esc).join(', ') || 'no module or date recorded';

/**
 * Fills the comparison section from `c` (compareCalibrations); `units` gives each sensor's
 * raw unit ({accelerometer: 'g', magnetometer: 'nT'}).
 */
export function renderComparison(c, units, names) {
  $('#chk-compare').hidden = false;
  $('#chk-compare-meta').textContent =
    `${names.previous} (${metaText(c.old_meta)}) → ${names.current} (${metaText(c.new_meta)})`;
  const summary = $('#chk-compare-summary');
  summary.className = `verdict ${c.flagged ? 'fail' : 'pass'}`;
  summary.textContent = `${c.flagged ? '⚑' : '✓'} ${c.compared} parameters compared, ${c.flagged} flagged (|z| > ${c.z_flag}); largest |z| ${fixed(c.max_abs_z, 2)}.`;
  $('#chk-compare-table tbody').innerHTML = c.parameters
    .map((p) => {
      const d = describe(p.name, units[p.sensor] ?? 'field units');
      const v = (x, n) => withUnit(x == null ? '—' : sig(x, n), d.unit);
      return `<tr class="${p.flagged ? 'flagged' : ''}" data-sensor="${esc(p.sensor)}" data-param="${esc(p.name)}">
      <td>${esc(SENSOR[p.sensor] ?? p.sensor)}</td><th scope="row">${d.html}</th>
      <td>${v(p.old, 6)}</td><td>${v(p.new, 6)}</td><td>${v(p.diff, 3)}</td><td>${v(p.se, 2)}</td>
      <td class="z">${p.z == null ? '—' : fixed(p.z, 2)}</td>
      <td class="flag">${p.flagged ? '⚑ flagged' : p.z == null ? 'no standard error' : 'no'}</td></tr>`;
    })
    .join('');
  $('#chk-compare-notes').innerHTML = (c.notes ?? []).map((n) => `<li>${esc(n)}</li>`).join('');
}

export function clearComparison() {
  $('#chk-compare').hidden = true;
  $('#chk-compare-table tbody').innerHTML = '';
}

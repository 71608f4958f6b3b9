// The calibration report's warnings: plain strings, or objects {code, message, sensor?,
// mapping?, lines?} whose axis-mapping suggestion gets an Apply button.
import { esc } from './format.js';

const FIELDS = { g: 'Accelerometer axes', h: 'Magnetometer axes' };
const sensorKey = (s) => (/^(g|acc)/i.test(s ?? '') ? 'g' : /^(h|mag)/i.test(s ?? '') ? 'h' : null);
const MAX_LINES = 8;

function item(w) {
  if (typeof w === 'string') return `<li>${esc(w)}</li>`;
  // the core's newer messages name their lines already: no second list
  const lines =
    Array.isArray(w.lines) && w.lines.length && !/\blines? \d/.test(w.message ?? '')
      ? ` <span class="muted small">(CSV ${w.lines.length === 1 ? 'line' : 'lines'} ${w.lines.slice(0, MAX_LINES).join(', ')}${w.lines.length > MAX_LINES ? ', …' : ''})</span>`
      : '';
  const s = sensorKey(w.sensor);
  const fix =
    s && w.mapping
      ? ` <span class="suggest">${/[.!?]$/.test(w.message ?? '') ? 'Set' : '— set'} ${FIELDS[s]} to <code>${esc(w.mapping)}</code>.</span> <button type="button" class="apply" data-apply="${s}" data-mapping="${esc(w.mapping)}">Apply</button>`
      : '';
  return `<li${w.code ? ` data-code="${esc(w.code)}"` : ''}>${esc(w.message ?? '')}${lines}${fix}</li>`;
}

/**
 * Shows `warnings` in `el` (nothing when there are none); Apply calls
 * onApply({ sensor: 'g' | 'h', mapping }).
 */
/**
 * @param {Element} el
 * @param {(import('./core.js').Warning | string)[]} [warnings]
 * @param {{onApply?: (fix: {sensor: string, mapping: string}) => void}} [how]
 */
export function renderWarnings(el, warnings = [], { onApply } = {}) {
  // string warnings name the CLI's flags: say which fields those are
  const flags = warnings.some((w) => typeof w === 'string' && /--[gh]-axes/.test(w))
    ? '<p class="small">--g-axes and --h-axes are the Accelerometer axes and Magnetometer axes fields above.</p>'
    : '';
  el.innerHTML = warnings.length
    ? `<strong>⚠ ${warnings.length === 1 ? 'Warning' : `${warnings.length} warnings`}</strong><ul>${warnings.map(item).join('')}</ul>${flags}`
    : '';
  for (const b of /** @type {NodeListOf<HTMLButtonElement>} */ (el.querySelectorAll('button[data-apply]'))) {
    b.addEventListener('click', () => onApply?.({ sensor: b.dataset.apply, mapping: b.dataset.mapping }));
  }
}

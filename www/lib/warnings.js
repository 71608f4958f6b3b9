// The core's warnings {code, message, sensor?, mapping?, lines?, …} as a list, and the Apply
// button of a suggested axis mapping (here and in the verdict's reasons). What is shown is
// decided by a warning's code and fields, never by its message's words.
import { esc } from './format.js';

/** The axes field of each triad (the core's `sensor` words): its key for onApply and its label. */
export const AXES_FIELDS = {
  accelerometer: { key: 'g', label: 'Accelerometer axes' },
  magnetometer: { key: 'h', label: 'Magnetometer axes' },
};
// the codes whose message lists their lines already (base/warning.rs's Display): no second list
const LISTS_ITS_LINES = new Set([
  'gross_errors_kept',
  'untestable',
  'exclusion_failed',
  'temperature_out_of_range',
  'preamble',
  'units_row',
  'repeated_header',
]);
const MAX_LINES = 8;

/** The Apply button of `mapping` for `sensor`'s axes field (its text `label`), or '' without one. */
export function applyButton(sensor, mapping, label = 'Apply') {
  const field = AXES_FIELDS[sensor];
  if (!field || !mapping) return '';
  return `<button type="button" class="apply" data-apply="${field.key}" data-mapping="${esc(mapping)}">${esc(label)}</button>`;
}

/** Apply buttons inside `el` call onApply({ sensor: 'g' | 'h', mapping }). */
export function wireApply(el, onApply) {
  for (const b of el.querySelectorAll('button[data-apply]')) {
    b.addEventListener('click', () => onApply?.({ sensor: b.dataset.apply, mapping: b.dataset.mapping }));
  }
}

function linesText(w) {
  if (!w.lines?.length || LISTS_ITS_LINES.has(w.code)) return '';
  const more = w.lines.length > MAX_LINES ? ', …' : '';
  const word = w.lines.length === 1 ? 'line' : 'lines';
  return ` <span class="muted small">(CSV ${word} ${w.lines.slice(0, MAX_LINES).join(', ')}${more})</span>`;
}

function item(w) {
  const button = applyButton(w.sensor, w.mapping);
  // no suggesting message ends in a full stop: the page's words follow as a clause
  const fix = button
    ? ` <span class="suggest">— set ${AXES_FIELDS[w.sensor].label} to <code>${esc(w.mapping)}</code>.</span> ${button}`
    : '';
  return `<li${w.code ? ` data-code="${esc(w.code)}"` : ''}>${esc(w.message ?? '')}${linesText(w)}${fix}</li>`;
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
  el.innerHTML = warnings.length
    ? `<strong>⚠ ${warnings.length === 1 ? 'Warning' : `${warnings.length} warnings`}</strong><ul>${warnings.map(item).join('')}</ul>`
    : '';
  wireApply(el, onApply);
}

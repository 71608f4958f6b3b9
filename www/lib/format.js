// Numbers and names as the page shows them: true minus signs, fixed decimals, "—" for none.

export const MINUS = '\u2212';
export const NB = '\u00a0';

export function fixed(v, d) {
  if (v == null || !Number.isFinite(v)) return '—';
  const s = v.toFixed(d);
  return /^-0(\.0*)?$/.test(s) ? s.slice(1) : s.replace('-', MINUS);
}
export const deg = (v, d = 1) => (v == null ? '—' : `${fixed(v, d)}°`);
export const pct = (v) => (v == null ? '—' : `${fixed(v, 1) + NB}%`);

export function sig(v, n = 5) {
  if (v == null || !Number.isFinite(v)) return '—';
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 1e6 || a < 1e-5)
    return v
      .toExponential(Math.max(0, n - 1))
      .replace('e+', 'e')
      .replace('-', MINUS);
  const d = Math.max(0, Math.min(10, n - 1 - Math.floor(Math.log10(Math.abs(v)))));
  return fixed(v, d);
}

export function minSec(s) {
  if (s == null || !Number.isFinite(s)) return '—';
  const t = Math.round(s),
    h = Math.floor(t / 3600),
    m = Math.floor((t % 3600) / 60),
    sec = t % 60;
  const ss = String(sec).padStart(2, '0');
  return h ? `${h}:${String(m).padStart(2, '0')}:${ss}` : `${m}:${ss}`;
}

// value ± standard error, with the decimals the error supports (two significant digits)
export function withErr(v, se, unit = '') {
  if (v == null) return '—';
  if (se == null || !Number.isFinite(se) || se <= 0) return (unit === '°' ? fixed(v, 2) : sig(v, 6)) + unit;
  const d = Math.max(0, Math.min(10, 1 - Math.floor(Math.log10(se))));
  return `${fixed(v, d)}${unit} ± ${fixed(se, d)}${unit}`;
}

export const seconds = (ms) =>
  ms < 1000 ? `${Math.max(1, Math.round(ms))}${NB}ms` : `${(ms / 1000).toFixed(2)}${NB}s`;
/**
 * What a triad's |v| − F figures are in, for a label: the unit the core finds for its field
 * (fieldUnit: given in the meta, or inferred from F, such as nT for H = 48 500), else
 * relative to F where F is 1 (normalized), else F's own unit, unnamed (`letter`: G or H).
 * @param {{name: string, source: string} | null | undefined} unit
 * @param {string} letter
 * @param {number | null | undefined} field
 */
export function fieldUnitLabel(unit, letter, field) {
  if (unit && unit.source !== 'unknown') return unit.name;
  if (field === 1) return `relative to ${letter} = 1`;
  return field == null ? `units of ${letter}` : `units of ${letter} = ${plain(field)}`;
}
export const plain = (v) => (Number.isFinite(v) ? String(+v.toPrecision(6)).replace('-', MINUS) : '—'); // 30, 2.5

const GREEK = { phi: 'φ', theta: 'θ', psi: 'ψ' };
export function paramHtml(name) {
  if (GREEK[name]) return GREEK[name];
  const [base, sub] = name.split('_');
  return sub ? `${base}<sub>${sub}</sub>` : base;
}
export const paramText = (name) => GREEK[name] ?? name;
export const esc = (s) =>
  String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);

// an error message as a sentence: one final period, whatever the message ends with
export const sentence = (text) => `${text}.`.replace(/\.\./, '.');
/** Today's local date as YYYY-MM-DD (what a date input takes), without Intl's start-up cost. */
export function today() {
  const d = new Date();
  const two = (n) => String(n).padStart(2, '0');
  return `${d.getFullYear()}-${two(d.getMonth() + 1)}-${two(d.getDate())}`;
}

// The Check view's figures in words (reference, limits, units, table errors), shared by the
// summary on the page and the printed certificate: the core's numbers, each with its unit.
import { deg, esc, fixed, MINUS, NB, plain } from '../lib/format.js';

const SOURCE = { user: 'given', WMM: 'World Magnetic Model', calibration: 'from the calibration', none: 'not checked' };
export const source = (s) => SOURCE[s] ?? s ?? '—';
export const CHECK_NAMES = { g_total: 'Gtotal', b_total: 'Btotal', dip: 'dip' };

// 48937 → "48 937 nT"; a unit that is not nT keeps the core's significant digits
export function field(v, unit) {
  if (v == null) return '—';
  const n = unit === 'nT' ? Math.round(v).toLocaleString('en-US').replace(/,/g, '\u2009') : plain(v);
  return `${n.replace('-', MINUS)}${NB}${unit}`;
}

export const unitOf = (units, sensor) => units?.[sensor]?.name ?? 'field units';

export function wmmText(w) {
  if (!w) return '';
  const dec = `${fixed(Math.abs(w.declination_deg), 2)}° ${w.declination_deg < 0 ? 'W' : 'E'}`;
  const lat = `${fixed(Math.abs(w.lat_deg), 2)}° ${w.lat_deg < 0 ? 'S' : 'N'}`;
  const lon = `${fixed(Math.abs(w.lon_deg), 2)}° ${w.lon_deg < 0 ? 'W' : 'E'}`;
  const at = w.lat_deg == null ? '' : ` at ${lat}, ${lon}, ${fixed(w.height_m, 0)}${NB}m, ${esc(w.date)}`;
  return (
    `${esc(w.model)}${at}: total field ${field(w.total_field_nt, 'nT')}, dip ${deg(w.dip_deg, 2)} ± ${fixed(w.dip_uncertainty_deg, 2)}°, ` +
    `horizontal ${field(w.horizontal_field_nt, 'nT')}, declination ${dec} (valid ${esc(w.valid_from)} to ${esc(w.valid_to)})` +
    (w.warning ? ` — ⚠ ${esc(w.warning)}` : '')
  );
}

/** qc.reference → "G 1 g (from the calibration) · field 50 000 nT (…) · dip 73.00° (…)". */
export function referenceText(ref, gUnit) {
  if (!ref) return '—';
  const dip = ref.dip_deg == null ? 'dip not checked' : `dip ${deg(ref.dip_deg, 2)} (${source(ref.dip_source)})`;
  return [
    ref.g == null ? null : `G ${plain(ref.g)}${NB}${esc(gUnit)} (${source(ref.g_source)})`,
    ref.field == null ? null : `field ${field(ref.field, ref.field_units)} (${source(ref.field_source)})`,
    dip,
  ]
    .filter(Boolean)
    .join(' · ');
}

/** qc.limits → "|ΔBtotal| ≤ 300 nT · |Δdip| ≤ 0.25° · |ΔGtotal| ≤ 0.003 g (0.003 of G)". */
export function limitsText(l, gUnit) {
  if (!l) return '—';
  const b = l.b == null ? 'Btotal off' : `|ΔBtotal| ≤ ${field(l.b, l.b_units)}`;
  const d = l.dip_deg == null ? 'dip off' : `|Δdip| ≤ ${plain(l.dip_deg)}°`;
  const g = l.g == null ? 'Gtotal off' : `|ΔGtotal| ≤ ${plain(l.g)}${NB}${esc(gUnit)} (${plain(l.g_fraction)} of G)`;
  return `${b} · ${d} · ${g} <span class="muted">(${esc(l.text)})</span>`;
}

export function tableErrorsText(t) {
  if (!t) return '';
  const one = (name, k) => `${name} RMS ${deg(t[`${k}_rms_deg`], 3)} (max ${deg(t[`${k}_max_deg`], 3)})`;
  return [one('inclination', 'inclination'), one('azimuth', 'azimuth'), one('tool face', 'toolface')].join(' · ');
}

// the units the check used, with the core's own note when it inferred one
export function unitsText(u) {
  if (!u) return '—';
  const one = (label, x) =>
    x ? `${label} ${esc(x.name)} (${esc(x.source)})${x.note ? ` — ${esc(x.note)}` : ''}` : null;
  return [one('magnetometer', u.h), one('accelerometer', u.g)].filter(Boolean).join('; ');
}

// what to change in this view about a note of the core (by its code; the core says what
// to give in neutral words, the page names its fields)
const CONTROLS = {
  dip_not_checked: 'the Typed reference dip, or the location and date',
  reference_is_calibration: 'the Typed reference, or the location and date',
  unit_assumed: 'the Magnetometer unit',
};
export function controlHint(note) {
  const c = CONTROLS[note?.code];
  return c ? ` (${c})` : '';
}

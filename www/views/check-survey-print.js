// The corrected survey's printable summary: one page from the apply report's correction (the
// core's numbers): reference and its σ, QC before and after, per shot the azimuth before and
// after with its σ, the MSA terms. Shown in print media only, like the certificate.
import { $ } from '../lib/dom.js';
import { esc, fixed } from '../lib/format.js';
import { printAlone } from './certificate.js';
import { MODE_NAMES, shotCells, termValue } from './check-correct.js';
import { limitsText, referenceText, unitOf } from './check-text.js';

const kv = (pairs) =>
  `<dl class="cert-kv">${pairs.map(([k, v]) => `<div><dt>${k}</dt><dd>${v}</dd></div>`).join('')}</dl>`;

function shotsTable(r) {
  const hUnit = r.units?.h_output ?? 'field units';
  const axial = r.correction.mode === 'axial';
  const md = r.rows.some((w) => w.md_m != null); // only where the survey has it
  const rows = r.rows
    .map((w) => {
      const s = shotCells(w, hUnit);
      return (
        `<tr><th scope="row">${w.line}</th>${md ? `<td>${s.md}</td>` : ''}<td>${s.before} ± ${s.beforeSd}</td><td>${s.after} ± ${s.afterSd}</td>` +
        (axial ? `<td>${s.dbz}</td>` : '') +
        `<td>${s.weak ? 'weak' : ''}</td><td>${esc(s.qcBefore)}</td><td>${esc(s.qcAfter)}</td></tr>`
      );
    })
    .join('');
  const dbz = axial ? `<th scope="col">ΔBz (${esc(hUnit)})</th>` : '';
  return `<table class="cert-table"><thead><tr><th scope="col">Line</th>${md ? '<th scope="col">md (m)</th>' : ''}<th scope="col">Azimuth before (1σ)</th><th scope="col">Azimuth after (1σ)</th>${dbz}<th scope="col">Weak</th><th scope="col">QC before</th><th scope="col">QC after</th></tr></thead><tbody>${rows}</tbody></table>`;
}

function termsTable(r) {
  const hUnit = r.units?.h_output ?? 'field units';
  const runs = r.correction.runs.filter((run) => run.terms.length);
  if (!runs.length) return '';
  const rows = runs
    .flatMap((run) =>
      run.terms.map(
        (t) =>
          `<tr><th scope="row">${esc(run.run)}</th><td>${esc(t.name)}</td><td>${termValue(t.name, t.estimate, hUnit)}</td><td>${termValue(t.name, t.std, hUnit)}</td><td>${termValue(t.name, t.prior_std, hUnit)}</td><td>${t.resolved ? 'yes' : 'no'}</td></tr>`,
      ),
    )
    .join('');
  return `<section><h2>MSA terms</h2><table class="cert-table"><thead><tr><th scope="col">Run</th><th scope="col">Term</th><th scope="col">Estimate</th><th scope="col">Posterior σ</th><th scope="col">Prior σ</th><th scope="col">Resolved</th></tr></thead><tbody>${rows}</tbody></table></section>`;
}

/** Fills #survey-print from apply report `r` (with a correction) and prints it alone. */
export function printCorrectedSurvey(view) {
  const r = view.report;
  const c = r.correction;
  const q = c.qc;
  const gUnit = unitOf(r.units, 'g');
  const n = r.rows.length;
  $('#survey-print').innerHTML = `
    <header class="cert-head">
      <h1>Corrected survey</h1>
      <p class="cert-module">${r.meta?.module ? `Module <strong>${esc(r.meta.module)}</strong>` : 'Module not recorded'} · ${esc(MODE_NAMES[c.mode] ?? c.mode)}</p>
    </header>
    <section>${kv([
      ['Calibration', esc(view.cal?.name ?? '')],
      ['Survey', esc(view.applied?.survey.name ?? '')],
      ['Reference', referenceText(r.qc.reference, gUnit)],
      ['Limits', limitsText(r.qc.limits, gUnit)],
      ['QC before', `${r.qc.rows_passed} of ${n} shots pass`],
      ['QC after', `${q.shots_passed} of ${n} shots pass; ${q.weak} weak`],
      ['Runs', c.runs.map((run) => `${esc(run.run)}: ${run.shots} shots, χ²/dof ${fixed(run.chi2_dof, 2)}`).join('; ')],
    ])}</section>
    <section><h2>Shots</h2>${shotsTable(r)}</section>
    ${termsTable(r)}
    ${c.warnings.length || c.notes.length ? `<section class="cert-notes"><h2>Warnings and notes</h2><ul>${[...c.warnings.map((w) => w.message), ...c.notes].map((t) => `<li>${esc(t)}</li>`).join('')}</ul></section>` : ''}
    <footer class="cert-foot"><p>drillcal; printed ${new Date().toISOString().slice(0, 10)}.</p>
      <p class="cert-sign"><span>Checked by</span><span>Date</span><span>Signature</span></p></footer>`;
  printAlone('print-survey');
}

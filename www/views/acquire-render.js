// The Acquire view's text from the core's snapshot: the next orientation in words, the
// live verdict with the worst σ against its target, the stations taken (each with its
// Retake button), the coverage, the lines read and refused. Nothing is computed here.
import { $ } from '../lib/dom.js';
import { esc, fixed, NB, plain, sentence, sig } from '../lib/format.js';
import { drawCells, drawCoverage, drawTable } from './acquire-draw.js';

/**
 * @typedef {import('../lib/core.js').AcquireSnapshot} AcquireSnapshot
 * @typedef {import('../lib/core.js').AcquireEvent} AcquireEvent
 * What the view keeps of the events between snapshots.
 * @typedef {{wrong: (AcquireEvent & {kind: 'wrong_orientation' | 'duplicate'}) | null, refused: (AcquireEvent & {kind: 'refused'}) | null,
 *   offers: Map<number, string>, done: string | null}} Heard
 */

const VERDICT = { pass: 'Pass', review: 'Review', fail: 'Fail' };
const angles = (o) => `ai${NB}${plain(o.ai)}° am${NB}${plain(o.am)}° ao${NB}${plain(o.ao)}°`;

function nextText(snap, heard) {
  // the core's own words when it said why it is done ("all 24 stations taken; verdict pass")
  if (snap.done) return heard.done ? sentence(heard.done.charAt(0).toUpperCase() + heard.done.slice(1)) : 'Done.';
  if (snap.handheld) return sentence(snap.handheld.guidance.charAt(0).toUpperCase() + snap.handheld.guidance.slice(1));
  if (!snap.next) return 'Hold the module still in a new direction.';
  return snap.next.words; // the angles in the core's words
}

function verdictOf(snap) {
  const c = snap.calibration;
  const taken = `${snap.stations.length} station${snap.stations.length === 1 ? '' : 's'} taken`;
  if (!c && snap.handheld) {
    // the core's own words for what the calibration waits for ("it runs from 18 stations on")
    const why = snap.handheld.missing.find((m) => m.startsWith('a calibration: ')) ?? '';
    return {
      cls: 'verdict',
      text: `Not calibrated yet: ${taken}; ${why.replace('a calibration: ', 'the calibration: ')}.`,
    };
  }
  if (!c)
    return {
      cls: 'verdict',
      text: `Not calibrated yet: ${taken}; the calibration runs once they determine every parameter.`,
    };
  return {
    cls: `verdict ${c.verdict}`,
    text: `${VERDICT[c.verdict] ?? c.verdict}: worst σ ${sig(c.worst_sigma, 3)} against the target ${sig(c.target, 3)}${snap.done ? ' (session done)' : ''}.`,
  };
}

function summary(snap) {
  const c = snap.calibration;
  const rows = [['Stations', String(snap.stations.length)]];
  if (c) {
    rows.push(['Worst σ', `${sig(c.worst_sigma, 3)} (target ${sig(c.target, 3)})`], ['Limiting', esc(c.limiting)]);
    if (c.flagged.length) rows.push(['Named by the gross-error test', c.flagged.map((i) => `#${i + 1}`).join(', ')]);
  }
  $('#acq-summary').innerHTML = rows.map(([k, v]) => `<div><dt>${k}</dt><dd>${v}</dd></div>`).join('');
  $('#acq-reasons').innerHTML = (c?.reasons ?? []).map((r) => `<li>${esc(r)}</li>`).join('');
}

function stationRow(s, i, flagged, offer) {
  const bad = flagged.has(s.index) || offer !== undefined;
  const title = offer ? ` title="${esc(offer)}"` : '';
  // the Retake button in the row's first cell: in view on a phone while the table scrolls
  return `<tr data-station="${s.index}"${bad ? ' class="flagged"' : ''}${title}>
    <th scope="row"><span class="acq-n">${i + 1}</span> <button type="button" data-retake="${s.index}" aria-label="Retake station ${i + 1} (${angles(s)})">Retake</button>${bad ? ' <span class="badge warn">retake?</span>' : ''}</th>
    <td>${plain(s.ai)}°</td><td>${plain(s.am)}°</td><td>${plain(s.ao)}°</td><td>${s.count}</td>
    <td>${sig(s.spread_g, 2)}</td><td>${sig(s.spread_h, 2)}</td><td>${fixed(s.t_start, 1)}–${fixed(s.t_end, 1)}</td></tr>`;
}

function stations(snap, heard) {
  const flagged = new Set(snap.calibration?.flagged ?? []);
  $('#acq-stations tbody').innerHTML = snap.stations
    .map((s, i) => stationRow(s, i, flagged, heard.offers.get(s.index)))
    .join('');
  $('#acq-count').textContent = `(${snap.stations.length})`;
  const offers = [...heard.offers.values()].map((why) => why.charAt(0).toUpperCase() + why.slice(1));
  const when = snap.handheld ? 'Retake drops it: shoot that direction again' : 'Retake it while the table is set up';
  $('#acq-retake-note').textContent = offers.length ? `${offers.join('; ')}. ${when}.` : '';
}

// the directions covered; hand-held mode: its cells and rolls filled, and what is still missing
function coverage(snap) {
  const h = snap.handheld;
  say('#acq-next-title', h ? 'Next shot' : 'Next orientation');
  if (!h) {
    drawCoverage($('#acq-coverage'), snap.coverage);
    $('#acq-coverage-text').textContent =
      `${snap.coverage.bins_hit} of ${snap.coverage.bins} equal-area direction bins hit (filled: z up, rings: z down).`;
    $('#acq-missing').textContent = '';
    return;
  }
  drawCells($('#acq-coverage'), snap.coverage, h);
  const n = (v) => v.filter(Boolean).length;
  $('#acq-coverage-text').textContent =
    `Cells hit: g ${n(h.g_cells)} of ${h.g_cells.length}, h ${n(h.h_cells)} of ${h.h_cells.length} (${h.cells_needed} each needed); ` +
    `roll sectors ${n(h.rolls)} of ${h.rolls.length} (${h.rolls_needed} needed). Equal-area cells, filled once a shot's direction falls in them.`;
  say('#acq-missing', h.enough ? 'Enough: coverage, verdict and σ all met.' : `Still needed: ${h.missing.join('; ')}.`);
}

function lines(snap, heard) {
  const r = heard.refused;
  const last = r ? ` — last: line ${r.line}: ${r.message}` : '';
  $('#acq-lines').textContent =
    `Lines read ${snap.lines.read}, refused ${snap.lines.refused}${snap.lines.refused ? last : ''}.`;
}

// an element's text, only when it changes (a live region speaks each change)
function say(sel, text, cls) {
  const el = $(sel);
  if (el.textContent !== text) el.textContent = text;
  if (cls !== undefined && el.className !== cls) el.className = cls;
}

/**
 * Shows `snap` with what the events said since (`heard`).
 * @param {AcquireSnapshot} snap
 * @param {Heard} heard
 */
export function renderSnapshot(snap, heard) {
  say('#acq-next', nextText(snap, heard));
  const wrong = heard.wrong;
  $('#acq-table').hidden = !snap.next;
  if (snap.next) drawTable($('#acq-table'), snap.next, wrong?.kind === 'wrong_orientation' ? wrong.reads : null);
  const note = !wrong
    ? ''
    : wrong.kind === 'duplicate'
      ? sentence(`Not taken: ${wrong.message}`)
      : `Wrong orientation, not taken: ${wrong.message}`;
  say('#acq-wrong-note', note);
  say('#acq-rest', snap.rest ? 'At rest' : 'Moving', `badge${snap.rest ? '' : ' warn'}`);
  const v = verdictOf(snap);
  say('#acq-verdict', v.text, v.cls);
  summary(snap);
  stations(snap, heard);
  coverage(snap);
  lines(snap, heard);
  const any = snap.stations.length > 0;
  $('#acq-export-csv').disabled = !any;
  $('#acq-export-raw').disabled = snap.lines.read === 0 && !any;
}

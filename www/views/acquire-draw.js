// The Acquire view's drawings: the table's three axes as dials (the orientation asked for,
// and what the module reads when it is elsewhere), the g and h directions the stations
// have covered (the core's unit vectors on two equal-area discs), and the live trace of
// |g| and |h| with the rest state. Display geometry only: every number is the core's.
import { COLORS, drawChart } from '../lib/chart.js';
import { plain } from '../lib/format.js';

const SVG = 'http://www.w3.org/2000/svg';
/** @type {[string, string][]} */
const AXES = [
  ['ai', 'inner'],
  ['am', 'middle'],
  ['ao', 'outer'],
];
const READ = '#d55e00';

const f1 = (v) => (Math.round(v * 10) / 10).toFixed(1);
// a radial segment of a dial from radius r0 to r1 at `deg` (0 up, clockwise as the table's scale reads)
function segment(cx, cy, [r0, r1], deg, attrs) {
  const [s, c] = [Math.sin((deg * Math.PI) / 180), Math.cos((deg * Math.PI) / 180)];
  return `<line x1="${f1(cx + r0 * s)}" y1="${f1(cy - r0 * c)}" x2="${f1(cx + r1 * s)}" y2="${f1(cy - r1 * c)}" ${attrs}/>`;
}

function dial(i, [key, name], next, reads) {
  const cx = 45 + i * 92;
  const cy = 40;
  const ticks = [0, 90, 180, 270].map((d) => segment(cx, cy, [24, 30], d, 'class="tick"')).join('');
  const asked = next
    ? segment(cx, cy, [0, 26], next[key], `stroke="${COLORS[0]}" stroke-width="3.5" stroke-linecap="round"`)
    : '';
  const off = reads && next && Math.abs(reads[key] - next[key]) > 0.5;
  const read = reads
    ? segment(
        cx,
        cy,
        [0, 22],
        reads[key],
        `stroke="${READ}" stroke-width="2" stroke-dasharray="4 3" stroke-linecap="round"`,
      )
    : '';
  const label = next ? `${plain(next[key])}°` : '—';
  return `<g class="dial${off ? ' off' : ''}">
    <circle cx="${cx}" cy="${cy}" r="30" class="rim"/>${ticks}${read}${asked}
    <circle cx="${cx}" cy="${cy}" r="3" fill="#333"/>
    <text x="${cx}" y="${cy + 48}" class="axis-name">${name} (${key})</text>
    <text x="${cx}" y="${cy + 64}" class="axis-angle">${label}${reads && off ? ` · reads ${plain(reads[key])}°` : ''}</text>
  </g>`;
}
/**
 * The table's three axes: the orientation asked for (solid) and, after a dwell in another
 * orientation, what the module read (dashed).
 * @param {Element} el
 * @param {{ai: number, am: number, ao: number} | null} next
 * @param {{ai: number, am: number, ao: number} | null} reads
 */
export function drawTable(el, next, reads) {
  el.innerHTML = `<svg xmlns="${SVG}" viewBox="0 0 276 112" class="acq-table-svg" aria-hidden="true" focusable="false">
    ${AXES.map((axis, i) => dial(i, axis, next, reads)).join('')}</svg>`;
}

// a unit vector on its hemisphere's equal-area disc (Lambert): radius √(1 − |z|)
function onDisc([x, y, z], cx, cy, r) {
  const n = Math.hypot(x, y, z) || 1;
  const flat = Math.hypot(x, y) || 1;
  const rho = r * Math.sqrt(Math.max(0, 1 - Math.abs(z / n)));
  return [f1(cx + (rho * x) / flat), f1(cy - (rho * y) / flat), z >= 0];
}

function disc(cx, name, vectors, color) {
  const cy = 62;
  const r = 52;
  const dots = vectors
    .map((v) => onDisc(v, cx, cy, r))
    .map(
      ([x, y, up]) =>
        `<circle cx="${x}" cy="${y}" r="4.5" ${up ? `fill="${color}"` : `fill="#fff" stroke="${color}" stroke-width="1.6"`}/>`,
    )
    .join('');
  return `<circle cx="${cx}" cy="${cy}" r="${r}" class="rim"/>
    <line x1="${cx - r}" y1="${cy}" x2="${cx + r}" y2="${cy}" class="tick"/><line x1="${cx}" y1="${cy - r}" x2="${cx}" y2="${cy + r}" class="tick"/>
    ${dots}<text x="${cx}" y="${cy + r + 16}" class="axis-name">${name} (${vectors.length})</text>`;
}

/**
 * The directions of g and h the stations have covered, in the module's frame (filled: z
 * up, rings: z down).
 * @param {Element} el
 * @param {{g: number[][], h: number[][]}} coverage
 */
export function drawCoverage(el, coverage) {
  el.innerHTML = `<svg xmlns="${SVG}" viewBox="0 0 260 140" class="acq-coverage-svg" aria-hidden="true" focusable="false">
    ${disc(65, 'g', coverage.g, COLORS[0])}${disc(195, 'h', coverage.h, COLORS[2])}</svg>`;
}

// the cells of the core's equal-area partition (live/coverage.rs): four bands of equal
// height in z, six 60° sectors of azimuth; on a hemisphere's Lambert disc a band is the
// ring between radii r·√(1 − |z|) of its edges
const SECTORS = 6;
const ringOf = (band, r) =>
  ({ 3: [0, r * Math.SQRT1_2], 2: [r * Math.SQRT1_2, r], 1: [r * Math.SQRT1_2, r], 0: [0, r * Math.SQRT1_2] })[band];
const at = (cx, cy, rho, deg) => [
  f1(cx + rho * Math.cos((deg * Math.PI) / 180)),
  f1(cy - rho * Math.sin((deg * Math.PI) / 180)),
];

// an annular sector from angle a0 to a1 (counter-clockwise, 0° along +x) between radii r0, r1
function cellPath(cx, cy, [r0, r1], a0, a1) {
  const [o0, o1] = [at(cx, cy, r1, a0), at(cx, cy, r1, a1)];
  if (r0 === 0) return `M${cx} ${cy}L${o0}A${f1(r1)} ${f1(r1)} 0 0 0 ${o1}Z`;
  const [i1, i0] = [at(cx, cy, r0, a1), at(cx, cy, r0, a0)];
  return `M${o0}A${f1(r1)} ${f1(r1)} 0 0 0 ${o1}L${i1}A${f1(r0)} ${f1(r0)} 0 0 1 ${i0}Z`;
}

// one hemisphere of one triad: its twelve cells (hit: filled) and the stations' directions on it
function hemisphere(cx, cy, r, name, cells, vectors, up, color) {
  const bands = up ? [3, 2] : [0, 1];
  const paths = bands
    .flatMap((band) =>
      Array.from({ length: SECTORS }, (_, k) => {
        const hit = cells[band * SECTORS + k];
        const d = cellPath(cx, cy, ringOf(band, r), k * 60, (k + 1) * 60);
        return `<path d="${d}" class="cell${hit ? ' hit' : ''}"${hit ? ` fill="${color}"` : ''}/>`;
      }),
    )
    .join('');
  const dots = vectors
    .filter(([, , z]) => z >= 0 === up)
    .map((v) => onDisc(v, cx, cy, r))
    .map(([x, y]) => `<circle cx="${x}" cy="${y}" r="3" fill="#fff" stroke="#222" stroke-width="1.2"/>`)
    .join('');
  return `${paths}${dots}<text x="${cx}" y="${cy + r + 14}" class="axis-name">${name}</text>`;
}

/**
 * Hand-held mode's coverage: each triad's 24 equal-area cells on two discs (z up, z down),
 * a cell filled once a station's direction falls in it, the stations as dots; the eight
 * roll sectors as a ring.
 * @param {Element} el
 * @param {{g: number[][], h: number[][]}} coverage
 * @param {{g_cells: boolean[], h_cells: boolean[], rolls: boolean[]}} hand
 */
export function drawCells(el, coverage, hand) {
  const r = 40;
  const discs = [
    hemisphere(50, 50, r, 'g, z up', hand.g_cells, coverage.g, true, COLORS[0]),
    hemisphere(145, 50, r, 'g, z down', hand.g_cells, coverage.g, false, COLORS[0]),
    hemisphere(50, 160, r, 'h, z up', hand.h_cells, coverage.h, true, COLORS[2]),
    hemisphere(145, 160, r, 'h, z down', hand.h_cells, coverage.h, false, COLORS[2]),
  ].join('');
  const n = hand.rolls.length;
  // the roll ring: 0° (x up) at the top, clockwise as a tool face reads
  const roll = hand.rolls
    .map((hit, k) => {
      const d = cellPath(240, 105, [26, 40], 90 - (k + 1) * (360 / n), 90 - k * (360 / n));
      return `<path d="${d}" class="cell${hit ? ' hit' : ''}"${hit ? ' fill="#1d6b35"' : ''}/>`;
    })
    .join('');
  el.innerHTML = `<svg xmlns="${SVG}" viewBox="0 0 290 222" class="acq-coverage-svg" aria-hidden="true" focusable="false">
    ${discs}${roll}<text x="240" y="109" class="axis-name">roll</text><text x="240" y="60" >0°</text></svg>`;
}

const WINDOW_S = 90; // the trace's span: the last minute and a half

/** The live trace: |g| (left axis), |h| (right axis) and, thick, |g| while at rest. */
export class Trace {
  id;
  u = null;
  data = [[], [], [], []];

  constructor(id) {
    this.id = id;
  }

  /** Appends the readings of `events` (the core's reading events). */
  add(events) {
    const [t, g, h, rest] = this.data;
    for (const e of events) {
      if (e.kind !== 'reading') continue;
      t.push(e.t);
      g.push(e.g_norm);
      h.push(e.h_norm);
      rest.push(e.rest ? e.g_norm : null);
    }
    const from = t.findIndex((x) => x >= t.at(-1) - WINDOW_S);
    if (from > 0) for (const col of this.data) col.splice(0, from);
  }

  clear() {
    this.data = [[], [], [], []];
    this.draw();
  }

  get length() {
    return this.data[0].length;
  }

  /** Draws what it has (the first time, the chart; then only its data). */
  draw() {
    if (this.u && document.getElementById(this.id).chart === this.u) return void this.u.setData(this.data);
    this.u = drawChart(this.id, {
      series: [
        { label: '|g|', stroke: COLORS[0], width: 1.5, value: (_u, v) => (v == null ? '—' : plain(v)) },
        { label: '|h|', stroke: COLORS[2], width: 1.5, scale: 'y2', value: (_u, v) => (v == null ? '—' : plain(v)) },
        { label: 'at rest', stroke: '#1d6b35', width: 5, value: (_u, v) => (v == null ? 'moving' : 'at rest') },
      ],
      data: this.data,
      height: 200,
      x: { label: 't (s)', name: 't', fmt: (v) => plain(v) },
      y: { label: '|g|' },
      y2: { label: '|h|' },
    });
  }
}

// Long work off the main thread. Calibration reads the File here (large files never cross
// as text) and makes one call into the wasm core; the accuracy and optimizer tasks call the
// core in chunks, post progress between chunks and stop at a {type: 'cancel'} message.
import * as core from './pkg/drillcal.js';

let ready;
const initOnce = (wasm) => (ready ??= core.default(wasm ? { module_or_path: wasm } : undefined));

function need(name) {
  if (typeof core[name] !== 'function') throw new Error(`this build of the core has no ${name}() yet`);
  return core[name];
}

async function readText(file, onProgress) {
  const reader = file.stream().getReader();
  const decoder = new TextDecoder(); // UTF-8; a BOM is dropped
  const parts = [];
  let done = 0, reported = 0;
  for (;;) {
    const { value, done: end } = await reader.read();
    if (end) break;
    parts.push(decoder.decode(value, { stream: true }));
    done += value.byteLength;
    if (done - reported > file.size / 50) {
      reported = done;
      onProgress(done / file.size);
    }
  }
  parts.push(decoder.decode());
  onProgress(1);
  return parts.join('');
}

const cancelled = new Set();
class Cancelled extends Error {}
// between chunks: lets a cancel message (or a short task) in, then checks for it
const breathe = (id) => new Promise((ok) => setTimeout(ok, 0)).then(() => { if (cancelled.delete(id)) throw new Cancelled(); });

const TASKS = {
  accuracy: (m) => need('accuracy')(m.dip, m.options),
  accuracySweep: (m) => need('accuracySweep')(m.n, m.options),
  optimize: (m) => need('optimize')(m.dip, m.options, m.dwell_s, m.move_rate_deg_s),
  async monteCarlo(m, progress) {
    const chunk = need('monteCarloChunk');
    const merge = need('monteCarloMerge');
    let sums = null;
    for (let first = 0; first < m.runs; first += m.chunk) {
      sums = merge(sums, chunk(m.dip, m.options, first, Math.min(m.chunk, m.runs - first)));
      progress(sums.runs / m.runs);
      await breathe(m.id);
    }
    return need('monteCarloSummary')(m.dip, m.options, sums);
  },
  async worstSweep(m, progress) {
    const at = need('optimizeWorstAt');
    const worst = [];
    for (const [i, dip] of m.dips.entries()) {
      await breathe(m.id);
      worst.push(at(dip, m.options));
      progress((i + 1) / m.dips.length);
    }
    return { dip_deg: m.dips, optimized: worst.map((w) => w[0]), dual: worst.map((w) => w[1]), common: worst.map((w) => w[2]) };
  },
};

self.onmessage = async ({ data: msg }) => {
  if (msg.type === 'init') return void initOnce(msg.wasm);
  if (msg.type === 'cancel') return void cancelled.add(msg.id);
  const post = (m, transfer) => self.postMessage({ id: msg.id, ...m }, transfer ?? []);
  try {
    await initOnce();
    if (msg.type === 'task') {
      const t0 = performance.now();
      const result = await TASKS[msg.task](msg, (fraction) => post({ type: 'progress', fraction }));
      return post({ type: 'result', result, ms: performance.now() - t0 });
    }
    let text, csv;
    if (msg.type === 'example') {
      post({ type: 'progress', stage: 'calibrating' });
      text = csv = need('simulate')(msg.simulate).csv;
    } else {
      if (msg.file && typeof core.checkSize === 'function') core.checkSize(msg.file.size); // before reading it all
      text = msg.file ? await readText(msg.file, (fraction) => post({ type: 'progress', stage: 'reading', fraction })) : msg.text;
      post({ type: 'progress', stage: 'calibrating' });
    }
    const report = need('calibrateCsv')(text, msg.options);
    post({ type: 'result', report, csv });
  } catch (err) {
    if (err instanceof Cancelled) return post({ type: 'cancelled' });
    cancelled.delete(msg.id);
    // a trap (panic) leaves the instance unusable: the page starts a fresh worker
    post({ type: 'error', message: err?.message || String(err), fatal: err instanceof WebAssembly.RuntimeError });
  }
};

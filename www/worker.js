// Long work off the main thread, driven by lib/worker-client.js. Messages in:
// {type: 'init', wasm} (the single file's bytes), {type: 'task', task, id, ...args},
// {type: 'cancel', id}, {type: 'demo', id, options, speed, from} (the Demo device: chunk
// {text} messages, then end; 'demo-go' and 'demo-end' steer its operator, below); out:
// progress {fraction, stage}, result {result, ms}, cancelled, error {message, detail,
// fatal} (an Error's own properties, such as the core's `detail`, do not survive
// postMessage: they are sent as data). Chunked tasks stop at a cancel
// between chunks; calibration reads the File here, streamed into the core's reader, so
// that a large file is never one text, then is one call into the core (the page restarts
// the worker to cancel it).
// biome-ignore lint/suspicious/noTsIgnore: www/pkg is there after scripts/build-web.sh only (its .d.ts then types it)
// @ts-ignore
import * as core from './pkg/drillcal.js';

let ready;
const initOnce = (wasm) => (ready ??= core.default(wasm ? { module_or_path: wasm } : undefined));

// The file into the core's reader chunk by chunk: its text is never one JS string.
async function readInto(stream, file, onProgress) {
  const reader = file.stream().getReader();
  let reported = 0;
  for (;;) {
    const { value, done } = await reader.read();
    if (done) break;
    stream.push(value); // parses as it goes: a bad row throws here, naming its line
    const read = stream.bytes();
    if (read - reported > file.size / 50) {
      reported = read;
      onProgress(read / file.size);
    }
  }
  onProgress(1);
}

// A File's text, decoded as it streams in (UTF-8; a BOM is dropped). Surveys are read
// whole (shots, not cooling records), since the certificate needs the same text again.
async function readText(file, onProgress) {
  const reader = file.stream().getReader();
  const decoder = new TextDecoder();
  const parts = [];
  let read = 0,
    reported = 0;
  for (;;) {
    const { value, done } = await reader.read();
    if (done) break;
    parts.push(decoder.decode(value, { stream: true }));
    read += value.byteLength;
    if (read - reported > file.size / 50) {
      reported = read;
      onProgress(read / file.size);
    }
  }
  parts.push(decoder.decode());
  onProgress(1);
  return parts.join('');
}

// a survey's text: the File read here (its size checked first), or the text sent
async function surveyText(m, progress) {
  if (!m.file) return m.text;
  core.checkSize(m.file.size);
  return readText(m.file, (fraction) => progress(fraction, 'reading'));
}

// a calibration's result with the unit of each triad's field, as the core finds it from the
// field and the meta (`g_units`, `h_units`); a unit the meta spells wrong is left unnamed
function withUnits(result) {
  const r = result.report;
  const unit = (letter, t) => {
    if (!t) return null;
    try {
      return core.fieldUnit(letter, t.field, r.meta?.[`${letter}_units`]);
    } catch {
      return null;
    }
  };
  return { ...result, units: { g: unit('g', r.accelerometer), h: unit('h', r.magnetometer) } };
}

const cancelled = new Set();
class Cancelled extends Error {}
// between chunks: lets a cancel message (or a short task) in, then checks for it
const breathe = (id) =>
  new Promise((ok) => setTimeout(ok, 0)).then(() => {
    if (cancelled.delete(id)) throw new Cancelled();
  });

const TASKS = {
  accuracy: (m) => core.accuracy(m.dip, m.options),
  accuracySweep: (m) => core.accuracySweep(m.n, m.options),
  optimize: (m) => core.optimize(m.dip, m.options, m.timing),
  async monteCarlo(m, progress) {
    const chunk = core.monteCarloChunk;
    const merge = core.monteCarloMerge;
    let sums = null;
    for (let first = 0; first < m.runs; first += m.chunk) {
      sums = merge(sums, chunk(m.dip, m.options, first, Math.min(m.chunk, m.runs - first)));
      progress(sums.runs / m.runs);
      await breathe(m.id);
    }
    return core.monteCarloSummary(m.dip, m.options, sums);
  },
  async worstSweep(m, progress) {
    const at = core.optimizeWorstAt;
    const worst = [];
    for (const [i, dip] of m.dips.entries()) {
      await breathe(m.id);
      worst.push(at(dip, m.options));
      progress((i + 1) / m.dips.length);
    }
    return {
      dip_deg: m.dips,
      optimized: worst.map((w) => w[0]),
      dual: worst.map((w) => w[1]),
      common: worst.map((w) => w[2]),
    };
  },
  // a CSV (m.file, a File, or m.text), or the example m.simulate describes; csv: the example's
  // input; units: what each triad's field is in (the core's fieldUnit)
  async calibrate(m, progress) {
    if (m.simulate) {
      progress(undefined, 'calibrating');
      const csv = core.simulate(m.simulate).csv;
      return withUnits({ report: core.calibrateCsv(csv, m.options), csv });
    }
    if (!m.file) {
      progress(undefined, 'calibrating');
      return withUnits({ report: core.calibrateCsv(m.text, m.options) });
    }
    core.checkSize(m.file.size); // before reading any of it
    const stream = new core.CsvStream(m.file.size);
    try {
      await readInto(stream, m.file, (fraction) => progress(fraction, 'reading'));
      progress(undefined, 'calibrating');
      return withUnits({ report: stream.calibrate(m.options) });
    } finally {
      stream.free(); // the reader's buffers go back to the wasm heap at once
    }
  },
  // the Check view: calibrations as objects or JSON text, a survey as m.file (read here) or m.text
  checkExample: (m) => core.checkExample(m.seed),
  async apply(m, progress) {
    const text = await surveyText(m, progress);
    progress(undefined, 'applying');
    return core.applyCsv(m.calibration, text, m.options);
  },
  compare: (m) => core.compareCalibrations(m.previous, m.calibration),
  async certificate(m, progress) {
    const text = m.file || typeof m.text === 'string' ? await surveyText(m, progress) : null;
    return core.certificate(m.calibration, text, m.options, m.certificate);
  },
};

// The Acquire view's Demo device (lib/serial-source.js): the core's DemoDevice, whose text
// is sent as a serial port would send it: in pieces of up to 64 characters (split
// anywhere), each line when its `t` comes (t / speed seconds after the first line of each
// piece of text played; speed Infinity: no waits), from character `from` on. A fixed
// profile's device plays its stream and ends. In adaptive mode its operator follows the
// session: each {type: 'demo-go', stations, ai, am, ao} (the session's next orientation,
// which the page hands on as an operator reads it off the screen) gives the text of the
// table turned there (nothing when asked already), and {type: 'asked', asked} goes back for
// the page to keep; {type: 'demo-end'} (the session is done) ends the stream. Timing only:
// the session parses the lines itself. The messages are handled one after another.
const PIECE = 64;
const demo = { device: null, speed: Infinity, tAt: -1, chain: Promise.resolve() };

async function play(text, from, post) {
  const lines = text.split(/(?<=\n)/);
  const header = lines.findIndex((l) => /^\s*[a-z]/i.test(l));
  const fields = (line) => line.trim().split(/[,;\t ]+/);
  if (header >= 0) demo.tAt = fields(lines[header]).indexOf('t');
  const timeOf = (line) => (demo.tAt < 0 ? NaN : Number(fields(line)[demo.tAt]));
  let at = 0;
  let t0 = null;
  const wall0 = performance.now();
  for (const line of lines) {
    const end = at + line.length;
    const part = line.slice(Math.max(0, from - at));
    at = end;
    if (!part) continue;
    const t = timeOf(line);
    if (Number.isFinite(t) && Number.isFinite(demo.speed)) {
      t0 ??= t;
      const wait = ((t - t0) / demo.speed) * 1000 - (performance.now() - wall0);
      if (wait > 4) await new Promise((ok) => setTimeout(ok, wait));
    }
    for (let i = 0; i < part.length; i += PIECE) post({ type: 'chunk', text: part.slice(i, i + PIECE) });
  }
}

async function demoMessage(m, post) {
  if (m.type === 'demo') {
    await initOnce();
    demo.device = new core.DemoDevice(m.options);
    demo.speed = m.speed;
    await play(demo.device.start(), m.from, post);
    if (!demo.device.follows) post({ type: 'end' });
  } else if (!demo.device?.follows) {
    // a recorded stream: it ends by itself
  } else if (m.type === 'demo-go') {
    const text = demo.device.go(m.stations, m.ai, m.am, m.ao);
    if (!text) return;
    post({ type: 'asked', asked: demo.device.asked() });
    await play(text, 0, post);
  } else if (m.type === 'demo-end') post({ type: 'end' });
}

self.onmessage = async ({ data: msg }) => {
  if (msg.type === 'init') return void initOnce(msg.wasm);
  if (['demo', 'demo-go', 'demo-end'].includes(msg.type)) {
    const post = (d) => self.postMessage({ id: msg.id, ...d });
    demo.chain = demo.chain
      .then(() => demoMessage(msg, post))
      .catch((err) => post({ type: 'error', message: err?.message || String(err), detail: err?.detail }));
    return;
  }
  if (msg.type === 'cancel') return void cancelled.add(msg.id);
  const post = (m) => self.postMessage({ id: msg.id, ...m });
  try {
    await initOnce();
    const task = Object.hasOwn(TASKS, msg.task) ? TASKS[msg.task] : null;
    if (msg.type !== 'task' || !task) throw new Error(`worker.js has no task ${msg.task}`);
    const t0 = performance.now();
    const result = await task(msg, (fraction, stage) => post({ type: 'progress', fraction, stage }));
    post({ type: 'result', result, ms: performance.now() - t0 });
  } catch (err) {
    if (err instanceof Cancelled) return post({ type: 'cancelled' });
    cancelled.delete(msg.id);
    // a trap (panic) leaves the instance unusable: the page starts a fresh worker
    post({
      type: 'error',
      message: err?.message || String(err),
      detail: err?.detail,
      fatal: err instanceof WebAssembly.RuntimeError,
    });
  }
};

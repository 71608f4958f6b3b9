// Acquire view: reads a module on the table live (Web Serial, or the Demo device: the
// core's simulated stream behind a stand-in port), stores every chunk in the raw log
// before the core's AcquireSession reads it, and shows what the session says: the next
// orientation, the trace with the rest state, the stations (with Retake), coverage, the
// live verdict; a stored session is offered for Resume on load. The page parses nothing.
import { $, $$, showAlert } from '../lib/dom.js';
import { download } from '../lib/download.js';
import { sentence } from '../lib/format.js';
import { openRawLog, STORE_NAMES } from '../lib/raw-log.js';
import { demoPort, readPort, serialSupport } from '../lib/serial-source.js';
import { stackTables } from '../lib/stack.js';
import { Trace } from './acquire-draw.js';
import { renderSnapshot } from './acquire-render.js';
import { Recorder, replay } from './acquire-session.js';

/**
 * @typedef {import('../lib/core.js').Core} Core
 * @typedef {import('../lib/core.js').AcquireEvent} AcquireEvent
 * @typedef {import('../lib/raw-log.js').LogMeta} LogMeta
 */

const SESSION_FIELDS = ['#acq-profile', '#acq-dip', '#acq-h', '#acq-columns', '#acq-prefix', '#acq-seed', '#acq-wrong'];
const source = () => /** @type {'serial' | 'demo'} */ ($('input[name="acq-source"]:checked').value);
const freshHeard = () => ({ wrong: null, refused: null, offers: new Map(), done: null });

// the session's options from the form (the core checks them: its error names the field)
function sessionOptions(core) {
  const text = (sel) => $(sel).value.trim();
  const o = { profile: $('#acq-profile').value, dip_deg: core.wasm.parseDip(text('#acq-dip')) };
  if (text('#acq-h')) o.h_nt = Number(text('#acq-h'));
  if (text('#acq-columns')) o.columns = text('#acq-columns');
  if (text('#acq-prefix')) o.prefix = text('#acq-prefix');
  return o;
}

// how this session is read: the port kind and, for the Demo device, the simulator's options
function sourceOf(options) {
  if (source() === 'serial') return { kind: 'serial' };
  const n = (sel) => Number($(sel).value || 0);
  return {
    kind: 'demo',
    demo: { profile: options.profile, dip_deg: options.dip_deg, seed: n('#acq-seed'), wrong_every: n('#acq-wrong') },
  };
}

function fillForm(meta) {
  const o = meta.options;
  $('#acq-profile').value = typeof o.profile === 'string' ? o.profile : 'dual';
  $('#acq-dip').value = String(o.dip_deg);
  $('#acq-h').value = o.h_nt ?? '';
  $('#acq-columns').value = o.columns ?? '';
  $('#acq-prefix').value = o.prefix ?? '';
  $(`#acq-source-${meta.source.kind}`).click();
  if (meta.source.demo) {
    $('#acq-seed').value = String(meta.source.demo.seed);
    $('#acq-wrong').value = String(meta.source.demo.wrong_every ?? 0);
  }
  showProfileFields();
}

/** A hand-held session sets no table, so the demo's wrong-orientation field is hidden. */
function showProfileFields() {
  const handheld = $('#acq-profile').value === 'handheld';
  $('#acq-wrong').closest('.field').hidden = handheld;
  $('#acq-wrong-hint').hidden = handheld;
}

function locked(view) {
  const live = !!view.recorder;
  for (const sel of SESSION_FIELDS) $(sel).disabled = live;
  const reading = !!view.reader;
  $('#acq-connect').disabled = reading;
  $('#acq-connect').textContent = live && !reading ? 'Reconnect' : 'Connect';
  $('#acq-disconnect').disabled = !reading;
  $('#acq-new').disabled = !live || reading;
  for (const r of $$('input[name="acq-source"]')) r.disabled = reading;
  $('#acq-live').hidden = !live;
}

function render(view) {
  view.timer = null;
  if (!view.recorder) return;
  const snapshot = view.recorder.session.snapshot();
  renderSnapshot(snapshot, view.heard);
  view.port?.follow?.(snapshot); // the Demo device's operator reads the next orientation too
  if (!$('#acq-view').hidden) view.trace.draw();
}
const schedule = (view) => (view.timer ??= setTimeout(() => render(view), 120));

function hear(view, events) {
  view.trace.add(events);
  for (const e of events) {
    if (e.kind === 'wrong_orientation' || e.kind === 'duplicate') view.heard.wrong = e;
    else if (e.kind === 'station') view.heard.wrong = null;
    else if (e.kind === 'refused') view.heard.refused = e;
    else if (e.kind === 'retake') view.heard.offers.set(e.index, e.reason);
    else if (e.kind === 'done') view.heard.done = e.message;
  }
  schedule(view);
}

function recorder(view, session, meta, read = 0) {
  view.heard = freshHeard();
  view.trace.clear();
  view.recorder = new Recorder(session, view.log, meta, {
    read,
    onEvents: (events) => hear(view, events),
    onFail: (err) => showAlert($('#acq-error'), sentence(err.message)),
  });
}

/** A new session from the form: its options checked by the core before any port is asked for. */
function newSession(view) {
  const options = sessionOptions(view.core);
  const session = new view.core.wasm.AcquireSession(options);
  /** @type {LogMeta} */
  const meta = { options, source: sourceOf(options), actions: [], started: new Date().toISOString() };
  return { session, meta };
}

// the port to read: the Demo device (going on where it stopped in this session) or the one the user chooses
async function portFor(view) {
  if (source() === 'serial') {
    const why = serialSupport();
    if (why) throw new Error(why);
    return navigator.serial.requestPort(); // first: it needs the click's activation
  }
  const meta = view.recorder?.meta ?? view.pending.meta;
  const demo = meta.source.demo ?? sourceOf(meta.options).demo;
  const from = meta.source.kind === 'demo' && view.recorder ? view.recorder.pushed : 0;
  // what its operator was asked is kept with the session: a reconnect or resume rebuilds it
  const onAsked = (asked) => {
    if (meta.source.demo !== demo) return;
    demo.asked = asked;
    view.log.saveMeta(meta).catch(() => {});
  };
  return demoPort(view.core.startWorker, { options: demo, speed: Number($('#acq-speed').value), from, onAsked });
}

async function connect(view) {
  showAlert($('#acq-error'), '');
  view.pending = view.recorder ? null : newSession(view); // throws the core's error on a bad field
  const port = await portFor(view);
  if (view.pending) {
    await view.log.start(view.pending.meta);
    recorder(view, view.pending.session, view.pending.meta);
    view.pending = null;
    render(view);
  }
  const baudRate = Number($('#acq-baud').value) || 115200;
  view.reader = await readPort(port, { baudRate, onChunk: (text) => view.recorder.take(text) });
  view.port = port;
  locked(view);
  $('#acq-status').textContent = port.demo
    ? `Reading the Demo device (${$('#acq-speed').selectedOptions[0].text.toLowerCase()}).`
    : `Reading the serial port at ${baudRate} baud, 8N1.`;
  view.reader.ended.then((end) => ended(view, end));
  render(view); // the Demo device's operator hears the first orientation asked for
  // on a phone the form fills the screen: the operator at the table needs the next orientation
  if (window.innerWidth < 700) $('#acq-live').scrollIntoView({ block: 'start' });
}

async function ended(view, end) {
  if (end.how === 'ended') await view.recorder?.finish().catch(() => {}); // a line cut short is refused
  await view.recorder?.settled();
  const demo = view.port?.demo;
  view.reader = null;
  view.port = null;
  locked(view);
  const n = view.recorder?.session.snapshot().stations.length ?? 0;
  const kept = `The ${n} station${n === 1 ? '' : 's'} taken ${n === 1 ? 'is' : 'are'} kept`;
  const text = {
    stopped: `Disconnected. ${kept}: Reconnect goes on with this session.`,
    ended: demo ? `The Demo device has played its whole stream. ${kept}.` : `The port ended its stream. ${kept}.`,
    lost: `The port vanished (${(end.error?.message ?? 'no reason given').replace(/\.$/, '')}). ${kept}: plug it in again and Reconnect.`,
  }[end.how];
  $('#acq-status').textContent = text;
  render(view);
}

// ids "acq-" live in views/acquire.html
function wireButtons(view) {
  $('#acq-connect').addEventListener('click', () =>
    connect(view).catch((err) => {
      view.pending?.session.free();
      view.pending = null;
      const chosen = err?.name === 'NotFoundError' ? 'No port was chosen' : err.message;
      showAlert($('#acq-error'), sentence(chosen));
      locked(view);
    }),
  );
  $('#acq-disconnect').addEventListener('click', () => view.reader?.stop());
  $('#acq-new').addEventListener('click', async () => {
    view.recorder?.session.free();
    view.recorder = null;
    await view.log.clear();
    $('#acq-status').textContent = 'The session was closed and its stored log deleted.';
    locked(view);
  });
  $('#acq-export-csv').addEventListener('click', () =>
    download('acquire-session.csv', view.recorder.session.export_csv()),
  );
  $('#acq-export-raw').addEventListener('click', () =>
    download('acquire-raw.txt', view.recorder.session.raw_log(), 'text/plain'),
  );
  $('#acq-stations').addEventListener('click', async (e) => {
    const b = /** @type {HTMLElement} */ (e.target).closest('[data-retake]');
    if (!b || !view.recorder) return;
    view.heard.offers.clear();
    await view.recorder.retake(Number(b.getAttribute('data-retake')));
    render(view);
    $('#acq-next').focus(); // the button is gone: the next orientation (the retake) has the focus
  });
}

async function resume(view, stored) {
  showAlert($('#acq-error'), '');
  try {
    const events = [];
    const session = replay((o) => new view.core.wasm.AcquireSession(o), stored, {
      onEvents: (e) => events.push(e),
      onAction: (a) => events.push(a),
    });
    recorder(view, session, stored.meta, stored.text.length);
    // as the operator saw it: a retake clears the offers made before it
    for (const e of events) Array.isArray(e) ? hear(view, e) : e.retake !== undefined && view.heard.offers.clear();
    fillForm(stored.meta);
    render(view);
    const n = session.snapshot().stations.length;
    $('#acq-status').textContent = `Resumed from the stored log: ${n} station${n === 1 ? '' : 's'}. Connect to go on.`;
  } catch (err) {
    showAlert($('#acq-error'), sentence(`The stored session cannot be replayed: ${err.message}`));
  }
  $('#acq-resume').hidden = true;
  locked(view);
}

async function offerResume(view) {
  const stored = await view.log.read().catch(() => null);
  if (!stored?.text) return;
  const m = stored.meta;
  const kb = (stored.text.length / 1024).toFixed(1);
  $('#acq-resume-text').textContent =
    `A session is stored in this browser (profile ${typeof m.options.profile === 'string' ? m.options.profile : 'list'}, dip ${m.options.dip_deg}°, ` +
    `${kb} kB read from the ${m.source.kind === 'demo' ? 'Demo device' : 'serial port'}, started ${m.started}). Resume replays it; Discard deletes it.`;
  $('#acq-resume').hidden = false;
  $('#acq-resume-go').onclick = () => resume(view, stored);
  $('#acq-resume-discard').onclick = async () => {
    await view.log.clear();
    $('#acq-resume').hidden = true;
  };
}

function wireForm() {
  for (const r of $$('input[name="acq-source"]'))
    r.addEventListener('change', () => {
      $('#acq-serial-fields').hidden = source() !== 'serial';
      $('#acq-demo-fields').hidden = source() !== 'demo';
    });
  $('#acq-profile').addEventListener('change', showProfileFields);
  showProfileFields();
  const why = serialSupport();
  const where =
    location.protocol === 'file:'
      ? ' Opened from file://: Chromium counts the page a secure context, so Web Serial is offered here too (Connect opens its port chooser); other browsers have no Web Serial.'
      : '';
  $('#acq-serial-note').textContent = `8 data bits, no parity, 1 stop bit (8N1).${why ? ` ${why}` : where}`;
}

/** The Acquire view: start(core) once the core is loaded; show() when its tab is shown. */
export function acquireView({ state }) {
  const view = { state, core: null, log: null, recorder: null, reader: null, port: null, pending: null };
  Object.assign(view, { trace: new Trace('acq-chart-trace'), heard: freshHeard(), timer: null });
  wireForm();
  wireButtons(view);
  stackTables($('#acq-view')); // the stations as cards on a phone
  // the Profile view's dip, while no session has fixed one
  state.subscribe(
    'dip',
    (dip) => {
      if (!view.recorder) $('#acq-dip').value = dip;
    },
    'acquire',
  );
  return {
    /** @param {Core} core */
    async start(core) {
      view.core = core;
      if (state.get('dip')) $('#acq-dip').value = state.get('dip');
      view.log = await openRawLog();
      $('#acq-store').textContent = `Raw log: ${STORE_NAMES[view.log.kind]}.`;
      await offerResume(view);
      locked(view);
    },
    show: () => view.recorder && render(view),
  };
}

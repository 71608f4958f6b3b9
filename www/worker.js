// Calibration off the main thread: reads the File here (large files never cross as text),
// makes one call into the wasm core and posts progress, the report or err.message.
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

self.onmessage = async ({ data: msg }) => {
  if (msg.type === 'init') return void initOnce(msg.wasm);
  const post = (m, transfer) => self.postMessage({ id: msg.id, ...m }, transfer ?? []);
  try {
    await initOnce();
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
    // a trap (panic) leaves the instance unusable: the page starts a fresh worker
    post({ type: 'error', message: err?.message || String(err), fatal: err instanceof WebAssembly.RuntimeError });
  }
};

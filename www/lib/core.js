// Loads the wasm core: from pkg/ on the served page, or from the blocks that
// scripts/single-file.mjs inlines into dist/drillcal.html (recognized by #drillcal-wasm).
// The glue is bundled into app.js (and into the single file) with the page's modules.
import * as wasm from '../pkg/drillcal.js';

function base64Bytes(b64) {
  const text = b64.replace(/\s+/g, '');
  if (Uint8Array.fromBase64) return Uint8Array.fromBase64(text); // native: ~10× the loop below
  const bin = atob(text);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  return bytes;
}

/**
 * The core: `wasm` (the bindings), `startWorker()` (a worker.js ready to take tasks) and
 * `singleFile` (true in dist/drillcal.html). The fetch and the compilation start before the
 * first await, so they run on other threads while the caller goes on.
 */
export async function loadCore() {
  const inline = document.getElementById('drillcal-wasm');
  if (!inline) {
    // named from the page, not from this module: www/app.js bundles it at another depth
    await wasm.default({ module_or_path: new URL('pkg/drillcal_bg.wasm', document.baseURI) });
    const url = new URL('worker.js', document.baseURI);
    return { wasm, singleFile: false, startWorker: () => new Worker(url, { type: 'module' }) };
  }
  const bytes = base64Bytes(inline.textContent);
  await wasm.default({ module_or_path: bytes });
  // a classic worker: file:// pages may not start module workers from blob: URLs
  const url = URL.createObjectURL(
    new Blob([document.getElementById('drillcal-worker').textContent], { type: 'text/javascript' }),
  );
  return {
    wasm,
    singleFile: true,
    startWorker() {
      const w = new Worker(url);
      w.postMessage({ type: 'init', wasm: bytes }); // the worker cannot fetch the wasm either
      return w;
    },
  };
}

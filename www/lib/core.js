// Loads the wasm core: from pkg/ on the served page, or from the blocks that
// scripts/single-file.mjs inlines into dist/drillcal.html (recognized by #drillcal-wasm).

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
 * `singleFile` (true in dist/drillcal.html).
 */
export async function loadCore() {
  const wasm = await import('../pkg/drillcal.js'); // bundled in the single file
  const inline = document.getElementById('drillcal-wasm');
  if (!inline) {
    await wasm.default();
    const url = new URL('../worker.js', import.meta.url);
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

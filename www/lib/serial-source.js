// The Acquire view's sources: one reader for a Web Serial port and for the Demo device,
// which is a stand-in port of the same shape (open(), a `readable` stream of bytes,
// close()) fed by worker.js playing the core's simulated stream at its `t` timing. The
// reader only moves bytes: it decodes them as text (UTF-8, a character split across
// reads kept whole) and hands each chunk on as it came; the core frames and parses.

/**
 * What the reader needs of a port: the Web Serial SerialPort's shape.
 * @typedef {{open(o: object): Promise<void>, close(): Promise<void>, readable: ReadableStream<Uint8Array> | null,
 *   demo?: boolean}} PortLike
 * How a read ended: 'stopped' (the page's Disconnect), 'ended' (the stream closed: the
 * Demo device's last line), or 'lost' (the port vanished) with the browser's error.
 * @typedef {{how: 'stopped' | 'ended' | 'lost', error?: Error}} ReadEnd
 */

/** Where Web Serial can be used here, in words for the view (null: it can). */
export function serialSupport() {
  if (!window.isSecureContext)
    return 'Web Serial needs a secure context (https:// or http://localhost); this page has none.';
  if (!('serial' in navigator))
    return 'This browser has no Web Serial (Chromium-based desktop browsers have it): use the Demo device, or the CLI (drillcal acquire --port).';
  return null;
}

/**
 * Opens `port` (8N1 at `baudRate`) and reads it until it ends, giving each decoded text
 * chunk to `onChunk` at once (never awaited: the port's buffer must not overrun while a
 * chunk is stored). `stop()` ends the read; `ended` resolves with how it ended.
 * @param {PortLike} port
 * @param {{baudRate: number, onChunk: (text: string) => void}} how
 * @returns {Promise<{stop: () => Promise<void>, ended: Promise<ReadEnd>}>}
 */
export async function readPort(port, { baudRate, onChunk }) {
  await port.open({ baudRate, dataBits: 8, stopBits: 1, parity: 'none', flowControl: 'none', bufferSize: 65536 });
  let reader = null;
  let stopping = false;
  const decoder = new TextDecoder();
  async function loop() {
    // a port whose read hit a framing or parity error gives a new stream: read on
    while (port.readable && !stopping) {
      reader = port.readable.getReader();
      try {
        for (;;) {
          const { value, done } = await reader.read();
          if (done) return { how: stopping ? 'stopped' : 'ended' };
          const text = decoder.decode(value, { stream: true });
          if (text) onChunk(text);
        }
      } catch (error) {
        if (stopping) return { how: 'stopped' };
        if (!port.readable || error?.name === 'NetworkError') return { how: 'lost', error };
        // BufferOverrunError, BreakError, FramingError, ParityError: the port reads on
      } finally {
        reader.releaseLock();
      }
    }
    return { how: stopping ? 'stopped' : 'lost' };
  }
  const ended = loop().then(async (end) => {
    const tail = decoder.decode();
    if (tail) onChunk(tail);
    await port.close().catch(() => {}); // a lost port cannot be closed: nothing to free
    return /** @type {ReadEnd} */ (end);
  });
  return {
    ended,
    async stop() {
      stopping = true;
      await reader?.cancel().catch(() => {});
      await ended;
    },
  };
}

/**
 * The Demo device: a port whose bytes are the core's DemoDevice text (its simulated stream,
 * or in adaptive mode its operator following the session), played by a worker at its `t`
 * timing (`speed` × real time; Infinity: as fast as it is read) in pieces the size of a
 * serial read, from character `from` on (a session resumed or reconnected goes on where the
 * device stopped). `follow(snapshot)` hands the session's next orientation to the operator
 * as one reads it off the screen (the core's device ignores it for a fixed profile); the
 * orientations asked so far come back through `onAsked`, for the page to keep with the
 * session (options.asked rebuilds the same device).
 * @param {() => Worker} startWorker
 * @param {{options: object, speed: number, from?: number, onAsked?: (asked: object[]) => void}} play
 * @returns {PortLike & {follow(snapshot: {next: {ai: number, am: number, ao: number} | null, stations: unknown[], done: boolean}): void}}
 */
export function demoPort(startWorker, { options, speed, from = 0, onAsked }) {
  let worker = null;
  const port = {
    demo: true,
    readable: null,
    async open() {
      worker = startWorker();
      const encoder = new TextEncoder();
      port.readable = new ReadableStream({
        start(controller) {
          worker.onmessage = ({ data: m }) => {
            if (m.type === 'chunk') controller.enqueue(encoder.encode(m.text));
            else if (m.type === 'asked') onAsked?.(m.asked);
            else if (m.type === 'end') controller.close();
            else if (m.type === 'error') controller.error(Object.assign(new Error(m.message), { detail: m.detail }));
          };
          worker.onerror = (e) => {
            e.preventDefault();
            controller.error(new Error(`the Demo device's worker failed${e.message ? `: ${e.message}` : ''}`));
          };
          worker.postMessage({ type: 'demo', id: 1, options, speed, from });
        },
        cancel: () => worker?.terminate(),
      });
    },
    follow({ next, stations, done }) {
      if (done) worker?.postMessage({ type: 'demo-end', id: 1 });
      else if (next) worker?.postMessage({ type: 'demo-go', id: 1, stations: stations.length, ...next });
    },
    async close() {
      worker?.terminate();
      worker = null;
    },
  };
  return port;
}

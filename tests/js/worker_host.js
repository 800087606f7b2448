// Runs web/lib/worker.js inside node:worker_threads with the little of a browser worker's global
// scope that it uses (self, postMessage, onmessage), for tests/js/worker.test.js.
import { readFileSync } from 'node:fs';
import { parentPort, workerData } from 'node:worker_threads';

globalThis.self = globalThis;
globalThis.postMessage = (message, transfer) => {
  parentPort.postMessage(message, transfer);
  // Report whether the transferred buffers left this thread (a transfer detaches them here).
  if (message.type === 'level')
    parentPort.postMessage({
      type: 'transferCheck',
      count: transfer.length,
      detached: transfer.every((b) => b.byteLength === 0),
    });
};
// The Emscripten glue takes its Node path in worker_threads (process exists) and reads __dirname.
globalThis.__dirname = new URL('../../web/dist/', import.meta.url).pathname;
// The browser entry fetches the .wasm, which Node's fetch cannot do from a file: URL. By default
// the shared module is instantiated from bytes first, and the worker's own createDecoder() call
// reuses it. With workerData.moduleDelayMs the worker loads the module itself, as in a browser,
// through a fetch that serves the .wasm file after that delay: requests then arrive while the
// module is still loading.
const wasmUrl = new URL('../../web/dist/tetspray_decoder.wasm', import.meta.url);
const delay = workerData?.moduleDelayMs;
if (delay) {
  const networkFetch = globalThis.fetch;
  globalThis.fetch = async (url, init) => {
    if (String(url) !== wasmUrl.href) return networkFetch(url, init);
    await new Promise((resolve) => setTimeout(resolve, delay));
    return new Response(readFileSync(wasmUrl), { headers: { 'content-type': 'application/octet-stream' } });
  };
} else {
  const { createDecoder } = await import('../../web/lib/index.js');
  (await createDecoder({ wasmBinary: readFileSync(wasmUrl) })).dispose();
}
await import('../../web/lib/worker.js');
parentPort.on('message', (data) => self.onmessage({ data }));
parentPort.postMessage({ type: 'ready' });

// tetspray for browsers and workers (the package's default entry; Node gets index.node.js).
// Imports no Node built-in, directly or indirectly.
//
// Finding the package's own files (the .wasm and the worker) when the package is bundled:
// - served as it is, or bundled by a bundler that follows `new URL('literal', import.meta.url)`
//   and `new Worker(new URL(...))` (Vite, webpack 5, Parcel, Rollup with its URL plugin), the
//   .wasm is fetched (streaming compilation where the server sends application/wasm) and the
//   worker started from the files the bundler copied;
// - bundled by a bundler that leaves those expressions alone (esbuild), they would point next to
//   the bundle, where nothing was copied: then copies embedded in JS modules are used
//   (web/dist/tetspray_decoder.wasm.js, tetspray_worker.js, made by web/build.mjs; only loaded
//   in that case, through dynamic imports that such a bundler bundles);
// - options.wasmUrl, wasmBinary and workerUrl override both (for a strict Content-Security-Policy
//   that forbids blob: workers, or for files served from elsewhere).
import { createDecoder as createDecoderBy } from './browser.js';
import { decodeStreamWith } from './core.js';

// The .wasm as the bundler left the URL (a function: import.meta.url is a blob: URL in a worker
// started from embedded code, which cannot be a base URL).
function packagedWasmUrl() {
  try {
    return new URL('../dist/tetspray_decoder.wasm', import.meta.url);
  } catch {
    return null;
  }
}

/**
 * Whether `new URL(…, import.meta.url)` finds the package's files: this module is the package's own
 * web/lib/index.js, or a bundler rewrote the .wasm's URL (to its own asset name).
 */
function packagedFilesFound() {
  const wasm = packagedWasmUrl();
  if (!wasm) return false;
  if (new URL(import.meta.url).pathname.endsWith('/lib/index.js')) return true;
  return !wasm.pathname.endsWith('/dist/tetspray_decoder.wasm');
}

function base64Bytes(text) {
  const binary = atob(text);
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
  return bytes;
}

let embeddedWasm = null;
/** The .wasm bytes embedded in web/dist/tetspray_decoder.wasm.js (loaded once). */
function embeddedWasmBinary() {
  embeddedWasm ??= import('../dist/tetspray_decoder.wasm.js').then(
    (m) => base64Bytes(m.default),
    (e) => {
      embeddedWasm = null;
      throw new Error(`tetspray: cannot load the embedded WebAssembly (${e.message ?? e}); set options.wasmUrl`);
    },
  );
  return embeddedWasm;
}

/**
 * Creates a decoder. The WebAssembly module is instantiated on the first call and shared by every
 * later decoder in this page or worker (options.wasmBinary and options.wasmUrl matter only then).
 * @param {import('./tetspray.d.ts').DecoderOptions} [options]
 * @returns {Promise<import('./tetspray.d.ts').Decoder>}
 */
export async function createDecoder(options = {}) {
  if (!options.wasmBinary && !options.wasmUrl && !packagedFilesFound())
    options = { ...options, wasmBinary: await embeddedWasmBinary() };
  return createDecoderBy(options);
}

/**
 * Decodes a Response or ReadableStream as it arrives; onLevel gets copies of every level in order.
 * Resolves with the decoder (complete); on an error or a cut-short stream, rejects with the message
 * and disposes the decoder (levels already delivered stay valid: they are copies).
 */
export function decodeStream(source, onLevel, options) {
  return decodeStreamWith(createDecoder, source, onLevel, options ?? {});
}

// A module worker that waits for the URL of the real worker code (a blob: URL of the embedded
// copy, which loads asynchronously) and keeps the requests that come meanwhile, so that
// decodeInWorker can hand out its Worker at once.
const bootstrapSource = `let queue = [];
let starting = false;
self.onmessage = (e) => {
  if (!starting && e.data && e.data.type === 'tetspray:start') {
    starting = true;
    // The worker's module sets its own onmessage as it runs; the requests kept go to it after.
    import(e.data.url).then(
      () => { const waiting = queue; queue = null; for (const data of waiting) self.onmessage({ data }); },
      (err) => self.postMessage({ type: 'error', message: 'tetspray: the worker could not start: ' + err.message, lodCount: 0 }));
  } else if (queue) queue.push(e.data);
};`;

function startEmbeddedWorker() {
  const bootUrl = URL.createObjectURL(new Blob([bootstrapSource], { type: 'text/javascript' }));
  const worker = new Worker(bootUrl, { type: 'module' });
  URL.revokeObjectURL(bootUrl);
  import('../dist/tetspray_worker.js').then(
    (m) => {
      const url = URL.createObjectURL(new Blob([m.default], { type: 'text/javascript' }));
      worker.postMessage({ type: 'tetspray:start', url });
    },
    (e) => worker.dispatchEvent(new ErrorEvent('error', { message: `cannot load the embedded worker: ${e.message}` })),
  );
  return worker;
}

function startWorker(options) {
  if (options.workerUrl) return { worker: new Worker(options.workerUrl, { type: 'module' }), embedded: false };
  if (!packagedFilesFound()) return { worker: startEmbeddedWorker(), embedded: true };
  // One expression, as bundlers that bundle workers recognise it.
  return { worker: new Worker(new URL('./worker.js', import.meta.url), { type: 'module' }), embedded: false };
}

function isResponse(source) {
  return (typeof Response !== 'undefined' && source instanceof Response) ||
    (source && typeof source === 'object' && 'ok' in source && 'body' in source && 'headers' in source);
}

// Reads a Response (or a promise of one) in this thread and posts its bytes to the worker as they
// come: the download can start before the worker and its module are ready, and the worker keeps
// the bytes until its decoder is.
async function forwardResponse(source, worker, request, job) {
  const post = (m, transfer) => !job.finished && worker.postMessage(m, transfer ?? []);
  let response;
  try {
    response = await source;
  } catch (e) {
    post({ ...request, contentLength: undefined });
    return post({ type: 'end', error: e && e.message ? e.message : String(e) });
  }
  if (job.finished) return response.body?.cancel().catch(() => {});
  const length = response.headers?.get?.('content-length');
  post({ ...request, contentLength: length == null || !(Number(length) >= 0) ? null : Number(length) });
  if (!response.ok)
    return post({ type: 'end', error: `HTTP ${response.status} ${response.statusText} for ${response.url || request.label}`.trim() });
  if (!response.body) return post({ type: 'end', error: `no response body for ${response.url || request.label}` });
  const reader = response.body.getReader();
  job.reader = reader;
  try {
    for (;;) {
      const { done, value } = await reader.read();
      if (done || job.finished) break;
      const bytes = value.byteOffset === 0 && value.byteLength === value.buffer.byteLength
        ? value.buffer : value.slice().buffer;
      post({ type: 'chunk', bytes }, [bytes]);
    }
    post({ type: 'end' });
  } catch (e) {
    post({ type: 'end', error: e && e.message ? e.message : String(e) });
  }
}

/**
 * Decodes `source` in a new module worker: a URL (fetched by the worker), or a Response or a
 * promise of one (read here and its bytes passed on, so that a download started early is used).
 * Levels arrive in onMessage with their ArrayBuffers transferred (not copied). The worker is
 * terminated after the 'done' or 'error' message, or by cancel() (after which no message arrives).
 */
export function decodeInWorker(source, onMessage, options = {}) {
  const { worker, embedded } = startWorker(options);
  const job = { finished: false, reader: null };
  const finish = () => {
    if (job.finished) return;
    job.finished = true;
    worker.terminate();
    job.reader?.cancel().catch(() => {});
  };
  worker.onmessage = (event) => {
    if (job.finished) return;
    const message = event.data;
    const last = message.type === 'done' || message.type === 'error';
    try {
      onMessage(message);
    } finally {
      if (last) finish();
    }
  };
  worker.onerror = (event) => {
    if (job.finished) return;
    if (event.preventDefault) event.preventDefault();
    const message = `tetspray: the worker failed${event.message ? `: ${event.message}` : ''}`;
    try {
      onMessage({ type: 'error', message, lodCount: 0 });
    } finally {
      finish();
    }
  };
  // The worker would resolve a relative URL against its own script; the caller means the page's.
  const base = globalThis.document?.baseURI ?? globalThis.location?.href;
  const absolute = (u) => (base ? new URL(u, base).href : String(u));
  const request = { maxLod: options.maxLod };
  if (options.wasmUrl) request.wasmUrl = absolute(options.wasmUrl);
  const send = (wasmBinary) => {
    if (job.finished) return;
    if (wasmBinary) request.wasmBinary = wasmBinary;
    if (isResponse(source) || (source && typeof source.then === 'function'))
      forwardResponse(source, worker, { ...request, type: 'decodeChunks' }, job);
    else worker.postMessage({ ...request, type: 'decode', url: absolute(source) });
  };
  if (options.wasmBinary) send(options.wasmBinary);
  else if (!options.wasmUrl && (embedded || !packagedFilesFound()))
    embeddedWasmBinary().then(send, (e) => worker.dispatchEvent(new ErrorEvent('error', { message: e.message })));
  else send(null);
  return {
    worker,
    cancel() {
      if (job.finished) return;
      worker.postMessage({ type: 'cancel' });
      finish();
    },
  };
}

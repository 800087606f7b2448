// The tetspray module worker (`new Worker(url, { type: 'module' })`; decodeInWorker starts it).
// Requests and messages: WorkerRequest and WorkerMessage in tetspray.d.ts. One decode at a time: a
// new 'decode', 'decodeBytes' or 'decodeChunks' cancels the running one, and a cancelled decode
// posts nothing more. 'decodeChunks' takes its bytes from the 'chunk' messages that follow it (the
// page's own download), up to an 'end'; they are kept while the module loads.
// Each 'level' message carries copies made for it, with their ArrayBuffers in the transfer list.
import { createDecoder } from './browser.js';
import { appendEachLevel, cutShortMessage } from './core.js';

// Bytes of a 'decodeBytes' request are fed in pieces of this size, for 'progress' messages and
// so that a 'cancel' can come in between.
const BYTES_PIECE = 1 << 20;

let job = null;

function transferList(level) {
  const list = [level.positions.buffer, level.tets.buffer, level.boundaryTriangles.buffer, level.boundaryTets.buffer];
  for (const name of Object.keys(level.fields)) list.push(level.fields[name].buffer);
  for (const name of Object.keys(level.regions)) list.push(level.regions[name].buffer);
  for (const name of Object.keys(level.cellFields)) list.push(level.cellFields[name].buffer);
  return list;
}

function messageOf(e) {
  return e && e.message ? e.message : String(e);
}

async function run(current, request) {
  const post = (message, transfer) => {
    if (!current.cancelled) self.postMessage(message, transfer ?? []);
  };
  let decoder = null;
  let headerSent = false;
  const sendHeader = () => {
    if (headerSent || decoder.totalLods === 0) return;
    headerSent = true;
    post({
      type: 'header',
      totalLods: decoder.totalLods,
      finalVertexCount: decoder.finalVertexCount,
      finalTetCount: decoder.finalTetCount,
      streamBytes: decoder.streamBytes,
      fields: decoder.fieldInfo,
      regionSets: decoder.regionSets,
      cellFields: decoder.cellFieldInfo,
    });
  };
  let received = 0;
  let contentLength; // the response's Content-Length (null without one); undefined for bytes
  // Feeds bytes; returns true once everything wanted is decoded.
  const feed = (bytes) => {
    received += bytes.byteLength;
    const ok = appendEachLevel(decoder, bytes, (level) => {
      sendHeader();
      post({ type: 'level', level }, transferList(level));
    });
    sendHeader();
    const progress = { type: 'progress', bytesReceived: received, totalBytes: decoder.streamBytes };
    if (contentLength !== undefined) progress.contentLength = contentLength;
    post(progress);
    if (!ok) throw new Error(decoder.error ?? 'tetspray: decoding failed');
    return decoder.complete;
  };
  // The download starts at once, while the module loads: the first level comes sooner.
  if (request.type === 'decodeChunks') contentLength = request.contentLength;
  const responsePromise =
    request.type === 'decode' ? fetch(request.url, { signal: current.controller.signal }) : null;
  responsePromise?.catch(() => {});  // its failure is reported where it is awaited
  try {
    const options = { maxLod: request.maxLod };
    if (request.wasmBinary) options.wasmBinary = request.wasmBinary;
    if (request.wasmUrl) options.wasmUrl = request.wasmUrl;
    decoder = await createDecoder(options);
    if (current.cancelled) return;
    if (request.type === 'decodeChunks') {
      for (;;) {
        const piece = await current.chunks.next();
        if (current.cancelled || piece.done) break;
        if (feed(new Uint8Array(piece.bytes))) break;
      }
    } else if (request.type === 'decodeBytes') {
      const all = new Uint8Array(request.bytes);
      for (let at = 0; at < all.length && !current.cancelled; at += BYTES_PIECE) {
        if (feed(all.subarray(at, at + BYTES_PIECE))) break;
        // Let a 'cancel' (or a new request) in between pieces.
        await new Promise((resolve) => setTimeout(resolve, 0));
      }
    } else {
      const response = await responsePromise;
      if (!response.ok) throw new Error(`HTTP ${response.status} ${response.statusText} for ${request.url}`.trim());
      if (!response.body) throw new Error(`no response body for ${request.url}`);
      const length = response.headers.get('content-length');
      contentLength = length === null || !(Number(length) >= 0) ? null : Number(length);
      const reader = response.body.getReader();
      try {
        for (;;) {
          const { done, value } = await reader.read();
          if (done || current.cancelled) break;
          if (feed(value)) break;
        }
      } finally {
        reader.cancel().catch(() => {});
      }
    }
    if (current.cancelled) return;
    if (decoder.error) throw new Error(decoder.error);
    if (!decoder.complete) throw new Error(cutShortMessage(decoder));
    post({ type: 'done', lodCount: decoder.lodCount });
  } catch (e) {
    post({ type: 'error', message: messageOf(e), lodCount: decoder ? decoder.lodCount : 0 });
  } finally {
    if (decoder) decoder.dispose();
    if (job === current) job = null;
  }
}

// The 'chunk' messages of a 'decodeChunks' decode, queued until the decoder takes them.
class ChunkQueue {
  constructor() {
    this.items = [];
    this.wake = null;
  }

  push(item) {
    this.items.push(item);
    this.wake?.();
    this.wake = null;
  }

  async next() {
    while (!this.items.length) await new Promise((resolve) => (this.wake = resolve));
    const item = this.items.shift();
    if (item.error) throw new Error(item.error);
    return item;
  }
}

function cancel() {
  if (!job) return;
  job.cancelled = true;
  job.controller.abort();
  job = null;
}

self.onmessage = (event) => {
  const request = event.data;
  if (!request || typeof request !== 'object') return;
  if (request.type === 'cancel') {
    cancel();
  } else if (request.type === 'decode' || request.type === 'decodeBytes' || request.type === 'decodeChunks') {
    cancel();
    job = { cancelled: false, controller: new AbortController(), chunks: new ChunkQueue() };
    run(job, request);
  } else if (request.type === 'chunk') {
    job?.chunks.push({ done: false, bytes: request.bytes });
  } else if (request.type === 'end') {
    job?.chunks.push({ done: true, error: request.error });
  } else {
    const message = `tetspray worker: unknown request type '${request.type}'`;
    self.postMessage({ type: 'error', message, lodCount: 0 });
  }
};

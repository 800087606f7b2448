// tetspray's decoder for browsers and workers, finding the .wasm by URL only: options.wasmBinary,
// options.wasmUrl, or the package's own file next to this module (new URL(…, import.meta.url),
// which Vite, webpack 5, Parcel and Rollup's URL plugin follow). The worker imports this module;
// pages import index.js, which adds the embedded copy for bundlers that do not (esbuild). No
// dynamic import here: bundlers may build workers in formats that cannot split code (Vite's iife).
import { createDecoderWith, decodeStreamWith } from './core.js';

function toBytes(b) {
  return b instanceof ArrayBuffer ? b : new Uint8Array(b.buffer, b.byteOffset, b.byteLength);
}

async function fetchWasm(url, imports) {
  const response = await fetch(url, { credentials: 'same-origin' });
  if (!response.ok)
    throw new Error(`tetspray: cannot fetch the decoder's WebAssembly from ${url}: HTTP ${response.status}`);
  // Streaming compilation needs the application/wasm type; other servers get the plain path.
  const type = response.headers.get('content-type') ?? '';
  if (typeof WebAssembly.instantiateStreaming === 'function' && type.split(';')[0].trim() === 'application/wasm')
    return WebAssembly.instantiateStreaming(response, imports);
  return WebAssembly.instantiate(await response.arrayBuffer(), imports);
}

const browserLoader = {
  async instantiate(imports, options) {
    if (options.wasmBinary) return WebAssembly.instantiate(toBytes(options.wasmBinary), imports);
    if (options.wasmUrl) return fetchWasm(options.wasmUrl, imports);
    // Written as one expression so that bundlers see the asset and copy it.
    return fetchWasm(new URL('../dist/tetspray_decoder.wasm', import.meta.url), imports);
  },
};

/**
 * Creates a decoder. The WebAssembly module is instantiated on the first call and shared by every
 * later decoder in this page or worker (options.wasmBinary and options.wasmUrl matter only then).
 * @param {import('./tetspray.d.ts').DecoderOptions} [options]
 * @returns {Promise<import('./tetspray.d.ts').Decoder>}
 */
export function createDecoder(options) {
  return createDecoderWith(browserLoader, options ?? {});
}

/**
 * Decodes a Response or ReadableStream as it arrives; onLevel gets copies of every level in order.
 * Resolves with the decoder (complete); on an error or a cut-short stream, rejects with the message
 * and disposes the decoder (levels already delivered stay valid: they are copies).
 */
export function decodeStream(source, onLevel, options) {
  return decodeStreamWith(createDecoder, source, onLevel, options ?? {});
}

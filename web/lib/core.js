// The environment-independent part of the tetspray JS API: the Decoder over the WebAssembly
// module's C API (decoder/tetspray.h), decodeStream, and the module cache. The entries index.js
// (browser, worker) and index.node.js (Node) differ only in how they get the .wasm bytes, so this
// file imports nothing but the Emscripten glue, which itself imports nothing.
import createTetsprayModule from '../dist/tetspray_decoder.mjs';

const UINT32_MAX = 0xffffffff;
const STATUS_COMPLETE = 1;
const STATUS_ERROR = 2;
const E_OUT_OF_MEMORY = 9;
// Header layout (docs/FORMAT.md section 3): header length at byte 8, u64 stream length at 12.
const HEADER_LENGTH_OFFSET = 8;
const STREAM_LENGTH_OFFSET = 12; // versions 2 to 4: a u64; version 5: a varint at 14
const COMPACT_STREAM_LENGTH_OFFSET = 14;
const KEPT_HEADER_BYTES = 24; // enough for either
const CHUNK_PREFIX_BYTES = 5;

// One module per page, worker or process: every decoder lives in its memory. A failed
// instantiation is forgotten so that a later call can try again (e.g. after a network error).
let modulePromise = null;

/**
 * The instantiated module, shared by all decoders. `loader.instantiate(imports)` resolves with a
 * WebAssembly.Instance (or the {instance, module} pair); `loader.callFactory`, if given, wraps the
 * call of the Emscripten factory.
 * @returns {Promise<object>}
 */
export function getModule(loader) {
  if (!modulePromise) {
    modulePromise = instantiate(loader).then(
      (m) => ({ m, poisoned: null }),
      (e) => {
        modulePromise = null;
        throw e;
      },
    );
  }
  return modulePromise;
}

function instantiate(loader) {
  return new Promise((resolve, reject) => {
    const moduleArg = {
      // The instance is made here rather than by the glue so that the .wasm comes from where the
      // caller says (options.wasmUrl, options.wasmBinary, node:fs) with errors that say what failed.
      instantiateWasm(imports, receiveInstance) {
        Promise.resolve()
          .then(() => loader.instantiate(imports))
          .then((r) => receiveInstance(r instanceof WebAssembly.Instance ? r : r.instance), reject);
        return {};
      },
      // Given, so that the glue does not resolve the .wasm against its import.meta.url, which is
      // not a valid base where the module runs from embedded code (a blob: worker).
      locateFile: (file) => file,
      // The glue prints only when the module aborts (out of memory); that becomes an error message.
      print() {},
      printErr() {},
    };
    const call = () => createTetsprayModule(moduleArg);
    const ready = loader.callFactory ? loader.callFactory(call) : call();
    Promise.resolve(ready).then(resolve, (e) => reject(e instanceof Error ? e : new Error(String(e))));
  });
}

function readU32(bytes, at) {
  return (bytes[at] | (bytes[at + 1] << 8) | (bytes[at + 2] << 16) | (bytes[at + 3] << 24)) >>> 0;
}

// The value of the LEB128 varint in bytes[0 .. n) (docs/FORMAT.md §4): up to 5 bytes, so up to
// 2^35 - 1 here; the decoder refuses what is malformed, this only chooses piece sizes.
function readVarint(bytes, n) {
  let value = 0;
  let scale = 1;
  for (let k = 0; k < n; ++k) {
    value += (bytes[k] & 0x7f) * scale;
    scale *= 128;
  }
  return value;
}

/**
 * Follows the stream's framing (the header length, then [u32 payload length][u8 type] chunk
 * prefixes, or from version 6 a varint payload length) to find where each header or chunk ends,
 * so that callers can append exactly up to a level's last byte and see every level. It only chooses piece sizes: the decoder judges the bytes,
 * so nonsense framing (a hostile stream) merely gives pieces that do not line up.
 */
export class Framing {
  constructor() {
    this.offset = 0; // stream bytes seen
    this.end = -1; // where the current header or chunk ends, -1 while its length is unknown
    this.prefix = new Uint8Array(HEADER_LENGTH_OFFSET + 4); // the bytes that give a piece's length
    this.prefixLength = 0;
    this.headerBytes = new Uint8Array(KEPT_HEADER_BYTES); // the first bytes (for the stream length)
  }

  /** Splits `chunk` (the next stream bytes) into pieces that end where headers or chunks end. */
  split(chunk) {
    const pieces = [];
    let start = 0;
    let i = 0;
    while (i < chunk.length) {
      if (this.end < 0) {
        // Collect the bytes that give this piece's length: version 6's chunk prefix is a varint
        // (its last byte below 0x80, at most 5 bytes), earlier versions' 5 bytes.
        const varint = this.offset > 0 && this.version() >= 6;
        const need = this.offset === 0 ? HEADER_LENGTH_OFFSET + 4 : CHUNK_PREFIX_BYTES;
        let ended = false;
        while (i < chunk.length && this.prefixLength < need && !ended) {
          const b = chunk[i++];
          if (this.offset + this.prefixLength < KEPT_HEADER_BYTES) {
            this.headerBytes[this.offset + this.prefixLength] = b;
          }
          this.prefix[this.prefixLength++] = b;
          ended = varint && b < 0x80;
        }
        if (this.prefixLength < need && !ended) break;
        const start0 = this.offset;
        const length =
          this.offset === 0
            ? readU32(this.prefix, HEADER_LENGTH_OFFSET)
            : varint
              ? this.prefixLength + readVarint(this.prefix, this.prefixLength)
              : CHUNK_PREFIX_BYTES + readU32(this.prefix, 0);
        this.end = start0 + Math.max(length, this.prefixLength);
        this.offset += this.prefixLength;
        this.prefixLength = 0;
        continue;
      }
      // Inside a header or chunk whose end is known.
      const take = Math.min(chunk.length - i, this.end - this.offset);
      for (let k = 0; k < take && this.offset + k < KEPT_HEADER_BYTES; ++k) {
        this.headerBytes[this.offset + k] = chunk[i + k];
      }
      i += take;
      this.offset += take;
      if (this.offset === this.end) {
        this.end = -1;
        pieces.push(chunk.subarray(start, i));
        start = i;
      }
    }
    if (start < chunk.length) pieces.push(chunk.subarray(start));
    return pieces;
  }

  /** The stream's format version, from its header. */
  version() {
    return this.headerBytes[4] | (this.headerBytes[5] << 8);
  }

  /** The declared stream length (exact, also above 2^32), or 0 before it has arrived. */
  streamBytes() {
    const version = this.version();
    if (version >= 5) {
      // An unsigned LEB128 varint (docs/FORMAT.md §3), at most 10 bytes.
      let value = 0;
      let scale = 1;
      for (let i = COMPACT_STREAM_LENGTH_OFFSET; i < KEPT_HEADER_BYTES; ++i) {
        if (this.seen() <= i) return 0;
        const b = this.headerBytes[i];
        value += (b & 0x7f) * scale;
        if (!(b & 0x80)) return value;
        scale *= 128;
      }
      return 0;
    }
    if (this.seen() < 20) return 0;
    const lo = readU32(this.headerBytes, STREAM_LENGTH_OFFSET);
    const hi = readU32(this.headerBytes, STREAM_LENGTH_OFFSET + 4);
    return hi * 4294967296 + lo;
  }

  seen() {
    return this.offset + this.prefixLength;
  }
}

function asBytes(chunk) {
  if (chunk instanceof Uint8Array) return chunk;
  if (chunk instanceof ArrayBuffer) return new Uint8Array(chunk);
  if (ArrayBuffer.isView(chunk)) return new Uint8Array(chunk.buffer, chunk.byteOffset, chunk.byteLength);
  throw new TypeError('tetspray: stream bytes must be a Uint8Array');
}

function checkMaxLod(maxLod) {
  if (maxLod === undefined) return UINT32_MAX;
  if (!Number.isInteger(maxLod) || maxLod < 0 || maxLod > UINT32_MAX)
    throw new RangeError(`tetspray: maxLod must be an integer in 0..${UINT32_MAX}, not ${maxLod}`);
  return maxLod;
}

/**
 * A decoder over one wasm-side tetspray_decoder. Arrays from current()/level() are copies (each
 * with its own ArrayBuffer, safe to keep and to transfer); arrays from view() are views into the
 * module's memory, valid only until the next call into the module by any decoder (append() replaces
 * the level, and any call can grow the memory, which detaches the views).
 */
export class Decoder {
  /** @internal Use createDecoder(). */
  constructor(shared, maxLod) {
    this._shared = shared;
    this._m = shared.m;
    this._d = this._m._tetspray_decoder_create(maxLod) >>> 0;
    if (!this._d) throw new Error('tetspray: out of memory creating a decoder');
    // Scratch for out-parameters: 6 doubles of bounds, then one u32 count.
    this._scratch = this._m._malloc(64) >>> 0;
    if (!this._scratch) {
      this._m._tetspray_decoder_destroy(this._d);
      throw new Error('tetspray: out of memory creating a decoder');
    }
    this._framing = new Framing();
    this._jsError = null; // an error raised on the JS side (out of memory, a module abort)
    this._fieldInfo = null;
    this._cellInfo = null;
    this._bounds = null;
    this._disposed = false;
    // The counts after the last good call, reported once the module is not trusted any more.
    this._counts = { lods: 0, totalLods: 0, vertices: 0, tets: 0 };
  }

  _live() {
    if (this._disposed) throw new Error('tetspray: the decoder has been disposed');
    if (this._shared.poisoned && !this._jsError) this._jsError = this._shared.poisoned;
    return !this._jsError;
  }

  /**
   * Appends stream bytes (any piece size; the bytes are copied, the chunk may be reused). Returns
   * true while the stream is fine; a malformed stream sets `error` and never throws.
   * @param {Uint8Array} chunk
   */
  append(chunk) {
    chunk = asBytes(chunk);
    if (!this._live()) return false;
    this._framing.split(chunk); // only to follow the header's u64 stream length
    return this._appendUntracked(chunk);
  }

  // append() without the framing tracker, for callers that have passed the bytes through it.
  _appendUntracked(chunk) {
    if (!this._live()) return false;
    const m = this._m;
    if (chunk.length === 0) return m._tetspray_decoder_status(this._d) !== STATUS_ERROR;
    let status;
    try {
      const ptr = m._malloc(chunk.length) >>> 0;
      if (!ptr) {
        this._jsError = `out of memory (a ${chunk.length}-byte piece does not fit in the WebAssembly memory)`;
        return false;
      }
      m.HEAPU8.set(chunk, ptr);
      status = m._tetspray_decoder_append(this._d, ptr, chunk.length);
      m._free(ptr);
    } catch (e) {
      // The module aborted (an allocation failed inside the decoder, which is built without
      // exceptions). Its state is unknown now: every decoder on it fails, and createDecoder()
      // makes a new module.
      const message = `out of memory (the WebAssembly module aborted: ${e && e.message ? e.message : e})`;
      this._shared.poisoned = message;
      this._jsError = message;
      modulePromise = null;
      return false;
    }
    this._fieldInfo = null;
    this._cellInfo = null;
    this._bounds = null;
    this._counts = {
      lods: m._tetspray_decoder_lod_count(this._d) >>> 0,
      totalLods: m._tetspray_decoder_total_lods(this._d) >>> 0,
      vertices: m._tetspray_decoder_final_vertex_count(this._d) >>> 0,
      tets: m._tetspray_decoder_final_tet_count(this._d) >>> 0,
    };
    return status !== STATUS_ERROR;
  }

  /** Complete levels of detail so far (0 before the base mesh, 1 with it). */
  get lodCount() {
    // After a JS-side error the module's memory is not trusted: the counts from the last good call.
    return this._live() ? this._m._tetspray_decoder_lod_count(this._d) >>> 0 : this._counts.lods;
  }

  /** Levels in the whole stream, from its header (0 until the header has arrived). */
  get totalLods() {
    return this._live() ? this._m._tetspray_decoder_total_lods(this._d) >>> 0 : this._counts.totalLods;
  }

  /** True once the whole stream (or maxLod) is decoded. */
  get complete() {
    return this._live() && this._m._tetspray_decoder_status(this._d) === STATUS_COMPLETE;
  }

  /** The error message of a malformed stream, or null. */
  get error() {
    if (!this._live()) return this._jsError;
    if (this._m._tetspray_decoder_status(this._d) !== STATUS_ERROR) return null;
    return this._m.UTF8ToString(this._m._tetspray_decoder_error_message(this._d) >>> 0);
  }

  /** The numeric error code (TETSPRAY_E_* of decoder/tetspray.h), 0 if none. */
  get errorCode() {
    if (!this._live()) return E_OUT_OF_MEMORY;
    return this._m._tetspray_decoder_error(this._d);
  }

  get finalVertexCount() {
    return this._live() ? this._m._tetspray_decoder_final_vertex_count(this._d) >>> 0 : this._counts.vertices;
  }

  get finalTetCount() {
    return this._live() ? this._m._tetspray_decoder_final_tet_count(this._d) >>> 0 : this._counts.tets;
  }

  /** The declared stream length from the header (0 before the header has been parsed). */
  get streamBytes() {
    // The C function returns a u64, which this build cannot pass to JS whole; the framing tracker
    // read the same header bytes.
    return this.totalLods > 0 ? this._framing.streamBytes() : 0;
  }

  /** @returns {{name: string, components: 1 | 3}[]} (a new array each call) */
  get fieldInfo() {
    if (!this._live()) return [];
    if (!this._fieldInfo) {
      const m = this._m;
      const n = m._tetspray_decoder_field_count(this._d) >>> 0;
      const info = [];
      for (let i = 0; i < n; ++i)
        info.push({
          name: m.UTF8ToString(m._tetspray_decoder_field_name(this._d, i) >>> 0),
          components: m._tetspray_decoder_field_components(this._d, i) >>> 0,
        });
      this._fieldInfo = info;
    }
    return this._fieldInfo.map((f) => ({ ...f }));
  }

  // The per-tet data the header names: region set names and cell field descriptions.
  _cells() {
    if (!this._cellInfo) {
      const m = this._m;
      const d = this._d;
      const regions = [];
      const fields = [];
      for (let i = 0, n = m._tetspray_decoder_region_set_count(d) >>> 0; i < n; ++i)
        regions.push(m.UTF8ToString(m._tetspray_decoder_region_set_name(d, i) >>> 0));
      for (let i = 0, n = m._tetspray_decoder_cell_field_count(d) >>> 0; i < n; ++i)
        fields.push({
          name: m.UTF8ToString(m._tetspray_decoder_cell_field_name(d, i) >>> 0),
          components: m._tetspray_decoder_cell_field_components(d, i) >>> 0,
        });
      this._cellInfo = { regions, fields };
    }
    return this._cellInfo;
  }

  /** @returns {string[]} the region label sets, in stream order (a new array each call) */
  get regionSets() {
    return this._live() ? this._cells().regions.slice() : [];
  }

  /** @returns {{name: string, components: 1 | 3}[]} the cell fields (a new array each call) */
  get cellFieldInfo() {
    return this._live() ? this._cells().fields.map((f) => ({ ...f })) : [];
  }

  _boundsArray() {
    if (!this._bounds) {
      this._m._tetspray_decoder_bounds(this._d, this._scratch);
      const f64 = this._m.HEAPF64;
      const at = this._scratch >>> 3;
      this._bounds = [f64[at], f64[at + 1], f64[at + 2], f64[at + 3], f64[at + 4], f64[at + 5]];
    }
    return /** @type {[number, number, number, number, number, number]} */ (this._bounds.slice());
  }

  // The current level's arrays; copy=false gives views into the module's memory. The accessors
  // may allocate (positions, boundary triangles and fields are computed on first use) and so grow
  // the memory, which detaches HEAP views taken before: all pointers are fetched first, and the
  // arrays are made afterwards from the HEAP arrays as they are then.
  _level(copy) {
    if (!this._live()) throw new Error(`tetspray: ${this._jsError}`);
    const m = this._m;
    const d = this._d;
    const lodCount = m._tetspray_decoder_lod_count(d) >>> 0;
    if (lodCount === 0) throw new Error('tetspray: no level of detail is complete yet');
    const vertexCount = m._tetspray_decoder_vertex_count(d) >>> 0;
    const tetCount = m._tetspray_decoder_tet_count(d) >>> 0;
    const f32 = (ptr, n) => {
      if (!ptr || n === 0) return new Float32Array(0);
      const heap = m.HEAPF32;
      return copy ? heap.slice(ptr >>> 2, (ptr >>> 2) + n) : heap.subarray(ptr >>> 2, (ptr >>> 2) + n);
    };
    const u32 = (ptr, n) => {
      if (!ptr || n === 0) return new Uint32Array(0);
      const heap = m.HEAPU32;
      return copy ? heap.slice(ptr >>> 2, (ptr >>> 2) + n) : heap.subarray(ptr >>> 2, (ptr >>> 2) + n);
    };
    const fieldPtrs = [];
    const info = this.fieldInfo;
    for (let i = 0; i < info.length; ++i) fieldPtrs.push(m._tetspray_decoder_field_values(d, i) >>> 0);
    const { regions: regionNames, fields: cellInfo } = this._cells();
    const regionPtrs = regionNames.map((_, i) => m._tetspray_decoder_region_labels(d, i, this._scratch + 48) >>> 0);
    const cellPtrs = cellInfo.map((_, i) => m._tetspray_decoder_cell_field_values(d, i, this._scratch + 48) >>> 0);
    const triPtr = m._tetspray_decoder_boundary_triangles(d, this._scratch + 48) >>> 0;
    const triCount = m.HEAPU32[(this._scratch + 48) >>> 2];
    // The tet of each triangle (for per-tet colours), computed from the triangles just made.
    const triTetPtr = m._tetspray_decoder_boundary_tets(d, this._scratch + 48) >>> 0;
    const triTetCount = m.HEAPU32[(this._scratch + 48) >>> 2];
    const posPtr = m._tetspray_decoder_positions_f32(d) >>> 0;
    const tetPtr = m._tetspray_decoder_tets(d) >>> 0;
    const bounds = this._boundsArray();
    // The decoder caches what the accessors return, so a later accessor never frees an earlier one's.
    const fields = {};
    for (let i = 0; i < info.length; ++i) fields[info[i].name] = f32(fieldPtrs[i], info[i].components * vertexCount);
    // Labels are int32: views of the same memory as HEAPU32 (the module exports no HEAP32).
    const i32 = (ptr, n) => {
      if (!ptr || n === 0) return new Int32Array(0);
      const view = new Int32Array(m.HEAPU32.buffer, ptr, n);
      return copy ? view.slice() : view;
    };
    const regions = {};
    for (let i = 0; i < regionNames.length; ++i) regions[regionNames[i]] = i32(regionPtrs[i], tetCount);
    const cellFields = {};
    for (let i = 0; i < cellInfo.length; ++i)
      cellFields[cellInfo[i].name] = f32(cellPtrs[i], cellInfo[i].components * tetCount);
    return {
      lod: lodCount - 1,
      vertexCount,
      tetCount,
      positions: f32(posPtr, 3 * vertexCount),
      tets: u32(tetPtr, 4 * tetCount),
      boundaryTriangles: u32(triPtr, 3 * triCount),
      boundaryTets: u32(triTetPtr, triTetCount),
      fields,
      regions,
      cellFields,
      bounds,
    };
  }

  /**
   * For streams encoded with --keep-order, once complete: decoded vertex i was input vertex
   * permutation[i] (a copy). null otherwise.
   * @returns {Uint32Array | null}
   */
  permutation() {
    if (!this._live()) return null;
    const m = this._m;
    const ptr = m._tetspray_decoder_permutation(this._d, this._scratch + 48) >>> 0;
    const n = m.HEAPU32[(this._scratch + 48) >>> 2];
    if (!ptr || n === 0) return null;
    return m.HEAPU32.slice(ptr >>> 2, (ptr >>> 2) + n);
  }

  /** The last complete level as copies (valid forever). Throws if no level is complete yet. */
  current() {
    return this._level(true);
  }

  /** level(lodCount - 1) is current(); other levels are gone (the decoder keeps only its last). */
  level(k) {
    const n = this.lodCount;
    if (k !== n - 1 || n === 0)
      throw new RangeError(
        n === 0
          ? `tetspray: level ${k} is not available: no level is complete yet`
          : `tetspray: level ${k} is not available: the decoder holds only its current level ` +
            `${n - 1} (keep copies from current() to step back)`,
      );
    return this._level(true);
  }

  /** The last complete level as views into the module's memory (see the class comment). */
  view() {
    return this._level(false);
  }

  /** Frees the decoder's memory; the decoder is unusable afterwards. Calling it twice is harmless. */
  dispose() {
    if (this._disposed) return;
    this._disposed = true;
    if (!this._shared.poisoned) {
      this._m._tetspray_decoder_destroy(this._d);
      this._m._free(this._scratch);
    }
    this._m = null;
  }
}

/** createDecoder for an entry: the loader says how the .wasm is obtained. */
export async function createDecoderWith(loader, options = {}) {
  const maxLod = checkMaxLod(options.maxLod);
  const shared = await getModule({
    instantiate: (imports) => loader.instantiate(imports, options),
    callFactory: loader.callFactory,
  });
  return new Decoder(shared, maxLod);
}

/**
 * Appends `chunk` in pieces that end at the stream's header and chunk boundaries and calls
 * onLevel(copy) for every level that completes, in order (a piece that completes a level is
 * followed by current(), before the next piece replaces that level). Returns false on an error.
 * @param {Decoder} decoder
 * @param {Uint8Array} chunk
 * @param {(level: object) => void} onLevel
 */
export function appendEachLevel(decoder, chunk, onLevel) {
  chunk = asBytes(chunk);
  for (const piece of decoder._framing.split(chunk)) {
    const before = decoder.lodCount;
    if (!decoder._appendUntracked(piece)) return false;
    if (decoder.lodCount > before) onLevel(decoder.current());
    if (decoder.complete) return true;
  }
  return true;
}

/** The message for a stream that ended before the decoder was complete. */
export function cutShortMessage(decoder) {
  const n = decoder.lodCount;
  const total = decoder.totalLods;
  // Every level but no end: a --keep-order stream cut inside its final permutation chunk.
  if (total > 0 && n === total) return `stream ended before its permutation chunk (all ${total} levels decoded)`;
  return `stream ended before the last level (${n} of ${total} levels)`;
}

function messageOf(e) {
  return e && e.message ? e.message : String(e);
}

/** decodeStream for an entry: `create` is that entry's createDecoder. */
export async function decodeStreamWith(create, source, onLevel, options = {}) {
  if (typeof onLevel !== 'function') throw new TypeError('tetspray: decodeStream needs an onLevel callback');
  let body = source;
  // A Response (also one of another realm or fetch implementation): has ok and body, no getReader.
  const isResponse =
    (typeof Response !== 'undefined' && source instanceof Response) ||
    (source &&
      typeof source === 'object' &&
      typeof source.getReader !== 'function' &&
      'ok' in source &&
      'body' in source);
  if (isResponse) {
    if (!source.ok) throw new Error(`tetspray: HTTP ${source.status} ${source.statusText}`.trim());
    if (!source.body) throw new Error('tetspray: the response has no body');
    body = source.body;
  }
  if (!body || typeof body.getReader !== 'function')
    throw new TypeError('tetspray: decodeStream takes a Response or a ReadableStream');
  const decoder = await create(options);
  const reader = body.getReader();
  const onProgress = options.onProgress;
  let received = 0;
  try {
    for (;;) {
      const { done, value } = await reader.read();
      if (done) break;
      received += value.byteLength;
      const ok = appendEachLevel(decoder, value, (level) => onLevel(level, decoder));
      if (onProgress) onProgress(received, decoder.streamBytes);
      if (!ok) throw new Error(decoder.error ?? 'tetspray: decoding failed');
      if (decoder.complete) {
        // Everything wanted is decoded (maxLod, or the whole stream): stop the download. Bytes
        // after the end of a whole stream would be an error, but nobody reads them.
        await reader.cancel().catch(() => {});
        return decoder;
      }
    }
    if (decoder.error) throw new Error(decoder.error);
    if (!decoder.complete) throw new Error(cutShortMessage(decoder));
    return decoder;
  } catch (e) {
    reader.cancel().catch(() => {});
    decoder.dispose();
    throw e instanceof Error ? e : new Error(messageOf(e));
  } finally {
    try {
      reader.releaseLock();
    } catch {
      // already released or errored
    }
  }
}

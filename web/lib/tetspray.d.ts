// tetspray: decode progressive tetrahedral mesh streams (.spray) in the browser, a worker or Node.
//
// The decoder is WebAssembly compiled from tetspray's C++ core. Feed it bytes as they arrive;
// every complete level of detail (LOD) is decoded at once and can be read between appends.
// Streams are treated as hostile: a malformed one sets `error` and never throws from append().
//
// Copies and views: every Level handed out by current(), level(k), decodeStream's onLevel and the
// worker's 'level' message holds copies (each array with its own ArrayBuffer, valid forever and
// transferable). Only Decoder.view() returns views into the WebAssembly memory, valid until the next
// call into the module by any decoder (the memory is shared and can grow, which detaches old views).

/** A mesh at one level of detail (copies, except from Decoder.view()). */
export interface Level {
  /** Level index: 0 is the base mesh. */
  lod: number;
  vertexCount: number;
  tetCount: number;
  /** x, y, z per vertex (3 * vertexCount). */
  positions: Float32Array;
  /** 4 vertex indices per tet (4 * tetCount), positively oriented. */
  tets: Uint32Array;
  /**
   * 3 vertex indices per boundary triangle, oriented outward (boundaryTriangles.length / 3 of
   * them), in tet order. The decoder keeps the boundary through the splits, so each level's costs
   * about a pass over one byte per tet, not a computation from scratch.
   */
  boundaryTriangles: Uint32Array;
  /**
   * The tet (an index into tets / 4) of each boundary triangle, one per triangle in the same
   * order: for colouring the surface by per-tet data (regions, cellFields).
   */
  boundaryTets: Uint32Array;
  /** Per-vertex fields: components * vertexCount values each (components: see Decoder.fieldInfo). */
  fields: { [name: string]: Float32Array };
  /**
   * Region label sets (materials, subdomains, physical groups): one int32 label per tet. A tet keeps
   * its label from the level that creates it to the last (the label of the input tet it becomes),
   * so each level's array is the first tetCount labels of the last level's. Names: Decoder.regionSets.
   */
  regions: { [name: string]: Int32Array };
  /** Cell fields: components * tetCount values each, tet-major, kept per tet like regions. */
  cellFields: { [name: string]: Float32Array };
  /** Bounding box of the final mesh: [minX, minY, minZ, maxX, maxY, maxZ]. */
  bounds: [number, number, number, number, number, number];
}

export interface FieldInfo {
  name: string;
  components: 1 | 3;
}

export interface DecoderOptions {
  /** Decode levels 0..maxLod only; later bytes are ignored. Default: all. */
  maxLod?: number;
  /**
   * The .wasm bytes, if the caller has them already (skips fetching). Like wasmUrl, used only by the
   * call that instantiates the module (the first one, or the first after a failed one).
   */
  wasmBinary?: ArrayBuffer | Uint8Array;
  /**
   * Where to fetch the .wasm from; default: web/dist/tetspray_decoder.wasm next to the package's
   * module (new URL('../dist/tetspray_decoder.wasm', import.meta.url), which Vite, webpack 5, Parcel
   * and Rollup's URL plugin follow and copy). Bundled by a bundler that leaves that expression
   * alone (esbuild), the browser entry uses the copy embedded in web/dist/tetspray_decoder.wasm.js
   * instead. In Node: a file path or file: URL (read with node:fs) or an http(s) URL.
   */
  wasmUrl?: string | URL;
}

/** Where the browser entry finds its files when the defaults do not do (see DecoderOptions). */
export interface WorkerOptions {
  /** Decode levels 0..maxLod only. */
  maxLod?: number;
  /**
   * The worker script (web/lib/worker.js, export 'tetspray/worker', or a bundle of it). Default: the
   * package's own, found as the .wasm is; bundled by esbuild, a blob: worker made from the copy
   * embedded in web/dist/tetspray_worker.js (give workerUrl where a Content-Security-Policy forbids
   * blob: workers).
   */
  workerUrl?: string | URL;
  /** The .wasm's URL, passed to the worker (resolved against the page). */
  wasmUrl?: string | URL;
  /** The .wasm's bytes, passed to the worker (copied). */
  wasmBinary?: ArrayBuffer | Uint8Array;
}

export interface Decoder {
  /**
   * Appends stream bytes (any piece size; the bytes are copied, so the chunk can be reused). Returns
   * true while the stream is fine. Never throws for stream content (only on a disposed decoder or
   * a chunk that is not bytes). A piece that completes several levels shows only the last of them:
   * decodeStream and the worker split pieces at level boundaries to report every level.
   */
  append(chunk: Uint8Array): boolean;
  /** Complete levels of detail so far (0 before the base mesh, 1 with it). */
  readonly lodCount: number;
  /** Levels in the whole stream (from its header; 0 until the header arrived). */
  readonly totalLods: number;
  /** True once the whole stream (or maxLod) is decoded. */
  readonly complete: boolean;
  /** The error message of a malformed stream, or null. */
  readonly error: string | null;
  /**
   * The numeric error code (see decoder/tetspray.h), 0 if none. TETSPRAY_E_OUT_OF_MEMORY (9) also
   * when the WebAssembly module itself failed (aborted): then every decoder of that module reports
   * the error, and the next createDecoder() instantiates a fresh module.
   */
  readonly errorCode: number;
  /** Final vertex and tet counts and the declared stream length, from the header (0 before it). */
  readonly finalVertexCount: number;
  readonly finalTetCount: number;
  /** Exact for any length below 2^53 (read from the header's u64). */
  readonly streamBytes: number;
  /** The per-vertex fields, in stream order (a new array on each read; empty before the header). */
  readonly fieldInfo: FieldInfo[];
  /** The region label sets, in stream order (a new array on each read; empty before the header). */
  readonly regionSets: string[];
  /** The cell fields, in stream order (a new array on each read; empty before the header). */
  readonly cellFieldInfo: FieldInfo[];
  /**
   * The mesh at the last complete level, as copies that stay valid forever. Throws if no level
   * is complete yet. `level(k)` is the same for k === lodCount - 1 and throws for other k: the
   * decoder keeps only its current level (keep the copies to step back).
   */
  current(): Level;
  level(k: number): Level;
  /**
   * The same arrays as views into the module's memory, without copying: valid only until the next
   * call on this or any other decoder (append(), current(), view(), dispose(), createDecoder(): they
   * share the memory, which can grow and so detach older views, and append() replaces the level).
   * Only `bounds` and the `fields`, `regions` and `cellFields` objects themselves are plain JS values.
   * Throws like current().
   */
  view(): Level;
  /**
   * For streams encoded with --keep-order, once complete: decoded vertex i was input vertex
   * permutation[i] (a copy). null otherwise.
   */
  permutation(): Uint32Array | null;
  /**
   * Frees the decoder's memory. The decoder is unusable afterwards (its members throw); copies it
   * gave out stay valid. Calling it again does nothing.
   */
  dispose(): void;
}

/**
 * Creates a decoder (instantiates the WebAssembly module once per page, worker or Node thread; all
 * decoders share it). Rejects if the module cannot be loaded, or with a RangeError for a maxLod
 * that is not an integer in 0..2^32-1.
 */
export function createDecoder(options?: DecoderOptions): Promise<Decoder>;

/**
 * Feeds a fetch Response (its body) or a ReadableStream to a new decoder as bytes arrive and calls
 * onLevel after each complete level with copies of that level: once per level, in order 0, 1, ...,
 * however the bytes are chunked. onProgress(bytesReceived, totalBytes) follows every chunk;
 * totalBytes is the header's declared stream length (0 until the header has arrived).
 * Resolves with the decoder once it is complete (with maxLod, as soon as level maxLod is decoded:
 * the rest of the stream is cancelled, not read). Rejects with an Error whose message is the
 * decoder's (or the network's, or "tetspray: HTTP <status>"), or "stream ended before the last level
 * (N of M levels)" when the stream is cut short, or what onLevel threw; the source is cancelled and
 * the decoder disposed then — levels already passed to onLevel stay valid.
 */
export function decodeStream(
  source: Response | ReadableStream<Uint8Array>,
  onLevel: (level: Level, decoder: Decoder) => void,
  options?: DecoderOptions & { onProgress?: (bytesReceived: number, totalBytes: number) => void },
): Promise<Decoder>;

/**
 * Messages between a page and the tetspray worker (web/lib/worker.js, export 'tetspray/worker').
 * The worker runs one decode at a time: a new 'decode'/'decodeBytes' cancels the running one, and
 * after 'cancel' (which aborts its fetch) a decode posts nothing more. A decode posts 'header' once,
 * 'progress' after every piece of bytes, 'level' for every level in order (its arrays are copies made
 * for the message, with their ArrayBuffers in the transfer list), then exactly one 'done' or 'error'.
 */
/** Where the worker's decoder gets the .wasm (default: the worker's own package files). */
interface WasmSource {
  wasmUrl?: string;
  wasmBinary?: ArrayBuffer | Uint8Array;
}
export type WorkerRequest =
  | ({ type: 'decode'; url: string; maxLod?: number } & WasmSource)
  | ({ type: 'decodeBytes'; bytes: ArrayBuffer; maxLod?: number } & WasmSource)
  /**
   * Decodes the bytes of the 'chunk' messages that follow, up to an 'end' (with `error`, the
   * download failed: that is the decode's error). The worker keeps chunks that come before its
   * decoder is ready. contentLength is repeated in the 'progress' messages.
   */
  | ({ type: 'decodeChunks'; maxLod?: number; contentLength?: number | null } & WasmSource)
  | { type: 'chunk'; bytes: ArrayBuffer }
  | { type: 'end'; error?: string }
  | { type: 'cancel' };
export type WorkerMessage =
  | {
      type: 'header';
      totalLods: number;
      finalVertexCount: number;
      finalTetCount: number;
      streamBytes: number;
      fields: FieldInfo[];
      regionSets: string[];
      cellFields: FieldInfo[];
    }
  | {
      type: 'progress';
      bytesReceived: number;
      /** The header's declared stream length (0 until the header has arrived). */
      totalBytes: number;
      /** For 'decode' and 'decodeChunks': the response's Content-Length (null when the server sent none). */
      contentLength?: number | null;
    }
  | { type: 'level'; level: Level }
  | { type: 'done'; lodCount: number }
  | { type: 'error'; message: string; lodCount: number };

/**
 * Starts the tetspray worker (a module worker: worker.js next to this module, options.workerUrl, or
 * the embedded copy, see WorkerOptions) and decodes `source` in it: a URL, fetched by the worker
 * (a relative URL is resolved against the page, not the worker), or a Response or a promise of one,
 * read in this thread and its bytes passed to the worker as they come (so a download started
 * before the worker, e.g. by an inline script, is used; the worker keeps the bytes until its
 * decoder is ready). Levels arrive through onMessage with their arrays transferred, not copied.
 * The worker is terminated after the 'done' or 'error' message; cancel() stops the decode (and the
 * reading of a Response), terminates the worker, and no message follows. Browser only: the Node
 * entry throws.
 */
export function decodeInWorker(
  source: string | URL | Response | Promise<Response>,
  onMessage: (message: WorkerMessage) => void,
  options?: WorkerOptions,
): { worker: Worker; cancel(): void };

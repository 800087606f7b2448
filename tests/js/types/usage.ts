// Uses every part of the tetspray API the way an application would; tsc --strict must accept it,
// and each @ts-expect-error line must be an error (else tsc fails with "unused directive").
import { createDecoder, decodeInWorker, decodeStream } from 'tetspray';
import type { Decoder, FieldInfo, Level, WorkerMessage, WorkerRequest } from 'tetspray';

function describe(level: Level, info: FieldInfo[]): string {
  const positions: Float32Array = level.positions;
  const tets: Uint32Array = level.tets;
  const triangles: Uint32Array = level.boundaryTriangles;
  const triangleTets: Uint32Array = level.boundaryTets;
  const [minX, , , maxX] = level.bounds;
  const fieldLengths = info.map((f) => `${f.name}:${f.components}:${level.fields[f.name]?.length ?? 0}`);
  return `${level.lod} ${level.vertexCount}/${level.tetCount} ${positions.length} ${tets.length} ${triangles.length} ${triangleTets.length} ${maxX - minX} ${fieldLengths.join(',')}`;
}

// Per-tet data: int32 labels per region set, float cell fields, named by the decoder.
function materials(level: Level, decoder: Decoder): string {
  const sets: string[] = decoder.regionSets;
  const cellInfo: FieldInfo[] = decoder.cellFieldInfo;
  const labels: Int32Array | undefined = level.regions[sets[0] ?? ''];
  const cells = cellInfo.map((f) => `${f.name}:${level.cellFields[f.name]?.length ?? 0}`);
  // @ts-expect-error labels are Int32Array, not Float32Array
  const wrong: Float32Array = level.regions['x'] as Int32Array;
  return `${labels?.length ?? 0} ${cells.join(',')} ${wrong.length}`;
}

async function incremental(chunks: Uint8Array[], wasm: ArrayBuffer): Promise<Level | null> {
  const decoder: Decoder = await createDecoder({ maxLod: 4, wasmBinary: wasm });
  let last: Level | null = null;
  for (const chunk of chunks) {
    const ok: boolean = decoder.append(chunk);
    if (!ok) {
      const message: string | null = decoder.error;
      const code: number = decoder.errorCode;
      throw new Error(`${code}: ${message ?? ''}`);
    }
    if (decoder.lodCount > 0) last = decoder.level(decoder.lodCount - 1);
    const view = decoder.view();
    view.positions.subarray(0, 3);
  }
  const facts: number[] = [decoder.totalLods, decoder.finalVertexCount, decoder.finalTetCount, decoder.streamBytes];
  const done: boolean = decoder.complete;
  if (done && facts.length === 4 && last) describe(decoder.current(), decoder.fieldInfo);
  if (done && last) materials(decoder.current(), decoder);
  decoder.dispose();
  // @ts-expect-error: append takes bytes, not a string
  decoder.append('bytes');
  // @ts-expect-error: lodCount is read-only
  decoder.lodCount = 3;
  return last;
}

async function streaming(url: string): Promise<number> {
  const levels: Level[] = [];
  const decoder = await decodeStream(await fetch(url), (level, d) => levels.push(level) && d.lodCount > 0, {
    wasmUrl: new URL('./tetspray_decoder.wasm', 'https://example.org/'),
    onProgress: (received: number, total: number) => console.log(received, total),
  });
  const body = new ReadableStream<Uint8Array>();
  await decodeStream(body, () => {});
  // @ts-expect-error: decodeStream takes a Response or a ReadableStream, not bytes
  await decodeStream(new Uint8Array(4), () => {});
  return decoder.lodCount + levels.length;
}

function inWorker(url: string): () => void {
  const { worker, cancel } = decodeInWorker(
    url,
    (message: WorkerMessage) => {
      switch (message.type) {
        case 'header':
          console.log(message.totalLods, message.finalVertexCount, message.finalTetCount, message.streamBytes, message.fields, message.regionSets, message.cellFields);
          break;
        case 'progress':
          console.log(message.bytesReceived / message.totalBytes, message.contentLength ?? 'no length');
          break;
        case 'level':
          console.log(describe(message.level, []));
          break;
        case 'done':
          console.log(message.lodCount);
          break;
        case 'error':
          console.error(message.message, message.lodCount);
          // @ts-expect-error: an error message has no level
          console.log(message.level);
          break;
      }
    },
    { maxLod: 2, workerUrl: new URL('./worker.js', 'https://example.org/') },
  );
  const w: Worker = worker;
  const requests: WorkerRequest[] = [
    { type: 'decode', url, maxLod: 1 },
    { type: 'decodeBytes', bytes: new ArrayBuffer(8) },
    { type: 'cancel' },
  ];
  for (const r of requests) w.postMessage(r);
  // @ts-expect-error: not a request type
  const bad: WorkerRequest = { type: 'stop' };
  console.log(bad);
  return cancel;
}

export { incremental, inWorker, streaming };

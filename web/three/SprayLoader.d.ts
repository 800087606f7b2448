// tetspray/three: a three.js loader for tetspray streams (.spray). `three` is a peer dependency.
import { BufferGeometry, Loader, LoadingManager, Plane } from 'three';
import type { Level, WorkerOptions } from '../lib/tetspray.js';

/** What a geometry made by SprayLoader holds besides its attributes. */
export interface SprayGeometryData {
  lod: number;
  /** Of the whole level (the geometry holds only the boundary's vertices). */
  vertexCount: number;
  tetCount: number;
  /** The final mesh's bounds: [minX, minY, minZ, maxX, maxY, maxZ]. */
  bounds: [number, number, number, number, number, number];
  /** The level's vertex index of each geometry vertex (of each corner, with a crease angle). */
  vertexIds: Uint32Array;
  /** The fields, each a vertex attribute named `attribute` (see fieldAttributeName). */
  fields: { name: string; components: 1 | 3; attribute: string }[];
}

/**
 * onProgress gets a ProgressEvent: loaded (bytes so far), total (the Content-Length, else the
 * stream header's declared length, 0 until known), lengthComputable.
 */
export type SprayProgress = ProgressEvent;

/** The attribute name of a field: its own name, prefixed 'field_' when three.js reserves it. */
export function fieldAttributeName(name: string): string;

/**
 * A level's boundary surface: an indexed BufferGeometry of the vertices it uses, with position,
 * normal (smooth) and one attribute per field; geometry.userData is a SprayGeometryData. With a
 * crease angle (radians): unindexed, normals sharp where the surface turns by more than it.
 */
export function levelToGeometry(level: Level, creaseAngle?: number | null): BufferGeometry;

/**
 * The exact cross-section of a level's tets by a plane (normal · p + constant = 0), as an indexed
 * BufferGeometry with position, normal (the plane's) and the fields interpolated linearly along
 * the cut edges; userData.tetCount is the number of tets the plane crosses.
 */
export function sliceGeometry(
  level: Level,
  plane: Plane | { normal: { x: number; y: number; z: number }; constant: number },
): BufferGeometry;

/** What a geometry made by boundaryCellGeometry() or sliceCellGeometry() holds. */
export interface SprayCellGeometryData {
  lod: number;
  tetCount: number;
  bounds: [number, number, number, number, number, number];
  /** The tet of each triangle (its attribute tetId repeats it at the three corners). */
  tetIds: Uint32Array;
  /** Region sets: an int32 attribute each, the triangle's tet's label at its three corners. */
  regions: { name: string; attribute: string }[];
  /** Cell fields: an attribute each, the triangle's tet's value at its three corners. */
  cellFields: { name: string; components: 1 | 3; attribute: string }[];
  /** sliceCellGeometry only: the tets the plane crosses. */
  sliceTetCount?: number;
}

/**
 * A level's boundary surface for per-tet data: non-indexed and flat (position, normal, tetId, one
 * attribute per region set and cell field, constant over each triangle); userData is a
 * SprayCellGeometryData.
 */
export function boundaryCellGeometry(level: Level): BufferGeometry;

/** The exact cross-section by a plane, flat per tet like boundaryCellGeometry(). */
export function sliceCellGeometry(
  level: Level,
  plane: Plane | { normal: { x: number; y: number; z: number }; constant: number },
): BufferGeometry;

/** Sets a 'color' attribute: each triangle colorOfTet(its tet) ([r, g, b] in 0..1). Returns geometry. */
export function cellColors(geometry: BufferGeometry, colorOfTet: (tet: number) => ArrayLike<number>): BufferGeometry;

export class SprayLoader extends Loader<BufferGeometry> {
  constructor(manager?: LoadingManager);
  /** Called for every level of detail as it is decoded, in order, with its geometry and arrays. */
  onLevel: ((geometry: BufferGeometry, level: Level) => void) | null;
  maxLod: number | undefined;
  creaseAngle: number | null;
  /** Sharp normals at edges turning by more than `angle` radians (unindexed geometry); null: smooth. */
  setCreaseAngle(angle: number | null): this;
  decoderOptions: Omit<WorkerOptions, 'maxLod'>;
  /** Where the decoder's worker and .wasm are, when the defaults do not find them. */
  setDecoderOptions(options: Omit<WorkerOptions, 'maxLod'>): this;
  /** Decodes levels 0..maxLod only. */
  setMaxLod(maxLod: number): this;
  /**
   * Streams `url`, decoding in the tetspray worker as bytes arrive; onLoad gets the last level's
   * geometry (and its arrays). Returns a handle whose cancel() stops the download and the worker.
   */
  load(
    url: string,
    onLoad?: (geometry: BufferGeometry, level: Level) => void,
    onProgress?: (event: ProgressEvent) => void,
    /** Gets an Error whose message says what failed. */
    onError?: (error: unknown) => void,
  ): { cancel(): void };
  /** Decodes a whole stream held in memory. */
  parse(
    data: ArrayBuffer | Uint8Array,
    onLoad?: (geometry: BufferGeometry, level: Level) => void,
    onError?: (error: unknown) => void,
  ): { cancel(): void };
}

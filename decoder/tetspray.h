/* tetspray decoder: the flat C API.
 *
 * Decodes .spray progressive tet-mesh streams (docs/FORMAT.md) incrementally: feed bytes as they
 * arrive with tetspray_decoder_append(), in pieces of any size; each complete level of detail
 * (LOD) is decoded as soon as its last byte arrives, and the mesh can be read between calls.
 *
 * Untrusted input. Every stream is treated as hostile, and for any bytes whatsoever:
 *  - Reads: every read is bounds-checked; lengths and offsets are checked by subtraction, so the
 *    checks hold with a 32-bit size_t (WebAssembly) as with a 64-bit one; the same bytes give the
 *    same status, error and levels on every platform (tests/hostile/ holds streams that check it).
 *  - Valid levels: every level handed out is a valid mesh: vertex indices in range, four distinct
 *    vertices per tet, no two tets on the same four vertices, every tet positively oriented on
 *    the stream's integer grid (an exact integer test), and no face shared by more than two tets
 *    (two that share one lie on its two sides). The base mesh is checked whole; each later level
 *    keeps faces manifold by construction and has the tets its chunk made or relabelled checked.
 *    A stream that breaks this gets an error naming its byte offset, and the last valid level
 *    stays available.
 *  - Memory: counts are checked before anything is allocated. The base mesh costs at least one
 *    byte a tet and a LOD chunk may add at most 32 tets a byte of its payload, and the decoder
 *    keeps at most about 256 bytes a tet (plus 4 bytes a field component a vertex, and per tet 4
 *    bytes a region set and 6 a cell field component, at most 8 of each), so its memory stays
 *    below about 8 KB per byte received (14 KB with the most per-tet data), plus twice the bytes
 *    buffered (at most one partial chunk and the last piece). Encoded streams need 80 to 90 bytes
 * per final tet (bench/run).
 *  - Time: a LOD chunk costs time linear in the size of the mesh it hands out (a split, linear in
 *    the tets around the vertex it splits and the length of its walk), and a call to append() is
 *    linear in the bytes it is given plus the levels it completes.
 * The decoder never aborts or reads out of bounds; when memory runs out (a std::bad_alloc in a
 * build with exceptions) the decoder reports TETSPRAY_E_OUT_OF_MEMORY. In the WebAssembly build,
 * which has no exceptions, running out of memory ends the module instead (web/lib reports it).
 *
 * Memory ownership: the decoder owns the arrays its accessors return. A pointer stays valid until
 * the next tetspray_decoder_append() or tetspray_decoder_destroy() on that decoder; copy what you
 * keep. Not thread-safe per decoder; separate decoders are independent.
 *
 * A NULL decoder (what tetspray_decoder_create() returns when out of memory) is accepted by every
 * function: append() and status() return TETSPRAY_ERROR, error() TETSPRAY_E_OUT_OF_MEMORY and
 * error_message() says so; counts are 0, bounds are zeros, arrays and names NULL (with *count
 * set to 0); destroy() does nothing.
 */
#ifndef TETSPRAY_H
#define TETSPRAY_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct tetspray_decoder tetspray_decoder;

/* Status of a decoder after append(). */
enum {
  TETSPRAY_NEED_MORE_DATA = 0, /* everything so far decoded; the stream is not complete */
  TETSPRAY_COMPLETE = 1,       /* the whole stream (or the requested LODs) decoded */
  TETSPRAY_ERROR = 2           /* malformed stream: see tetspray_decoder_error() */
};

/* Error codes (tetspray_decoder_error()). */
enum {
  TETSPRAY_OK = 0,
  TETSPRAY_E_BAD_MAGIC = 1,           /* not a tetspray stream */
  TETSPRAY_E_UNSUPPORTED_VERSION = 2, /* a stream version this decoder does not read */
  TETSPRAY_E_BAD_HEADER = 3,
  TETSPRAY_E_BAD_CHUNK = 4,
  TETSPRAY_E_BAD_BASE_MESH = 5,
  TETSPRAY_E_BAD_SPLIT = 6,
  TETSPRAY_E_LIMIT = 7,         /* a count larger than the stream could hold */
  TETSPRAY_E_TRAILING_DATA = 8, /* bytes after the end of the stream */
  TETSPRAY_E_OUT_OF_MEMORY = 9
};

/* Creates a decoder, or returns NULL when out of memory. max_lod: decode levels 0..max_lod only
 * (UINT32_MAX for all); later bytes are then ignored. */
tetspray_decoder* tetspray_decoder_create(uint32_t max_lod);
/* Frees the decoder and every array it returned. NULL is allowed. */
void tetspray_decoder_destroy(tetspray_decoder* d);

/* Feeds `size` more bytes of the stream. Returns the status. data == NULL is read as no bytes,
 * whatever `size` says. After TETSPRAY_ERROR further calls change nothing. After
 * TETSPRAY_COMPLETE more bytes are an error (TETSPRAY_E_TRAILING_DATA, the levels kept), as they
 * are when they arrive with the rest, unless max_lod ended the decoding early (then they are
 * ignored). */
int tetspray_decoder_append(tetspray_decoder* d, const uint8_t* data, size_t size);
int tetspray_decoder_status(const tetspray_decoder* d);
/* The error code (TETSPRAY_OK if none) and a message naming the stream offset and the problem;
 * the message is "" without an error and lives as long as the decoder. */
int tetspray_decoder_error(const tetspray_decoder* d);
const char* tetspray_decoder_error_message(const tetspray_decoder* d);

/* Stream facts from the header, 0 until the header has arrived. total LODs = levels 0..lods. */
uint32_t tetspray_decoder_total_lods(const tetspray_decoder* d); /* refinement steps + 1 */
uint32_t tetspray_decoder_final_vertex_count(const tetspray_decoder* d);
uint32_t tetspray_decoder_final_tet_count(const tetspray_decoder* d);
uint64_t tetspray_decoder_stream_bytes(const tetspray_decoder* d); /* declared total length */
/* Bounding box of the positions: min x y z, max x y z (6 doubles written to out). */
void tetspray_decoder_bounds(const tetspray_decoder* d, double out[6]);

/* Number of complete LODs: 0 before the base mesh, 1 with it. The mesh accessors below give
 * LOD lod_count - 1. */
uint32_t tetspray_decoder_lod_count(const tetspray_decoder* d);

uint32_t tetspray_decoder_vertex_count(const tetspray_decoder* d);
uint32_t tetspray_decoder_tet_count(const tetspray_decoder* d);
/* x y z per vertex (3 * vertex_count values), dequantized; NULL before the first level. */
const float* tetspray_decoder_positions_f32(tetspray_decoder* d);
const double* tetspray_decoder_positions_f64(tetspray_decoder* d);
/* 4 vertex indices per tet (4 * tet_count), positively oriented; NULL before the first level. */
const uint32_t* tetspray_decoder_tets(const tetspray_decoder* d);
/* 3 vertex indices per boundary triangle, oriented outward; count via *count (triangles). In tet
 * order (and face order within a tet). The first call computes them from scratch; from then on the
 * decoder keeps the boundary through every split (one byte a tet), so that reading it at every
 * level costs little more than reading it at the last. */
const uint32_t* tetspray_decoder_boundary_triangles(tetspray_decoder* d, uint32_t* count);
/* The tet (an index into tetspray_decoder_tets()) of each boundary triangle, in the order of
 * tetspray_decoder_boundary_triangles(), for colouring the surface by per-tet data (region labels,
 * cell fields); count via *count (one per triangle). Computed only when asked, in one pass over
 * the tets of the current level (it computes the triangles too if they were not asked for), and
 * kept until the next level. Safe for any stream: it reads only the validated level's tets and the
 * triangles the decoder made from them. */
const uint32_t* tetspray_decoder_boundary_tets(tetspray_decoder* d, uint32_t* count);

/* Per-vertex fields. */
uint32_t tetspray_decoder_field_count(const tetspray_decoder* d);
const char* tetspray_decoder_field_name(const tetspray_decoder* d,
                                        uint32_t field); /* NULL if bad index */
uint32_t tetspray_decoder_field_components(const tetspray_decoder* d,
                                           uint32_t field); /* 1 or 3; 0 bad */
/* components * vertex_count values, dequantized; NULL for a bad index. */
const float* tetspray_decoder_field_values(tetspray_decoder* d, uint32_t field);

/* Per-tet data: region label sets (int32 labels: materials, subdomains, physical groups) and cell
 * fields (1 or 3 floats per tet), as the header names them; 0 sets or fields in a stream without
 * per-tet data (docs/FORMAT.md section 13). A tet keeps its data from the level that creates it to
 * the last, so each level's arrays are the final arrays' first tet_count (times components)
 * entries, and the last level's labels are the input's exactly (cell fields within half a
 * quantization step). Names: NULL for a bad index, valid as long as the decoder. */
uint32_t tetspray_decoder_region_set_count(const tetspray_decoder* d);
const char* tetspray_decoder_region_set_name(const tetspray_decoder* d, uint32_t set);
/* One label per tet of the current level; *count (if count is not NULL) receives tet_count, or 0
 * with NULL for a bad index or before the first level. Owned by the decoder (see above). */
const int32_t* tetspray_decoder_region_labels(const tetspray_decoder* d, uint32_t set,
                                              uint32_t* count);
uint32_t tetspray_decoder_cell_field_count(const tetspray_decoder* d);
const char* tetspray_decoder_cell_field_name(const tetspray_decoder* d, uint32_t field);
uint32_t tetspray_decoder_cell_field_components(const tetspray_decoder* d,
                                                uint32_t field); /* 1 or 3; 0 bad */
/* components * tet_count values, dequantized, tet-major; *count (if not NULL) receives their
 * number, or 0 with NULL for a bad index or before the first level. Owned by the decoder. */
const float* tetspray_decoder_cell_field_values(tetspray_decoder* d, uint32_t field,
                                                uint32_t* count);

/* For streams encoded with --keep-order, once complete: decoded vertex i was input vertex
 * permutation[i]. NULL (and *count = 0) otherwise. */
const uint32_t* tetspray_decoder_permutation(const tetspray_decoder* d, uint32_t* count);

#ifdef __cplusplus
}
#endif

#endif /* TETSPRAY_H */

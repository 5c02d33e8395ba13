/*
 * mesh_formats.h - internal interface between the mesh file dispatchers
 * (mesh_write.c, mesh_read.c) and the per-format code (stl.c, obj.c,
 * ply_read.c, ply_write.c):
 *
 *   - isosurf_out: a buffered output stream over an atomic file. Writers fill
 *     a 64 KiB chunk in memory and hand it to the file when it is full, so
 *     large meshes are written in a few big writes instead of one per value.
 *   - isosurf_growbuf: a growable byte buffer (through the caller's allocator)
 *     for readers that learn counts only while parsing.
 *   - token and number helpers for the text formats. Files are read whole
 *     into memory and are not NUL-terminated, so every helper takes an
 *     explicit end.
 *   - one writer and one reader per format. Readers work on memory; the
 *     `name` they take is used in messages only.
 */
#ifndef ISOSURF_MESH_FORMATS_H
#define ISOSURF_MESH_FORMATS_H

#include "file_io.h"

#include <string.h>

/* Extensions read, and written (isosurf_mesh_format_from_path, isosurf.h). */
#define ISOSURF_MESH_EXTENSIONS ".stl, .obj or .ply"
#define ISOSURF_MESH_WRITE_EXTENSIONS ".stl, .obj, .ply, .glb, .vtp or .gii"

/* ---- output ------------------------------------------------------------ */

/* The writers' staging buffer. A chunk this size goes past stdio's 4 KiB
 * buffer in one write; 1 MiB against 64 KiB cut a 192 MB binary PLY's write
 * and fsync from 0.175-0.188 s to 0.141-0.162 s here (medians of 8). A 2 MiB
 * stdio buffer on top (2 MiB writes) measured no faster. */
#define ISOSURF_OUT_CHUNK ((size_t)1024 * 1024)

typedef struct isosurf_out {
    isosurf_atomic_file *file;
    unsigned char *buf; /* ISOSURF_OUT_CHUNK bytes */
    size_t len;
    isosurf_error *err;
} isosurf_out;

/* Room for n (<= ISOSURF_OUT_CHUNK) bytes at the end of the chunk, flushing
 * first if needed; the caller fills all n. NULL after a write error (err
 * filled). */
unsigned char *isosurf_out_reserve(isosurf_out *o, size_t n);
/* Appends bytes; any size. */
isosurf_status isosurf_out_write(isosurf_out *o, const void *data, size_t n);
/* Appends formatted text (one call must produce less than a chunk). */
isosurf_status isosurf_out_printf(isosurf_out *o, const char *fmt, ...) ISOSURF_PRINTF(2, 3);
/* Hands the buffered bytes to the file. */
isosurf_status isosurf_out_flush(isosurf_out *o);
/* Appends n 32-bit values (floats or integers) little endian. */
isosurf_status isosurf_out_le32(isosurf_out *o, const void *values, size_t n);

static inline void isosurf_put_u16le(unsigned char *p, uint16_t v)
{
    p[0] = (unsigned char)v;
    p[1] = (unsigned char)(v >> 8);
}

/* 1 on a little-endian host, where the binary formats' records are the
 * mesh's arrays as they are. */
static inline int isosurf_host_little_endian(void)
{
    const uint16_t one = 1;
    unsigned char first;
    memcpy(&first, &one, 1);
    return first == 1;
}

static inline void isosurf_put_u32le(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)v;
    p[1] = (unsigned char)(v >> 8);
    p[2] = (unsigned char)(v >> 16);
    p[3] = (unsigned char)(v >> 24);
}

static inline void isosurf_put_f32le(unsigned char *p, float v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    isosurf_put_u32le(p, u);
}

static inline uint32_t isosurf_get_u32le(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static inline float isosurf_get_f32le(const unsigned char *p)
{
    uint32_t u = isosurf_get_u32le(p);
    float v;
    memcpy(&v, &u, sizeof v);
    return v;
}

/* "RAS" or "LPS" when the mesh is in that world convention (mesh->space),
 * else NULL: the writers then name none. Written as Slicer writes and
 * reads it ("SPACE=LPS": the STL header, a PLY comment, the OBJ's leading
 * comment, a VTP field data string array named SPACE). */
static inline const char *isosurf_mesh_space_tag(const isosurf_mesh *mesh)
{
    return mesh->space == ISOSURF_SPACE_RAS   ? "RAS"
           : mesh->space == ISOSURF_SPACE_LPS ? "LPS"
                                              : NULL;
}

/* The writers. The mesh was validated by isosurf_write_mesh (indices in
 * range, buffers present); `path` is used in messages. */
isosurf_status isosurf_stl_write(isosurf_out *o, const char *path, const isosurf_mesh *mesh,
                                 int ascii);
isosurf_status isosurf_obj_write(isosurf_out *o, const char *path, const isosurf_mesh *mesh);
isosurf_status isosurf_ply_write(isosurf_out *o, const char *path, const isosurf_mesh *mesh,
                                 int ascii);
isosurf_status isosurf_glb_write(isosurf_out *o, const char *path, const isosurf_mesh *mesh);
isosurf_status isosurf_vtp_write(isosurf_out *o, const char *path, const isosurf_mesh *mesh);
isosurf_status isosurf_gifti_write(isosurf_out *o, const char *path, const isosurf_mesh *mesh);
/* The PLY header of `mesh` (format, vertex and face elements with the
 * properties the writer gives them, labels when not NULL) into buf, NUL
 * ended; returns its length, which is less than ISOSURF_PLY_HEADER_MAX. */
#define ISOSURF_PLY_HEADER_MAX 512
size_t isosurf_ply_header(char *buf, size_t size, const isosurf_mesh *mesh, int ascii,
                          const int32_t *labels);
/* PLY and VTP with per-triangle label pairs (2 per triangle, [front, back];
 * NULL: none, as the writers above). */
isosurf_status isosurf_ply_write_labeled(isosurf_out *o, const char *path,
                                         const isosurf_mesh *mesh, int ascii,
                                         const int32_t *labels);
isosurf_status isosurf_vtp_write_labeled(isosurf_out *o, const char *path,
                                         const isosurf_mesh *mesh, const int32_t *labels);

/* isosurf_mesh_stream_open flag, for tests: chunks of a few KiB (cutting
 * records at many offsets) instead of STREAM_CHUNK, so that small meshes
 * are written in many chunks while they are extracted. */
#define ISOSURF_WRITE_STREAM_SMALL_CHUNKS (1u << 30)

/* ---- input ------------------------------------------------------------- */

typedef struct isosurf_growbuf {
    unsigned char *data;
    size_t len, cap;                    /* bytes */
    const isosurf_allocator *allocator; /* resolved */
} isosurf_growbuf;

static inline void isosurf_growbuf_init(isosurf_growbuf *b, const isosurf_allocator *allocator)
{
    b->data = NULL;
    b->len = b->cap = 0;
    b->allocator = allocator;
}

/* Makes room for n more bytes without a later copy; false when out of
 * memory or on size overflow. */
bool isosurf_growbuf_reserve(isosurf_growbuf *b, size_t n);
/* Appends n bytes; false when out of memory or on size overflow. */
bool isosurf_growbuf_push(isosurf_growbuf *b, const void *src, size_t n);
/* Gives the buffer to the caller (never NULL unless out of memory: an empty
 * buffer becomes a 1-byte allocation) and resets b. */
void *isosurf_growbuf_take(isosurf_growbuf *b);
void isosurf_growbuf_free(isosurf_growbuf *b);

/* Text helpers. Whitespace is space, tab, CR, LF, VT, FF. */
static inline bool isosurf_is_space(unsigned char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

/* The next whitespace-separated token in [*pos, end): sets *tok and *len and
 * advances *pos past it. Returns false at the end of the data. */
bool isosurf_next_token(const char *data, size_t end, size_t *pos, const char **tok, size_t *len);
/* Case-insensitive comparison of a token with a NUL-terminated word. */
bool isosurf_token_is(const char *tok, size_t len, const char *word);
/* Parse a whole token as a number; false if it is not one (or has trailing
 * characters). Floats use strtof so "%.9g" output round-trips exactly. */
bool isosurf_parse_float(const char *tok, size_t len, float *out);
bool isosurf_parse_double(const char *tok, size_t len, double *out);
bool isosurf_parse_int64(const char *tok, size_t len, int64_t *out);
/* A token shortened for messages: writes at most 40 characters to buf. */
const char *isosurf_token_quote(const char *tok, size_t len, char buf[48]);

/* The readers: `name` is the path for messages, `allocator` resolved, `out`
 * zeroed by the caller and left zeroed on error. */
isosurf_status isosurf_stl_read(const char *name, const unsigned char *data, size_t size,
                                const isosurf_allocator *allocator, isosurf_mesh *out,
                                isosurf_error *err);
isosurf_status isosurf_obj_read(const char *name, const unsigned char *data, size_t size,
                                const isosurf_allocator *allocator, isosurf_mesh *out,
                                isosurf_error *err);
isosurf_status isosurf_ply_read(const char *name, const unsigned char *data, size_t size,
                                const isosurf_allocator *allocator, isosurf_mesh *out,
                                isosurf_error *err);

/* isosurf_ply_read that also returns, when the face element has int-like
 * scalar properties label_front and label_back, their values (2 per
 * triangle, a polygon's pair copied to each of its triangles) in *labels
 * (from `allocator`); else *labels is NULL. */
isosurf_status isosurf_ply_read_labeled(const char *name, const unsigned char *data, size_t size,
                                        const isosurf_allocator *allocator, isosurf_mesh *out,
                                        int32_t **labels, isosurf_error *err);

/* 1 if the bytes look like a binary or ASCII STL, for sniffing files whose
 * extension says nothing. */
int isosurf_stl_sniff(const unsigned char *data, size_t size);

/* isosurf_read_mesh on a file already in memory (for fuzzers): `name` gives
 * the messages and, with ISOSURF_MESH_FORMAT_AUTO, the extension. */
isosurf_status isosurf_read_mesh_memory(const char *name, const void *data, size_t size,
                                        isosurf_mesh_format format,
                                        const isosurf_allocator *allocator, isosurf_mesh *out,
                                        isosurf_error *err);

#endif /* ISOSURF_MESH_FORMATS_H */

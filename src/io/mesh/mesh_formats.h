/*
 * mesh_formats.h - internal interface between the mesh file dispatchers
 * (mesh_write.c, mesh_read.c, through the table of mesh_format_table.c) and
 * the per-format code (stl.c, obj.c, ply_read.c, ply_write.c, glb_write.c,
 * vtp_write.c, gifti_write.c). The format files use the helpers of
 * src/io/common: the buffered output (out_buffer.h, a 1 MiB chunk over an
 * atomic file) and the growable buffer and token parsing (text_tokens.h).
 * One writer and one reader per format; readers work on memory, and the
 * `name` they take is used in messages only.
 */
#ifndef ISOSURF_MESH_FORMATS_H
#define ISOSURF_MESH_FORMATS_H

#include "out_buffer.h"
#include "text_tokens.h"

/* Extensions read, and written (isosurf_mesh_format_from_path, isosurf.h). */
#define ISOSURF_MESH_EXTENSIONS ".stl, .obj, .ply, .off or .vtk"
#define ISOSURF_MESH_WRITE_EXTENSIONS ".stl, .obj, .ply, .glb, .vtp, .gii, .off or .vtk"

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

/* The convention "SPACE=RAS" or "SPACE=LPS" in text[0, len) names (the
 * first such token), else ISOSURF_SPACE_UNKNOWN (mesh_space.c); the readers
 * set mesh->space from it. */
int isosurf__mesh_space_scan(const char *text, size_t len);

/* The mesh attribute "color" (3 or 4 components) when the mesh has one,
 * else NULL: what the PLY writer stores as vertex colours (ply_write.c). */
const isosurf_vertex_attribute *isosurf__mesh_color(const isosurf_mesh *mesh);

/* The writers. The mesh was validated by isosurf_write_mesh (indices in
 * range, buffers present); `path` is used in messages. */
isosurf_status isosurf__stl_write(isosurf_out *o, const char *path, const isosurf_mesh *mesh,
                                 int ascii);
isosurf_status isosurf__obj_write(isosurf_out *o, const char *path, const isosurf_mesh *mesh);
isosurf_status isosurf__glb_write(isosurf_out *o, const char *path, const isosurf_mesh *mesh);
isosurf_status isosurf__gifti_write(isosurf_out *o, const char *path, const isosurf_mesh *mesh);
isosurf_status isosurf__off_write(isosurf_out *o, const char *path, const isosurf_mesh *mesh);
isosurf_status isosurf__vtk_poly_write(isosurf_out *o, const char *path, const isosurf_mesh *mesh,
                                      int ascii);
/* The PLY header of `mesh` (format, vertex and face elements with the
 * properties the writer gives them, labels when not NULL) into buf, NUL
 * ended; returns its length, which is less than ISOSURF_PLY_HEADER_MAX. */
#define ISOSURF_PLY_HEADER_MAX 512
size_t isosurf__ply_header(char *buf, size_t size, const isosurf_mesh *mesh, int ascii,
                          const int32_t *labels);
/* PLY and VTP, with per-triangle label pairs (2 per triangle, [front, back])
 * or without (labels NULL). */
isosurf_status isosurf__ply_write_labeled(isosurf_out *o, const char *path,
                                         const isosurf_mesh *mesh, int ascii,
                                         const int32_t *labels);
isosurf_status isosurf__vtp_write_labeled(isosurf_out *o, const char *path,
                                         const isosurf_mesh *mesh, const int32_t *labels);

/* isosurf_mesh_stream_open flag, for tests: chunks of a few KiB (cutting
 * records at many offsets) instead of STREAM_CHUNK, so that small meshes
 * are written in many chunks while they are extracted. */
#define ISOSURF_WRITE_STREAM_SMALL_CHUNKS (1u << 30)

/* ---- input ------------------------------------------------------------- */

/* The readers: `name` is the path for messages, `allocator` resolved, `out`
 * zeroed by the caller and left zeroed on error. */
isosurf_status isosurf__stl_read(const char *name, const unsigned char *data, size_t size,
                                const isosurf_allocator *allocator, isosurf_mesh *out,
                                isosurf_error *err);
isosurf_status isosurf__obj_read(const char *name, const unsigned char *data, size_t size,
                                const isosurf_allocator *allocator, isosurf_mesh *out,
                                isosurf_error *err);
isosurf_status isosurf__ply_read(const char *name, const unsigned char *data, size_t size,
                                const isosurf_allocator *allocator, isosurf_mesh *out,
                                isosurf_error *err);

isosurf_status isosurf__off_read(const char *name, const unsigned char *data, size_t size,
                                const isosurf_allocator *allocator, isosurf_mesh *out,
                                isosurf_error *err);

isosurf_status isosurf__vtk_poly_read(const char *name, const unsigned char *data, size_t size,
                                     const isosurf_allocator *allocator, isosurf_mesh *out,
                                     isosurf_error *err);

/* isosurf__ply_read that also returns, when the face element has int-like
 * scalar properties label_front and label_back, their values (2 per
 * triangle, a polygon's pair copied to each of its triangles) in *labels
 * (from `allocator`); else *labels is NULL. */
isosurf_status isosurf__ply_read_labeled(const char *name, const unsigned char *data, size_t size,
                                        const isosurf_allocator *allocator, isosurf_mesh *out,
                                        int32_t **labels, isosurf_error *err);

/* 1 if the bytes look like a binary or ASCII STL, or start with PLY's magic
 * line, for sniffing files whose extension says nothing. */
int isosurf__stl_sniff(const unsigned char *data, size_t size);
int isosurf__ply_sniff(const unsigned char *data, size_t size);
/* "OFF" (with its C, N, ST prefixes) as the first word. */
int isosurf__off_sniff(const unsigned char *data, size_t size);
/* A legacy VTK file whose DATASET is POLYDATA. */
int isosurf__vtk_poly_sniff(const unsigned char *data, size_t size);

/* ---- the format table (mesh_format_table.c) ------------------------------ */

/* A writer: `ascii` for the formats with a text variant, `labels` (2 per
 * triangle, or NULL) for those whose row says stores_labels. */
typedef isosurf_status isosurf_mesh_writer(isosurf_out *o, const char *path,
                                           const isosurf_mesh *mesh, int ascii,
                                           const int32_t *labels);
typedef isosurf_status isosurf_mesh_reader(const char *name, const unsigned char *data,
                                           size_t size, const isosurf_allocator *allocator,
                                           isosurf_mesh *out, isosurf_error *err);

typedef struct isosurf_mesh_format_entry {
    isosurf_mesh_format format;
    const char *name;      /* isosurf_mesh_format_name */
    const char *extension; /* with the dot, matched ignoring case */
    int (*sniff)(const unsigned char *data, size_t size); /* NULL: by extension only */
    isosurf_mesh_reader *read;                             /* NULL: written, not read */
    isosurf_mesh_writer *write;
    bool stores_labels; /* writes the per-triangle label pairs */
    bool u32_triangles; /* the triangle count is stored in 32 bits */
} isosurf_mesh_format_entry;

/* The rows, in sniffing order; the row of a format, or NULL. */
extern const isosurf_mesh_format_entry isosurf__mesh_formats[];
extern const size_t isosurf__mesh_format_count;
const isosurf_mesh_format_entry *isosurf__mesh_format_find(isosurf_mesh_format format);

/* isosurf_read_mesh, and with `labels` not NULL the label reader's: a PLY
 * file (by extension, or "ply" at the start) through
 * isosurf__ply_read_labeled, any other through isosurf__read_mesh_memory. */
isosurf_status isosurf__read_mesh_file(const char *path, isosurf_mesh_format format,
                                      const isosurf_allocator *allocator, isosurf_mesh *out,
                                      int32_t **labels, isosurf_error *err);

/* isosurf_read_mesh on a file already in memory (for fuzzers): `name` gives
 * the messages and, with ISOSURF_MESH_FORMAT_AUTO, the extension. */
isosurf_status isosurf__read_mesh_memory(const char *name, const void *data, size_t size,
                                        isosurf_mesh_format format,
                                        const isosurf_allocator *allocator, isosurf_mesh *out,
                                        isosurf_error *err);

#endif /* ISOSURF_MESH_FORMATS_H */

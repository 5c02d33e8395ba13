/*
 * ugrid_cursor.h - a cursor over a whole file in memory, for the readers
 * whose text and binary parts interleave (legacy VTK, Gmsh .msh): tokens,
 * numbers and binary values with checked ends, every error naming the file
 * and what was being read.
 */
#ifndef ISOSURF_UGRID_CURSOR_H
#define ISOSURF_UGRID_CURSOR_H

#include "unstructured_formats.h"

typedef struct ugrid_cursor {
    const char *path;
    const char *data; /* NUL-terminated */
    size_t n, pos;
    int big_endian; /* of binary values */
} ugrid_cursor;

/* Reads the whole file (from `a`) into c->data; free it with isosurf__free. */
isosurf_status isosurf__ucur_open(ugrid_cursor *c, const char *path, const isosurf_allocator *a,
                                  isosurf_error *err);

/* The next whitespace-separated token; 0 at the end of the file. */
int isosurf__ucur_token(ugrid_cursor *c, const char **tok, size_t *len);
/* The next token into buf (NUL-terminated), FORMAT naming `what` at the
 * end of the file or when it is cap bytes or longer. */
isosurf_status isosurf__ucur_word(ugrid_cursor *c, char *buf, size_t cap, const char *what,
                                  isosurf_error *err);
isosurf_status isosurf__ucur_int(ugrid_cursor *c, int64_t *v, const char *what, isosurf_error *err);
isosurf_status isosurf__ucur_real(ugrid_cursor *c, double *v, const char *what, isosurf_error *err);
/* Moves past the end of the current line. */
void isosurf__ucur_next_line(ugrid_cursor *c);

/* A binary value type: its size in bytes and how it converts to double. */
typedef enum ugrid_type {
    UG_I8,
    UG_U8,
    UG_I16,
    UG_U16,
    UG_I32,
    UG_U32,
    UG_I64,
    UG_U64,
    UG_F32,
    UG_F64
} ugrid_type;
size_t isosurf__ucur_type_size(ugrid_type t);

/* `count` values: as text numbers (`binary` 0) or binary values of type t
 * in the cursor's byte order, into out as doubles. */
isosurf_status isosurf__ucur_values(ugrid_cursor *c, int binary, ugrid_type t, size_t count,
                                    double *out, const char *what, isosurf_error *err);

#endif /* ISOSURF_UGRID_CURSOR_H */

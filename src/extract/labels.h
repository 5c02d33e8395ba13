/*
 * labels.h - what labels.c (the cells and polygons of a label map, one slab
 * of cell layers at a time) and labels_run.c (the public call: padding,
 * slabs in parallel, their merge, relaxation) share.
 */
#ifndef ISOSURF_EXTRACT_LABELS_H
#define ISOSURF_EXTRACT_LABELS_H

#include "common.h"

/* Where a vertex may go when relaxed: anywhere in its cell; on its face
 * (normal to axis a); on its grid edge (along axis a). */
enum { VERTEX_CELL = 0, VERTEX_FACE = 1, VERTEX_EDGE = 4 };

typedef struct cell_rec {
    uint32_t vbase;    /* first vertex of the cell; NO_VERTEX when none */
    uint32_t fbase[3]; /* first of the two vertices of the lower face normal to each
                          axis, when split */
    uint64_t comp;     /* vertex of crossed edge e (relative to vbase) at bits 4e */
    uint8_t split[3];  /* face_split of the lower faces */
} cell_rec;

/* A growable array from the call's allocator. */
typedef struct label_vec {
    void *data;
    size_t count, capacity, item;
} label_vec;

/* One slab's work: the padded labels (shared, read only) and what the slab
 * made. A slab of cell layers k0..k1 - 1 with k0 > 0 first builds layer
 * k0 - 1 again (its "ghost" vertices, local numbers 0..ghosts - 1, are the
 * vertices the slab before made for that layer's cells, starting at its
 * last_layer_start), so its polygons can join them. */
typedef struct label_ctx {
    const isosurf_allocator *alloc;
    const int32_t *labels; /* padded labels, (nx + 2) (ny + 2) (nz + 2) */
    size_t padded[3];      /* padded dims */
    int32_t background;
    double origin[3], spacing[3];
    cell_rec *ring;        /* two layers of (p0 - 1) (p1 - 1) cells */
    label_vec pos;         /* float x 3 */
    label_vec tri;         /* uint32 x 3 */
    label_vec triangle_labels; /* int32 x 2: the labels in front of and behind each triangle */
    label_vec kind;        /* uint8 per vertex: VERTEX_CELL, VERTEX_FACE + a, VERTEX_EDGE + a */
    size_t vertices;       /* local vertices, ghosts included */
    size_t ghosts;
    size_t last_layer_start; /* local number of the first vertex of the last layer's cells */
    size_t failed_layer;   /* where the slab ran out of memory */
    int32_t *found;        /* labels_run.c: the labels of the slab's triangles but the
                              background, ascending, each once */
    size_t found_count;
    int too_large;
} label_ctx;

/* Builds and emits cell layers k0..k1 - 1 into c (see label_ctx). Returns 0
 * on no memory (c->failed_layer says where) or too many vertices
 * (c->too_large). */
int isosurf__labels_slab(label_ctx *c, size_t k0, size_t k1);

#endif

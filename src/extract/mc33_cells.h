/*
 * mc33_cells.h - what mc33 adds to marching cubes' cell loop (mc.c) at its
 * slow cells (bit_slow_cells: an ambiguous face, or two lone opposite
 * corners): the plan of such a cell (mc33_topology.c, mc33_plan.c) through a
 * per-thread cache of the configurations seen, the plans pass 1 keeps for
 * pass 2, and the vertices inside cells (mc33_cells.c).
 */
#ifndef ISOSURF_MC33_CELLS_H
#define ISOSURF_MC33_CELLS_H

#include "mc.h"

#include <stdatomic.h>
#include <string.h>

/* Per thread: the plans of the configurations seen (mc33_cells.c). */
typedef struct plan_memo plan_memo;

/* A zeroed memo, or NULL when out of memory (freed with isosurf__free). */
plan_memo *isosurf__mc33_memo_new(const isosurf_allocator *a);
size_t isosurf__mc33_memo_bytes(void);

/* The plan of slow cell (i, j, k) with case `code` (corner order): its
 * corner values, the topology of their trilinear interpolant and the
 * triangles, through `memo`. The same plan for the same cell in either
 * pass, whatever the memo held, so the counts of pass 1 hold in pass 2. */
void isosurf__mc33_cell_plan(const mc_ctx *c, const mc33_case *cases, plan_memo *memo, size_t i, size_t j,
                    size_t k, unsigned code, mc33_plan *plan);

/* Writes interior vertex p (local to cell (i, j, k)) of a plan to slot v:
 * its world position and, with normals, isosurf__grid_cell_normal. */
void isosurf__mc33_interior_vertex(const mc_ctx *c, size_t i, size_t j, size_t k, const double p[3],
                          size_t v, isosurf_mesh *mesh);

/*
 * Pass 1 works out each slow cell's plan to count its triangles, and pass 2
 * needs the same plans again. A layer's plans are kept, in the order of its
 * cells, as records in one block of at most `cap` bytes, a few bytes a plane
 * sample, so the working memory stays O(nx * ny); a layer whose records do
 * not fit is worked out again in pass 2. Which layers are kept can depend on
 * the threads' timing, but not the output: a kept plan is the one pass 2
 * would compute.
 *
 * A record: the triangle count and the interior vertex count (a byte each),
 * the triangles' corner refs (3 bytes each), the interior vertices (3
 * doubles each).
 */
typedef struct slow_cache {
    uint8_t *block;       /* NULL: nothing kept (mc, or the estimate) */
    size_t capacity;      /* bytes */
    atomic_size_t used;   /* bytes of the block handed out */
    size_t *layer_offset; /* per layer: offset + 1 of its records, 0 if not kept */
} slow_cache;

/* Allocates the cache of a grid of nx * ny * nz samples, or leaves it empty
 * (nothing is kept) when out of memory; isosurf__mc33_slow_cache_free frees it. */
void isosurf__mc33_slow_cache_alloc(slow_cache *sc, const isosurf_allocator *a, size_t nx, size_t ny,
                           size_t nz);
void isosurf__mc33_slow_cache_free(slow_cache *sc, const isosurf_allocator *a);
/* What isosurf__mc33_slow_cache_alloc allocates (for the estimate). */
size_t isosurf__mc33_slow_cache_bytes(size_t nx, size_t ny, size_t nz);

/* Pass 1's records of the layer being counted, per thread. */
typedef struct layer_records {
    uint8_t *bytes; /* allocated at the first slow cell */
    size_t length;
    int complete;   /* every record of the layer is in bytes */
} layer_records;

/* The bytes of one thread's layer_records, per plane sample. */
#define MC33_LAYER_RECORDS_PER_SAMPLE 2

/* Appends plan p to the records of a layer of `plane` samples while they
 * fit (else marks them incomplete). */
void isosurf__mc33_record_plan(layer_records *r, const isosurf_allocator *a, size_t plane,
                      const mc33_plan *p);
/* After layer k's cells: its complete records into the cache, if they fit. */
void isosurf__mc33_keep_records(slow_cache *sc, const layer_records *r, size_t k);

/* The first record of layer k, or NULL where pass 1 did not keep them. */
static inline const uint8_t *mc33_kept_records(const slow_cache *sc, size_t k)
{
    return sc->layer_offset && sc->layer_offset[k] ? sc->block + sc->layer_offset[k] - 1 : NULL;
}

/* Reads the record at `rec`: its counts, its triangles' refs (*triangles,
 * in place) and its interior vertices (into plan->interior). Returns the
 * next record. */
static ISOSURF_ALWAYS_INLINE const uint8_t *mc33_record_read(const uint8_t *rec, mc33_plan *plan,
                                                             unsigned *triangle_count,
                                                             unsigned *interior_count,
                                                             const uint8_t **triangles)
{
    unsigned nt = rec[0], ni = rec[1];
    const uint8_t *tri = rec + 2;
    memcpy(plan->interior, tri + 3 * nt, 3 * sizeof(double) * ni);
    *triangle_count = nt;
    *interior_count = ni;
    *triangles = tri;
    return tri + 3 * nt + 3 * sizeof(double) * ni;
}

#endif /* ISOSURF_MC33_CELLS_H */

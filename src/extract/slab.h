/*
 * slab.h - the driver every grid method runs on: two passes over z-layers,
 * split into slabs across threads, with output order fixed by the data alone.
 *
 * Pass 1 (count) runs per layer and reports how many vertices the layer owns
 * and how many triangles it emits. A prefix sum over layers gives each layer
 * its place in the output, so the mesh is allocated once at its exact size.
 * Pass 2 (emit) runs per slab of consecutive layers and writes each layer's
 * vertices and triangles at those places. Because the places depend only on
 * the per-layer counts, the output is byte-identical for any thread count and
 * any slab split.
 */
#ifndef ISOSURF_SLAB_H
#define ISOSURF_SLAB_H

#include "methods.h"

typedef struct slab_counts {
    size_t vertices;
    size_t triangles;
} slab_counts;

typedef struct slab_method {
    /* Per-thread scratch, allocated once per slab call. NULL: none. */
    void *(*scratch_new)(void *ctx, const isosurf_allocator *allocator);
    void (*scratch_free)(void *ctx, void *scratch, const isosurf_allocator *allocator);
    /* Counts layers [k0, k1) into counts[k0 .. k1-1] (k0 < k1). */
    void (*count)(void *ctx, void *scratch, size_t k0, size_t k1, slab_counts *counts);
    /* Emits layers [k0, k1). vertex_offset[k] / triangle_offset[k] give the
     * first output vertex / triangle of layer k (arrays of layers + 1).
     * Returns nonzero where what it found disagrees with pass 1's counts
     * (the input changed between the passes: a file rewritten under its
     * mapping, an array written by another thread): it then stops. It
     * never writes a vertex or triangle past `spare` beyond the mesh's
     * end, and the ids it writes are vertices of the mesh. */
    int (*emit)(void *ctx, void *scratch, size_t k0, size_t k1, const size_t *vertex_offset,
                const size_t *triangle_offset, isosurf_mesh *mesh);
    /* The vertices and triangles past a layer's counted end that emit may
     * write before it checks (a row's worth: its checks are per row, not
     * per cell); slab_run allocates them beyond the mesh's end. NULL:
     * none. */
    void (*spare)(const void *ctx, size_t *vertices, size_t *triangles);
    /* For the memory estimate: scratch bytes per sample of one z-plane (an
     * upper bound, per thread), and bytes the method holds besides it for
     * the whole run (mc33's kept plans) or allocates after the mesh is built
     * (NULL: none). */
    size_t scratch_per_plane_sample;
    size_t ctx_size; /* the method's context, allocated before isosurf__slab_run */
    size_t (*after_bytes)(const void *ctx, const isosurf_extract_options *options,
                          size_t vertices, size_t triangles);
    /* The exact scratch of one thread, where the method knows it (NULL: the
     * per-sample bound above is used). */
    size_t (*scratch_bytes)(const void *ctx);
} slab_method;

/* The slabs of one pass as layer bounds: slab s is layers
 * [bounds[s], bounds[s + 1]) (bounds holds layers + 1 entries at most);
 * returns the number of slabs. weight[k] is layer k's share of the pass's
 * work (NULL: equal shares). One thread: slabs of max(4, ceil(layers / 4))
 * layers, the last one shorter. Several: guided, each slab 1/(2T) of the
 * work left but at least 1/(16T) of the whole and two layers (slab.c says
 * why). max_share > 0 caps a slab at that share of the whole (of the
 * layers with one thread, but at least 4); 0: no cap. */
size_t isosurf__slab_plan(const double *weight, size_t layers, int threads, double max_share,
                 size_t *bounds);

/* Runs both passes over `layers` layers and returns the mesh in `out`.
 * For an estimate (call->estimate) it stops after the count pass, filling
 * the estimate; otherwise it enforces call->options.max_memory before each
 * pass's allocations and tells call->slab_stream of each finished slab.
 * `plane` is the number of samples in one z-plane. */
isosurf_status isosurf__slab_run(const slab_method *method, void *ctx, size_t layers, size_t plane,
                        int with_normals, const extract_call *call, isosurf_mesh *out,
                        isosurf_error *err);

#endif /* ISOSURF_SLAB_H */

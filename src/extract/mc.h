/*
 * mc.h - what marching cubes (mc.c) shares with its per-type kernels
 * (mc_kernel.h, included once per sample type), its SIMD masks and its
 * vertex batches; the grid context itself is grid.h's.
 */
#ifndef ISOSURF_MC_H
#define ISOSURF_MC_H

#include "grid.h"
#include "mc33.h"
#include "mc_table.h"
#include "slab.h"
#include "volume_index.h"

/* What pass 1 of mc and mc33 learns of each plane row (mc_ctx.row_kind),
 * so that pass 2 reads only the rows the level crosses and the per-row loops
 * skip the rows on one side. */
enum { ROW_OUTSIDE = 0, ROW_INSIDE = 1, ROW_MIXED = 2 };

/* A row pair of the same ROW_OUTSIDE or ROW_INSIDE: no edge between them is
 * crossed. */
static inline int rows_same_side(unsigned a, unsigned b)
{
    return a == b && a != ROW_MIXED;
}

/* mask_avx2.c: x86-64 builds with GCC or clang compile AVX2 row masks,
 * used when the CPU has AVX2 (isosurf__mc_cpu_has_avx2). isosurf__mc_mask_rows_avx2 writes the
 * bit rows (bit_rows.h) of `rows` contiguous rows of n samples from `row`,
 * row_stride bytes apart, into rows of rw >= (n + 63) / 64 words from
 * `words` (the bits past n 0): a plane in one call. Both return 1, or 0 for
 * a type they do not handle. */
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define ISOSURF_HAVE_AVX2_MASK 1
#else
#define ISOSURF_HAVE_AVX2_MASK 0
#endif
int isosurf__mc_cpu_has_avx2(void);
int isosurf__mc_mask_rows_avx2(const mc_ctx *c, const char *row, ptrdiff_t row_stride, size_t rows,
                      size_t n, uint64_t *words, size_t rw);
/* One run: the n >= 1 contiguous samples at `p` into (n + 63) / 64 words. */
int isosurf__mc_mask_run_avx2(const mc_ctx *c, const char *p, size_t n, uint64_t *words);

/*
 * A batch of crossed grid edges of one plane, all along one axis, between the
 * per-type loads (mc_kernel.h) and the shared arithmetic
 * (mc_vertex_batch.c): the samples at both ends and, with normals, the
 * gradients there, in arrays per quantity, so the interpolation, the
 * normalisation (a square root and a division per vertex) and the
 * conversions run as vector loops instead of one dependent chain per vertex.
 * The arithmetic is the scalar one, operation for operation, so the output
 * does not depend on the vector width.
 */
#define MC_EDGE_BATCH 64

typedef struct mc_edge_batch {
    double a[MC_EDGE_BATCH], b[MC_EDGE_BATCH]; /* samples at the edge's ends */
    double g0[3][MC_EDGE_BATCH], g1[3][MC_EDGE_BATCH]; /* gradients there */
} mc_edge_batch;

/* Writes the vertices (and normals, if c->with_normals) of the n <= MC_EDGE_BATCH
 * edges (is[q], js[q], k) -> +axis to slots first + q, from the loaded batch. */
void isosurf__mc_edge_batch_write(const mc_ctx *c, int axis, size_t k, const uint32_t *is,
                         const uint32_t *js, size_t first, size_t n,
                         const mc_edge_batch *b, isosurf_mesh *mesh);

/* Kernels for each sample type, defined in mc_kernels.c. */
extern const mc_kernel isosurf__mc_kernels[ISOSURF_DTYPE_COUNT];
/* With ISOSURF_INTERP_CUBIC (cubic_kernel.h). */
extern const mc_kernel isosurf__mc_cubic_kernels[ISOSURF_DTYPE_COUNT];

/* Sets ctx->thr and ctx->flip for `raw_level` and the side convention.
 * Returns 0 when samples can be on both sides, or nonzero when every sample
 * of this type is on the same side (the mesh is empty). */
int isosurf__mc_set_threshold(mc_ctx *ctx, isosurf_dtype dtype, double raw_level, int inside_is_low,
                     int strict);

#endif /* ISOSURF_MC_H */

/*
 * mc.h - internal context shared by marching cubes (mc.c) and its per-type
 * kernels (mc_kernel.h, included once per sample type).
 */
#ifndef ISOSURF_MC_H
#define ISOSURF_MC_H

#include "common.h"
#include "mc33.h"
#include "mc_table.h"
#include "slab.h"
#include "volume_index.h"

typedef union mc_threshold {
    uint8_t u8;
    int8_t i8;
    uint16_t u16;
    int16_t i16;
    uint32_t u32;
    int32_t i32;
    float f32;
    double f64;
} mc_threshold;

struct mc_ctx;

/* The per-sample-type work, one instance per type (mc_kernel.h). Each call
 * covers a whole plane, so the indirect call is paid per plane, not per
 * sample. */
typedef struct mc_kernel {
    /* mask[j*nx + i] = 1 if sample (i, j, k) is inside. */
    void (*mask_plane)(const struct mc_ctx *c, size_t k, uint8_t *mask);
    /* Rows j0..j1-1 of the same mask as bit rows (bit_rows.h) at bits + j *
     * bit_row_words(nx); `bytes`: nx + 8 scratch. */
    void (*mask_bits)(const struct mc_ctx *c, size_t k, size_t j0, size_t j1, uint8_t *bytes,
                      uint64_t *bits);
    /* Writes the vertices of edges (i[q], j[q], k) -> +axis, q < n, to slots
     * first + q of the mesh. */
    void (*edge_vertices)(const struct mc_ctx *c, int axis, size_t k, const uint32_t *i,
                          const uint32_t *j, size_t first, size_t n, isosurf_mesh *mesh);
    /* Corner values of a cell relative to the level, inside positive (mc33). */
    void (*cell_values)(const struct mc_ctx *c, size_t i, size_t j, size_t k, double r[8]);
    /* Central-difference gradient of sample (i, j, k), raw units per world unit. */
    void (*gradient)(const struct mc_ctx *c, size_t i, size_t j, size_t k, double g[3]);
    /* Writes the vertex of the edge (i, j, k) -> (i, j, k) + d, d having bit
     * a set for +1 along axis a (dir 1..7), to slot `v` (marching tetrahedra). */
    void (*vertex_dir)(const struct mc_ctx *c, size_t i, size_t j, size_t k, unsigned dir,
                       size_t v, isosurf_mesh *mesh);
} mc_kernel;

typedef struct mc_ctx {
    const char *base;    /* sample (0, 0, 0) */
    const char *end;     /* past the highest sample of a dense volume, else NULL
                          * (how far mask_avx2.c may read beyond a row) */
    isosurf_dtype dtype;
    int avx2;            /* rows are masked by mask_avx2.c */
    ptrdiff_t stride[3]; /* bytes */
    size_t nx, ny, nz;
    double spacing[3], origin[3];
    double inv_spacing[3];
    double level;        /* level in raw sample units, for interpolation */
    mc_threshold thr;    /* inside: flip ? v <= thr : v >= thr */
    int flip;
    double thr_value;    /* thr as a double (exact): the inside test on a double sample */
    const struct isosurf_volume_index *index; /* NULL: none (volume_index.h) */
    /* With an index, mc and mc33 fill these per extraction
     * (volume_index_bands): the class of each band of blocks (a block row
     * across x) and of each slab of blocks (a block plane), or NULL. */
    const uint8_t *band_class, *slab_class;
    double normal_sign;  /* outward normal = normal_sign * grad(raw) */
    int with_normals;
    const mc_kernel *kernel;
    mc_table table;
    size_t *plane_xy;    /* per plane: crossed x and y edges (pass 1) */
    size_t *plane_x;     /* per plane: crossed x edges (pass 1; mc and mc33) */
    size_t *layer_z;     /* per layer: crossed z edges (pass 1) */
    uint8_t *row_kind;   /* per plane row (k * ny + j), pass 1: a ROW_* below */
    /* mc33 only */
    int topological;     /* resolve ambiguities by the trilinear interpolant */
    int ties_inside;     /* samples exactly at the level are inside */
} mc_ctx;

/* What pass 1 of mc and mc33 learns of each plane row (mc_ctx.row_kind),
 * so that pass 2 reads only the rows the level crosses and the per-row loops
 * skip the rows on one side. */
enum { ROW_OUTSIDE = 0, ROW_INSIDE = 1, ROW_MIXED = 2 };

/* Sets up grid, level, sides and kernel (mc.c); nonzero: one side only. */
int mc_ctx_setup(mc_ctx *c, const isosurf_volume *v, double level,
                 const isosurf_extract_options *o);

/* mask_avx2.c: x86-64 builds with GCC or clang compile AVX2 row masks,
 * used when the CPU has AVX2 (mc_cpu_has_avx2). mc_mask_rows_avx2 writes the
 * bit rows (bit_rows.h) of `rows` contiguous rows of n samples from `row`,
 * row_stride bytes apart, into rows of rw >= (n + 63) / 64 words from
 * `words` (the bits past n 0): a plane in one call. Both return 1, or 0 for
 * a type they do not handle. */
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define ISOSURF_HAVE_AVX2_MASK 1
#else
#define ISOSURF_HAVE_AVX2_MASK 0
#endif
int mc_cpu_has_avx2(void);
int mc_mask_rows_avx2(const mc_ctx *c, const char *row, ptrdiff_t row_stride, size_t rows,
                      size_t n, uint64_t *words, size_t rw);
/* One run: the n >= 1 contiguous samples at `p` into (n + 63) / 64 words. */
int mc_mask_run_avx2(const mc_ctx *c, const char *p, size_t n, uint64_t *words);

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
void mc_edge_batch_write(const mc_ctx *c, int axis, size_t k, const uint32_t *is,
                         const uint32_t *js, size_t first, size_t n,
                         const mc_edge_batch *b, isosurf_mesh *mesh);

/* Kernels for each sample type, defined in mc_kernels.c. */
extern const mc_kernel mc_kernels[ISOSURF_DTYPE_COUNT];

/* Sets ctx->thr and ctx->flip for `raw_level` and the side convention.
 * Returns 0 when samples can be on both sides, or nonzero when every sample
 * of this type is on the same side (the mesh is empty). */
int mc_set_threshold(mc_ctx *ctx, isosurf_dtype dtype, double raw_level, int inside_is_low,
                     int strict);

#endif /* ISOSURF_MC_H */

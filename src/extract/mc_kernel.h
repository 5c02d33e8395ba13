/*
 * mc_kernel.h - per-sample-type inner loops of marching cubes. Included by
 * mc_kernels.c once per type with SAMPLE_T (the C type), SAMPLE_IS_INTEGER
 * (0 or 1), THR (the member of mc_threshold) and KNAME(x) (a name suffix)
 * defined.
 */

static inline SAMPLE_T KNAME(load)(const char *p)
{
    SAMPLE_T v;
    memcpy(&v, p, sizeof v); /* strides need not be aligned */
    return v;
}

/* One contiguous row of the inside mask. `restrict` tells the compiler the
 * byte store cannot alias the samples, so the loop vectorises into wide
 * compares (the volume's only full read per pass). */
static void KNAME(mask_row)(const char *restrict row, size_t n, SAMPLE_T thr, int flip,
                            uint8_t *restrict m)
{
    if (flip) {
        for (size_t i = 0; i < n; i++) {
            SAMPLE_T v;
            memcpy(&v, row + i * sizeof(SAMPLE_T), sizeof v);
            m[i] = v <= thr;
        }
    } else {
        for (size_t i = 0; i < n; i++) {
            SAMPLE_T v;
            memcpy(&v, row + i * sizeof(SAMPLE_T), sizeof v);
            m[i] = v >= thr;
        }
    }
}

/* The inside bytes of the n samples at p, `step` bytes apart. */
static void KNAME(mask_span)(const mc_ctx *c, const char *p, ptrdiff_t step, size_t n, uint8_t *m)
{
    const SAMPLE_T thr = c->thr.THR;
    if (step == (ptrdiff_t)sizeof(SAMPLE_T)) {
        KNAME(mask_row)(p, n, thr, c->flip, m);
        return;
    }
    for (size_t i = 0; i < n; i++) {
        SAMPLE_T v = KNAME(load)(p + (ptrdiff_t)i * step);
        m[i] = c->flip ? v <= thr : v >= thr;
    }
}

/* Row j of plane k's inside bytes with the volume index (volume_index.h):
 * the samples of a block the level does not cross are not read; each run of
 * blocks that it crosses is masked in one go. */
static void KNAME(mask_row_indexed)(const mc_ctx *c, size_t j, size_t k, const char *row,
                                    uint8_t *m)
{
    double t;
    const double *keys = volume_index_keys(c->index, c->flip, c->thr_value, &t);
    size_t b = volume_index_row(c->index, j, k), nx = c->nx;
    const ptrdiff_t s0 = c->stride[0];
    for (size_t i = 0; i < nx;) {
        int cls = volume_index_class(keys, b + i / 64, t);
        size_t end = i + 64 < nx ? i + 64 : nx;
        while (end < nx && volume_index_class(keys, b + end / 64, t) == cls)
            end = end + 64 < nx ? end + 64 : nx;
        if (cls == BLOCK_MIXED)
            KNAME(mask_span)(c, row + (ptrdiff_t)i * s0, s0, end - i, m + i);
        else
            memset(m + i, cls, end - i);
        i = end;
    }
}

/* The same as bit words: words of blocks the level does not cross are set
 * without reading, runs of crossed blocks are masked in one go. */
static void KNAME(mask_bits_indexed)(const mc_ctx *c, size_t j, size_t k, const char *row,
                                     uint8_t *bytes, uint64_t *words)
{
    double t;
    const double *keys = volume_index_keys(c->index, c->flip, c->thr_value, &t);
    size_t nx = c->nx, rw = bit_row_words(nx), b = volume_index_row(c->index, j, k);
    size_t nw = (nx + 63) / 64;
    const ptrdiff_t s0 = c->stride[0];
    int band = c->band_class ? volume_index_band_of(c->index, c->band_class, j, k) : BLOCK_MIXED;
    if (band == BAND_DENSE && s0 == (ptrdiff_t)sizeof(SAMPLE_T) && c->avx2 &&
        isosurf__mc_mask_run_avx2(c, row, nx, words)) { /* mostly mixed: the row in one go */
        for (size_t w = nw; w < rw; w++)
            words[w] = 0;
        return;
    }
    if (band == BLOCK_OUTSIDE || band == BLOCK_INSIDE) { /* the whole row is on one side */
        bit_row_fill(words, nx, rw, band == BLOCK_INSIDE);
        return;
    }
    for (size_t w = 0; w < nw;) {
        int cls = volume_index_class(keys, b + w, t);
        if (cls != BLOCK_MIXED) {
            size_t n = nx - 64 * w < 64 ? nx - 64 * w : 64;
            words[w++] = cls == BLOCK_OUTSIDE ? 0 : n == 64 ? ~0ull : (1ull << n) - 1;
            continue;
        }
        size_t end = w + 1;
        while (end < nw && volume_index_class(keys, b + end, t) == BLOCK_MIXED)
            end++;
        size_t i = 64 * w, n = (end * 64 < nx ? end * 64 : nx) - i;
        const char *p = row + (ptrdiff_t)i * s0;
        if (!(s0 == (ptrdiff_t)sizeof(SAMPLE_T) && c->avx2 && isosurf__mc_mask_run_avx2(c, p, n, words + w))) {
            KNAME(mask_span)(c, p, s0, n, bytes);
            memset(bytes + n, 0, 8);
            bit_row_pack(bytes, n, words + w, end - w);
        }
        w = end;
    }
    for (size_t w = nw; w < rw; w++)
        words[w] = 0;
}

/* One plane's inside mask: mask[j*nx + i] = 1 if sample (i, j, k) is inside. */
ISOSURF_HOT static void KNAME(mask_plane)(const mc_ctx *c, size_t k, uint8_t *mask)
{
    const SAMPLE_T thr = c->thr.THR;
    for (size_t j = 0; j < c->ny; j++) {
        const char *row = c->base + (ptrdiff_t)j * c->stride[1] + (ptrdiff_t)k * c->stride[2];
        uint8_t *m = mask + j * c->nx;
        const ptrdiff_t s0 = c->stride[0];
        if (c->index) {
            KNAME(mask_row_indexed)(c, j, k, row, m);
        } else if (s0 == (ptrdiff_t)sizeof(SAMPLE_T)) {
            KNAME(mask_row)(row, c->nx, thr, c->flip, m);
        } else {
            for (size_t i = 0; i < c->nx; i++) {
                SAMPLE_T v = KNAME(load)(row + (ptrdiff_t)i * s0);
                m[i] = c->flip ? v <= thr : v >= thr;
            }
        }
    }
}

/* Rows j0 <= j < j1 of plane k's inside mask as bit rows (bit_rows.h) at
 * bits + j * rw, through one row of 0/1 bytes in `bytes` (nx rounded up to
 * 8, scratch). */
ISOSURF_HOT static void KNAME(mask_bits)(const mc_ctx *c, size_t k, size_t j0, size_t j1,
                                         uint8_t *bytes, uint64_t *bits)
{
    const SAMPLE_T thr = c->thr.THR;
    size_t nx = c->nx, rw = bit_row_words(nx);
    const char *plane = c->base + (ptrdiff_t)k * c->stride[2];
    if (!c->index && c->avx2 && c->stride[0] == (ptrdiff_t)sizeof(SAMPLE_T) &&
        isosurf__mc_mask_rows_avx2(c, plane + (ptrdiff_t)j0 * c->stride[1], c->stride[1], j1 - j0, nx,
                          bits + j0 * rw, rw))
        return;
    memset(bytes + nx, 0, 8); /* the pad of the last group */
    for (size_t j = j0; j < j1; j++) {
        const char *row = plane + (ptrdiff_t)j * c->stride[1];
        const ptrdiff_t s0 = c->stride[0];
        if (c->index) {
            KNAME(mask_bits_indexed)(c, j, k, row, bytes, bits + j * rw);
            continue;
        }
        if (s0 == (ptrdiff_t)sizeof(SAMPLE_T)) {
            KNAME(mask_row)(row, nx, thr, c->flip, bytes);
        } else {
            for (size_t i = 0; i < nx; i++) {
                SAMPLE_T v = KNAME(load)(row + (ptrdiff_t)i * s0);
                bytes[i] = c->flip ? v <= thr : v >= thr;
            }
        }
        bit_row_pack(bytes, nx, bits + j * rw, rw);
    }
}

static inline double KNAME(at)(const mc_ctx *c, size_t i, size_t j, size_t k)
{
    return (double)KNAME(load)(c->base + (ptrdiff_t)i * c->stride[0] +
                               (ptrdiff_t)j * c->stride[1] + (ptrdiff_t)k * c->stride[2]);
}

/* One gradient component along an axis with `n` samples, at index `i`, for
 * the sample at `p`: central difference inside, one-sided at the border. */
static inline double KNAME(diff)(const char *p, ptrdiff_t stride, size_t i, size_t n,
                                 double inv_h)
{
    /* Differences in double: u32 would wrap and i32 overflow in their type. */
    if (likely(i > 0 && i + 1 < n))
        return ((double)KNAME(load)(p + stride) - (double)KNAME(load)(p - stride)) *
               (0.5 * inv_h);
    if (n < 2)
        return 0.0;
    return i == 0 ? ((double)KNAME(load)(p + stride) - (double)KNAME(load)(p)) * inv_h
                  : ((double)KNAME(load)(p) - (double)KNAME(load)(p - stride)) * inv_h;
}

/* Gradient in raw units per world unit at sample (i, j, k). */
static void KNAME(gradient)(const mc_ctx *c, size_t i, size_t j, size_t k, double g[3])
{
    const char *p = c->base + (ptrdiff_t)i * c->stride[0] + (ptrdiff_t)j * c->stride[1] +
                    (ptrdiff_t)k * c->stride[2];
    g[0] = KNAME(diff)(p, c->stride[0], i, c->nx, c->inv_spacing[0]);
    g[1] = KNAME(diff)(p, c->stride[1], j, c->ny, c->inv_spacing[1]);
    g[2] = KNAME(diff)(p, c->stride[2], k, c->nz, c->inv_spacing[2]);
}

/* a - b as a double, exactly as (double)a - (double)b (which is exact for
 * every integer type here): integer samples subtract in 64-bit integers
 * first, one conversion instead of two. */
static inline double KNAME(sub)(const char *pa, const char *pb)
{
#if SAMPLE_IS_INTEGER
    return (double)((int64_t)KNAME(load)(pa) - (int64_t)KNAME(load)(pb));
#else
    return (double)KNAME(load)(pa) - (double)KNAME(load)(pb);
#endif
}

/* The same gradient for a sample at least one step from every border (the
 * same expressions, so the same bits, without the border tests). */
static inline void KNAME(gradient_inner)(const mc_ctx *c, const char *p, double g[3])
{
    for (int q = 0; q < 3; q++)
        g[q] = KNAME(sub)(p + c->stride[q], p - c->stride[q]) * (0.5 * c->inv_spacing[q]);
}

/* The outward unit normal at fraction t of the edge from sample (i, j, k)
 * (at p, value a) to (i, j, k) + d (at p + step): the gradients at both ends
 * interpolated. Inlined where d is a constant. */
static inline void KNAME(edge_normal)(const mc_ctx *c, const char *p, ptrdiff_t step, size_t i,
                                      size_t j, size_t k, const size_t d[3], double t,
                                      double a, float *nout)
{
    double g0[3], g1[3], n[3], len2 = 0;
    /* Both ends at least one sample from every border; i - 1 wraps for
     * i = 0, so one unsigned compare per axis. */
    if (likely(i - 1 < c->nx - 2 - d[0] && j - 1 < c->ny - 2 - d[1] &&
               k - 1 < c->nz - 2 - d[2])) {
        KNAME(gradient_inner)(c, p, g0);
        KNAME(gradient_inner)(c, p + step, g1);
    } else {
        KNAME(gradient)(c, i, j, k, g0);
        KNAME(gradient)(c, i + d[0], j + d[1], k + d[2], g1);
    }
    for (int q = 0; q < 3; q++) {
        n[q] = c->normal_sign * (g0[q] + t * (g1[q] - g0[q]));
        len2 += n[q] * n[q];
    }
    if (len2 > 0 && isfinite(len2)) {
        double inv = 1.0 / sqrt(len2);
        for (int q = 0; q < 3; q++)
            nout[q] = (float)(n[q] * inv);
    } else {
        /* No usable gradient: along the edge (in index space), from its
         * inside end to its outside end. */
        int first_inside = c->flip ? a <= c->thr_value : a >= c->thr_value;
        float u = (float)(1.0 / sqrt((double)(d[0] + d[1] + d[2])));
        for (int q = 0; q < 3; q++)
            nout[q] = d[q] ? (first_inside ? u : -u) : 0.0f;
    }
}

/*
 * Writes vertex `v` of the edge from sample (i, j, k) to (i, j, k) + d, with
 * d = (dir & 1, dir >> 1 & 1, dir >> 2 & 1): grid edges (mc, mc33) and the
 * diagonals of marching tetrahedra. Linear interpolation along the edge;
 * NaN/Inf samples give a non-finite t and the edge midpoint; samples at the
 * level give t = 0 or 1, and the vertex is kept ISOSURF_EDGE_MARGIN off the
 * sample so that the vertices of neighbouring edges never coincide. Normal:
 * the gradients at both ends interpolated, outward. Inlined where dir is a
 * constant.
 */
static ISOSURF_ALWAYS_INLINE void KNAME(vertex_at)(const mc_ctx *c, size_t i, size_t j, size_t k,
                                                   unsigned dir, size_t v, isosurf_mesh *mesh)
{
    size_t d[3] = {dir & 1u, (dir >> 1) & 1u, (dir >> 2) & 1u};
    const char *p = c->base + (ptrdiff_t)i * c->stride[0] + (ptrdiff_t)j * c->stride[1] +
                    (ptrdiff_t)k * c->stride[2];
    ptrdiff_t step = (ptrdiff_t)d[0] * c->stride[0] + (ptrdiff_t)d[1] * c->stride[1] +
                     (ptrdiff_t)d[2] * c->stride[2];
    double a = (double)KNAME(load)(p), b = (double)KNAME(load)(p + step);
    double t = grid_edge_clamp((c->level - a) / (b - a));

    /* Indices as signed: one conversion instruction (they are < 2^63). */
    ptrdiff_t at[3] = {(ptrdiff_t)i, (ptrdiff_t)j, (ptrdiff_t)k};
    float *out = mesh->positions + 3 * v;
    for (int q = 0; q < 3; q++)
        out[q] = (float)(c->origin[q] + ((double)at[q] + (d[q] ? t : 0.0)) * c->spacing[q]);
    if (c->with_normals)
        KNAME(edge_normal)(c, p, step, i, j, k, d, t, a, mesh->normals + 3 * v);
}

static void KNAME(vertex_dir)(const mc_ctx *c, size_t i, size_t j, size_t k, unsigned dir,
                              size_t v, isosurf_mesh *mesh)
{
    KNAME(vertex_at)(c, i, j, k, dir, v, mesh);
}

/* Loads the batch (mc.h) of the n <= MC_EDGE_BATCH edges (is[q], js[q], k)
 * -> + d: both end samples and, with normals, the gradients there, as
 * edge_normal computes them. Inlined per axis, d constant.
 *
 * Ten loads per edge give both gradients: along the edge's own axis the
 * ends are each other's neighbours. The differences are gradient_inner's
 * operations, so the bits are the same. Edges with an end on the border
 * are noted and done by gradient() afterwards. (Gathering the samples into
 * per-type arrays first and differencing them in a vector loop was tried:
 * more instructions than this, and no faster.) */
static ISOSURF_ALWAYS_INLINE void KNAME(edge_batch_load)(const mc_ctx *c, unsigned dir,
                                                         int contiguous, size_t k,
                                                         const uint32_t *is, const uint32_t *js,
                                                         size_t n, mc_edge_batch *b)
{
    const size_t d[3] = {dir & 1u, (dir >> 1) & 1u, (dir >> 2) & 1u};
    const int ax = dir == 1u ? 0 : dir == 2u ? 1 : 2;
    /* With `contiguous` a constant, the x stride is one too: fewer live
     * registers in the gather loop. */
    const ptrdiff_t stride[3] = {contiguous ? (ptrdiff_t)sizeof(SAMPLE_T) : c->stride[0],
                                 c->stride[1], c->stride[2]};
    const char *plane = c->base + (ptrdiff_t)k * stride[2];
    const ptrdiff_t step = stride[ax];
    if (!c->with_normals) {
        for (size_t q = 0; q < n; q++) {
            const char *p = plane + (ptrdiff_t)js[q] * stride[1] + (ptrdiff_t)is[q] * stride[0];
            b->a[q] = (double)KNAME(load)(p);
            b->b[q] = (double)KNAME(load)(p + step);
        }
        return;
    }
    /* The two other axes. */
    const int o0 = ax == 0 ? 1 : 0, o1 = ax == 2 ? 1 : 2;
    const ptrdiff_t so0 = stride[o0], so1 = stride[o1];
    uint8_t border[MC_EDGE_BATCH];
    size_t borders = 0;
    /* Both ends at least one sample from every border (i - 1 wraps for
     * i = 0, so one unsigned compare per axis). */
    const int inner_k = k - 1 < c->nz - 2 - d[2];
    const size_t inner_i = c->nx - 2 - d[0], inner_j = c->ny - 2 - d[1];
    const double h_ax = 0.5 * c->inv_spacing[ax];
    const double h0 = 0.5 * c->inv_spacing[o0], h1 = 0.5 * c->inv_spacing[o1];
    for (size_t q = 0; q < n; q++) {
        size_t i = is[q], j = js[q];
        const char *p = plane + (ptrdiff_t)j * stride[1] + (ptrdiff_t)i * stride[0];
        double a = (double)KNAME(load)(p), v = (double)KNAME(load)(p + step);
        b->a[q] = a;
        b->b[q] = v;
        if (likely(inner_k & (i - 1 < inner_i) & (j - 1 < inner_j))) {
            b->g0[ax][q] = (v - (double)KNAME(load)(p - step)) * h_ax;
            b->g1[ax][q] = ((double)KNAME(load)(p + 2 * step) - a) * h_ax;
            b->g0[o0][q] = KNAME(sub)(p + so0, p - so0) * h0;
            b->g0[o1][q] = KNAME(sub)(p + so1, p - so1) * h1;
            b->g1[o0][q] = KNAME(sub)(p + step + so0, p + step - so0) * h0;
            b->g1[o1][q] = KNAME(sub)(p + step + so1, p + step - so1) * h1;
        } else {
            border[borders++] = (uint8_t)q;
        }
    }
    for (size_t r = 0; r < borders; r++) {
        size_t q = border[r], i = is[q], j = js[q];
        double g0[3], g1[3];
        KNAME(gradient)(c, i, j, k, g0);
        KNAME(gradient)(c, i + d[0], j + d[1], k + d[2], g1);
        for (int a = 0; a < 3; a++) {
            b->g0[a][q] = g0[a];
            b->g1[a][q] = g1[a];
        }
    }
}

/* The vertices of the crossed grid edges (is[q], js[q], k) -> +axis, q < n,
 * into slots first + q (mc, mc33, caps), in batches (mc.h). */
ISOSURF_HOT static void KNAME(edge_vertices)(const mc_ctx *c, int axis, size_t k,
                                             const uint32_t *is, const uint32_t *js,
                                             size_t first, size_t n, isosurf_mesh *mesh)
{
    mc_edge_batch b;
    const int contiguous = c->stride[0] == (ptrdiff_t)sizeof(SAMPLE_T);
    for (size_t q = 0; q < n; q += MC_EDGE_BATCH) {
        size_t m = n - q < MC_EDGE_BATCH ? n - q : MC_EDGE_BATCH;
        const uint32_t *iq = is + q, *jq = js + q;
        switch (axis + 3 * contiguous) {
        case 0: KNAME(edge_batch_load)(c, 1u, 0, k, iq, jq, m, &b); break;
        case 1: KNAME(edge_batch_load)(c, 2u, 0, k, iq, jq, m, &b); break;
        case 2: KNAME(edge_batch_load)(c, 4u, 0, k, iq, jq, m, &b); break;
        case 3: KNAME(edge_batch_load)(c, 1u, 1, k, iq, jq, m, &b); break;
        case 4: KNAME(edge_batch_load)(c, 2u, 1, k, iq, jq, m, &b); break;
        default: KNAME(edge_batch_load)(c, 4u, 1, k, iq, jq, m, &b); break;
        }
        isosurf__mc_edge_batch_write(c, axis, k, iq, jq, first + q, m, &b, mesh);
    }
}

/* The eight corner values of cell (i, j, k), relative to the level and signed
 * so that inside is positive (corner c = x + 2y + 4z). */
static void KNAME(cell_values)(const mc_ctx *c, size_t i, size_t j, size_t k, double r[8])
{
    double sign = c->flip ? -1.0 : 1.0;
    for (int q = 0; q < 8; q++)
        r[q] = sign * (KNAME(at)(c, i + (q & 1), j + ((q >> 1) & 1), k + (q >> 2)) - c->level);
}

#include "cubic_kernel.h"

#undef SAMPLE_T
#undef SAMPLE_IS_INTEGER
#undef THR
#undef KNAME

/*
 * volume_index.c - isosurf_volume_index: per-block sample ranges, built in
 * one pass, so that extractions at other levels skip the blocks the level
 * does not cross (layout and block test: volume_index.h; used by the mask
 * kernels in mc_kernel.h).
 */
#include "volume_index.h"

#include <math.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

/* Folds one row's samples into the ranges of its blocks (lo, hi, has_nan
 * indexed by the row's word), in the sample type, one type per instance. */
#define DEFINE_ROW_RANGES(NAME, T, IS_FLOAT)                                                      \
    static void NAME(const char *row, ptrdiff_t step, size_t nx, double *lo, double *hi,          \
                     uint8_t *has_nan)                                                            \
    {                                                                                             \
        for (size_t w = 0, i = 0; i < nx; w++) {                                                  \
            size_t end = nx - i < VOLUME_INDEX_BX ? nx : i + VOLUME_INDEX_BX;                     \
            int nan = 0, any = 0;                                                                 \
            T mn = 0, mx = 0;                                                                     \
            for (; i < end; i++) {                                                                \
                T v;                                                                              \
                memcpy(&v, row + (ptrdiff_t)i * step, sizeof v);                                  \
                if (IS_FLOAT && v != v) {                                                         \
                    nan = 1;                                                                      \
                    continue;                                                                     \
                }                                                                                 \
                if (!any) {                                                                       \
                    mn = mx = v;                                                                  \
                    any = 1;                                                                      \
                }                                                                                 \
                mn = v < mn ? v : mn;                                                             \
                mx = v > mx ? v : mx;                                                             \
            }                                                                                     \
            if (any) {                                                                            \
                lo[w] = (double)mn < lo[w] ? (double)mn : lo[w];                                  \
                hi[w] = (double)mx > hi[w] ? (double)mx : hi[w];                                  \
            }                                                                                     \
            has_nan[w] |= (uint8_t)nan;                                                           \
        }                                                                                         \
    }

DEFINE_ROW_RANGES(ranges_u8, uint8_t, 0)
DEFINE_ROW_RANGES(ranges_i8, int8_t, 0)
DEFINE_ROW_RANGES(ranges_u16, uint16_t, 0)
DEFINE_ROW_RANGES(ranges_i16, int16_t, 0)
DEFINE_ROW_RANGES(ranges_u32, uint32_t, 0)
DEFINE_ROW_RANGES(ranges_i32, int32_t, 0)
DEFINE_ROW_RANGES(ranges_f32, float, 1)
DEFINE_ROW_RANGES(ranges_f64, double, 1)

typedef void (*row_ranges_fn)(const char *, ptrdiff_t, size_t, double *, double *, uint8_t *);

static const row_ranges_fn row_ranges[ISOSURF_DTYPE_COUNT] = {
    [ISOSURF_U8] = ranges_u8,   [ISOSURF_I8] = ranges_i8,   [ISOSURF_U16] = ranges_u16,
    [ISOSURF_I16] = ranges_i16, [ISOSURF_U32] = ranges_u32, [ISOSURF_I32] = ranges_i32,
    [ISOSURF_F32] = ranges_f32, [ISOSURF_F64] = ranges_f64,
};

/* The byte strides a view means (all zero: contiguous). */
static void view_strides(const isosurf_volume *v, ptrdiff_t s[3])
{
    size_t size = isosurf_dtype_size(v->dtype);
    if (!v->strides[0] && !v->strides[1] && !v->strides[2]) {
        s[0] = (ptrdiff_t)size;
        s[1] = (ptrdiff_t)(size * v->dims[0]);
        s[2] = (ptrdiff_t)(size * v->dims[0] * v->dims[1]);
    } else {
        memcpy(s, v->strides, 3 * sizeof *s);
    }
}

void isosurf__volume_index_bands(const struct isosurf_volume_index *x, const double *keys, double t,
                        uint8_t *band, uint8_t *slab)
{
    size_t nbx = x->blocks[0], nby = x->blocks[1], nbz = x->blocks[2];
    for (size_t bz = 0; bz < nbz; bz++) {
        int whole = -1; /* the slab's class so far; -1: no band yet */
        for (size_t by = 0; by < nby; by++) {
            size_t b = (bz * nby + by) * nbx, mixed = 0;
            int first = volume_index_class(keys, b, t), cls = first;
            for (size_t w = 0; w < nbx; w++) {
                int here = volume_index_class(keys, b + w, t);
                mixed += here == BLOCK_MIXED;
                cls = here == first ? cls : BLOCK_MIXED;
            }
            if (mixed && 2 * mixed >= nbx)
                cls = BAND_DENSE;
            band[bz * nby + by] = (uint8_t)cls;
            cls = cls == BAND_DENSE ? BLOCK_MIXED : cls; /* a slab is one of the three */
            whole = whole < 0 || whole == cls ? cls : BLOCK_MIXED;
        }
        slab[bz] = (uint8_t)whole;
    }
}

int isosurf__volume_index_matches(const struct isosurf_volume_index *x, const isosurf_volume *v)
{
    ptrdiff_t s[3];
    view_strides(v, s);
    return x->data == v->data && x->dtype == v->dtype && x->dims[0] == v->dims[0] &&
           x->dims[1] == v->dims[1] && x->dims[2] == v->dims[2] && x->strides[0] == s[0] &&
           x->strides[1] == s[1] && x->strides[2] == s[2];
}

/* Keys (volume_index.h) of the blocks of block plane bz, through the
 * per-block ranges lo, hi, has_nan of that plane (scratch of the caller). */
static void index_block_plane(isosurf_volume_index *x, size_t bz, double *lo, double *hi,
                              uint8_t *nan)
{
    size_t nbx = x->blocks[0], nby = x->blocks[1], plane = nbx * nby;
    for (size_t b = 0; b < plane; b++) {
        lo[b] = INFINITY;
        hi[b] = -INFINITY;
        nan[b] = 0;
    }
    size_t k1 = (bz + 1) * VOLUME_INDEX_BZ < x->dims[2] ? (bz + 1) * VOLUME_INDEX_BZ : x->dims[2];
    const char *base = x->data;
    for (size_t k = bz * VOLUME_INDEX_BZ; k < k1; k++)
        for (size_t j = 0; j < x->dims[1]; j++) {
            size_t b = (j / VOLUME_INDEX_BY) * nbx;
            const char *row = base + (ptrdiff_t)j * x->strides[1] + (ptrdiff_t)k * x->strides[2];
            row_ranges[x->dtype](row, x->strides[0], x->dims[0], lo + b, hi + b, nan + b);
        }
    double *up = x->up + 2 * bz * plane, *down = x->down + 2 * bz * plane;
    for (size_t b = 0; b < plane; b++) {
        up[2 * b] = hi[b];
        up[2 * b + 1] = nan[b] ? -INFINITY : lo[b];
        down[2 * b] = -lo[b];
        down[2 * b + 1] = nan[b] ? -INFINITY : -hi[b];
    }
}

isosurf_status isosurf_volume_index_build(const isosurf_volume *volume, int threads,
                                          const isosurf_allocator *allocator,
                                          isosurf_volume_index **out, isosurf_error *err)
{
    ISOSURF_REQUIRE(out != NULL, err);
    *out = NULL;
    ISOSURF_REQUIRE(volume != NULL, err);
    isosurf_status st = isosurf_volume_validate(volume, err);
    if (st != ISOSURF_OK)
        return st;
    ISOSURF_RETURN_IF(threads < 0, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "volume index: threads = %d must be 0 (all cores) or positive", threads);
    isosurf_allocator a = isosurf__allocator_resolve(allocator);
    isosurf_volume_index *x = isosurf__calloc(&a, 1, sizeof *x);
    ISOSURF_RETURN_IF(!x, err, ISOSURF_ERR_NO_MEMORY, "volume index: out of memory");
    x->allocator = a;
    x->data = volume->data;
    x->dtype = volume->dtype;
    memcpy(x->dims, volume->dims, sizeof x->dims);
    view_strides(volume, x->strides);
    const size_t size[3] = {VOLUME_INDEX_BX, VOLUME_INDEX_BY, VOLUME_INDEX_BZ};
    for (int d = 0; d < 3; d++)
        x->blocks[d] = (x->dims[d] + size[d] - 1) / size[d];
    size_t count = x->blocks[0] * x->blocks[1] * x->blocks[2]; /* <= samples: no overflow */
    size_t plane = x->blocks[0] * x->blocks[1];
    x->up = isosurf__alloc(&a, 2 * count * sizeof *x->up);
    x->down = isosurf__alloc(&a, 2 * count * sizeof *x->down);
    if (!x->up || !x->down) {
        isosurf_volume_index_free(x);
        return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "volume index: cannot allocate %zu blocks",
                            count);
    }
    long planes = (long)x->blocks[2];
    int failed = 0;
#ifdef _OPENMP
    int n = isosurf_thread_count(threads);
#pragma omp parallel num_threads(n) reduction(| : failed)
#else
    (void)threads;
#endif
    {
        /* per-thread ranges of one block plane */
        double *lo = isosurf__alloc(&a, plane * sizeof *lo);
        double *hi = isosurf__alloc(&a, plane * sizeof *hi);
        uint8_t *nan = isosurf__alloc(&a, plane);
        failed = !lo || !hi || !nan;
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 1)
#endif
        for (long bz = 0; bz < planes; bz++)
            if (!failed)
                index_block_plane(x, (size_t)bz, lo, hi, nan);
        isosurf__free(&a, lo);
        isosurf__free(&a, hi);
        isosurf__free(&a, nan);
    }
    if (failed) {
        isosurf_volume_index_free(x);
        return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "volume index: out of memory");
    }
    x->min = INFINITY;
    x->max = -INFINITY;
    for (size_t b = 0; b < count; b++) {
        double hi = x->up[2 * b], lo = -x->down[2 * b];
        x->min = lo < x->min ? lo : x->min;
        x->max = hi > x->max ? hi : x->max;
    }
    *out = x;
    return ISOSURF_OK;
}

void isosurf_volume_index_range(const isosurf_volume_index *index, double *min, double *max)
{
    if (min)
        *min = index ? index->min : NAN;
    if (max)
        *max = index ? index->max : NAN;
}

size_t isosurf_volume_index_bytes(const isosurf_volume_index *index)
{
    if (!index)
        return 0;
    size_t count = index->blocks[0] * index->blocks[1] * index->blocks[2];
    return sizeof *index + count * 4 * sizeof(double);
}

void isosurf_volume_index_free(isosurf_volume_index *index)
{
    if (!index)
        return;
    isosurf_allocator a = index->allocator;
    isosurf__free(&a, index->up);
    isosurf__free(&a, index->down);
    isosurf__free(&a, index);
}

/*
 * test_volume_index.c - isosurf_volume_index: every block's class agrees
 * with its samples, extraction with the index is byte-identical to
 * extraction without it (every method, sample type, side convention, NaN
 * samples, strided views, thread counts), the skip path is really taken, and
 * an index of another view is refused.
 */
#include "extract_util.h"
#include "sample.h"
#include "volume_index.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A field of (nx, ny, nz) samples of `dtype`: the sphere field (value 0 at
 * radius 0.6 of the half-extent, growing inwards) scaled into the type's
 * range, a cube of constant samples in one corner (whole blocks inside),
 * and for float types a few NaN samples, one alone in an inside block. */
static void *make_samples(isosurf_dtype dtype, const size_t n[3])
{
    size_t size = isosurf_dtype_size(dtype), count = n[0] * n[1] * n[2];
    unsigned char *p = malloc(count * size);
    for (size_t k = 0; k < n[2]; k++)
        for (size_t j = 0; j < n[1]; j++)
            for (size_t i = 0; i < n[0]; i++) {
                double x = 2.0 * i / (n[0] - 1) - 1, y = 2.0 * j / (n[1] - 1) - 1,
                       z = 2.0 * k / (n[2] - 1) - 1;
                double f = 0.6 - sqrt(x * x + y * y + z * z); /* in [-1.2, 0.6] */
                if (i < 20 && j < 12 && k < 12)
                    f = 0.5; /* constant: inside at levels below 0.5 */
                double v = dtype == ISOSURF_F32 || dtype == ISOSURF_F64 ? f : 100 * f + 120;
                if (dtype == ISOSURF_I8 || dtype == ISOSURF_I16 || dtype == ISOSURF_I32)
                    v -= 120;
                if (dtype == ISOSURF_F32)
                    v = (i == 5 && j == 5 && k == 5) || (i == 40 && j == 33 && k == 30) ? NAN : v;
                else if (dtype == ISOSURF_F64)
                    v = i == 7 && j == 2 && k == 9 ? NAN : v;
                else
                    v = (double)lround(v);
                size_t at = (k * n[1] + j) * n[0] + i;
                isosurf_store_sample(dtype, p + at * size, v);
            }
    return p;
}

/* The levels tried for a type: below, inside and above the range, and the
 * constant corner's value exactly (ties are inside). */
static int levels_for(isosurf_dtype dtype, double *out)
{
    int is_float = dtype == ISOSURF_F32 || dtype == ISOSURF_F64;
    int is_signed = dtype == ISOSURF_I8 || dtype == ISOSURF_I16 || dtype == ISOSURF_I32;
    double shift = is_float ? 0 : is_signed ? 0 : 120, scale = is_float ? 1 : 100;
    const double f[] = {-2, -0.3, 0, 0.17, 0.5, 0.55, 1};
    for (int i = 0; i < 7; i++)
        out[i] = f[i] * scale + shift;
    return 7;
}

/* Brute force: each block's class holds for each of its samples. */
static void check_classes(const isosurf_volume *v, const isosurf_volume_index *x, double thr,
                          int flip, size_t *constant)
{
    for (size_t k = 0; k < v->dims[2]; k++)
        for (size_t j = 0; j < v->dims[1]; j++)
            for (size_t i = 0; i < v->dims[0]; i++) {
                size_t b = volume_index_row(x, j, k) + i / VOLUME_INDEX_BX;
                double t;
                const double *keys = volume_index_keys(x, flip, thr, &t);
                int cls = volume_index_class(keys, b, t);
                isosurf_volume raw = *v;
                raw.value_scale = 1, raw.value_offset = 0;
                double s = isosurf_volume_sample(&raw, i, j, k);
                int inside = flip ? s <= thr : s >= thr;
                if (cls != BLOCK_MIXED && inside != (cls == BLOCK_INSIDE)) {
                    CHECK_MSG(0, "block %zu says %d but sample (%zu,%zu,%zu) = %g at %g", b, cls,
                              i, j, k, s, thr);
                    return;
                }
                *constant += cls != BLOCK_MIXED;
            }
}

static const isosurf_method methods[] = {ISOSURF_METHOD_MC, ISOSURF_METHOD_MC33,
                                         ISOSURF_METHOD_MT, ISOSURF_METHOD_SN,
                                         ISOSURF_METHOD_DC, ISOSURF_METHOD_MDC};

static void check_same_output(const isosurf_volume *v, const isosurf_volume_index *x,
                              double level, const char *what)
{
    for (size_t m = 0; m < sizeof methods / sizeof methods[0]; m++)
        for (int invert = 0; invert < 2; invert++) {
            isosurf_extract_options o = {0};
            o.method = methods[m];
            o.threads = 1 + (int)(m % 2);
            o.flags = invert ? ISOSURF_EXTRACT_INVERT : 0;
            isosurf_mesh plain, indexed;
            isosurf_error err;
            CHECK_OK(isosurf_extract(v, level, &o, &plain, &err), &err);
            o.index = x;
            o.threads = 2 - (int)(m % 2);
            CHECK_OK(isosurf_extract(v, level, &o, &indexed, &err), &err);
            CHECK_MSG(meshes_identical(&plain, &indexed),
                      "%s, %s, level %g%s: the index changed the mesh (%zu/%zu triangles)", what,
                      isosurf_method_name(methods[m]), level, invert ? ", inverted" : "",
                      plain.triangle_count, indexed.triangle_count);
            isosurf_mesh_free(&plain);
            isosurf_mesh_free(&indexed);
        }
}

static void test_types(void)
{
    const size_t n[3] = {70, 37, 41}; /* partial words and blocks on every axis */
    for (int t = 0; t < ISOSURF_DTYPE_COUNT; t++) {
        isosurf_dtype dtype = (isosurf_dtype)t;
        void *samples = make_samples(dtype, n);
        isosurf_volume v;
        isosurf_volume_init(&v, samples, dtype, n[0], n[1], n[2]);
        isosurf_volume_index *x = NULL;
        isosurf_error err;
        CHECK_OK(isosurf_volume_index_build(&v, 2, NULL, &x, &err), &err);
        if (!x) {
            free(samples);
            continue;
        }
        /* The range is the samples' own, NaN left out. */
        isosurf_volume_stats stats;
        CHECK_OK(isosurf_volume_stats_compute(&v, &stats, &err), &err);
        double lo, hi;
        isosurf_volume_index_range(x, &lo, &hi);
        CHECK_MSG(lo == stats.min && hi == stats.max, "%s: range [%g, %g], stats [%g, %g]",
                  isosurf_dtype_name(dtype), lo, hi, stats.min, stats.max);
        double levels[8];
        int nl = levels_for(dtype, levels);
        size_t constant = 0;
        for (int l = 0; l < nl; l++) {
            for (int flip = 0; flip < 2; flip++)
                check_classes(&v, x, levels[l], flip, &constant);
            check_same_output(&v, x, levels[l], isosurf_dtype_name(dtype));
        }
        CHECK_MSG(constant > 0, "%s: no block was ever skipped", isosurf_dtype_name(dtype));
        isosurf_volume_index_free(x);
        free(samples);
    }
}

/* A view with negative x and z strides into a bigger block, and a NaN
 * sample alone in an otherwise inside block (that block must be read). */
static void test_strided_and_nan(void)
{
    const size_t big[3] = {80, 40, 50};
    float *block = make_samples(ISOSURF_F32, big);
    for (size_t i = 0; i < big[0] * big[1] * big[2]; i++)
        if (isnan(block[i]))
            block[i] = 0.5f;
    block[(3 * big[1] + 2) * big[0] + 10] = NAN; /* inside the constant corner */
    isosurf_volume v;
    isosurf_volume_init(&v, block, ISOSURF_F32, 66, 35, 40);
    v.strides[0] = -4;
    v.strides[1] = (ptrdiff_t)(4 * big[0]);
    v.strides[2] = -(ptrdiff_t)(4 * big[0] * big[1]);
    v.data = block + (45 * big[1] + 1) * big[0] + 70;
    isosurf_volume_index *x = NULL;
    isosurf_error err;
    CHECK_OK(isosurf_volume_index_build(&v, 1, NULL, &x, &err), &err);
    if (x) {
        size_t constant = 0;
        for (double level = -0.4; level < 0.7; level += 0.25) {
            check_classes(&v, x, level, 0, &constant);
            check_same_output(&v, x, level, "strided f32");
        }
        CHECK(constant > 0);
        isosurf_volume_index_free(x);
    }
    /* The NaN's block is never all inside. */
    isosurf_volume w;
    isosurf_volume_init(&w, block, ISOSURF_F32, big[0], big[1], big[2]);
    CHECK_OK(isosurf_volume_index_build(&w, 0, NULL, &x, &err), &err);
    if (x) {
        size_t b = volume_index_row(x, 2, 3);
        double t;
        const double *up = volume_index_keys(x, 0, 0.3, &t);
        CHECK(volume_index_class(up, b, t) == BLOCK_MIXED);
        up = volume_index_keys(x, 0, 0.9, &t);
        CHECK(volume_index_class(up, b, t) == BLOCK_OUTSIDE);
        const double *down = volume_index_keys(x, 1, 0.6, &t);
        CHECK(volume_index_class(down, b, t) == BLOCK_MIXED); /* v <= 0.6: all but the NaN */
        check_same_output(&w, x, 0.3, "NaN in an inside block");
        isosurf_volume_index_free(x);
    }
    free(block);
}

static void test_other_view_refused(void)
{
    const size_t n[3] = {20, 20, 20};
    float *a = make_samples(ISOSURF_F32, n), *b = make_samples(ISOSURF_F32, n);
    isosurf_volume va, vb;
    isosurf_volume_init(&va, a, ISOSURF_F32, 20, 20, 20);
    isosurf_volume_init(&vb, b, ISOSURF_F32, 20, 20, 20);
    isosurf_volume_index *x = NULL;
    isosurf_error err;
    CHECK_OK(isosurf_volume_index_build(&va, 1, NULL, &x, &err), &err);
    isosurf_extract_options o = {0};
    o.index = x;
    isosurf_mesh m;
    CHECK(isosurf_extract(&vb, 0, &o, &m, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK_MSG(strcmp(err.message, "extract: the volume index was built for another view (data, "
                                  "dims, strides or sample type differ)") == 0,
              "message: %s", err.message);
    va.dims[2] = 19; /* same data, other dims */
    CHECK(isosurf_extract(&va, 0, &o, &m, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    va.dims[2] = 20;
    va.strides[0] = 4, va.strides[1] = 80, va.strides[2] = 1600; /* explicit = contiguous */
    CHECK_OK(isosurf_extract(&va, 0, &o, &m, &err), &err);
    isosurf_mesh_free(&m);
    CHECK(isosurf_volume_index_bytes(x) > 0);
    isosurf_volume_index *y = x;
    CHECK(isosurf_volume_index_build(&va, -1, NULL, &y, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(y == NULL);
    isosurf_volume_index_free(x);
    isosurf_volume_index_free(NULL);
    free(a);
    free(b);
}

/* A small off-centre ball in a grid with partial blocks, at levels that
 * shrink and grow it: most slabs and bands of blocks lie wholly on one
 * side, so mc and mc33 skip whole layers and fill whole mask rows from the
 * index, at slab boundaries that fall anywhere for 1 to 3 threads. */
static void test_sparse_levels(void)
{
    const size_t n[3] = {67, 45, 83};
    float *f = malloc(n[0] * n[1] * n[2] * sizeof *f);
    for (size_t k = 0; k < n[2]; k++)
        for (size_t j = 0; j < n[1]; j++)
            for (size_t i = 0; i < n[0]; i++) {
                double x = 2.0 * i / (n[0] - 1) - 1.3, y = 2.0 * j / (n[1] - 1) - 0.8,
                       z = 2.0 * k / (n[2] - 1) - 1.1;
                f[(k * n[1] + j) * n[0] + i] = (float)(0.3 - sqrt(x * x + y * y + z * z));
            }
    isosurf_volume v;
    isosurf_volume_init(&v, f, ISOSURF_F32, n[0], n[1], n[2]);
    isosurf_volume_index *x = NULL;
    isosurf_error err;
    CHECK_OK(isosurf_volume_index_build(&v, 1, NULL, &x, &err), &err);
    const double levels[] = {0.25, 0.1, 0, -0.2, -0.6};
    for (size_t l = 0; x && l < sizeof levels / sizeof levels[0]; l++)
        for (int m = 0; m < 2; m++)
            for (int threads = 1; threads <= 3; threads++)
                for (int invert = 0; invert < 2; invert++) {
                    isosurf_extract_options o = {0};
                    o.method = m ? ISOSURF_METHOD_MC33 : ISOSURF_METHOD_MC;
                    o.threads = threads;
                    o.flags = invert ? ISOSURF_EXTRACT_INVERT : 0;
                    isosurf_mesh plain, indexed;
                    CHECK_OK(isosurf_extract(&v, levels[l], &o, &plain, &err), &err);
                    o.index = x;
                    CHECK_OK(isosurf_extract(&v, levels[l], &o, &indexed, &err), &err);
                    CHECK_MSG(plain.triangle_count > 0, "level %g: no surface", levels[l]);
                    CHECK_MSG(meshes_identical(&plain, &indexed),
                              "sparse ball, %s, level %g, %d threads%s: the index changed the "
                              "mesh (%zu/%zu triangles)",
                              isosurf_method_name(o.method), levels[l], threads,
                              invert ? ", inverted" : "", plain.triangle_count,
                              indexed.triangle_count);
                    isosurf_mesh_free(&plain);
                    isosurf_mesh_free(&indexed);
                }
    isosurf_volume_index_free(x);
    free(f);
}

int main(void)
{
    test_types();
    test_strided_and_nan();
    test_sparse_levels();
    test_other_view_refused();
    return test_finish("test_volume_index");
}

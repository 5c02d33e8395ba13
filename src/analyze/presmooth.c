/*
 * presmooth.c - isosurf_volume_gaussian: a separable Gaussian blur of a
 * volume before extraction (what nii2mesh users call pre-smoothing).
 *
 * The kernel is exp(-x^2 / 2 sigma^2), x = -r..r with r = floor(4 sigma +
 * 0.5), normalised to sum 1 (scipy.ndimage.gaussian_filter's truncate = 4);
 * the edges reflect (d c b a | a b c d | d c b a: scipy's default mode).
 * The output is f32 holding the blurred stored values; value_scale /
 * value_offset, spacing and origin are copied, so the same level means the
 * same thing.
 *
 * Streamed in slabs: each thread takes a z-slab of output planes and keeps
 * a ring of 2r + 1 planes blurred along x and y (doubles), so the scratch is
 * O(threads * (2r + 1) * nx * ny), not a second volume. Every output value is
 * the same fixed-order sum whatever the slab bounds, so the bytes do not
 * depend on the thread count.
 */
#include <math.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "common.h"
#include "sample.h"

/* Index i reflected into 0..n-1 (scipy's "reflect": the edge sample repeats). */
static size_t reflect(ptrdiff_t i, size_t n)
{
    ptrdiff_t m = (ptrdiff_t)n;
    if (m == 1)
        return 0;
    ptrdiff_t period = 2 * m;
    i %= period;
    if (i < 0)
        i += period;
    return (size_t)(i < m ? i : period - 1 - i);
}

/* Plane z of the input blurred along x then y into `out` (nx * ny doubles);
 * `row` holds max(nx, ny) doubles of scratch. */
static void blur_plane(const isosurf_volume *v, size_t z, const double *w, int r, double *row,
                       double *tmp, double *out)
{
    size_t nx = v->dims[0], ny = v->dims[1];
    const char *base = (const char *)v->data + (ptrdiff_t)z * v->strides[2];
    for (size_t y = 0; y < ny; y++) {
        const char *line = base + (ptrdiff_t)y * v->strides[1];
        for (size_t x = 0; x < nx; x++)
            row[x] = isosurf_load_sample(v->dtype, line + (ptrdiff_t)x * v->strides[0]);
        for (size_t x = 0; x < nx; x++) {
            double s = 0;
            for (int k = -r; k <= r; k++)
                s += w[k + r] * row[reflect((ptrdiff_t)x + k, nx)];
            tmp[y * nx + x] = s;
        }
    }
    for (size_t x = 0; x < nx; x++) {
        for (size_t y = 0; y < ny; y++)
            row[y] = tmp[y * nx + x];
        for (size_t y = 0; y < ny; y++) {
            double s = 0;
            for (int k = -r; k <= r; k++)
                s += w[k + r] * row[reflect((ptrdiff_t)y + k, ny)];
            out[y * nx + x] = s;
        }
    }
}

/* Output planes z0..z1-1 (one thread's slab) into dst. The distinct input
 * planes of one output plane's window (reflected at the edges) are fewer
 * than 2r + 2 consecutive ones, so they never share a slot of the ring
 * (index mod 2r + 1). Returns 0, or -1 when the scratch is not there. */
static int blur_slab(const isosurf_volume *v, const double *w, int r, size_t z0, size_t z1,
                     float *dst, const isosurf_allocator *a)
{
    size_t nx = v->dims[0], ny = v->dims[1], nz = v->dims[2], plane = nx * ny;
    size_t ring_n = (size_t)(2 * r + 1);
    size_t rowlen = nx > ny ? nx : ny;
    double *ring = isosurf__alloc(a, (ring_n + 1) * plane * sizeof *ring);
    double *row = isosurf__alloc(a, rowlen * sizeof *row);
    long long *held = isosurf__alloc(a, ring_n * sizeof *held); /* the plane in each slot */
    int ok = ring && row && held;
    if (ok) {
        double *tmp = ring + ring_n * plane;
        for (size_t s = 0; s < ring_n; s++)
            held[s] = -1;
        for (size_t z = z0; z < z1; z++) {
            for (int k = -r; k <= r; k++) {
                size_t zi = reflect((ptrdiff_t)z + k, nz), slot = zi % ring_n;
                if (held[slot] != (long long)zi) {
                    blur_plane(v, zi, w, r, row, tmp, ring + slot * plane);
                    held[slot] = (long long)zi;
                }
            }
            float *out = dst + z * plane;
            for (size_t i = 0; i < plane; i++) {
                double sum = 0;
                for (int k = -r; k <= r; k++)
                    sum += w[k + r] * ring[(reflect((ptrdiff_t)z + k, nz) % ring_n) * plane + i];
                out[i] = (float)sum;
            }
        }
    }
    isosurf__free(a, ring);
    isosurf__free(a, row);
    isosurf__free(a, held);
    return ok ? 0 : -1;
}

#define PRESMOOTH_MAX_SIGMA 64.0

isosurf_status isosurf_volume_gaussian(const isosurf_volume *in,
                                       const isosurf_gaussian_options *options,
                                       isosurf_volume_data *out, isosurf_error *err)
{
    ISOSURF_REQUIRE(in != NULL && options != NULL && out != NULL, err);
    memset(out, 0, sizeof *out);
    isosurf_status st = isosurf_volume_validate(in, err);
    if (st)
        return st;
    double sigma = options->sigma;
    ISOSURF_RETURN_IF(!(sigma > 0) || sigma > PRESMOOTH_MAX_SIGMA, err,
                      ISOSURF_ERR_INVALID_ARGUMENT, "presmooth: sigma %g is not in (0, %g] voxels",
                      sigma, PRESMOOTH_MAX_SIGMA);
    int r = (int)floor(4.0 * sigma + 0.5);
    if (r < 1)
        r = 1;
    double w[2 * 256 + 1], total = 0;
    for (int k = -r; k <= r; k++)
        total += w[k + r] = exp(-0.5 * (double)k * (double)k / (sigma * sigma));
    for (int k = 0; k <= 2 * r; k++)
        w[k] /= total;
    size_t nz = in->dims[2];
    if ((st = isosurf__volume_data_alloc_like(out, ISOSURF_F32, in, options->allocator, err)) !=
        ISOSURF_OK)
        return st;
    float *dst = out->data;
    const isosurf_allocator *a = &out->allocator;
    int threads = isosurf_thread_count(options->threads);
    /* Slabs of at least 2r + 1 planes (each slab recomputes 2r of them),
     * a few per thread for the progress line. */
    size_t min_slab = (size_t)(4 * r + 2);
    size_t slabs = (size_t)threads * 4;
    if (slabs > nz / min_slab)
        slabs = nz / min_slab;
    if (slabs < 1)
        slabs = 1;
    int failed = 0, cancelled = 0;
    size_t done = 0;
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
#endif
    for (long long s = 0; s < (long long)slabs; s++) {
        int skip;
#ifdef _OPENMP
#pragma omp atomic read
#endif
        skip = cancelled;
        if (skip)
            continue;
        size_t z0 = nz * (size_t)s / slabs, z1 = nz * (size_t)(s + 1) / slabs;
        if (blur_slab(in, w, r, z0, z1, dst, a) != 0) {
#ifdef _OPENMP
#pragma omp atomic write
#endif
            failed = 1;
        }
        size_t d;
#ifdef _OPENMP
#pragma omp atomic capture
#endif
        d = ++done;
        int master = 1;
#ifdef _OPENMP
        master = omp_get_thread_num() == 0;
#endif
        if (master && options->progress &&
            options->progress(options->progress_user, (double)d / (double)slabs)) {
#ifdef _OPENMP
#pragma omp atomic write
#endif
            cancelled = 1;
        }
    }
    if (failed || cancelled) {
        isosurf_volume_data_free(out);
        return failed ? isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                                      "presmooth: cannot allocate the slab scratch")
                      : isosurf__fail(err, ISOSURF_ERR_CANCELLED, "presmooth: cancelled");
    }
    return ISOSURF_OK;
}

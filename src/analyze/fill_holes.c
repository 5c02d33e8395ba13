/*
 * fill_holes.c - isosurf_volume_fill_holes: cavities (samples outside the
 * surface, f < level, that no 6-connected path of outside samples joins to
 * the grid's border) become inside: they get the volume's largest sample
 * (smallest with invert), so the extraction at `level` gives no surface
 * around them. A flood fill from every outside sample on the border marks
 * what is connected; the rest of the outside is a cavity. Serial (the result
 * is the same either way); scratch: one byte per sample and a queue of at
 * most one index per sample.
 */
#include <math.h>
#include <string.h>

#include "common.h"
#include "sample.h"

isosurf_status isosurf_volume_fill_holes(const isosurf_volume *in, double level, int invert,
                                         const isosurf_allocator *allocator,
                                         isosurf_volume_data *out, size_t *filled,
                                         isosurf_error *err)
{
    ISOSURF_REQUIRE(in != NULL && out != NULL, err);
    memset(out, 0, sizeof *out);
    isosurf_status st = isosurf_volume_validate(in, err);
    if (st)
        return st;
    ISOSURF_RETURN_IF(!isfinite(level), err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "fill holes: the level is not finite");
    size_t nx = in->dims[0], ny = in->dims[1], nz = in->dims[2], n = nx * ny * nz;
    if ((st = isosurf__volume_data_alloc_like(out, in->dtype, in, allocator, err)) != ISOSURF_OK)
        return st;
    const isosurf_allocator *a = &out->allocator;
    unsigned char *mark = isosurf__calloc(a, n, 1); /* 1 outside, 2 reached from the border */
    size_t *queue = isosurf__alloc(a, n * sizeof *queue);
    if (!mark || !queue) {
        isosurf__free(a, mark);
        isosurf__free(a, queue);
        isosurf_volume_data_free(out);
        return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                             "fill holes: cannot allocate %zu bytes of scratch",
                             n * (1 + sizeof *queue));
    }
    /* Copy the samples; the level compares with the stored value, as the
     * extractors do (level - value_offset) / value_scale. */
    double scale = in->value_scale == 0 ? 1.0 : in->value_scale;
    double raw_level = (level - in->value_offset) / scale;
    int flip = (scale < 0) != (invert != 0); /* "inside" is raw <= raw_level */
    size_t ssz = isosurf_dtype_size(in->dtype);
    char *dst = out->data;
    double fill = flip ? INFINITY : -INFINITY;
    for (size_t z = 0, i = 0; z < nz; z++)
        for (size_t y = 0; y < ny; y++)
            for (size_t x = 0; x < nx; x++, i++) {
                const char *p = (const char *)in->data + (ptrdiff_t)x * in->strides[0] +
                                (ptrdiff_t)y * in->strides[1] + (ptrdiff_t)z * in->strides[2];
                memcpy(dst + i * ssz, p, ssz);
                double f = isosurf_load_sample(in->dtype, p);
                int inside = flip ? f < raw_level : f >= raw_level;
                if (!inside)
                    mark[i] = 1; /* NaN is outside */
                if (f == f)
                    fill = flip ? fmin(fill, f) : fmax(fill, f);
            }
    size_t head = 0, tail = 0;
    for (size_t z = 0, i = 0; z < nz; z++)
        for (size_t y = 0; y < ny; y++)
            for (size_t x = 0; x < nx; x++, i++)
                if (mark[i] == 1 &&
                    (x == 0 || y == 0 || z == 0 || x == nx - 1 || y == ny - 1 || z == nz - 1)) {
                    mark[i] = 2;
                    queue[tail++] = i;
                }
    while (head < tail) {
        size_t i = queue[head++];
        size_t x = i % nx, y = (i / nx) % ny, z = i / (nx * ny);
        size_t nb[6];
        int k = 0;
        if (x > 0)
            nb[k++] = i - 1;
        if (x + 1 < nx)
            nb[k++] = i + 1;
        if (y > 0)
            nb[k++] = i - nx;
        if (y + 1 < ny)
            nb[k++] = i + nx;
        if (z > 0)
            nb[k++] = i - nx * ny;
        if (z + 1 < nz)
            nb[k++] = i + nx * ny;
        for (int j = 0; j < k; j++)
            if (mark[nb[j]] == 1) {
                mark[nb[j]] = 2;
                queue[tail++] = nb[j];
            }
    }
    size_t count = 0;
    for (size_t i = 0; i < n; i++)
        if (mark[i] == 1) {
            isosurf_store_sample(in->dtype, dst + i * ssz, fill);
            count++;
        }
    if (filled)
        *filled = count;
    isosurf__free(a, mark);
    isosurf__free(a, queue);
    return ISOSURF_OK;
}

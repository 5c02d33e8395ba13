/* bench_volume.c - writes the raw volumes bench/run.sh feeds to both
 * `isosurf bench` and vtk_flying_edges (issue 4). Built only by
 * bench/CMakeLists.txt.
 *
 *   bench_volume field NAME N TYPE OUT.raw
 *       the synthetic field NAME on an N^3 grid, as TYPE (f32, u8 or i16),
 *       and prints the level that matches the field's natural level L:
 *         f32: the samples as they are, level L
 *         u8:  q = floor(128 + (f - L) * s), s = 127.99 / max|f - L|: f >= L
 *              exactly when q >= 128, so level 127.5 puts every sample on
 *              the same side as L does in f32 (same signs, same mc topology)
 *         i16: q = floor((f - L) * s), s = 32767 / max|f - L|, level -0.5
 *   bench_volume dense-gyroid N OUT.raw
 *       a gyroid with a 16-sample period (level 0; prints 0): the same
 *       surface per cell at every N, for fitting time against cells
 *   bench_volume convert IN OUT.raw
 *       any volume file isosurf reads, as raw samples of its own type;
 *       prints "NX,NY,NZ TYPE".
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "isosurf.h"

static int fail(const char *what, const isosurf_error *err)
{
    fprintf(stderr, "bench_volume: %s: %s\n", what, err ? err->message : "bad arguments");
    return 1;
}

/* Quantises f32 samples into `out` (u8 or i16) around `level`. */
static void quantise(const float *f, size_t n, double level, isosurf_dtype type, void *out)
{
    double amax = 0;
    for (size_t i = 0; i < n; i++)
        amax = fmax(amax, fabs(f[i] - level));
    if (amax == 0)
        amax = 1;
    for (size_t i = 0; i < n; i++) {
        double x = f[i] - level;
        if (type == ISOSURF_U8)
            ((uint8_t *)out)[i] = (uint8_t)floor(128 + x * (127.99 / amax));
        else
            ((int16_t *)out)[i] = (int16_t)floor(x * (32767 / amax));
    }
}

static int field(const char *name, const char *nstr, const char *tname, const char *out)
{
    isosurf_field_kind kind;
    isosurf_dtype type;
    long n = strtol(nstr, NULL, 10);
    if (!isosurf_field_parse(name, &kind) || !isosurf_dtype_parse(tname, &type) || n < 2 ||
        (type != ISOSURF_F32 && type != ISOSURF_U8 && type != ISOSURF_I16))
        return fail("field NAME N f32|u8|i16 OUT.raw", NULL);
    double level = isosurf_field_get_info(kind)->level;
    isosurf_error err = {0};
    isosurf_volume_data f = {0}, q = {0};
    if (isosurf_field_generate(kind, (size_t)n, 0, &f, NULL, &err) != ISOSURF_OK)
        return fail(name, &err);
    isosurf_volume *v = &f.view;
    if (type != ISOSURF_F32) {
        if (isosurf_volume_data_alloc(&q, type, (size_t)n, (size_t)n, (size_t)n, NULL, &err) !=
            ISOSURF_OK)
            return fail(name, &err);
        quantise(f.data, f.data_size / sizeof(float), level, type, q.data);
        q.view.spacing[0] = q.view.spacing[1] = q.view.spacing[2] = f.view.spacing[0];
        memcpy(q.view.origin, f.view.origin, sizeof q.view.origin);
        v = &q.view;
        level = type == ISOSURF_U8 ? 127.5 : -0.5;
    }
    int rc = isosurf_write_volume(out, v, ISOSURF_VOLUME_FORMAT_RAW, 0, &err) != ISOSURF_OK;
    if (rc)
        fail(out, &err);
    else
        printf("%.17g\n", level);
    isosurf_volume_data_free(&q);
    isosurf_volume_data_free(&f);
    return rc;
}

/* A gyroid with a period of 16 samples whatever n, so that the share of
 * cells the surface crosses (and the output per cell) stays the same as the
 * grid grows: the volume for fitting time against cells. Level 0. */
static int dense_gyroid(const char *nstr, const char *out)
{
    long n = strtol(nstr, NULL, 10);
    if (n < 2)
        return fail("dense-gyroid N OUT.raw", NULL);
    isosurf_error err = {0};
    isosurf_volume_data d = {0};
    if (isosurf_volume_data_alloc(&d, ISOSURF_F32, (size_t)n, (size_t)n, (size_t)n, NULL, &err) !=
        ISOSURF_OK)
        return fail(out, &err);
    float *f = d.data;
    const double w = 2 * 3.14159265358979323846 / 16;
    for (long z = 0; z < n; z++)
        for (long y = 0; y < n; y++)
            for (long x = 0; x < n; x++) {
                double a = w * x + 0.3, b = w * y + 0.7, c = w * z + 1.1;
                f[(z * n + y) * n + x] =
                    (float)(sin(a) * cos(b) + sin(b) * cos(c) + sin(c) * cos(a));
            }
    int rc = isosurf_write_volume(out, &d.view, ISOSURF_VOLUME_FORMAT_RAW, 0, &err) != ISOSURF_OK;
    if (rc)
        fail(out, &err);
    else
        printf("0\n");
    isosurf_volume_data_free(&d);
    return rc;
}

static int convert(const char *in, const char *out)
{
    isosurf_error err = {0};
    isosurf_volume_data d = {0};
    if (isosurf_read_volume(in, NULL, &d, &err) != ISOSURF_OK)
        return fail(in, &err);
    int rc = isosurf_write_volume(out, &d.view, ISOSURF_VOLUME_FORMAT_RAW, 0, &err) != ISOSURF_OK;
    if (rc)
        fail(out, &err);
    else
        printf("%zu,%zu,%zu %s\n", d.view.dims[0], d.view.dims[1], d.view.dims[2],
               isosurf_dtype_name(d.view.dtype));
    isosurf_volume_data_free(&d);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc == 6 && strcmp(argv[1], "field") == 0)
        return field(argv[2], argv[3], argv[4], argv[5]);
    if (argc == 4 && strcmp(argv[1], "convert") == 0)
        return convert(argv[2], argv[3]);
    if (argc == 4 && strcmp(argv[1], "dense-gyroid") == 0)
        return dense_gyroid(argv[2], argv[3]);
    fprintf(stderr, "usage: bench_volume field NAME N f32|u8|i16 OUT.raw\n"
                    "       bench_volume dense-gyroid N OUT.raw\n"
                    "       bench_volume convert IN OUT.raw\n");
    return 2;
}

/*
 * test_mc33_plans.c - mc33 keeps pass 1's plans of its slow cells for pass 2
 * (slow_cache in src/extract/mc.c) while they fit. The mesh must be the one
 * it gives when pass 2 works every slow cell out again (forced through
 * extract_call.fresh_plans): same bytes, normals included, at 1 and 3
 * threads, on fields whose slow cells have interior vertices (the records'
 * doubles) and tunnels, from a few per layer (every layer kept) to noise in
 * every cell (the layers' records do not fit and are worked out again),
 * with layers of both kinds in one volume.
 */
#include "methods.h"
#include "test_util.h"

#include <isosurf.h>

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static uint64_t rng_state = 0x853c49e6748fea9bull;

static double uniform(void)
{
    rng_state = rng_state * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(rng_state >> 11) / 9007199254740992.0;
}

static isosurf_status extract(const isosurf_volume *v, unsigned flags, int threads, int fresh,
                              isosurf_mesh *m, isosurf_error *err)
{
    extract_call call = {.fresh_plans = fresh};
    call.options.threads = threads;
    call.options.flags = flags;
    call.options.method = ISOSURF_METHOD_MC33;
    return isosurf__extract_mc33(v, 0.0, &call, m, err);
}

static int mesh_equal(const isosurf_mesh *a, const isosurf_mesh *b)
{
    if (a->vertex_count != b->vertex_count || a->triangle_count != b->triangle_count)
        return 0;
    size_t v = 3 * a->vertex_count * sizeof(float), t = 3 * a->triangle_count * sizeof(uint32_t);
    return !memcmp(a->positions, b->positions, v) &&
           (!a->normals || !memcmp(a->normals, b->normals, v)) &&
           !memcmp(a->indices, b->indices, t);
}

/* mc's vertex count: one a crossed edge. mc33 has these and its interior ones. */
static size_t edge_vertices(const isosurf_volume *v)
{
    isosurf_extract_options o = {.method = ISOSURF_METHOD_MC, .threads = 1,
                                 .flags = ISOSURF_EXTRACT_NO_NORMALS};
    isosurf_mesh m;
    isosurf_error err;
    CHECK_OK(isosurf_extract(v, 0.0, &o, &m, &err), &err);
    size_t n = m.vertex_count;
    isosurf_mesh_free(&m);
    return n;
}

static void check_field(const char *what, const float *data, const size_t n[3])
{
    isosurf_volume v;
    isosurf_volume_init(&v, data, ISOSURF_F32, n[0], n[1], n[2]);
    v.spacing[2] = 1.5;
    isosurf_error err;
    size_t interior = 0;
    for (int threads = 1; threads <= 3; threads += 2)
        for (int inv = 0; inv < 2; inv++) {
            unsigned flags = inv ? ISOSURF_EXTRACT_INVERT : 0;
            isosurf_mesh kept = {0}, fresh = {0};
            CHECK_OK(extract(&v, flags, threads, 0, &kept, &err), &err);
            CHECK_OK(extract(&v, flags, threads, 1, &fresh, &err), &err);
            CHECK_MSG(mesh_equal(&kept, &fresh),
                      "%s, %d threads%s: kept plans give %zu/%zu, fresh ones %zu/%zu", what,
                      threads, inv ? ", inverted" : "", kept.vertex_count, kept.triangle_count,
                      fresh.vertex_count, fresh.triangle_count);
            if (threads == 1 && !inv)
                interior = kept.vertex_count - edge_vertices(&v);
            isosurf_mesh_free(&kept);
            isosurf_mesh_free(&fresh);
        }
    CHECK_MSG(interior > 0, "%s: no interior vertex, so the records' doubles go untested", what);
}

int main(void)
{
    const size_t n[3] = {48, 40, 36};
    size_t count = n[0] * n[1] * n[2];
    float *f = malloc(count * sizeof *f);

    /* A smooth field with small blocks of noise here and there: a few slow
     * cells a layer, with tunnels and interior vertices, all kept. */
    for (size_t k = 0, q = 0; k < n[2]; k++)
        for (size_t j = 0; j < n[1]; j++)
            for (size_t i = 0; i < n[0]; i++, q++) {
                double s = sin(0.35 * (double)i) * cos(0.3 * (double)j) + 0.4 * sin(0.25 * (double)k);
                int block = (i / 4 + 3 * (j / 4) + 5 * (k / 4)) % 7 == 0;
                f[q] = (float)(block ? uniform() - 0.5 : s);
            }
    check_field("sparse noise", f, n);

    /* Noise in every cell: no layer's records fit. */
    for (size_t q = 0; q < count; q++)
        f[q] = (float)(uniform() - 0.5);
    check_field("dense noise", f, n);

    /* Noise growing with z: kept below, worked out again above. */
    for (size_t k = 0, q = 0; k < n[2]; k++)
        for (size_t j = 0; j < n[1]; j++)
            for (size_t i = 0; i < n[0]; i++, q++) {
                double s = sin(0.4 * (double)i) * cos(0.5 * (double)j) + 0.3 * cos(0.3 * (double)k);
                f[q] = (float)(s + (uniform() - 0.5) * (double)(k * k) / 300.0);
            }
    check_field("graded noise", f, n);

    free(f);
    return test_finish("test_mc33_plans");
}

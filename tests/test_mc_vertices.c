/*
 * test_mc_vertices.c - every vertex and normal of mc and mc33 against a
 * reference computed here, edge by edge, from the samples: the crossing
 * t = (level - a) / (b - a) (kept ISOSURF_EDGE_MARGIN off the samples, the
 * midpoint for NaN), the position origin + (index + t) * spacing, and the
 * normal as the gradients at both ends (central differences, one-sided at
 * the border) interpolated at t, normalised, pointing outward.
 *
 * The library computes vertices in batches with vector loops
 * (mc_vertex_batch.c); the reference is one scalar chain per edge in the
 * same operations, so the comparison is exact: it fails if a batch mixes up
 * its edges (an index, a row, a slot), drops one at a batch boundary, or if
 * the arithmetic changes. Fields: random samples of every type (so batches
 * span many rows and flat gradients occur), non-unit spacing and origin,
 * inside above and below the level, strided views, and stripes whose
 * gradients all vanish (the fallback normal, also with ties inverted).
 */
#include "sample.h"
#include "test_util.h"

#include <isosurf.h>

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct ref_vertex {
    float p[3], n[3];
} ref_vertex;

static int cmp_pos(const void *x, const void *y)
{
    const float *a = x, *b = y;
    for (int q = 0; q < 3; q++)
        if (a[q] != b[q])
            return a[q] < b[q] ? -1 : 1;
    return 0;
}

static double sample(const isosurf_volume *v, size_t i, size_t j, size_t k)
{
    return isosurf_volume_sample(v, i, j, k);
}

/* Central difference along axis a at (i, j, k), raw units per world unit. */
static double diff(const isosurf_volume *v, const size_t at[3], int a)
{
    size_t lo[3] = {at[0], at[1], at[2]}, hi[3] = {at[0], at[1], at[2]};
    double h = v->spacing[a], scale = 1.0 / h;
    if (v->dims[a] < 2)
        return 0.0;
    if (at[a] > 0 && at[a] + 1 < v->dims[a]) {
        lo[a]--, hi[a]++;
        scale = 0.5 * (1.0 / h);
    } else if (at[a] == 0) {
        hi[a]++;
    } else {
        lo[a]--;
    }
    return (sample(v, hi[0], hi[1], hi[2]) - sample(v, lo[0], lo[1], lo[2])) * scale;
}

/* The reference vertices of every crossed grid edge, sorted by position. */
static ref_vertex *reference(const isosurf_volume *v, double level, int low, size_t *count)
{
    size_t cap = 3 * v->dims[0] * v->dims[1] * v->dims[2], n = 0;
    ref_vertex *r = malloc(cap * sizeof *r);
    const double margin = ISOSURF_EDGE_MARGIN;
    for (size_t k = 0; k < v->dims[2]; k++)
        for (size_t j = 0; j < v->dims[1]; j++)
            for (size_t i = 0; i < v->dims[0]; i++)
                for (int axis = 0; axis < 3; axis++) {
                    size_t p0[3] = {i, j, k}, p1[3] = {i, j, k};
                    p1[axis]++;
                    if (p1[axis] >= v->dims[axis])
                        continue;
                    double a = sample(v, i, j, k), b = sample(v, p1[0], p1[1], p1[2]);
                    /* inverted: inside is f < level, so ties stay outside */
                    int in_a = low ? a < level : a >= level;
                    int in_b = low ? b < level : b >= level;
                    if (in_a == in_b)
                        continue;
                    double t = (level - a) / (b - a);
                    if (!(t >= margin))
                        t = t == t ? margin : 0.5;
                    if (t > 1.0 - margin)
                        t = 1.0 - margin;
                    ref_vertex *out = &r[n++];
                    for (int q = 0; q < 3; q++)
                        out->p[q] = (float)(v->origin[q] +
                                            ((double)p0[q] + (q == axis ? t : 0.0)) * v->spacing[q]);
                    double g[3], len2 = 0;
                    for (int q = 0; q < 3; q++) {
                        double g0 = diff(v, p0, q), g1 = diff(v, p1, q);
                        g[q] = (low ? 1.0 : -1.0) * (g0 + t * (g1 - g0));
                        len2 += g[q] * g[q];
                    }
                    if (len2 > 0 && isfinite(len2)) {
                        double inv = 1.0 / sqrt(len2);
                        for (int q = 0; q < 3; q++)
                            out->n[q] = (float)(g[q] * inv);
                    } else { /* along the edge, from its inside end outward */
                        for (int q = 0; q < 3; q++)
                            out->n[q] = q == axis ? (in_a ? 1.0f : -1.0f) : 0.0f;
                    }
                }
    qsort(r, n, sizeof *r, cmp_pos);
    *count = n;
    return r;
}

/* Extracts with `method` and compares every vertex with the reference. */
static void check_volume(const char *what, const isosurf_volume *v, double level, int invert,
                         isosurf_method method)
{
    size_t nref;
    ref_vertex *ref = reference(v, level, invert, &nref);
    isosurf_extract_options o = {0};
    o.method = method;
    o.flags = invert ? ISOSURF_EXTRACT_INVERT : 0;
    o.threads = 2;
    isosurf_mesh m;
    isosurf_error err;
    CHECK_OK(isosurf_extract(v, level, &o, &m, &err), &err);
    /* mc33 adds vertices inside some cells; mc has exactly the edges' */
    CHECK_MSG(method == ISOSURF_METHOD_MC33 ? m.vertex_count >= nref : m.vertex_count == nref,
              "%s: %zu vertices, %zu crossed edges", what, m.vertex_count, nref);
    size_t matched = 0, wrong_normal = 0;
    for (size_t q = 0; q < m.vertex_count; q++) {
        const ref_vertex *r = bsearch(m.positions + 3 * q, ref, nref, sizeof *ref, cmp_pos);
        if (!r)
            continue; /* an mc33 interior vertex (counted below) */
        matched++;
        wrong_normal += memcmp(r->n, m.normals + 3 * q, sizeof r->n) != 0;
    }
    CHECK_MSG(matched == nref, "%s: %zu of %zu edge vertices where expected", what, matched, nref);
    CHECK_MSG(wrong_normal == 0, "%s: %zu normals differ from the reference", what, wrong_normal);
    isosurf_mesh_free(&m);
    free(ref);
}

/* A random field of `dtype` (n0 x n1 x n2), its samples spread over the
 * type's range around `mid`, with flat patches (zero gradients) and samples
 * exactly at the level. */
static void *random_field(isosurf_dtype dtype, const size_t n[3], unsigned seed, double mid,
                          double spread)
{
    size_t count = n[0] * n[1] * n[2], size = isosurf_dtype_size(dtype);
    char *data = malloc(count * size);
    srand(seed);
    for (size_t s = 0; s < count; s++) {
        double x = mid + spread * ((double)rand() / RAND_MAX - 0.5);
        if (s % 97 < 9)
            x = mid; /* flat patch at the level */
        isosurf_store_sample(dtype, data + s * size, x);
    }
    return data;
}

int main(void)
{
    static const struct {
        isosurf_dtype dtype;
        double mid, spread;
    } types[] = {
        {ISOSURF_U8, 128, 250},        {ISOSURF_I8, 0, 250},
        {ISOSURF_U16, 30000, 60000},   {ISOSURF_I16, 0, 60000},
        {ISOSURF_U32, 2e9, 4e9},       {ISOSURF_I32, 0, 4e9},
        {ISOSURF_F32, 0.25, 2.0},      {ISOSURF_F64, -3.0, 10.0},
    };
    const size_t n[3] = {71, 37, 23}; /* rows longer than a batch, odd sizes */
    char what[96];
    for (size_t t = 0; t < sizeof types / sizeof types[0]; t++) {
        void *data = random_field(types[t].dtype, n, 11u + (unsigned)t, types[t].mid,
                                  types[t].spread);
        isosurf_volume v;
        isosurf_volume_init(&v, data, types[t].dtype, n[0], n[1], n[2]);
        v.spacing[0] = 0.5, v.spacing[1] = 1.25, v.spacing[2] = 2.0;
        v.origin[0] = -3.0, v.origin[1] = 7.5, v.origin[2] = 0.125;
        for (int invert = 0; invert < 2; invert++)
            for (int method = 0; method < 2; method++) {
                isosurf_method mth = method ? ISOSURF_METHOD_MC33 : ISOSURF_METHOD_MC;
                snprintf(what, sizeof what, "%s %s%s", isosurf_dtype_name(types[t].dtype),
                         method ? "mc33" : "mc", invert ? " inverted" : "");
                check_volume(what, &v, types[t].mid, invert, mth);
            }
        /* A strided view: every other sample along x, z reversed. */
        isosurf_volume s = v;
        size_t size = isosurf_dtype_size(types[t].dtype);
        s.dims[0] = (n[0] + 1) / 2;
        s.strides[0] = (ptrdiff_t)(2 * size);
        s.strides[1] = (ptrdiff_t)(n[0] * size);
        s.strides[2] = -(ptrdiff_t)(n[0] * n[1] * size);
        s.data = (const char *)data + (n[2] - 1) * n[0] * n[1] * size;
        snprintf(what, sizeof what, "%s mc strided", isosurf_dtype_name(types[t].dtype));
        check_volume(what, &s, types[t].mid, 0, ISOSURF_METHOD_MC);
        free(data);
    }
    /* Samples alternating 0, 1 along x: every gradient is zero, so each
     * normal is the fallback along its edge, outward; with the inversion the
     * samples at the level (1) are outside, so it points towards them. */
    uint8_t stripes[8 * 4 * 4];
    for (size_t s = 0; s < sizeof stripes; s++)
        stripes[s] = (uint8_t)(s % 2);
    isosurf_volume z;
    isosurf_volume_init(&z, stripes, ISOSURF_U8, 8, 4, 4);
    check_volume("u8 stripes", &z, 1.0, 0, ISOSURF_METHOD_MC);
    check_volume("u8 stripes inverted", &z, 1.0, 1, ISOSURF_METHOD_MC);
    return test_finish("test_mc_vertices");
}

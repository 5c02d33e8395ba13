/*
 * fuzz_extract.c - every extraction method on tiny volumes made from the
 * fuzzer's bytes, with the invariants each method promises (isosurf.h):
 *   every method: finite coordinates (and unit, finite normals), indices in
 *     range, no degenerate triangle (repeated index or zero area), the same
 *     vertex and triangle counts whether or not normals are asked for;
 *   mc, mc33, mt: when the level set cannot reach the grid border (the
 *     volume is padded with a layer of outside samples), a closed, manifold,
 *     consistently oriented mesh;
 *   sn, dc, mdc (dual methods, which join pieces at ambiguous faces): with
 *     the same padding, no boundary edge and consistent orientation;
 *   dc, mdc: their documented exception, zero-area triangles where samples
 *     sit exactly at the level (integer data), is not counted against them.
 * Methods are found by walking ids from 1 until isosurf_method_name returns
 * NULL, so a new method is fuzzed as soon as it is in the table.
 *
 * Input: 8 bytes of parameters, then samples (native byte order, repeated
 * cyclically if short; all zero if none).
 *   b0..b2  interior dims, 1 + b % 7 each
 *   b3      sample type (b % 8)
 *   b4      flags: 1 no normals, 2 invert, 4 no padding, 8 float padding is
 *           +-inf instead of NaN, 16 flipped x stride, 32 negative value scale
 *   b5      level: 0..3 a sample's value (b6 picks it) plus 0, +0.5, -0.5 or
 *           +1e-7 of it; else b6 - 128 as is
 *   b7      spacing: 1, 0.5, 2.5 or (0.7, 1.3, 0.2)
 */
#include "fuzz_util.h"
#include "sample.h"

#include <float.h>
#include <math.h>

#define MAX_INTERIOR 7

/* The raw value a padding sample needs to be outside: the type's lowest
 * value when inside is raw above the level, its highest when below, NaN for
 * floats unless asked for an infinity. Returns 0 when no sample of the type
 * can be outside (the whole grid is then inside or the mesh empty anyway). */
static int outside_value(isosurf_dtype t, int inside_low, double raw_level, int inf_pad,
                         double *out)
{
    static const double lo[] = {0, -128, 0, -32768, 0, -2147483648.0, -INFINITY, -INFINITY};
    static const double hi[] = {255,          127,          65535,    32767,
                                4294967295.0, 2147483647.0, INFINITY, INFINITY};
    if ((t == ISOSURF_F32 || t == ISOSURF_F64) && !inf_pad) {
        *out = NAN;
        return 1;
    }
    *out = inside_low ? hi[t] : lo[t];
    return inside_low ? raw_level < *out : raw_level > *out;
}

static void check_mesh(const char *name, const isosurf_mesh *m, int closed_expected)
{
    int dual = !strcmp(name, "sn") || !strcmp(name, "dc") || !strcmp(name, "mdc");
    int zero_area_allowed = !strcmp(name, "dc") || !strcmp(name, "mdc");
    for (size_t i = 0; i < 3 * m->vertex_count; i++)
        FUZZ_ASSERT(isfinite(m->positions[i]), "%s: coordinate %zu is %g", name, i,
                    (double)m->positions[i]);
    if (m->normals)
        for (size_t v = 0; v < m->vertex_count; v++) {
            const float *n = m->normals + 3 * v;
            double len = sqrt((double)n[0] * n[0] + (double)n[1] * n[1] + (double)n[2] * n[2]);
            FUZZ_ASSERT(fabs(len - 1.0) < 1e-3, "%s: normal %zu has length %g", name, v, len);
        }
    for (size_t i = 0; i < 3 * m->triangle_count; i++)
        FUZZ_ASSERT(m->indices[i] < m->vertex_count, "%s: index %u of %zu vertices", name,
                    (unsigned)m->indices[i], m->vertex_count);
    isosurf_mesh_report r;
    isosurf_error err;
    FUZZ_ASSERT(isosurf_mesh_check(m, &r, NULL, &err) == ISOSURF_OK, "%s: %s", name, err.message);
    for (size_t t = 0; t < m->triangle_count; t++) {
        const uint32_t *q = m->indices + 3 * t;
        FUZZ_ASSERT(q[0] != q[1] && q[1] != q[2] && q[0] != q[2],
                    "%s: triangle %zu repeats a vertex", name, t);
    }
    FUZZ_ASSERT(zero_area_allowed || r.degenerate_triangles == 0, "%s: %zu degenerate triangles",
                name, r.degenerate_triangles);
    if (!closed_expected)
        return;
    FUZZ_ASSERT(r.boundary_edges == 0, "%s: %zu boundary edges in a padded volume", name,
                r.boundary_edges);
    FUZZ_ASSERT(r.oriented, "%s: not consistently oriented", name);
    if (dual)
        return;
    FUZZ_ASSERT(r.closed && r.nonmanifold_edges == 0 && r.nonmanifold_vertices == 0,
                "%s: closed %d, %zu non-manifold edges, %zu non-manifold vertices", name, r.closed,
                r.nonmanifold_edges, r.nonmanifold_vertices);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 8)
        return 0;
    size_t in[3];
    for (int a = 0; a < 3; a++)
        in[a] = 1 + data[a] % MAX_INTERIOR;
    isosurf_dtype t = (isosurf_dtype)(data[3] % ISOSURF_DTYPE_COUNT);
    unsigned flags = data[4];
    int pad = !(flags & 4);
    const uint8_t *src = data + 8;
    size_t src_n = size - 8, ts = isosurf_dtype_size(t);

    size_t dims[3], count = 1;
    for (int a = 0; a < 3; a++) {
        dims[a] = in[a] + (pad ? 2 : 0);
        count *= dims[a];
    }
    unsigned char *buf = calloc(count, ts);
    if (!buf)
        abort();

    /* The interior samples, x fastest, from the input bytes. */
    size_t interior = in[0] * in[1] * in[2];
    unsigned char *samples = calloc(interior, ts);
    if (!samples)
        abort();
    for (size_t b = 0; src_n && b < interior * ts; b++)
        samples[b] = src[b % src_n];

    isosurf_volume v;
    isosurf_volume_init(&v, buf, t, dims[0], dims[1], dims[2]);
    v.value_scale = flags & 32 ? -2.0 : 1.0;
    v.value_offset = flags & 32 ? 3.0 : 0.0;
    static const double spacings[4][3] = {
        {1, 1, 1}, {0.5, 0.5, 0.5}, {2.5, 2.5, 2.5}, {0.7, 1.3, 0.2}};
    memcpy(v.spacing, spacings[data[7] % 4], sizeof v.spacing);

    /* The level, in physical units. */
    double level;
    if (data[5] % 8 < 4) {
        size_t pick = data[6] % interior;
        isosurf_volume tmp;
        isosurf_volume_init(&tmp, samples, t, in[0], in[1], in[2]);
        tmp.value_scale = v.value_scale;
        tmp.value_offset = v.value_offset;
        double s =
            isosurf_volume_sample(&tmp, pick % in[0], pick / in[0] % in[1], pick / (in[0] * in[1]));
        static const double nudge[4] = {0, 0.5, -0.5, 1e-7};
        level = isnan(s) ? 0.0 : s + nudge[data[5] % 4];
    } else {
        level = (double)data[6] - 128.0;
    }
    int invert = (flags & 2) != 0;
    int inside_low = (v.value_scale < 0) != invert;
    double raw_level = (level - v.value_offset) / v.value_scale;

    double outside = 0;
    int closed_expected =
        pad && !isnan(level) && outside_value(t, inside_low, raw_level, flags & 8, &outside);
    for (size_t k = 0; k < dims[2]; k++)
        for (size_t j = 0; j < dims[1]; j++)
            for (size_t i = 0; i < dims[0]; i++) {
                unsigned char *p = buf + ts * (i + dims[0] * (j + dims[1] * k));
                int border = pad && (i == 0 || j == 0 || k == 0 || i + 1 == dims[0] ||
                                     j + 1 == dims[1] || k + 1 == dims[2]);
                if (border)
                    isosurf_store_sample(t, p, closed_expected ? outside : 0.0);
                else if (pad)
                    memcpy(p, samples + ts * ((i - 1) + in[0] * ((j - 1) + in[1] * (k - 1))), ts);
                else
                    memcpy(p, samples + ts * (i + in[0] * (j + in[1] * k)), ts);
            }
    if (flags & 16) { /* the same samples through a view flipped along x */
        v.data = buf + ts * (dims[0] - 1);
        v.strides[0] = -(ptrdiff_t)ts;
        v.strides[1] = (ptrdiff_t)(ts * dims[0]);
        v.strides[2] = (ptrdiff_t)(ts * dims[0] * dims[1]);
    }

    for (int id = 1; isosurf_method_name((isosurf_method)id); id++) {
        const char *name = isosurf_method_name((isosurf_method)id);
        isosurf_method parsed;
        FUZZ_ASSERT(isosurf_method_parse(name, &parsed) && parsed == (isosurf_method)id,
                    "method %d (%s) does not parse back", id, name);
        isosurf_extract_options o = {.method = (isosurf_method)id,
                                     .threads = 1,
                                     .flags = (invert ? ISOSURF_EXTRACT_INVERT : 0) |
                                              (flags & 1 ? ISOSURF_EXTRACT_NO_NORMALS : 0),
                                     .sn.relax_iterations = data[7] >> 6};
        isosurf_mesh m;
        isosurf_error err;
        isosurf_status st = isosurf_extract(&v, level, &o, &m, &err);
        FUZZ_ASSERT(st == ISOSURF_OK, "%s: %s", name, err.message);
        FUZZ_ASSERT((flags & 1) ? m.normals == NULL : m.normals != NULL || m.vertex_count == 0,
                    "%s: normals %p with flags %u", name, (void *)m.normals, flags);
        check_mesh(name, &m, closed_expected);

        /* Normals never change the geometry. */
        isosurf_mesh other;
        o.flags ^= ISOSURF_EXTRACT_NO_NORMALS;
        FUZZ_ASSERT(isosurf_extract(&v, level, &o, &other, &err) == ISOSURF_OK, "%s: %s", name,
                    err.message);
        FUZZ_ASSERT(other.vertex_count == m.vertex_count &&
                        other.triangle_count == m.triangle_count &&
                        !memcmp(other.positions, m.positions, 3 * sizeof(float) * m.vertex_count) &&
                        !memcmp(other.indices, m.indices, 3 * sizeof(uint32_t) * m.triangle_count),
                    "%s: the mesh differs with and without normals", name);
        isosurf_mesh_free(&other);
        isosurf_mesh_free(&m);
    }
    free(samples);
    free(buf);
    return 0;
}

/*
 * test_extract_parts.c - isosurf_extract_part (issue 25): a grid split
 * into parts of z-layers, each part extracted from a copy of only the
 * planes isosurf_part_planes names, concatenated in order, is byte for byte
 * the mesh isosurf_extract makes of the whole grid: positions, normals and
 * indices, for mc33, mc, mt, sn, dc and mdc, with and without normals, for one and two
 * threads, and for splits into 1..7 parts, uneven and random splits with
 * empty parts, and more parts than layers. The volumes: the gyroid, seeded
 * noise, random {0, 1, 2} grids (mc33's ambiguous faces and ties
 * everywhere), random floats (tunnels and interior vertices in most cells,
 * cut by every part border), an integer type, a scaled and inverted grid,
 * non-unit spacing and origin, and a view with a negative z stride; and
 * some of them again with ISOSURF_INTERP_CUBIC (issue 31).
 */
#include "extract_util.h"

#include <stdint.h>

/* A contiguous copy of planes [p0, p1) of `v`, or of its own view with
 * strides (copy = 0): only those planes exist for the part. */
typedef struct part_view {
    isosurf_volume view;
    void *buf;
} part_view;

static part_view view_of_planes(const isosurf_volume *v, size_t p0, size_t p1, int copy)
{
    part_view p;
    memset(&p, 0, sizeof p);
    p.view = *v;
    p.view.dims[2] = p1 - p0;
    size_t size = isosurf_dtype_size(v->dtype), plane = v->dims[0] * v->dims[1] * size;
    ptrdiff_t sz = v->strides[2] ? v->strides[2] : (ptrdiff_t)plane;
    if (!copy) {
        p.view.data = (const char *)v->data + (ptrdiff_t)p0 * sz;
        return p;
    }
    /* malloc(0) may be NULL: keep a byte so the view stays valid */
    p.buf = malloc((p1 - p0) * plane + 1);
    if (!p.buf) {
        fprintf(stderr, "out of memory\n");
        exit(2);
    }
    for (size_t k = p0; k < p1; k++)
        memcpy((char *)p.buf + (k - p0) * plane, (const char *)v->data + (ptrdiff_t)k * sz, plane);
    p.view.data = p.buf;
    p.view.strides[0] = p.view.strides[1] = p.view.strides[2] = 0;
    return p;
}

/* Extracts the parts of the split `bounds` (parts + 1 layer numbers) and
 * concatenates them into `out`. Returns 0 on failure (reported). */
static int extract_split(const isosurf_volume *v, double level, const isosurf_extract_options *o,
                         const size_t *bounds, size_t parts, int copy, isosurf_mesh *out)
{
    size_t cap_v = 0, cap_t = 0, nv = 0, nt = 0;
    isosurf_mesh *m = calloc(parts, sizeof *m);
    int ok = m != NULL;
    for (size_t p = 0; ok && p < parts; p++) {
        isosurf_part part = {v->dims[2], 0, bounds[p], bounds[p + 1], nv};
        size_t p0, p1;
        isosurf_error err = {0};
        CHECK_OK(isosurf_part_planes(o->method, &part, &p0, &p1, &err), &err);
        part.view_z = p0;
        part_view pv = view_of_planes(v, p0, p1, copy);
        isosurf_status st = isosurf_extract_part(&pv.view, level, o, &part, &m[p], &err);
        CHECK_MSG(st == ISOSURF_OK, "part %zu [%zu, %zu): %s", p, part.z0, part.z1, err.message);
        isosurf_extract_estimate e;
        part.vertex_offset = 0;
        CHECK_OK(isosurf_extract_part_estimate(&pv.view, level, o, &part, &e, &err), &err);
        CHECK(e.vertices == m[p].vertex_count && e.triangles == m[p].triangle_count);
        free(pv.buf);
        ok = st == ISOSURF_OK;
        nv += m[p].vertex_count;
        nt += m[p].triangle_count;
    }
    (void)cap_v, (void)cap_t;
    isosurf_error err = {0};
    int normals = !(o->flags & ISOSURF_EXTRACT_NO_NORMALS);
    if (ok && isosurf_mesh_alloc(out, nv, nt, normals, NULL, &err) != ISOSURF_OK)
        ok = 0;
    size_t at_v = 0, at_t = 0;
    for (size_t p = 0; ok && p < parts; p++) {
        memcpy(out->positions + 3 * at_v, m[p].positions, 12 * m[p].vertex_count);
        if (normals)
            memcpy(out->normals + 3 * at_v, m[p].normals, 12 * m[p].vertex_count);
        memcpy(out->indices + 3 * at_t, m[p].indices, 12 * m[p].triangle_count);
        CHECK((m[p].normals != NULL) == normals);
        at_v += m[p].vertex_count;
        at_t += m[p].triangle_count;
    }
    for (size_t p = 0; m && p < parts; p++)
        isosurf_mesh_free(&m[p]);
    free(m);
    return ok;
}

/* bounds of `parts` parts over `layers`: even (r * L / N), or random with
 * empty parts when seed is not 0. */
static void split(size_t layers, size_t parts, uint64_t seed, size_t *bounds)
{
    bounds[0] = 0;
    bounds[parts] = layers;
    for (size_t p = 1; p < parts; p++)
        bounds[p] = layers * p / parts;
    if (!seed)
        return;
    uint64_t s = seed;
    for (size_t p = 1; p < parts; p++)
        bounds[p] = rng_next(&s) % (layers + 1);
    /* sorted, with repeats: empty parts */
    for (size_t a = 1; a < parts; a++)
        for (size_t b = a + 1; b < parts; b++)
            if (bounds[b] < bounds[a]) {
                size_t t = bounds[a];
                bounds[a] = bounds[b];
                bounds[b] = t;
            }
}

static int compared = 0;
/* Two threads for a few volumes only (the split is what is tested). */
static int max_threads = 2;
/* The edge placement of every check (main runs some with cubic too). */
static isosurf_interp interp = ISOSURF_INTERP_LINEAR;

static void check_volume(const char *what, const isosurf_volume *v, double level, unsigned flags,
                         int copy)
{
    static const isosurf_method methods[] = {ISOSURF_METHOD_MC33, ISOSURF_METHOD_MC,
                                             ISOSURF_METHOD_MT,   ISOSURF_METHOD_SN,
                                             ISOSURF_METHOD_DC,   ISOSURF_METHOD_MDC};
    size_t layers = v->dims[2] - 1;
    for (int mi = 0; mi < 6; mi++)
        for (int normals = 0; normals < 2; normals++)
            for (int threads = 1; threads <= max_threads; threads++) {
                isosurf_extract_options o = {0};
                o.method = methods[mi];
                o.threads = threads;
                o.interp = interp;
                o.flags = flags | (normals ? 0 : ISOSURF_EXTRACT_NO_NORMALS);
                isosurf_mesh whole;
                isosurf_error err = {0};
                CHECK_OK(isosurf_extract(v, level, &o, &whole, &err), &err);
                size_t bounds[64];
                /* 1..7 even parts, random splits with empty parts, and more
                 * parts than layers (most of them empty) */
                for (size_t trial = 0; trial < 12; trial++) {
                    size_t parts = trial < 7 ? trial + 1 : trial < 11 ? 2 + trial % 6 : 0;
                    uint64_t seed = trial < 7 ? 0 : 1000 * trial + (uint64_t)mi;
                    if (trial == 11) {
                        parts = layers + 3 < 60 ? layers + 3 : 60;
                        seed = 0;
                    }
                    split(layers, parts, seed, bounds);
                    isosurf_mesh joined = {0};
                    int ok = extract_split(v, level, &o, bounds, parts, copy, &joined);
                    int same = ok && meshes_identical(&whole, &joined);
                    CHECK_MSG(same,
                              "%s %s%s normals %d threads %d: %zu parts (split %zu): %zu/%zu "
                              "vertices %zu/%zu triangles",
                              what, isosurf_method_name(o.method), interp ? " cubic" : "",
                              normals, threads, parts, trial,
                              joined.vertex_count, whole.vertex_count, joined.triangle_count,
                              whole.triangle_count);
                    compared++;
                    isosurf_mesh_free(&joined);
                }
                isosurf_mesh_free(&whole);
            }
}

/* Random floats in [-1, 1]: nearly every cell is crossed, with ambiguous
 * faces, tunnels and interior vertices on every part border. */
static isosurf_volume_data make_random_floats(size_t nx, size_t ny, size_t nz, uint64_t seed)
{
    isosurf_volume_data d;
    isosurf_error err;
    if (isosurf_volume_data_alloc(&d, ISOSURF_F32, nx, ny, nz, NULL, &err))
        exit(2);
    float *f = d.data;
    uint64_t s = seed;
    for (size_t i = 0; i < nx * ny * nz; i++)
        f[i] = (float)((double)(rng_next(&s) % 2001) / 1000.0 - 1.0);
    return d;
}

static void check_contract(void)
{
    isosurf_volume_data d = make_field(ISOSURF_FIELD_SPHERE, 16, 0);
    isosurf_error err = {0};
    isosurf_mesh m;
    isosurf_part part = {16, 0, 2, 5, 0};
    isosurf_extract_options o = {0};
    size_t p0, p1;
    CHECK_OK(isosurf_part_planes(ISOSURF_METHOD_DEFAULT, &part, &p0, &p1, &err), &err);
    CHECK(p0 == 0 && p1 == 8); /* two planes below, three above (cubic, issue 31) */
    part.z0 = 0;
    part.z1 = 15;
    CHECK_OK(isosurf_part_planes(ISOSURF_METHOD_MT, &part, &p0, &p1, &err), &err);
    CHECK(p0 == 0 && p1 == 16);
    part.z1 = 16; /* past the 15 layers */
    CHECK(isosurf_part_planes(ISOSURF_METHOD_MC, &part, &p0, &p1, &err) ==
          ISOSURF_ERR_INVALID_ARGUMENT);
    part.z1 = 4;
    CHECK(isosurf_part_planes((isosurf_method)99, &part, &p0, &p1, &err) ==
          ISOSURF_ERR_UNSUPPORTED);
    /* the dual methods: three planes on each side (dc's kink-aware
     * gradients at the corners of the layer before the part) */
    part.z0 = 5;
    part.z1 = 9;
    CHECK_OK(isosurf_part_planes(ISOSURF_METHOD_DC, &part, &p0, &p1, &err), &err);
    CHECK(p0 == 2 && p1 == 12);
    part.z0 = 0;
    part.z1 = 4;
    /* a view that lacks the planes the part needs */
    isosurf_volume v = d.view;
    v.dims[2] = 4; /* planes 0..3, the part needs 0..5 */
    CHECK(isosurf_extract_part(&v, 0.5, &o, &part, &m, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(m.vertex_count == 0 && m.positions == NULL);
    v.dims[2] = 16;
    part.view_z = 1; /* 1 + 16 planes: more than the grid has */
    CHECK(isosurf_extract_part(&v, 0.5, &o, &part, &m, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    part.view_z = 0;
    o.flags = ISOSURF_EXTRACT_CAP;
    CHECK(isosurf_extract_part(&v, 0.5, &o, &part, &m, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    o.flags = 0;
    o.method = ISOSURF_METHOD_DC;
    o.dc.adaptive_tolerance = 1e-3;
    CHECK(isosurf_extract_part(&v, 0.5, &o, &part, &m, &err) == ISOSURF_ERR_UNSUPPORTED);
    o.dc.adaptive_tolerance = 0;
    o.method = ISOSURF_METHOD_SN;
    o.sn.relax_iterations = 2;
    CHECK(isosurf_extract_part(&v, 0.5, &o, &part, &m, &err) == ISOSURF_ERR_UNSUPPORTED);
    o.sn.relax_iterations = 0;
    o.method = ISOSURF_METHOD_MC;
    /* an index past 2^32 - 1 (the sphere crosses layers 4..12) */
    double level = isosurf_field_get_info(ISOSURF_FIELD_SPHERE)->level;
    part.z0 = 4;
    part.z1 = 12;
    part.vertex_offset = (size_t)UINT32_MAX - 3;
    CHECK(isosurf_extract_part(&v, level, &o, &part, &m, &err) == ISOSURF_ERR_TOO_LARGE);
    CHECK(m.positions == NULL);
    part.vertex_offset = 5;
    CHECK_OK(isosurf_extract_part(&v, level, &o, &part, &m, &err), &err);
    CHECK(m.triangle_count > 0 && m.indices[0] >= 5);
    isosurf_mesh_free(&m);
    /* an empty part is an empty mesh, with normals as asked */
    part.vertex_offset = 0;
    part.z0 = part.z1 = 7;
    CHECK_OK(isosurf_extract_part(&v, 0.5, &o, &part, &m, &err), &err);
    CHECK(m.vertex_count == 0 && m.triangle_count == 0);
    isosurf_mesh_free(&m);
    isosurf_volume_data_free(&d);
}

int main(void)
{
    check_contract();

    isosurf_volume_data g = make_field(ISOSURF_FIELD_GYROID, 24, 0);
    check_volume("gyroid", &g.view, 0.0, 0, 1);
    max_threads = 1;
    /* non-unit spacing and an origin off 0: positions are computed from
     * the whole grid's origin in every part */
    g.view.spacing[0] = 0.7;
    g.view.spacing[2] = 1.3;
    g.view.origin[0] = -12.25;
    g.view.origin[2] = 101.1;
    check_volume("gyroid spaced", &g.view, 0.3, 0, 1);
    isosurf_volume_data_free(&g);

    isosurf_volume_data n = make_field(ISOSURF_FIELD_NOISE, 19, 7);
    check_volume("noise", &n.view, 0.0, 0, 1);
    check_volume("noise inverted", &n.view, 0.1, ISOSURF_EXTRACT_INVERT, 1);
    /* z flipped: the view's z stride negative, the parts' views into it */
    isosurf_volume flipped = n.view;
    size_t plane = n.view.dims[0] * n.view.dims[1] * sizeof(float);
    flipped.data = (const char *)n.data + (n.view.dims[2] - 1) * plane;
    flipped.strides[0] = 4;
    flipped.strides[1] = (ptrdiff_t)(4 * n.view.dims[0]);
    flipped.strides[2] = -(ptrdiff_t)plane;
    check_volume("noise flipped", &flipped, 0.0, 0, 0);
    isosurf_volume_data_free(&n);

    uint64_t s = 25;
    for (int trial = 0; trial < 6; trial++) {
        isosurf_volume_data t = make_ternary(&s, trial);
        char what[64];
        snprintf(what, sizeof what, "ternary %d (%zux%zux%zu)", trial, t.view.dims[0],
                 t.view.dims[1], t.view.dims[2]);
        max_threads = trial == 0 ? 2 : 1;
        check_volume(what, &t.view, 1.0, 0, 1);
        isosurf_volume_data_free(&t);
    }

    max_threads = 2;
    isosurf_volume_data r = make_random_floats(9, 7, 17, 3);
    check_volume("random floats", &r.view, 0.0, 0, 1);
    max_threads = 1;
    r.view.value_scale = -2.0; /* inside is raw below the level */
    r.view.value_offset = 0.5;
    check_volume("random floats scaled", &r.view, 0.4, 0, 1);
    isosurf_volume_data_free(&r);

    /* two planes: one layer, every split but one part empty */
    isosurf_volume_data thin = make_random_floats(6, 5, 2, 9);
    check_volume("two planes", &thin.view, 0.0, 0, 1);
    isosurf_volume_data_free(&thin);

    /* cubic edge placement (issue 31): reads two planes beyond an edge's
     * ends; the parts' copies hold only the planes isosurf_part_planes
     * names, so a read past them shows here (and under the sanitizers) */
    interp = ISOSURF_INTERP_CUBIC;
    max_threads = 2;
    isosurf_volume_data gc = make_field(ISOSURF_FIELD_GYROID, 20, 0);
    check_volume("gyroid", &gc.view, 0.0, 0, 1);
    isosurf_volume_data_free(&gc);
    max_threads = 1;
    isosurf_volume_data nc = make_field(ISOSURF_FIELD_NOISE, 17, 5);
    check_volume("noise", &nc.view, 0.0, 0, 1);
    isosurf_volume flipped_c = nc.view;
    plane = nc.view.dims[0] * nc.view.dims[1] * sizeof(float);
    flipped_c.data = (const char *)nc.data + (nc.view.dims[2] - 1) * plane;
    flipped_c.strides[0] = 4;
    flipped_c.strides[1] = (ptrdiff_t)(4 * nc.view.dims[0]);
    flipped_c.strides[2] = -(ptrdiff_t)plane;
    check_volume("noise flipped", &flipped_c, 0.0, 0, 0);
    isosurf_volume_data_free(&nc);
    isosurf_volume_data rc = make_random_floats(7, 6, 13, 11);
    check_volume("random floats", &rc.view, 0.0, 0, 1);
    isosurf_volume_data_free(&rc);
    s = 31;
    isosurf_volume_data tc = make_ternary(&s, 1);
    check_volume("ternary", &tc.view, 1.0, 0, 1);
    isosurf_volume_data_free(&tc);

    fprintf(stderr, "%d splits compared\n", compared);
    return test_finish("test_extract_parts");
}

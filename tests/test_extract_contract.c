/*
 * test_extract_contract.c - the promises of isosurf_extract beyond topology:
 * native sample types, strided views, world coordinates, invert and negative
 * value_scale, byte-identical output for any thread count, vertices on the
 * level set, NaN samples, empty results, argument errors, allocation failure
 * and cancellation.
 */
#include "extract_util.h"
#include "sample.h"

#include <stdint.h>

/* Same integer values stored in every sample type give the same mesh. */
static void check_native_types(void)
{
    isosurf_volume_data f = make_field(ISOSURF_FIELD_TORUS, 40, 0);
    size_t n = 40 * 40 * 40;
    const float *src = f.data;
    isosurf_mesh ref = {0};
    const isosurf_dtype types[] = {ISOSURF_F32, ISOSURF_F64, ISOSURF_U8, ISOSURF_I8,
                                   ISOSURF_U16, ISOSURF_I16, ISOSURF_U32, ISOSURF_I32};
    for (int t = 0; t < 8; t++) {
        isosurf_volume_data v;
        isosurf_error err;
        CHECK_OK(isosurf_volume_data_alloc(&v, types[t], 40, 40, 40, NULL, &err), &err);
        for (size_t s = 0; s < n; s++) {
            /* values in [-100, 25]: a quantised torus, level 10 */
            double q = floor(src[s] * 400.0 + 0.5);
            if (q < -100) q = -100;
            int isigned = types[t] == ISOSURF_I8 || types[t] == ISOSURF_I16 ||
                          types[t] == ISOSURF_I32 || types[t] == ISOSURF_F32 ||
                          types[t] == ISOSURF_F64;
            double val = isigned ? q : q + 100; /* unsigned types: offset by 100 */
            isosurf_store_sample(types[t], (char *)v.data + s * isosurf_dtype_size(types[t]),
                                 val);
            if (!isigned)
                v.view.value_offset = -100; /* physical values equal the signed ones */
        }
        isosurf_mesh m;
        isosurf_mesh_report r = mesh_and_check(&v.view, 10.0, NULL, &m);
        CHECK_CLOSED_MANIFOLD(r, isosurf_dtype_name(types[t]));
        CHECK(r.euler == 0);
        if (t == 0)
            ref = m;
        else {
            CHECK_MSG(meshes_identical(&ref, &m), "%s mesh differs from f32",
                      isosurf_dtype_name(types[t]));
            isosurf_mesh_free(&m);
        }
        isosurf_volume_data_free(&v);
    }
    isosurf_mesh_free(&ref);
    isosurf_volume_data_free(&f);
}

/* Thread counts 1..5 and 0 (all cores) give byte-identical output. */
static void check_determinism(void)
{
    isosurf_volume_data f = make_field(ISOSURF_FIELD_GYROID, 90, 0);
    isosurf_mesh ref;
    isosurf_extract_options o = {.threads = 1, .method = test_method};
    mesh_and_check(&f.view, 0.1, &o, &ref);
    CHECK(ref.triangle_count > 100000);
    for (int t = 0; t <= 5; t++) {
        o.threads = t;
        isosurf_mesh m;
        isosurf_error err;
        CHECK_OK(isosurf_extract(&f.view, 0.1, &o, &m, &err), &err);
        CHECK_MSG(meshes_identical(&ref, &m), "threads=%d differs from threads=1", t);
        isosurf_mesh_free(&m);
    }
    isosurf_mesh_free(&ref);
    isosurf_volume_data_free(&f);

    /* Random values: ambiguous cells everywhere, so mc33's tunnels and
     * interior vertices are on every slab boundary too. */
    isosurf_volume_data rnd;
    isosurf_error err;
    CHECK_OK(isosurf_volume_data_alloc(&rnd, ISOSURF_F32, 37, 41, 45, NULL, &err), &err);
    uint64_t x = 77;
    float *d = rnd.data;
    for (size_t q = 0; q < 37 * 41 * 45; q++) {
        x = x * 6364136223846793005ull + 1442695040888963407ull;
        d[q] = (float)((double)(x >> 11) / 9007199254740992.0 - 0.5);
    }
    o.threads = 1;
    isosurf_mesh_report r = mesh_and_check(&rnd.view, 0.0, &o, &ref);
    CHECK(r.oriented && r.nonmanifold_edges == 0 && r.nonmanifold_vertices == 0 &&
          r.degenerate_triangles == 0);
    for (int t = 2; t <= 5; t++) {
        o.threads = t;
        isosurf_mesh m;
        CHECK_OK(isosurf_extract(&rnd.view, 0.0, &o, &m, &err), &err);
        CHECK_MSG(meshes_identical(&ref, &m), "random volume: threads=%d differs", t);
        isosurf_mesh_free(&m);
    }
    isosurf_mesh_free(&ref);
    isosurf_volume_data_free(&rnd);
}

/* A sub-block view of a bigger array (strided, no copy) gives the same mesh
 * as a contiguous copy of that block; a view flipped along x (negative
 * stride) gives the mirrored surface with the same area and volume. */
static void check_strided_views(void)
{
    isosurf_volume_data big = make_field(ISOSURF_FIELD_METABALLS, 64, 3);
    const float *src = big.data;
    size_t o0 = 5, o1 = 7, o2 = 3, n0 = 50, n1 = 52, n2 = 55;
    isosurf_volume view = big.view;
    view.data = src + (o2 * 64 + o1) * 64 + o0;
    view.dims[0] = n0;
    view.dims[1] = n1;
    view.dims[2] = n2;
    isosurf_volume_data copy;
    isosurf_error err;
    CHECK_OK(isosurf_volume_data_alloc(&copy, ISOSURF_F32, n0, n1, n2, NULL, &err), &err);
    float *dst = copy.data;
    for (size_t k = 0; k < n2; k++)
        for (size_t j = 0; j < n1; j++)
            for (size_t i = 0; i < n0; i++)
                dst[(k * n1 + j) * n0 + i] = src[((k + o2) * 64 + j + o1) * 64 + i + o0];
    for (int a = 0; a < 3; a++) {
        copy.view.spacing[a] = view.spacing[a];
        copy.view.origin[a] = view.origin[a];
    }
    isosurf_mesh a, b;
    mesh_and_check(&view, 0.5, NULL, &a);
    mesh_and_check(&copy.view, 0.5, NULL, &b);
    CHECK(a.triangle_count > 0 && meshes_identical(&a, &b));
    isosurf_mesh_free(&a);
    isosurf_mesh_free(&b);

    isosurf_volume flipped = big.view;
    flipped.data = src + 63;
    flipped.strides[0] = -(ptrdiff_t)sizeof(float);
    flipped.strides[1] = 64 * sizeof(float);
    flipped.strides[2] = 64 * 64 * sizeof(float);
    isosurf_mesh_report r0 = mesh_and_check(&big.view, 0.5, NULL, NULL);
    isosurf_mesh_report r1 = mesh_and_check(&flipped, 0.5, NULL, NULL);
    CHECK_CLOSED_MANIFOLD(r1, "flipped view");
    CHECK(r0.triangles == r1.triangles && r0.euler == r1.euler);
    /* The mirror image of a polygon may be split along the other diagonal,
     * so area and volume agree to the triangulation's difference only. */
    CHECK_NEAR(r0.area, r1.area, 1e-4 * r0.area);
    CHECK_NEAR(r0.volume, r1.volume, 1e-4 * r0.volume);
    CHECK(r1.volume > 0);
    isosurf_volume_data_free(&copy);
    isosurf_volume_data_free(&big);
}

/* Spacing and origin: vertices are world points; volume scales with the
 * voxel volume; translating the origin translates every vertex. */
static void check_world_coordinates(void)
{
    isosurf_volume_data f = make_field(ISOSURF_FIELD_SPHERE, 33, 0);
    isosurf_mesh a, b;
    isosurf_mesh_report ra = mesh_and_check(&f.view, 0.0, NULL, &a);
    isosurf_volume moved = f.view;
    const double shift[3] = {100.5, -20.25, 3.0}, scale[3] = {0.5, 2.0, 3.0};
    for (int d = 0; d < 3; d++) {
        moved.origin[d] = shift[d];
        moved.spacing[d] = f.view.spacing[d] * scale[d];
    }
    isosurf_mesh_report rb = mesh_and_check(&moved, 0.0, NULL, &b);
    CHECK(a.vertex_count == b.vertex_count && a.triangle_count == b.triangle_count);
    double worst = 0;
    for (size_t v = 0; v < a.vertex_count; v++)
        for (int d = 0; d < 3; d++) {
            double expect = shift[d] + (a.positions[3 * v + d] + 1.0) * scale[d];
            double e = fabs(b.positions[3 * v + d] - expect);
            worst = e > worst ? e : worst;
        }
    CHECK_MSG(worst < 1e-4, "world coordinates off by %g", worst);
    CHECK_NEAR(rb.volume, ra.volume * 3.0, 1e-4 * ra.volume);
    CHECK(memcmp(a.indices, b.indices, a.triangle_count * 12) == 0);
    isosurf_mesh_free(&a);
    isosurf_mesh_free(&b);
    isosurf_volume_data_free(&f);
}

/* Invert, and a negative value_scale, swap the sides: the same surface with
 * the winding and normals reversed and a negative enclosed volume. */
static void check_invert(void)
{
    isosurf_volume_data f = make_field(ISOSURF_FIELD_TORUS, 41, 0);
    isosurf_mesh a, b, c;
    isosurf_mesh_report ra = mesh_and_check(&f.view, 0.05, NULL, &a);
    isosurf_extract_options inv = {.flags = ISOSURF_EXTRACT_INVERT};
    isosurf_mesh_report rb = mesh_and_check(&f.view, 0.05, &inv, &b);
    CHECK(rb.closed && rb.oriented && rb.euler == 0);
    CHECK_NEAR(rb.volume, -ra.volume, 1e-6);
    CHECK_NEAR(rb.area, ra.area, 1e-6);
    /* physical = -raw + 0.1: physical >= 0.05 <=> raw <= 0.05, the invert of
     * the original up to samples exactly at the level (none here). */
    isosurf_volume neg = f.view;
    neg.value_scale = -1.0;
    neg.value_offset = 0.1;
    isosurf_mesh_report rc = mesh_and_check(&neg, 0.05, NULL, &c);
    CHECK(rc.closed && rc.oriented);
    CHECK_NEAR(rc.volume, -ra.volume, 1e-6);
    CHECK(b.vertex_count == a.vertex_count && c.vertex_count == a.vertex_count);
    double dot = 0;
    for (size_t v = 0; v < a.vertex_count; v++)
        for (int d = 0; d < 3; d++)
            dot += a.normals[3 * v + d] * b.normals[3 * v + d];
    CHECK_NEAR(dot / a.vertex_count, -1.0, 1e-6);
    isosurf_mesh_free(&a);
    isosurf_mesh_free(&b);
    isosurf_mesh_free(&c);
    isosurf_volume_data_free(&f);
}

/* A linear field is reproduced exactly by edge interpolation: every vertex
 * lies on the plane, and every normal is the plane's outward normal. */
static void check_vertices_on_level_set(void)
{
    isosurf_volume_data v;
    isosurf_error err;
    CHECK_OK(isosurf_volume_data_alloc(&v, ISOSURF_F64, 20, 21, 22, NULL, &err), &err);
    double *d = v.data;
    for (size_t k = 0; k < 22; k++)
        for (size_t j = 0; j < 21; j++)
            for (size_t i = 0; i < 20; i++)
                d[(k * 21 + j) * 20 + i] = 0.3 * i + 0.5 * j - 0.7 * k;
    isosurf_mesh m;
    isosurf_mesh_report r = mesh_and_check(&v.view, 1.234, NULL, &m);
    CHECK(m.vertex_count > 100 && r.oriented && r.nonmanifold_edges == 0 && r.euler == 1);
    double worst = 0, worst_n = 0, len = sqrt(0.09 + 0.25 + 0.49);
    for (size_t q = 0; q < m.vertex_count; q++) {
        const float *p = m.positions + 3 * q, *n = m.normals + 3 * q;
        double e = fabs(0.3 * p[0] + 0.5 * p[1] - 0.7 * p[2] - 1.234);
        worst = e > worst ? e : worst;
        double en = fabs(n[0] + 0.3 / len) + fabs(n[1] + 0.5 / len) + fabs(n[2] - 0.7 / len);
        worst_n = en > worst_n ? en : worst_n;
    }
    CHECK_MSG(worst < 1e-5, "vertex off the level set by %g", worst);
    CHECK_MSG(worst_n < 1e-5, "normal off by %g", worst_n);
    isosurf_mesh_free(&m);
    isosurf_volume_data_free(&v);
}

/* NaN samples are outside and never give NaN coordinates or normals. Only
 * interior samples are changed: an infinite (inside) sample on the border
 * would open the surface there. */
static void check_nan_samples(void)
{
    isosurf_mesh m;
    isosurf_mesh_report r = mesh_nan_metaballs(NULL, &m);
    CHECK_CLOSED_MANIFOLD(r, "metaballs with NaN and Inf");
    isosurf_mesh_free(&m);
}

static void check_empty_and_errors(void)
{
    isosurf_volume_data f = make_field(ISOSURF_FIELD_SPHERE, 16, 0);
    isosurf_mesh m;
    isosurf_error err;
    /* above the maximum and below the minimum: empty, not an error */
    CHECK_OK(isosurf_extract(&f.view, 5.0, NULL, &m, &err), &err);
    CHECK(m.vertex_count == 0 && m.triangle_count == 0);
    isosurf_mesh_free(&m);
    CHECK_OK(isosurf_extract(&f.view, -5.0, NULL, &m, &err), &err);
    CHECK(m.triangle_count == 0);
    isosurf_mesh_free(&m);
    /* a level beyond the range of the sample type */
    uint8_t bytes[27] = {0};
    bytes[13] = 200;
    isosurf_volume u8;
    isosurf_volume_init(&u8, bytes, ISOSURF_U8, 3, 3, 3);
    CHECK_OK(isosurf_extract(&u8, 300.0, NULL, &m, &err), &err);
    CHECK(m.triangle_count == 0);
    isosurf_mesh_free(&m);
    CHECK_OK(isosurf_extract(&u8, 100.0, NULL, &m, &err), &err);
    CHECK(m.vertex_count == 6 && m.triangle_count == 8); /* an octahedron */
    isosurf_mesh_free(&m);
    /* flat volumes have no cells */
    isosurf_volume flat = f.view;
    flat.dims[2] = 1;
    CHECK_OK(isosurf_extract(&flat, 0.0, NULL, &m, &err), &err);
    CHECK(m.triangle_count == 0);
    isosurf_mesh_free(&m);

    CHECK(isosurf_extract(&f.view, NAN, NULL, &m, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(strstr(err.message, "NaN") != NULL);
    isosurf_volume bad = f.view;
    bad.dims[1] = 0;
    CHECK(isosurf_extract(&bad, 0.0, NULL, &m, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(strstr(err.message, "dims[1]") != NULL);
    bad = f.view;
    bad.spacing[0] = -1;
    CHECK(isosurf_extract(&bad, 0.0, NULL, &m, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(strstr(err.message, "spacing[0]") != NULL);
    bad = f.view;
    bad.data = NULL;
    CHECK(isosurf_extract(&bad, 0.0, NULL, &m, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    isosurf_extract_options o = {.threads = -2};
    CHECK(isosurf_extract(&f.view, 0.0, &o, &m, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    o = (isosurf_extract_options){.method = (isosurf_method)99};
    CHECK(isosurf_extract(&f.view, 0.0, &o, &m, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(m.positions == NULL && m.indices == NULL);

    /* without normals */
    o = (isosurf_extract_options){.flags = ISOSURF_EXTRACT_NO_NORMALS};
    CHECK_OK(isosurf_extract(&f.view, 0.0, &o, &m, &err), &err);
    CHECK(m.normals == NULL && m.triangle_count > 0);
    isosurf_mesh_free(&m);
    isosurf_volume_data_free(&f);
}

static void check_allocation_failures(void)
{
    isosurf_volume_data f = make_field(ISOSURF_FIELD_SPHERE, 24, 0);
    isosurf_extract_options o = {.method = test_method};
    check_extract_allocation_failures(&f.view, 0.0, &o, isosurf_method_name(test_method));
    isosurf_volume_data_free(&f);
}

int main(void)
{
    const isosurf_method methods[] = {ISOSURF_METHOD_MC, ISOSURF_METHOD_MC33};
    for (int mi = 0; mi < 2; mi++) {
        test_method = methods[mi];
        printf("method %s\n", isosurf_method_name(test_method));
        check_native_types();
        check_determinism();
        check_strided_views();
        check_world_coordinates();
        check_invert();
        check_vertices_on_level_set();
        check_nan_samples();
        check_empty_and_errors();
        check_allocation_failures();
        check_extract_cancel(&(isosurf_extract_options){.method = test_method}, 64);
    }
    return test_finish("test_extract_contract");
}

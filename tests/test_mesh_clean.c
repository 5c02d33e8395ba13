/*
 * test_mesh_clean.c - the clean-up helpers on meshes built with each
 * defect: welding a triangle soup (exact and with a tolerance), degenerate
 * and duplicate triangles, inconsistent and inward winding, a Moebius strip,
 * noise specks beside a large component; errors and out-of-memory.
 */
#include "mesh_util.h"
#include "test_alloc.h"

/* Every triangle with its own three vertices, optionally jittered by up to
 * `jitter` per coordinate. */
static isosurf_mesh soup(const isosurf_mesh *src, float jitter, uint64_t seed)
{
    isosurf_mesh m;
    isosurf_error err;
    if (isosurf_mesh_alloc(&m, 3 * src->triangle_count, src->triangle_count, 0, NULL, &err))
        exit(2);
    for (size_t h = 0; h < 3 * src->triangle_count; h++) {
        for (int k = 0; k < 3; k++) {
            float r = (float)(rng_next(&seed) % 2001) / 1000.0f - 1.0f;
            m.positions[3 * h + k] = src->positions[3 * (size_t)src->indices[h] + k] + jitter * r;
        }
        m.indices[h] = (uint32_t)h;
    }
    return m;
}

static void test_weld(void)
{
    isosurf_mesh torus = field_mesh(ISOSURF_FIELD_TORUS, 32);
    isosurf_mesh_report r0 = mesh_report(&torus);
    isosurf_error err;
    /* Exact: the soup welds back to the extracted mesh's topology. */
    isosurf_mesh s = soup(&torus, 0, 1);
    isosurf_clean_report cr = {0};
    CHECK(mesh_report(&s).components == torus.triangle_count);
    CHECK_OK(isosurf_mesh_weld(&s, 0, NULL, &cr, &err), &err);
    isosurf_mesh_report r1 = mesh_report(&s);
    CHECK_CLOSED_MANIFOLD(r1, "welded soup");
    CHECK(s.vertex_count == torus.vertex_count);
    CHECK(r1.euler == r0.euler && r1.genus == 1 && r1.components == 1);
    CHECK(cr.welded_vertices == 3 * torus.triangle_count - torus.vertex_count);
    CHECK(cr.unreferenced_vertices == 0);
    isosurf_mesh_free(&s);

    /* With a tolerance: jitter of 1e-5 welds at 1e-4 (Chebyshev distance of
     * two copies <= 2e-5), stays apart at 1e-6. */
    s = soup(&torus, 1e-5f, 2);
    isosurf_mesh s2 = mesh_copy(&s);
    CHECK_OK(isosurf_mesh_weld(&s, 1e-4, NULL, NULL, &err), &err);
    r1 = mesh_report(&s);
    CHECK_CLOSED_MANIFOLD(r1, "jittered soup welded at 1e-4");
    CHECK(s.vertex_count == torus.vertex_count && r1.euler == 0);
    CHECK_OK(isosurf_mesh_weld(&s2, 1e-6, NULL, NULL, &err), &err);
    CHECK_MSG(s2.vertex_count > torus.vertex_count * 2, "%zu vertices after weld at 1e-6",
              s2.vertex_count);
    isosurf_mesh_free(&s);
    isosurf_mesh_free(&s2);

    /* -0 equals 0; kept vertices keep their order; an unused vertex goes. */
    static const float pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 7, 7, 7, -0.0f, 0, 0, 1, 0, 0, 1, 1, 0};
    static const uint32_t idx[] = {0, 1, 2, 4, 6, 5};
    isosurf_mesh m = mesh_from(pos, 7, idx, 2);
    cr = (isosurf_clean_report){0};
    CHECK_OK(isosurf_mesh_weld(&m, 0, NULL, &cr, &err), &err);
    CHECK(m.vertex_count == 4 && cr.welded_vertices == 2 && cr.unreferenced_vertices == 1);
    static const uint32_t want[] = {0, 1, 2, 0, 3, 1};
    CHECK(memcmp(m.indices, want, sizeof want) == 0);
    CHECK(m.positions[9] == 1 && m.positions[10] == 1 && m.positions[11] == 0);

    CHECK(isosurf_mesh_weld(&m, -1, NULL, NULL, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(strcmp(err.message, "weld: tolerance -1 is not a finite distance >= 0") == 0);
    m.positions[0] = NAN;
    CHECK(isosurf_mesh_weld(&m, 0.5, NULL, NULL, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(strcmp(err.message, "weld: vertex 0 coordinate nan is not finite or too large for "
                              "tolerance 0.5") == 0);
    isosurf_mesh_free(&m);
    isosurf_mesh_free(&torus);
}

static void test_degenerate(void)
{
    static const float pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 0, 0, 1, 1, 0};
    static const uint32_t idx[] = {
        0, 1, 2, /* kept */
        0, 0, 1, /* repeated index */
        0, 1, 3, /* collinear: zero area */
        1, 4, 2, /* kept */
        0, 1, 2, /* duplicate */
        2, 0, 1, /* duplicate, rotated */
        0, 2, 1, /* duplicate, opposite winding */
        4, 1, 3, /* kept */
    };
    isosurf_mesh m = mesh_from(pos, 5, idx, 8);
    isosurf_clean_report cr = {0};
    isosurf_error err;
    CHECK_OK(isosurf_mesh_remove_degenerate(&m, NULL, &cr, &err), &err);
    CHECK(m.triangle_count == 3 && cr.degenerate_triangles == 2 && cr.duplicate_triangles == 3);
    static const uint32_t want[] = {0, 1, 2, 1, 4, 2, 4, 1, 3};
    CHECK(memcmp(m.indices, want, sizeof want) == 0);
    CHECK(m.vertex_count == 5);
    isosurf_mesh_report r = mesh_report(&m);
    CHECK(r.degenerate_triangles == 0);
    isosurf_mesh_free(&m);

    /* A clean extracted mesh loses nothing. */
    isosurf_mesh s = field_mesh(ISOSURF_FIELD_SPHERE, 24);
    isosurf_mesh c = mesh_copy(&s);
    cr = (isosurf_clean_report){0};
    CHECK_OK(isosurf_mesh_remove_degenerate(&c, NULL, &cr, &err), &err);
    CHECK(meshes_identical(&s, &c) && cr.degenerate_triangles == 0 && cr.duplicate_triangles == 0);
    isosurf_mesh_free(&s);
    isosurf_mesh_free(&c);
}

static void flip_triangle(isosurf_mesh *m, size_t t)
{
    uint32_t x = m->indices[3 * t + 1];
    m->indices[3 * t + 1] = m->indices[3 * t + 2];
    m->indices[3 * t + 2] = x;
}

static void test_orient(void)
{
    isosurf_mesh sphere = field_mesh(ISOSURF_FIELD_SPHERE, 24);
    isosurf_mesh_report r0 = mesh_report(&sphere);
    isosurf_error err;
    /* A random third of the triangles flipped. */
    isosurf_mesh m = mesh_copy(&sphere);
    uint64_t seed = 7;
    size_t flipped = 0;
    for (size_t t = 0; t < m.triangle_count; t++)
        if (rng_next(&seed) % 3 == 0) {
            flip_triangle(&m, t);
            flipped++;
        }
    CHECK(!mesh_report(&m).oriented);
    isosurf_clean_report cr = {0};
    CHECK_OK(isosurf_mesh_orient(&m, NULL, &cr, &err), &err);
    CHECK(cr.flipped_triangles == flipped && cr.nonorientable_components == 0);
    CHECK(memcmp(m.indices, sphere.indices, sphere.triangle_count * 12) == 0);
    /* Normals were recomputed from the fixed winding: outward. */
    size_t inward = 0;
    for (size_t v = 0; v < m.vertex_count; v++) {
        const float *p = m.positions + 3 * v, *q = m.normals + 3 * v;
        inward += p[0] * q[0] + p[1] * q[1] + p[2] * q[2] <= 0;
    }
    CHECK(inward == 0);
    isosurf_mesh_free(&m);

    /* Inside-out sphere beside a correct one: the flipped one is turned. */
    isosurf_mesh inv = mesh_copy(&sphere);
    for (size_t t = 0; t < inv.triangle_count; t++)
        flip_triangle(&inv, t);
    for (size_t v = 0; v < inv.vertex_count; v++)
        inv.positions[3 * v] += 3.0f;
    m = mesh_concat(&sphere, &inv);
    CHECK(mesh_report(&m).volume < 0.5 * r0.volume); /* the two cancel */
    cr = (isosurf_clean_report){0};
    CHECK_OK(isosurf_mesh_orient(&m, NULL, &cr, &err), &err);
    isosurf_mesh_report r = mesh_report(&m);
    CHECK(cr.flipped_triangles == sphere.triangle_count);
    CHECK(r.oriented && r.components == 2);
    CHECK_NEAR(r.volume, 2 * r0.volume, 1e-6 * r0.volume);
    isosurf_mesh_free(&m);
    isosurf_mesh_free(&inv);

    /* A Moebius strip: 6 quads around a twisted loop. */
    enum { Q = 6 };
    float pos[2 * Q * 3];
    for (int i = 0; i < Q; i++) {
        double a = 2 * M_PI * i / Q, tw = a / 2;
        for (int s = 0; s < 2; s++) {
            double w = s ? 0.3 : -0.3, rr = 1 + w * cos(tw);
            pos[3 * (2 * i + s)] = (float)(rr * cos(a));
            pos[3 * (2 * i + s) + 1] = (float)(rr * sin(a));
            pos[3 * (2 * i + s) + 2] = (float)(w * sin(tw));
        }
    }
    uint32_t idx[Q * 6];
    for (int i = 0; i < Q; i++) {
        uint32_t a = (uint32_t)(2 * i), b = a + 1, c, d;
        if (i + 1 < Q) {
            c = a + 2;
            d = a + 3;
        } else { /* the half twist: the last quad joins the sides swapped */
            c = 1;
            d = 0;
        }
        uint32_t q[6] = {a, c, b, b, c, d};
        memcpy(idx + 6 * i, q, sizeof q);
    }
    m = mesh_from(pos, 2 * Q, idx, 2 * Q);
    r = mesh_report(&m);
    CHECK(r.nonmanifold_edges == 0 && r.boundary_edges > 0);
    cr = (isosurf_clean_report){0};
    CHECK_OK(isosurf_mesh_orient(&m, NULL, &cr, &err), &err);
    CHECK(cr.nonorientable_components == 1);
    CHECK(!mesh_report(&m).oriented);
    isosurf_mesh_free(&m);
    isosurf_mesh_free(&sphere);
}

static void test_components(void)
{
    isosurf_mesh sphere = field_mesh(ISOSURF_FIELD_SPHERE, 20);
    isosurf_mesh torus = field_mesh(ISOSURF_FIELD_TORUS, 20);
    static const float tpos[] = {5, 0, 0, 6, 0, 0, 5, 1, 0, 5, 0, 1};
    static const uint32_t tidx[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    isosurf_mesh tet = mesh_from(tpos, 4, tidx, 4);
    isosurf_mesh a = mesh_concat(&tet, &sphere), b = mesh_concat(&a, &torus), c = mesh_concat(&b, &tet);
    CHECK(mesh_report(&c).components == 4);
    size_t st = sphere.triangle_count, tt = torus.triangle_count;
    isosurf_error err;

    /* Specks below 5 triangles go; the rest keep their order. */
    isosurf_mesh m = mesh_copy(&c);
    isosurf_clean_report cr = {0};
    CHECK_OK(isosurf_mesh_filter_components(&m, 5, 0, NULL, &cr, &err), &err);
    CHECK(m.triangle_count == st + tt && cr.removed_components == 2 && cr.removed_triangles == 8);
    CHECK(m.vertex_count == sphere.vertex_count + torus.vertex_count);
    CHECK(cr.unreferenced_vertices == 8);
    isosurf_mesh_report r = mesh_report(&m);
    CHECK(r.components == 2 && r.unreferenced_vertices == 0 && r.closed);
    CHECK(memcmp(m.positions, sphere.positions, sphere.vertex_count * 12) == 0);
    isosurf_mesh_free(&m);

    /* The largest only. */
    m = mesh_copy(&c);
    CHECK_OK(isosurf_mesh_filter_components(&m, 0, 1, NULL, NULL, &err), &err);
    size_t big = st > tt ? st : tt;
    CHECK(m.triangle_count == big && mesh_report(&m).components == 1);
    isosurf_mesh_free(&m);

    /* Ties: the two tetrahedra, keep 3 keeps the first one. */
    m = mesh_copy(&c);
    CHECK_OK(isosurf_mesh_filter_components(&m, 0, 3, NULL, NULL, &err), &err);
    CHECK(m.triangle_count == st + tt + 4 && m.positions[0] == 5.0f);
    CHECK(mesh_report(&m).components == 3);
    isosurf_mesh_free(&m);

    /* Out of memory at each allocation: nothing changes, nothing leaks. */
    int ok = 0;
    for (long budget = 0; budget < 40 && !ok; budget++) {
        test_alloc t = {.budget = budget};
        isosurf_allocator al = test_alloc_allocator(&t);
        m = mesh_copy(&c);
        isosurf_status s1 = isosurf_mesh_filter_components(&m, 5, 0, &al, NULL, &err);
        isosurf_status s2 = isosurf_mesh_orient(&m, &al, NULL, &err);
        isosurf_status s3 = isosurf_mesh_weld(&m, 0, &al, NULL, &err);
        isosurf_status s4 = isosurf_mesh_remove_degenerate(&m, &al, NULL, &err);
        CHECK(t.live == 0);
        CHECK((s1 == ISOSURF_OK || s1 == ISOSURF_ERR_NO_MEMORY) &&
              (s2 == ISOSURF_OK || s2 == ISOSURF_ERR_NO_MEMORY) &&
              (s3 == ISOSURF_OK || s3 == ISOSURF_ERR_NO_MEMORY) &&
              (s4 == ISOSURF_OK || s4 == ISOSURF_ERR_NO_MEMORY));
        if (s1 == ISOSURF_ERR_NO_MEMORY)
            CHECK(m.triangle_count == c.triangle_count);
        ok = s1 == ISOSURF_OK && s2 == ISOSURF_OK && s3 == ISOSURF_OK && s4 == ISOSURF_OK;
        isosurf_mesh_free(&m);
    }
    CHECK(ok);
    isosurf_mesh_free(&a);
    isosurf_mesh_free(&b);
    isosurf_mesh_free(&c);
    isosurf_mesh_free(&tet);
    isosurf_mesh_free(&sphere);
    isosurf_mesh_free(&torus);
}

int main(void)
{
    test_weld();
    test_degenerate();
    test_orient();
    test_components();
    return test_finish("test_mesh_clean");
}

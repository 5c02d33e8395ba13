/*
 * test_mesh_decimate.c - isosurf_mesh_decimate: a sphere and a torus
 * decimated to 10% stay closed, manifold and oriented with the same Euler
 * characteristic, no triangle faces against the analytic outward normal,
 * area and volume stay within a few percent; boundaries of open meshes are
 * kept exactly; the error bound stops early; the output is deterministic;
 * bad options and out-of-memory fail cleanly.
 */
#include "mesh_util.h"
#include "test_alloc.h"

/* Outward direction of the analytic surface at p. */
static void outward(isosurf_field_kind kind, const double p[3], double o[3])
{
    if (kind == ISOSURF_FIELD_SPHERE) {
        memcpy(o, p, 3 * sizeof *o);
        return;
    }
    /* Torus around z: from the nearest point of the core circle r = 0.55. */
    double rxy = sqrt(p[0] * p[0] + p[1] * p[1]);
    double c[3] = {0.55 * p[0] / rxy, 0.55 * p[1] / rxy, 0};
    for (int k = 0; k < 3; k++)
        o[k] = p[k] - c[k];
}

static size_t inward_triangles(const isosurf_mesh *m, isosurf_field_kind kind)
{
    size_t bad = 0;
    for (size_t t = 0; t < m->triangle_count; t++) {
        const float *a = m->positions + 3 * (size_t)m->indices[3 * t],
                    *b = m->positions + 3 * (size_t)m->indices[3 * t + 1],
                    *c = m->positions + 3 * (size_t)m->indices[3 * t + 2];
        double e1[3], e2[3], n[3], cen[3], o[3];
        for (int k = 0; k < 3; k++) {
            e1[k] = (double)b[k] - a[k];
            e2[k] = (double)c[k] - a[k];
            cen[k] = ((double)a[k] + b[k] + c[k]) / 3;
        }
        n[0] = e1[1] * e2[2] - e1[2] * e2[1];
        n[1] = e1[2] * e2[0] - e1[0] * e2[2];
        n[2] = e1[0] * e2[1] - e1[1] * e2[0];
        outward(kind, cen, o);
        bad += n[0] * o[0] + n[1] * o[1] + n[2] * o[2] <= 0;
    }
    return bad;
}

static void test_closed(isosurf_field_kind kind, size_t n)
{
    const char *name = isosurf_field_get_info(kind)->name;
    isosurf_mesh base = field_mesh(kind, n);
    isosurf_mesh_report r0 = mesh_report(&base);
    isosurf_mesh m = mesh_copy(&base);
    isosurf_decimate_options o = {.target_ratio = 0.1};
    isosurf_error err;
    CHECK_OK(isosurf_mesh_decimate(&m, &o, &err), &err);
    isosurf_mesh_report r = mesh_report(&m);
    printf("%s %zu^3: %zu -> %zu triangles, area %.5f -> %.5f, volume %.5f -> %.5f\n", name, n,
           r0.triangles, r.triangles, r0.area, r.area, r0.volume, r.volume);
    size_t target = (size_t)ceil(0.1 * (double)base.triangle_count);
    CHECK_MSG(r.triangles <= target && r.triangles >= target - 2, "%s: %zu triangles, target %zu",
              name, r.triangles, target);
    CHECK_CLOSED_MANIFOLD(r, name);
    CHECK_MSG(r.euler == r0.euler && r.genus == r0.genus && r.components == 1,
              "%s: euler %lld genus %lld", name, r.euler, r.genus);
    CHECK_MSG(fabs(r.area - r0.area) < 0.03 * r0.area, "%s: area %g vs %g", name, r.area,
              r0.area);
    CHECK_MSG(fabs(r.volume - r0.volume) < 0.03 * r0.volume, "%s: volume %g vs %g", name,
              r.volume, r0.volume);
    size_t bad = inward_triangles(&m, kind);
    CHECK_MSG(bad == 0, "%s: %zu triangles face inward", name, bad);
    CHECK(inward_triangles(&base, kind) == 0);
    /* Normals recomputed: unit length. */
    CHECK(m.normals != NULL);
    size_t not_unit = 0;
    for (size_t v = 0; v < m.vertex_count; v++) {
        const float *q = m.normals + 3 * v;
        not_unit += fabs(sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2]) -
                         1) > 1e-5;
    }
    CHECK(not_unit == 0);
    isosurf_self_intersection_report si;
    CHECK_OK(isosurf_mesh_self_intersections(&m, 0, NULL, &si, &err), &err);
    CHECK_MSG(si.count == 0, "%s: %zu self-intersections after decimation", name, si.count);
    /* Deterministic. */
    isosurf_mesh again = mesh_copy(&base);
    CHECK_OK(isosurf_mesh_decimate(&again, &o, &err), &err);
    CHECK(meshes_identical(&m, &again));
    isosurf_mesh_free(&again);
    /* A fixed triangle count. */
    isosurf_mesh_free(&m);
    m = mesh_copy(&base);
    o = (isosurf_decimate_options){.target_triangles = 500};
    CHECK_OK(isosurf_mesh_decimate(&m, &o, &err), &err);
    r = mesh_report(&m);
    CHECK_MSG(r.triangles <= 500 && r.triangles >= 498 && r.euler == r0.euler && r.closed,
              "%s: %zu triangles for 500, euler %lld, closed %d", name, r.triangles, r.euler,
              r.closed);
    isosurf_mesh_free(&m);
    isosurf_mesh_free(&base);
}

/* Far below the sampling error nothing much collapses; a coarse bound lets
 * the collapses run to the ratio. */
static void test_error_bound(void)
{
    isosurf_mesh base = field_mesh(ISOSURF_FIELD_SPHERE, 32);
    isosurf_mesh fine = mesh_copy(&base), coarse = mesh_copy(&base);
    isosurf_decimate_options o = {.target_ratio = 0.05, .max_error = 1e-7};
    isosurf_error err;
    CHECK_OK(isosurf_mesh_decimate(&fine, &o, &err), &err);
    o.max_error = 0.05;
    CHECK_OK(isosurf_mesh_decimate(&coarse, &o, &err), &err);
    CHECK_MSG(fine.triangle_count > base.triangle_count / 2, "%zu of %zu left at 1e-7",
              fine.triangle_count, base.triangle_count);
    CHECK(coarse.triangle_count <= (size_t)ceil(0.05 * (double)base.triangle_count));
    /* error bound alone */
    isosurf_mesh only = mesh_copy(&base);
    o = (isosurf_decimate_options){.max_error = 0.002};
    CHECK_OK(isosurf_mesh_decimate(&only, &o, &err), &err);
    CHECK(only.triangle_count < base.triangle_count && only.triangle_count > coarse.triangle_count);
    CHECK(mesh_report(&only).closed);
    isosurf_mesh_free(&fine);
    isosurf_mesh_free(&coarse);
    isosurf_mesh_free(&only);
    isosurf_mesh_free(&base);
}

/* The gyroid reaches the grid border: its boundary survives unchanged. */
static void test_boundary(void)
{
    isosurf_mesh base = field_mesh(ISOSURF_FIELD_GYROID, 24);
    isosurf_mesh_report r0 = mesh_report(&base);
    CHECK(r0.boundary_edges > 0);
    isosurf_mesh m = mesh_copy(&base);
    isosurf_decimate_options o = {.target_ratio = 0.2};
    isosurf_error err;
    CHECK_OK(isosurf_mesh_decimate(&m, &o, &err), &err);
    isosurf_mesh_report r = mesh_report(&m);
    CHECK(r.triangles < r0.triangles / 2);
    CHECK_MSG(r.boundary_edges == r0.boundary_edges && r.euler == r0.euler &&
                  r.nonmanifold_edges == 0 && r.nonmanifold_vertices == 0 && r.oriented,
              "boundary %zu -> %zu, euler %lld -> %lld", r0.boundary_edges, r.boundary_edges,
              r0.euler, r.euler);
    /* Every vertex on the border of [-1, 1]^3 is still there, unmoved. */
    size_t border0 = 0, border = 0;
    for (size_t v = 0; v < base.vertex_count; v++)
        for (int k = 0; k < 3; k++)
            if (fabsf(base.positions[3 * v + k]) == 1.0f) {
                border0++;
                break;
            }
    for (size_t v = 0; v < m.vertex_count; v++)
        for (int k = 0; k < 3; k++)
            if (fabsf(m.positions[3 * v + k]) == 1.0f) {
                border++;
                break;
            }
    CHECK_MSG(border == border0 && border > 0, "border vertices %zu -> %zu", border0, border);
    isosurf_mesh_free(&m);
    isosurf_mesh_free(&base);
}

static void test_errors(void)
{
    isosurf_mesh m = field_mesh(ISOSURF_FIELD_SPHERE, 12);
    isosurf_error err;
    isosurf_decimate_options o = {0};
    CHECK(isosurf_mesh_decimate(&m, &o, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(strcmp(err.message,
                 "decimate: no target (target_ratio, target_triangles or max_error)") == 0);
    CHECK(isosurf_mesh_decimate(&m, NULL, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    o.target_ratio = 1.5;
    CHECK(isosurf_mesh_decimate(&m, &o, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(strcmp(err.message, "decimate: target_ratio 1.5 is not in (0, 1]") == 0);
    o = (isosurf_decimate_options){.max_error = -1};
    CHECK(isosurf_mesh_decimate(&m, &o, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    /* Out of memory at each allocation. */
    isosurf_mesh ref = mesh_copy(&m);
    o = (isosurf_decimate_options){.target_ratio = 0.3};
    CHECK_OK(isosurf_mesh_decimate(&ref, &o, &err), &err);
    int ok = 0;
    for (long budget = 0; budget < 40 && !ok; budget++) {
        test_alloc c = {.budget = budget};
        isosurf_allocator a = test_alloc_allocator(&c);
        isosurf_mesh t = mesh_copy(&m);
        o.allocator = &a;
        isosurf_status st = isosurf_mesh_decimate(&t, &o, &err);
        CHECK(c.live == 0);
        if (st == ISOSURF_OK) {
            ok = 1;
            CHECK(meshes_identical(&t, &ref));
        } else {
            CHECK(st == ISOSURF_ERR_NO_MEMORY);
            CHECK(t.triangle_count == m.triangle_count);
        }
        isosurf_mesh_free(&t);
    }
    CHECK(ok);
    isosurf_mesh_free(&ref);
    isosurf_mesh_free(&m);
}

int main(void)
{
    test_closed(ISOSURF_FIELD_SPHERE, 64);
    test_closed(ISOSURF_FIELD_TORUS, 64);
    test_error_bound();
    test_boundary();
    test_errors();
    return test_finish("test_mesh_decimate");
}

/*
 * test_self_intersect.c - isosurf_mesh_self_intersections and its
 * triangle-triangle test: hand-made crossing, touching, coplanar and
 * near-miss pairs; random pairs against a reference built from
 * segment-triangle tests; the grid count against brute force on
 * interpenetrating spheres; clean extracted meshes report 0; the same
 * report for every thread count.
 */
#include "../src/analyze/tri_tri.h"
#include "mesh_util.h"

static int tt(const double p[3][3], const double q[3][3])
{
    int r = isosurf__tri_tri_intersect(p, q);
    /* Symmetric and independent of the vertex order. */
    double p2[3][3], q2[3][3];
    memcpy(p2[0], p[2], sizeof p2[0]);
    memcpy(p2[1], p[0], sizeof p2[0]);
    memcpy(p2[2], p[1], sizeof p2[0]);
    memcpy(q2[0], q[1], sizeof q2[0]);
    memcpy(q2[1], q[0], sizeof q2[0]);
    memcpy(q2[2], q[2], sizeof q2[0]);
    CHECK(isosurf__tri_tri_intersect(q, p) == r);
    CHECK(isosurf__tri_tri_intersect(p2, q2) == r);
    return r;
}

static void test_pairs(void)
{
    const double base[3][3] = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}};
    /* Pierces the middle. */
    const double cross_[3][3] = {{0.5, 0.5, -1}, {0.5, 0.5, 1}, {1.5, 0.2, 0}};
    CHECK(tt(base, cross_) == 1);
    /* Parallel above. */
    const double above[3][3] = {{0, 0, 1}, {2, 0, 1}, {0, 2, 1}};
    CHECK(tt(base, above) == 0);
    /* Crosses the plane outside the triangle (beyond the hypotenuse). */
    const double beside[3][3] = {{1.6, 1.6, -1}, {1.6, 1.6, 1}, {3, 3, 0}};
    CHECK(tt(base, beside) == 0);
    /* Just beside the hypotenuse x + y = 2. */
    const double near[3][3] = {{1.0005, 1.0005, -1}, {1.0005, 1.0005, 1}, {3, 3, 0}};
    CHECK(tt(base, near) == 0);
    const double hit[3][3] = {{0.9995, 0.9995, -1}, {0.9995, 0.9995, 1}, {3, 3, 0}};
    CHECK(tt(base, hit) == 1);
    /* A vertex touching the face from above. */
    const double touch[3][3] = {{0.5, 0.5, 0}, {0.5, 0, 1}, {0, 0.5, 1}};
    CHECK(tt(base, touch) == 1);
    /* Coplanar: overlapping, inside, disjoint, sharing only an edge segment. */
    const double co_over[3][3] = {{1, 1, 0}, {3, 1, 0}, {1, 3, 0}};
    const double co_in[3][3] = {{0.2, 0.2, 0}, {0.5, 0.2, 0}, {0.2, 0.5, 0}};
    const double co_out[3][3] = {{3, 3, 0}, {4, 3, 0}, {3, 4, 0}};
    const double co_edge[3][3] = {{0.5, 0, 0}, {1.5, 0, 0}, {1, -1, 0}};
    CHECK(tt(base, co_over) == 1);
    CHECK(tt(base, co_in) == 1);
    CHECK(tt(base, co_out) == 0);
    CHECK(tt(base, co_edge) == 1);
    /* Edge-to-edge crossing in space (two edges meet at one point). */
    const double edge[3][3] = {{1, -1, 0}, {1, 1, 0}, {1, 0, -1}};
    CHECK(tt(base, edge) == 1);
}

/* Reference for triangles in general position: they meet iff an edge of
 * one crosses the other (segment-triangle with barycentric coordinates). */
static int seg_tri(const double a[3], const double b[3], const double t[3][3])
{
    double e1[3], e2[3], d[3], s[3], h[3], q[3];
    for (int k = 0; k < 3; k++) {
        e1[k] = t[1][k] - t[0][k];
        e2[k] = t[2][k] - t[0][k];
        d[k] = b[k] - a[k];
        s[k] = a[k] - t[0][k];
    }
    h[0] = d[1] * e2[2] - d[2] * e2[1];
    h[1] = d[2] * e2[0] - d[0] * e2[2];
    h[2] = d[0] * e2[1] - d[1] * e2[0];
    double det = e1[0] * h[0] + e1[1] * h[1] + e1[2] * h[2];
    if (fabs(det) < 1e-12)
        return 0;
    double u = (s[0] * h[0] + s[1] * h[1] + s[2] * h[2]) / det;
    q[0] = s[1] * e1[2] - s[2] * e1[1];
    q[1] = s[2] * e1[0] - s[0] * e1[2];
    q[2] = s[0] * e1[1] - s[1] * e1[0];
    double v = (d[0] * q[0] + d[1] * q[1] + d[2] * q[2]) / det;
    double w = (e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) / det;
    return u >= 0 && v >= 0 && u + v <= 1 && w >= 0 && w <= 1;
}

static int reference(const double p[3][3], const double q[3][3])
{
    for (int i = 0; i < 3; i++)
        if (seg_tri(p[i], p[(i + 1) % 3], q) || seg_tri(q[i], q[(i + 1) % 3], p))
            return 1;
    return 0;
}

static void test_random_pairs(void)
{
    uint64_t s = 99;
    int hits = 0, mismatches = 0;
    for (int trial = 0; trial < 20000; trial++) {
        double p[3][3], q[3][3];
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 3; k++) {
                p[i][k] = (double)(rng_next(&s) % 100000) / 50000.0;
                q[i][k] = (double)(rng_next(&s) % 100000) / 50000.0 + 0.5;
            }
        int r = isosurf__tri_tri_intersect(p, q);
        hits += r;
        mismatches += r != reference(p, q);
    }
    printf("random pairs: %d of 20000 intersect, %d mismatches\n", hits, mismatches);
    CHECK(hits > 1000 && hits < 19000);
    CHECK(mismatches == 0);
}

static isosurf_self_intersection_report self_x(const isosurf_mesh *m, int threads)
{
    isosurf_self_intersection_report r;
    isosurf_error err;
    CHECK_OK(isosurf_mesh_self_intersections(m, threads, NULL, &r, &err), &err);
    return r;
}

/* O(m^2) count with the same narrow phase. */
static size_t brute_force(const isosurf_mesh *m)
{
    size_t count = 0;
    for (uint32_t a = 0; a < m->triangle_count; a++)
        for (uint32_t b = a + 1; b < m->triangle_count; b++) {
            const uint32_t *ta = m->indices + 3 * (size_t)a, *tb = m->indices + 3 * (size_t)b;
            int shared = 0;
            for (int i = 0; i < 3; i++)
                shared |= ta[i] == tb[0] || ta[i] == tb[1] || ta[i] == tb[2];
            if (shared)
                continue;
            double p[3][3], q[3][3];
            for (int c = 0; c < 3; c++)
                for (int k = 0; k < 3; k++) {
                    p[c][k] = m->positions[3 * (size_t)ta[c] + k];
                    q[c][k] = m->positions[3 * (size_t)tb[c] + k];
                }
            count += (size_t)isosurf__tri_tri_intersect(p, q);
        }
    return count;
}

static void test_meshes(void)
{
    /* Clean extracted meshes, closed and open. */
    isosurf_field_kind kinds[] = {ISOSURF_FIELD_SPHERE, ISOSURF_FIELD_TORUS,
                                  ISOSURF_FIELD_GYROID, ISOSURF_FIELD_METABALLS};
    for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++) {
        isosurf_mesh m = field_mesh(kinds[i], 40);
        isosurf_self_intersection_report r = self_x(&m, 0);
        CHECK_MSG(r.count == 0 && r.example_count == 0, "%s: %zu self-intersections",
                  isosurf_field_get_info(kinds[i])->name, r.count);
        isosurf_mesh_free(&m);
    }

    /* Two crossing triangles. */
    static const float pos[] = {0, 0, 0, 2, 0, 0, 0, 2, 0, 0.5f, 0.5f, -1, 0.5f, 0.5f, 1,
                                1.5f, 0.2f, 0};
    static const uint32_t idx[] = {0, 1, 2, 3, 4, 5};
    isosurf_mesh two = mesh_from(pos, 6, idx, 2);
    isosurf_self_intersection_report r = self_x(&two, 1);
    CHECK(r.count == 1 && r.example_count == 1 && r.examples[0][0] == 0 &&
          r.examples[0][1] == 1);
    /* Sharing a vertex excludes the pair. */
    two.indices[3] = 0;
    r = self_x(&two, 1);
    CHECK(r.count == 0);
    isosurf_mesh_free(&two);

    /* Two interpenetrating spheres, and two apart. */
    isosurf_mesh s = field_mesh(ISOSURF_FIELD_SPHERE, 14);
    isosurf_mesh moved = mesh_copy(&s);
    for (size_t v = 0; v < moved.vertex_count; v++)
        moved.positions[3 * v] += 0.6f;
    isosurf_mesh both = mesh_concat(&s, &moved);
    r = self_x(&both, 1);
    size_t brute = brute_force(&both);
    printf("spheres at distance 0.6: %zu intersecting pairs (brute force %zu)\n", r.count, brute);
    CHECK(r.count > 0 && r.count == brute);
    CHECK(r.example_count == ISOSURF_SELF_INTERSECTION_EXAMPLES);
    for (size_t i = 0; i < r.example_count; i++) {
        CHECK(r.examples[i][0] < s.triangle_count && r.examples[i][1] >= s.triangle_count);
        if (i)
            CHECK(r.examples[i - 1][0] < r.examples[i][0] ||
                  (r.examples[i - 1][0] == r.examples[i][0] &&
                   r.examples[i - 1][1] < r.examples[i][1]));
    }
    for (int threads = 2; threads <= 4; threads++) {
        isosurf_self_intersection_report rt = self_x(&both, threads);
        CHECK(memcmp(&rt, &r, sizeof r) == 0);
    }
    isosurf_mesh_free(&both);
    for (size_t v = 0; v < moved.vertex_count; v++)
        moved.positions[3 * v] += 1.0f; /* now 1.6 apart: radius 0.75 each */
    both = mesh_concat(&s, &moved);
    r = self_x(&both, 0);
    CHECK(r.count == 0);
    isosurf_mesh_free(&both);
    isosurf_mesh_free(&moved);
    isosurf_mesh_free(&s);

    /* Errors. */
    static const uint32_t bad[] = {0, 1, 7, 3, 4, 5};
    isosurf_mesh m = mesh_from(pos, 6, bad, 2);
    isosurf_error err;
    CHECK(isosurf_mesh_self_intersections(&m, 1, NULL, &r, &err) == ISOSURF_ERR_FORMAT);
    CHECK(strcmp(err.message, "mesh: triangle 0 has index 7 but there are 6 vertices") == 0);
    isosurf_mesh_free(&m);
}

int main(void)
{
    test_pairs();
    test_random_pairs();
    test_meshes();
    return test_finish("test_self_intersect");
}

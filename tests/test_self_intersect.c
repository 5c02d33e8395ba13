/*
 * test_self_intersect.c - isosurf_mesh_self_intersections and its
 * triangle-triangle test: hand-made crossing, touching, coplanar and
 * near-miss pairs; random pairs against a reference built from
 * segment-triangle tests; the grid count against brute force on
 * interpenetrating spheres; clean extracted meshes report 0; the same
 * report for every thread count.
 */
#include "../src/core/tri_tri.h"
#include "mesh_util.h"

/* Exact orientation of integer points (|coordinate| < 2^20) in 128 bits. */
static int orient3d_int(const int64_t a[3], const int64_t b[3], const int64_t c[3],
                        const int64_t d[3])
{
    __int128 u[3], v[3], w[3];
    for (int k = 0; k < 3; k++) {
        u[k] = b[k] - a[k];
        v[k] = c[k] - a[k];
        w[k] = d[k] - a[k];
    }
    __int128 det = u[0] * (v[1] * w[2] - v[2] * w[1]) + u[1] * (v[2] * w[0] - v[0] * w[2]) +
                   u[2] * (v[0] * w[1] - v[1] * w[0]);
    return (det > 0) - (det < 0);
}

/* The filtered signs against exact integer arithmetic where the double
 * determinant cannot tell; the plane form must agree. */
static void test_predicates(void)
{
    /* Points a, b, c and d = a + s (b - a) + t (c - a) for small integers s, t,
     * some nudged by one grid step. */
    uint64_t seed = 2026;
    int zeros = 0, mismatches = 0, mismatches2 = 0;
    for (int trial = 0; trial < 200000; trial++) {
        int64_t ip[4][3];
        double p[4][3];
        int64_t s = (int64_t)(rng_next(&seed) % 4) - 1, t = (int64_t)(rng_next(&seed) % 4) - 1;
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 3; k++)
                ip[i][k] = (int64_t)(rng_next(&seed) % (1u << 20)) - (1 << 19);
        for (int k = 0; k < 3; k++) {
            int64_t nudge = (int64_t)(rng_next(&seed) % 7) - 3;
            ip[3][k] = ip[0][k] + s * (ip[1][k] - ip[0][k]) + t * (ip[2][k] - ip[0][k]) +
                       (nudge == 1 || nudge == -1 ? nudge : 0);
        }
        /* |coordinate| < 2^23 times 2^-12: floats; the double determinant
         * rounds (products of 2^73), so near zero only the exact stage can
         * tell the sign. */
        for (int i = 0; i < 4; i++)
            for (int k = 0; k < 3; k++)
                p[i][k] = ldexp((double)ip[i][k], -12);
        int want = orient3d_int(ip[0], ip[1], ip[2], ip[3]);
        int got = isosurf__orient3d(p[0], p[1], p[2], p[3]);
        isosurf__plane pl;
        isosurf__plane_of(p, &pl);
        zeros += want == 0;
        mismatches += got != want;
        mismatches2 += isosurf__plane_side(&pl, p, p[3]) != want;
        /* orient2d on the xy projection against the same integers. */
        __int128 l = (__int128)(ip[1][0] - ip[0][0]) * (ip[3][1] - ip[0][1]),
                 r = (__int128)(ip[1][1] - ip[0][1]) * (ip[3][0] - ip[0][0]);
        int want2 = (l > r) - (l < r);
        mismatches2 += isosurf__orient2d(p[0][0], p[0][1], p[1][0], p[1][1], p[3][0], p[3][1]) !=
                       want2;
    }
    printf("predicates: %d exact zeros of 200000, %d + %d mismatches\n", zeros, mismatches,
           mismatches2);
    CHECK(zeros > 10000);
    CHECK(mismatches == 0 && mismatches2 == 0);
    /* Huge and tiny float coordinates together (the exact stage's range):
     * d = a moved by one ulp along x, either way. */
    const float fa[3] = {1e38f, 1e-38f, 0}, fb[3] = {-1e38f, 3e-39f, 1},
                fc[3] = {1e-45f, 1e38f, -1e38f};
    double a[3], b[3], c[3], dm[3], dp[3];
    for (int k = 0; k < 3; k++) {
        a[k] = fa[k];
        b[k] = fb[k];
        c[k] = fc[k];
        dm[k] = dp[k] = fa[k];
    }
    dm[0] = nextafterf(fa[0], 0);
    dp[0] = nextafterf(fa[0], 3e38f);
    int sm = isosurf__orient3d(a, b, c, dm), sp = isosurf__orient3d(a, b, c, dp);
    CHECK(isosurf__orient3d(a, b, c, a) == 0);
    CHECK(sm != 0 && sm == -sp);
    /* d on the line through a and b is coplanar with any c. */
    double e[3] = {(double)-1e38f, (double)3e-39f, 1}; /* = b */
    CHECK(isosurf__orient3d(a, b, e, c) == 0);
}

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

static size_t pair_count(const float *pos, size_t nv, const uint32_t *idx, size_t nt)
{
    isosurf_mesh m = mesh_from(pos, nv, idx, nt);
    isosurf_self_intersection_report r = self_x(&m, 1);
    isosurf_mesh_free(&m);
    return r.count;
}

/* Neighbours through a vertex or an edge: only what they share, or more. */
static void test_neighbours(void)
{
    /* Vertex 0 = (0,0,0) shared; triangle 1 leaves the plane z = 0. */
    const float v[] = {0, 0, 0, 2, 0, 0, 0, 2, 0, 1, 1, 1, 1, 1, -1, 0, -1, 0, -1, -1, 0,
                       -1, 0, 1};
    const uint32_t touch_only[] = {0, 1, 2, 0, 3, 7}; /* above z = 0 but at vertex 0 */
    const uint32_t pierce[] = {0, 1, 2, 0, 3, 4};     /* edge 3-4 touches (1,1,0) */
    const uint32_t coplanar_out[] = {0, 1, 2, 0, 6, 5}; /* in z = 0, y < 0 */
    CHECK(pair_count(v, 8, touch_only, 2) == 0);
    CHECK(pair_count(v, 8, pierce, 2) == 1);
    CHECK(pair_count(v, 8, coplanar_out, 2) == 0);
    /* Coplanar, sharing vertex 0, the second's wedge inside the first's. */
    const float w[] = {0, 0, 0, 4, 0, 0, 0, 4, 0, 1, 1, 0, 2, 1, 0};
    const uint32_t wedge[] = {0, 1, 2, 0, 3, 4};
    CHECK(pair_count(w, 5, wedge, 2) == 1);
    /* A common edge 0-1: folded onto each other in one plane, opened flat,
     * bent out of the plane, and the same triangle twice (reversed). */
    const float e[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.5f, 2, 0, 0.5f, -1, 0, 0.5f, 1, 1};
    const uint32_t folded[] = {0, 1, 2, 1, 0, 3};
    const uint32_t flat[] = {0, 1, 2, 1, 0, 4};
    const uint32_t bent[] = {0, 1, 2, 1, 0, 5};
    const uint32_t twice[] = {0, 1, 2, 0, 2, 1};
    CHECK(pair_count(e, 6, folded, 2) == 1);
    CHECK(pair_count(e, 6, flat, 2) == 0);
    CHECK(pair_count(e, 6, bent, 2) == 0);
    CHECK(pair_count(e, 6, twice, 2) == 1);
}

/* O(m^2) count with the same narrow phase. */
static size_t brute_force(const isosurf_mesh *m)
{
    size_t count = 0;
    for (uint32_t a = 0; a < m->triangle_count; a++)
        for (uint32_t b = a + 1; b < m->triangle_count; b++) {
            const uint32_t *ta = m->indices + 3 * (size_t)a, *tb = m->indices + 3 * (size_t)b;
            double p[3][3], q[3][3];
            for (int c = 0; c < 3; c++)
                for (int k = 0; k < 3; k++) {
                    p[c][k] = m->positions[3 * (size_t)ta[c] + k];
                    q[c][k] = m->positions[3 * (size_t)tb[c] + k];
                }
            count += (size_t)isosurf__tri_pair_intersect(p, ta, q, tb);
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
    /* Sharing vertex 0, the second still pierces the first elsewhere (its
     * far edge ends at (1.5, 0.2, 0), inside the first): a pair. */
    two.indices[3] = 0;
    r = self_x(&two, 1);
    CHECK(r.count == 1);
    isosurf_mesh_free(&two);
    test_neighbours();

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
    test_predicates();
    test_pairs();
    test_random_pairs();
    test_meshes();
    return test_finish("test_self_intersect");
}

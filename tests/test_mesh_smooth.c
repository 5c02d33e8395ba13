/*
 * test_mesh_smooth.c - isosurf_mesh_smooth and isosurf_mesh_compute_normals:
 * Taubin keeps a sphere's volume while Laplacian shrinks it, the
 * displacement bound holds, rims of open meshes stay fixed, topology is
 * unchanged, output is the same for every thread count, normals are
 * area-weighted and outward, bad options and out-of-memory fail cleanly.
 */
#include "mesh_util.h"
#include "test_alloc.h"

static double max_move(const isosurf_mesh *a, const isosurf_mesh *b)
{
    double worst = 0;
    for (size_t v = 0; v < a->vertex_count; v++) {
        double d2 = 0;
        for (int k = 0; k < 3; k++) {
            double d = (double)a->positions[3 * v + k] - b->positions[3 * v + k];
            d2 += d * d;
        }
        if (d2 > worst)
            worst = d2;
    }
    return sqrt(worst);
}

static isosurf_mesh smoothed(const isosurf_mesh *src, isosurf_smooth_method method,
                             unsigned iterations, double bound, int threads)
{
    isosurf_mesh m = mesh_copy(src);
    isosurf_smooth_options o = {.method = method, .iterations = iterations,
                                .max_displacement = bound, .threads = threads};
    isosurf_error err;
    CHECK_OK(isosurf_mesh_smooth(&m, &o, &err), &err);
    return m;
}

static void test_sphere_volume(void)
{
    const size_t n = 48;
    isosurf_mesh base = field_mesh(ISOSURF_FIELD_SPHERE, n);
    isosurf_mesh_report r0 = mesh_report(&base);
    CHECK_CLOSED_MANIFOLD(r0, "sphere");
    isosurf_mesh taubin = smoothed(&base, ISOSURF_SMOOTH_TAUBIN, 50, 0, 1);
    isosurf_mesh lap = smoothed(&base, ISOSURF_SMOOTH_LAPLACIAN, 50, 0, 1);
    isosurf_mesh_report rt = mesh_report(&taubin), rl = mesh_report(&lap);
    double dt = (rt.volume - r0.volume) / r0.volume, dl = (rl.volume - r0.volume) / r0.volume;
    printf("sphere %zu^3: volume %.6f, Taubin 50: %+.3f%%, Laplacian 50: %+.3f%%\n", n,
           r0.volume, 100 * dt, 100 * dl);
    CHECK_MSG(fabs(dt) < 0.01, "Taubin changed the volume by %.3f%%", 100 * dt);
    CHECK_MSG(dl < -0.03, "Laplacian shrank the volume by only %.3f%%", -100 * dl);
    CHECK_MSG(fabs(dl) > 5 * fabs(dt), "Laplacian %.3f%% vs Taubin %.3f%%", dl, dt);
    /* Smoothing moves vertices, never the connectivity. */
    CHECK_CLOSED_MANIFOLD(rt, "taubin");
    CHECK(rt.triangles == r0.triangles && rt.euler == r0.euler && rt.genus == 0);
    CHECK(memcmp(taubin.indices, base.indices, base.triangle_count * 12) == 0);
    CHECK(max_move(&taubin, &base) > 0);

    /* The mean radius: Taubin stays on the sphere, Laplacian sinks inside. */
    double mean_r[2];
    const isosurf_mesh *ms[2] = {&taubin, &lap};
    for (int i = 0; i < 2; i++) {
        double sum = 0;
        for (size_t v = 0; v < ms[i]->vertex_count; v++) {
            const float *p = ms[i]->positions + 3 * v;
            sum += sqrt((double)p[0] * p[0] + (double)p[1] * p[1] + (double)p[2] * p[2]);
        }
        mean_r[i] = sum / (double)ms[i]->vertex_count;
    }
    CHECK_MSG(fabs(mean_r[0] - 0.75) < 0.003 * 0.75, "Taubin mean radius %g", mean_r[0]);
    CHECK_MSG(mean_r[1] < 0.99 * 0.75, "Laplacian mean radius %g", mean_r[1]);

    /* Normals recomputed: unit and outward on the smoothed sphere. */
    size_t bad = 0;
    for (size_t v = 0; v < taubin.vertex_count; v++) {
        const float *p = taubin.positions + 3 * v, *q = taubin.normals + 3 * v;
        double len = sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2]);
        double rr = sqrt((double)p[0] * p[0] + (double)p[1] * p[1] + (double)p[2] * p[2]);
        double cosang = (p[0] * q[0] + p[1] * q[1] + p[2] * q[2]) / rr;
        bad += fabs(len - 1) > 1e-5 || cosang < 0.95;
    }
    CHECK_MSG(bad == 0, "%zu smoothed normals not unit and radial", bad);

    /* The bound: a quarter voxel. */
    double voxel = 2.0 / (double)(n - 1), bound = 0.25 * voxel;
    isosurf_mesh bounded = smoothed(&base, ISOSURF_SMOOTH_LAPLACIAN, 50, bound, 1);
    double moved = max_move(&bounded, &base);
    CHECK_MSG(moved <= bound, "moved %g > bound %g", moved, bound);
    CHECK_MSG(moved > 0.9 * bound, "moved %g: the bound %g was never reached", moved, bound);
    CHECK_MSG(max_move(&lap, &base) > bound, "unbounded Laplacian moved less than the bound");
    isosurf_mesh_report rb = mesh_report(&bounded);
    CHECK(rb.volume > rl.volume);

    /* Same bytes for every thread count. */
    for (int threads = 2; threads <= 4; threads += 2) {
        isosurf_mesh t = smoothed(&base, ISOSURF_SMOOTH_TAUBIN, 50, 0, threads);
        CHECK_MSG(meshes_identical(&t, &taubin), "Taubin with %d threads differs", threads);
        isosurf_mesh_free(&t);
        t = smoothed(&base, ISOSURF_SMOOTH_LAPLACIAN, 50, bound, threads);
        CHECK_MSG(meshes_identical(&t, &bounded), "bounded Laplacian, %d threads", threads);
        isosurf_mesh_free(&t);
    }
    isosurf_mesh_free(&base);
    isosurf_mesh_free(&taubin);
    isosurf_mesh_free(&lap);
    isosurf_mesh_free(&bounded);
}

/* A 6x6-vertex grid in the plane z = 0 with interior heights: the rim
 * stays put, the interior flattens towards it. */
static void test_open_mesh(void)
{
    enum { G = 6 };
    float pos[G * G * 3];
    uint32_t idx[(G - 1) * (G - 1) * 6];
    size_t t = 0;
    for (int j = 0; j < G; j++)
        for (int i = 0; i < G; i++) {
            int rim = i == 0 || j == 0 || i == G - 1 || j == G - 1;
            pos[3 * (j * G + i)] = (float)i;
            pos[3 * (j * G + i) + 1] = (float)j;
            pos[3 * (j * G + i) + 2] = rim ? 0.0f : (float)((i * 7 + j * 3) % 5) - 2.0f;
        }
    for (int j = 0; j + 1 < G; j++)
        for (int i = 0; i + 1 < G; i++) {
            uint32_t a = (uint32_t)(j * G + i), b = a + 1, c = a + G, d = c + 1;
            uint32_t q[6] = {a, b, d, a, d, c};
            memcpy(idx + 6 * t++, q, sizeof q);
        }
    isosurf_mesh m = mesh_from(pos, G * G, idx, t * 2);
    isosurf_smooth_options o = {.method = ISOSURF_SMOOTH_LAPLACIAN, .iterations = 200};
    isosurf_error err;
    CHECK_OK(isosurf_mesh_smooth(&m, &o, &err), &err);
    double interior = 0;
    int rim_moved = 0;
    for (int j = 0; j < G; j++)
        for (int i = 0; i < G; i++) {
            const float *p = m.positions + 3 * (j * G + i);
            int rim = i == 0 || j == 0 || i == G - 1 || j == G - 1;
            if (rim)
                rim_moved |= p[0] != (float)i || p[1] != (float)j || p[2] != 0.0f;
            else
                interior = fmax(interior, fabs(p[2]));
        }
    CHECK_MSG(!rim_moved, "a boundary vertex moved");
    CHECK_MSG(interior < 0.01, "interior height %g after 200 Laplacian steps", interior);
    isosurf_mesh_free(&m);
}

/* Area weighting: at the corner of the unit tetrahedron, three right-angle
 * faces of area 1/2 with normals -x, -y, -z; the slanted face is not at it. */
static void test_normals(void)
{
    static const float pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 9, 9, 9};
    static const uint32_t idx[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    isosurf_mesh m = mesh_from(pos, 5, idx, 4);
    isosurf_error err;
    CHECK_OK(isosurf_mesh_compute_normals(&m, 1, NULL, &err), &err);
    CHECK(m.normals != NULL);
    double s = 1 / sqrt(3.0);
    CHECK_NEAR(m.normals[0], -s, 1e-6);
    CHECK_NEAR(m.normals[1], -s, 1e-6);
    CHECK_NEAR(m.normals[2], -s, 1e-6);
    /* Vertex 1 at (1,0,0): faces -z (area 1/2), -y (1/2), slanted (sqrt(3)/2):
     * sum of cross products (0,0,-1) + (0,-1,0) + (1,1,1) = (1, 0, 0). */
    CHECK_NEAR(m.normals[3], 1, 1e-6);
    CHECK_NEAR(m.normals[4], 0, 1e-6);
    CHECK_NEAR(m.normals[5], 0, 1e-6);
    /* The unused vertex gets zero. */
    CHECK(m.normals[12] == 0 && m.normals[13] == 0 && m.normals[14] == 0);
    isosurf_mesh_free(&m);
}

static void test_errors(void)
{
    static const float pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    static const uint32_t idx[] = {0, 1, 2};
    isosurf_mesh m = mesh_from(pos, 3, idx, 1);
    isosurf_error err;
    isosurf_smooth_options o = {.lambda = 1.5};
    CHECK(isosurf_mesh_smooth(&m, &o, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(strcmp(err.message, "smooth: lambda 1.5 is not in (0, 1]") == 0);
    o = (isosurf_smooth_options){.mu = -0.3};
    CHECK(isosurf_mesh_smooth(&m, &o, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    CHECK(strcmp(err.message, "smooth: mu -0.3 is not in [-1, -lambda) = [-1, -0.5)") == 0);
    o = (isosurf_smooth_options){.max_displacement = -1};
    CHECK(isosurf_mesh_smooth(&m, &o, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    o = (isosurf_smooth_options){.method = (isosurf_smooth_method)7};
    CHECK(isosurf_mesh_smooth(&m, &o, &err) == ISOSURF_ERR_INVALID_ARGUMENT);
    m.indices[2] = 3;
    CHECK(isosurf_mesh_smooth(&m, NULL, &err) == ISOSURF_ERR_FORMAT);
    CHECK(strcmp(err.message, "mesh: triangle 0 has index 3 but there are 3 vertices") == 0);
    CHECK(isosurf_mesh_compute_normals(&m, 0, NULL, &err) == ISOSURF_ERR_FORMAT);
    isosurf_mesh_free(&m);
}

/* Every allocation failing in turn: NO_MEMORY, no leak, positions intact. */
static void test_out_of_memory(void)
{
    isosurf_mesh base = field_mesh(ISOSURF_FIELD_TORUS, 16);
    isosurf_mesh ref = smoothed(&base, ISOSURF_SMOOTH_TAUBIN, 3, 0, 1);
    int reached_ok = 0;
    for (long budget = 0; budget < 16 && !reached_ok; budget++) {
        test_alloc c = {.budget = budget};
        isosurf_allocator a = test_alloc_allocator(&c);
        isosurf_mesh m = mesh_copy(&base);
        isosurf_smooth_options o = {.iterations = 3, .threads = 1, .allocator = &a};
        isosurf_error err;
        isosurf_status st = isosurf_mesh_smooth(&m, &o, &err);
        CHECK(c.live == 0);
        if (st == ISOSURF_OK) {
            reached_ok = 1;
            CHECK(meshes_identical(&m, &ref));
        } else {
            CHECK(st == ISOSURF_ERR_NO_MEMORY);
            CHECK(memcmp(m.positions, base.positions, base.vertex_count * 12) == 0);
        }
        isosurf_mesh_free(&m);
    }
    CHECK(reached_ok);
    isosurf_mesh_free(&base);
    isosurf_mesh_free(&ref);
}

int main(void)
{
    test_sphere_volume();
    test_open_mesh();
    test_normals();
    test_errors();
    test_out_of_memory();
    return test_finish("test_mesh_smooth");
}

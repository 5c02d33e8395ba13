/*
 * test_grid_intersections.c - meshes of mc and mt never cross themselves
 * (issue 28), counted with the exact, CGAL-equal rule of
 * isosurf_mesh_self_intersections: every one of the 256 sign patterns of one
 * cell with random magnitudes (a quarter of the samples exactly at the
 * level), 10,000 random small grids (2-5 samples a side, values on a coarse
 * integer lattice so that many tie with the level, or continuous), the
 * three-valued volumes of extract_util.h (a third of the samples at the
 * level) and noise fields of 40 seeds. mc33's counts on the same inputs are
 * printed, not asserted: its tunnel and interior-vertex cells still cross
 * (docs/methods.md).
 */
#include "extract_util.h"

static size_t crossings(const isosurf_volume *v, double level, isosurf_method method)
{
    isosurf_extract_options o = {0};
    o.method = method;
    o.flags = ISOSURF_EXTRACT_NO_NORMALS;
    o.threads = 1;
    isosurf_mesh m;
    isosurf_error err;
    if (isosurf_extract(v, level, &o, &m, &err) != ISOSURF_OK) {
        fprintf(stderr, "extract: %s\n", err.message);
        exit(2);
    }
    isosurf_self_intersection_report r;
    if (isosurf_mesh_self_intersections(&m, 1, NULL, &r, &err) != ISOSURF_OK) {
        fprintf(stderr, "self-intersections: %s\n", err.message);
        exit(2);
    }
    isosurf_mesh_free(&m);
    return r.count;
}

static isosurf_volume_data f32_grid(size_t nx, size_t ny, size_t nz)
{
    isosurf_volume_data v;
    isosurf_error err;
    if (isosurf_volume_data_alloc(&v, ISOSURF_F32, nx, ny, nz, NULL, &err)) {
        fprintf(stderr, "alloc: %s\n", err.message);
        exit(2);
    }
    return v;
}

static const isosurf_method methods[3] = {ISOSURF_METHOD_MC, ISOSURF_METHOD_MT,
                                          ISOSURF_METHOD_MC33};
static const char *names[3] = {"mc", "mt", "mc33"};

int main(void)
{
    size_t total[3] = {0, 0, 0};
    uint64_t s = 28;
    /* 256 sign patterns x 16 magnitudes on one cell, level 0, inside f >= 0. */
    for (unsigned code = 0; code < 256; code++)
        for (int rep = 0; rep < 16; rep++) {
            isosurf_volume_data v = f32_grid(2, 2, 2);
            float *d = v.data;
            for (int c = 0; c < 8; c++) {
                float u = (float)(rng_next(&s) % 1000 + 1) / 1000.0f;
                if (rng_next(&s) % 4 == 0)
                    u = (code >> c) & 1 ? 0.0f : 1e-6f;
                d[c] = (code >> c) & 1 ? u : -u;
            }
            for (int m = 0; m < 3; m++)
                total[m] += crossings(&v.view, 0.0, methods[m]);
            isosurf_volume_data_free(&v);
        }
    printf("256 patterns x 16: mc %zu, mt %zu, mc33 %zu crossing pairs\n", total[0], total[1],
           total[2]);
    /* 10,000 random small grids. */
    size_t grids[3] = {0, 0, 0};
    for (int trial = 0; trial < 10000; trial++) {
        size_t n[3];
        for (int a = 0; a < 3; a++)
            n[a] = 2 + rng_next(&s) % 4;
        isosurf_volume_data v = f32_grid(n[0], n[1], n[2]);
        float *d = v.data;
        for (size_t i = 0; i < n[0] * n[1] * n[2]; i++)
            d[i] = trial % 2 ? (float)((int)(rng_next(&s) % 5) - 2)
                             : (float)((double)(rng_next(&s) % 20001) / 10000.0 - 1.0);
        for (int m = 0; m < 3; m++)
            grids[m] += crossings(&v.view, 0.0, methods[m]);
        isosurf_volume_data_free(&v);
    }
    printf("10000 small grids: mc %zu, mt %zu, mc33 %zu crossing pairs\n", grids[0], grids[1],
           grids[2]);
    /* Three-valued volumes and noise fields. */
    size_t more[3] = {0, 0, 0};
    uint64_t t = 7;
    for (int trial = 0; trial < 200; trial++) {
        isosurf_volume_data v = make_ternary(&t, trial);
        for (int m = 0; m < 3; m++)
            more[m] += crossings(&v.view, 1.0, methods[m]);
        isosurf_volume_data_free(&v);
    }
    for (uint64_t seed = 1; seed <= 40; seed++) {
        isosurf_volume_data v = make_field(ISOSURF_FIELD_NOISE, 24, seed);
        for (int m = 0; m < 3; m++)
            for (int l = -1; l <= 1; l++)
                more[m] += crossings(&v.view, 0.15 * l, methods[m]);
        isosurf_volume_data_free(&v);
    }
    printf("ternary volumes and noise: mc %zu, mt %zu, mc33 %zu crossing pairs\n", more[0],
           more[1], more[2]);
    for (int m = 0; m < 2; m++) {
        CHECK_MSG(total[m] == 0 && grids[m] == 0 && more[m] == 0, "%s crosses itself", names[m]);
    }
    return test_finish("test_grid_intersections");
}

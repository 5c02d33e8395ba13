/* methods.c - one row per extraction method on one volume, for the methods
 * table (bench/methods.sh writes bench/methods.md; issue 5). Built only by
 * bench/CMakeLists.txt.
 *
 *   methods field:NAME:N NAME        the synthetic field NAME sampled on an
 *                                    N^3 grid (f32), at its natural level
 *   methods FILE LABEL LEVEL         a volume file at LEVEL
 *
 * For each method (mc, mc33, mt, sn, sn --relax 10, dc, mdc) prints a
 * Markdown table row: volume, method, triangles, extraction time (the best
 * of METHODS_RUNS runs, default 3, on METHODS_THREADS threads, default 1,
 * normals on: on a shared machine the best run is the least disturbed one,
 * and one thread is not slowed by waiting for a descheduled other), closed (no boundary
 * or non-manifold edge), non-manifold edges and vertices, and for the fields
 * the distance of the vertices to the true surface in grid spacings h: mean
 * and max of |f(v) - level| / |grad f(v)| with the analytic f and gradient
 * (isosurf_field_eval). For sphere, torus and box f is a signed distance
 * (|grad f| = 1), so that is the exact distance; for csg (the max of two
 * signed distances) it is exact outside the solid and a lower bound inside
 * near the crease; for gyroid and metaballs it is the first-order estimate.
 * dc and mdc use Hermite data from the samples only (no exact field). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "isosurf.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

typedef struct method_row {
    const char *label;
    isosurf_method method;
    unsigned relax;
} method_row;

static const method_row rows[] = {
    {"mc", ISOSURF_METHOD_MC, 0},  {"mc33", ISOSURF_METHOD_MC33, 0},
    {"mt", ISOSURF_METHOD_MT, 0},  {"sn", ISOSURF_METHOD_SN, 0},
    {"sn --relax 10", ISOSURF_METHOD_SN, 10},
    {"dc", ISOSURF_METHOD_DC, 0},  {"mdc", ISOSURF_METHOD_MDC, 0},
};

/* Mean and max over the vertices of |f(v) - level| / |grad f(v)| / h. */
static void field_distance(isosurf_field_kind kind, double level, double h, const isosurf_mesh *m,
                           double *mean, double *max)
{
    double sum = 0, top = 0;
    size_t n = 0;
    for (size_t v = 0; v < m->vertex_count; v++) {
        double p[3] = {m->positions[3 * v], m->positions[3 * v + 1], m->positions[3 * v + 2]};
        double f, g[3];
        isosurf_error err;
        if (isosurf_field_eval(kind, 0, p, &f, g, &err))
            continue;
        double gl = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
        if (!(gl > 0))
            continue;
        double d = fabs(f - level) / gl / h;
        sum += d;
        top = d > top ? d : top;
        n++;
    }
    *mean = n ? sum / (double)n : NAN;
    *max = n ? top : NAN;
}

int main(int argc, char **argv)
{
    isosurf_volume_data data;
    isosurf_volume view;
    isosurf_error err;
    isosurf_field_kind kind = ISOSURF_FIELD_SPHERE;
    int is_field = 0;
    double level;
    const char *label;
    if (argc == 3 && strncmp(argv[1], "field:", 6) == 0) {
        char name[64];
        const char *colon = strchr(argv[1] + 6, ':');
        size_t len = colon ? (size_t)(colon - (argv[1] + 6)) : 0;
        if (!colon || len >= sizeof name) {
            fprintf(stderr, "methods: bad field spec %s (want field:NAME:N)\n", argv[1]);
            return 2;
        }
        memcpy(name, argv[1] + 6, len);
        name[len] = 0;
        size_t n = (size_t)strtoul(colon + 1, NULL, 10);
        if (!isosurf_field_parse(name, &kind)) {
            fprintf(stderr, "methods: unknown field %s\n", name);
            return 2;
        }
        if (isosurf_field_generate(kind, n, 0, &data, NULL, &err)) {
            fprintf(stderr, "methods: %s\n", err.message);
            return 1;
        }
        view = data.view;
        level = isosurf_field_get_info(kind)->level;
        is_field = 1;
        label = argv[2];
    } else if (argc == 4) {
        if (isosurf_read_volume(argv[1], NULL, &data, &err)) {
            fprintf(stderr, "methods: %s\n", err.message);
            return 1;
        }
        view = data.view;
        label = argv[2];
        level = strtod(argv[3], NULL);
    } else {
        fprintf(stderr, "usage: methods field:NAME:N LABEL | methods FILE LABEL LEVEL\n");
        return 2;
    }
    int runs = getenv("METHODS_RUNS") ? atoi(getenv("METHODS_RUNS")) : 3;
    if (runs < 1 || runs > 99)
        runs = 3;
    int threads = getenv("METHODS_THREADS") ? atoi(getenv("METHODS_THREADS")) : 1;
    double h = view.spacing[0];
    for (size_t r = 0; r < sizeof rows / sizeof rows[0]; r++) {
        isosurf_extract_options o = {0};
        o.method = rows[r].method;
        o.sn.relax_iterations = rows[r].relax;
        o.threads = threads;
        double t[99];
        isosurf_mesh m;
        for (int k = 0; k < runs; k++) {
            double t0 = now();
            if (isosurf_extract(&view, level, &o, &m, &err)) {
                fprintf(stderr, "methods: %s %s: %s\n", label, rows[r].label, err.message);
                return 1;
            }
            t[k] = now() - t0;
            if (k + 1 < runs)
                isosurf_mesh_free(&m);
        }
        qsort(t, (size_t)runs, sizeof t[0], cmp_double);
        isosurf_mesh_report rep;
        if (isosurf_mesh_check(&m, &rep, NULL, &err)) {
            fprintf(stderr, "methods: check: %s\n", err.message);
            return 1;
        }
        printf("| %s | %s | %zu | %.1f | %s | %zu | %zu |", label, rows[r].label, m.triangle_count,
               1e3 * t[0], rep.closed ? "yes" : "no", rep.nonmanifold_edges,
               rep.nonmanifold_vertices);
        if (is_field && kind != ISOSURF_FIELD_NOISE) {
            double mean, max;
            field_distance(kind, level, h, &m, &mean, &max);
            printf(" %.4f | %.4f |\n", mean, max);
        } else {
            printf(" | |\n");
        }
        fflush(stdout);
        isosurf_mesh_free(&m);
    }
    isosurf_volume_data_free(&data);
    return 0;
}

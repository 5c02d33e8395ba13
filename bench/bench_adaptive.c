/*
 * bench_adaptive.c - adaptive dual contouring (dc.adaptive_tolerance, the
 * octree of src/extract/dc_octree.c) against uniform dc on the synthetic
 * fields: triangles, wall time (best of --runs, --threads threads), the
 * sampled symmetric Hausdorff distance and the mean distance to the uniform
 * mesh (hausdorff.c: area-uniform samples plus vertices, both ways, after
 * dropping unreferenced vertices: dc gives a vertex to every active cell,
 * also to border cells whose crossed edges all lie on the grid's faces and
 * so get no quad), and
 * whether the mesh is closed with uniform dc's Euler characteristic. Box and
 * csg get exact Hermite data (isosurf_field_eval), as `isosurf extract`
 * gives gen:box and gen:csg. Prints a Markdown table.
 *
 * usage: bench_adaptive [--runs N] [--threads N] [--samples N]
 *                       [--tolerances T1,T2,...] [FIELD:N ...]
 * (default: 3 runs, 1 thread, 200000 samples, 1e-6,1e-5,1e-4,1e-3,
 * sphere:128 box:128 csg:128 gyroid:128)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../tests/field_callback.h"
#include "hausdorff.h"
#include "isosurf.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void die(const char *what, const isosurf_error *err)
{
    fprintf(stderr, "bench_adaptive: %s: %s\n", what, err->message);
    exit(1);
}

/* Best wall time of `runs` extractions; the last mesh kept in *out. */
static double timed(const isosurf_volume *v, double level, const isosurf_extract_options *o,
                    int runs, isosurf_mesh *out)
{
    double best = INFINITY;
    isosurf_error err;
    for (int r = 0; r < runs; r++) {
        isosurf_mesh m;
        double t0 = now();
        if (isosurf_extract(v, level, o, &m, &err))
            die("extract", &err);
        double t = now() - t0;
        best = t < best ? t : best;
        if (r + 1 < runs)
            isosurf_mesh_free(&m);
        else
            *out = m;
    }
    return best;
}

int main(int argc, char **argv)
{
    int runs = 3, threads = 1;
    size_t samples = 200000;
    double tol[16] = {1e-6, 1e-5, 1e-4, 1e-3};
    int ntol = 4;
    const char *list[32];
    int nl = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--runs") == 0 && i + 1 < argc)
            runs = atoi(argv[++i]);
        else if (strcmp(argv[i], "--threads") == 0 && i + 1 < argc)
            threads = atoi(argv[++i]);
        else if (strcmp(argv[i], "--samples") == 0 && i + 1 < argc)
            samples = (size_t)atol(argv[++i]);
        else if (strcmp(argv[i], "--tolerances") == 0 && i + 1 < argc) {
            ntol = 0;
            for (char *s = argv[++i]; *s && ntol < 16;) {
                char *end;
                tol[ntol++] = strtod(s, &end);
                s = *end == ',' ? end + 1 : end;
                if (end == s && *s)
                    break;
            }
        } else if (nl < 32)
            list[nl++] = argv[i];
    }
    if (runs < 1)
        runs = 1;
    static const char *const defaults[] = {"sphere:128", "box:128", "csg:128", "gyroid:128"};
    if (nl == 0)
        for (int i = 0; i < 4; i++)
            list[nl++] = defaults[i];

    printf("| field | n | TOL | triangles | vs uniform | time (s) | Hausdorff | mean dist | "
           "Hausdorff / h | closed | Euler |\n");
    printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|\n");
    for (int f = 0; f < nl; f++) {
        char name[64];
        size_t n = 0;
        if (sscanf(list[f], "%63[^:]:%zu", name, &n) != 2) {
            fprintf(stderr, "bench_adaptive: expected FIELD:N, got '%s'\n", list[f]);
            return 2;
        }
        isosurf_field_kind kind;
        if (!isosurf_field_parse(name, &kind)) {
            fprintf(stderr, "bench_adaptive: unknown field '%s'\n", name);
            return 2;
        }
        isosurf_volume_data v;
        isosurf_error err;
        if (isosurf_field_generate(kind, n, 0, &v, NULL, &err))
            die("field", &err);
        double level = isosurf_field_get_info(kind)->level, h = v.view.spacing[0];
        field_user user = {kind};
        isosurf_extract_options o = {.method = ISOSURF_METHOD_DC, .threads = threads};
        if (kind == ISOSURF_FIELD_BOX || kind == ISOSURF_FIELD_CSG) {
            o.dc.field = exact_field;
            o.dc.field_user = &user;
        }
        isosurf_mesh uni;
        double tu = timed(&v.view, level, &o, runs, &uni);
        isosurf_mesh_report ur;
        if (isosurf_mesh_check(&uni, &ur, NULL, &err) ||
            isosurf_mesh_weld(&uni, 0.0, NULL, NULL, &err))
            die("check", &err);
        printf("| %s | %zu | uniform | %zu | 1 | %.3f | | | | %s | %lld |\n", name, n,
               uni.triangle_count, tu, ur.closed ? "yes" : "no", ur.euler);
        for (int t = 0; t < ntol; t++) {
            isosurf_extract_options ao = o;
            ao.dc.adaptive_tolerance = tol[t];
            isosurf_mesh m;
            double ta = timed(&v.view, level, &ao, runs, &m);
            isosurf_mesh_report r;
            if (isosurf_mesh_check(&m, &r, NULL, &err) ||
                isosurf_mesh_weld(&m, 0.0, NULL, NULL, &err))
                die("check", &err);
            distance_stats a = sampled_distance(&m, &uni, samples, 1);
            distance_stats b = sampled_distance(&uni, &m, samples, 2);
            double hmax = fmax(a.max, b.max), hmean = 0.5 * (a.mean + b.mean);
            printf("| %s | %zu | %g | %zu | %.3f | %.3f | %.2e | %.2e | %.3f | %s | %lld |\n",
                   name, n, tol[t], m.triangle_count,
                   (double)m.triangle_count / (double)uni.triangle_count, ta, hmax, hmean,
                   hmax / h, r.closed ? "yes" : "no", r.euler);
            isosurf_mesh_free(&m);
        }
        isosurf_mesh_free(&uni);
        isosurf_volume_data_free(&v);
    }
    return 0;
}

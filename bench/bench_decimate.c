/*
 * bench_decimate.c - isosurf_mesh_decimate against meshoptimizer's
 * meshopt_simplify on the same extracted meshes at the same triangle counts:
 * CPU time (best of --runs) and the sampled symmetric Hausdorff distance to the
 * original mesh (max and mean over area-uniform samples plus vertices, both
 * ways), plus whether the result is still closed and manifold with the same
 * Euler characteristic. Prints a Markdown table.
 *
 * meshopt_simplify gets target_index_count = 3 * (isosurf's triangle count)
 * and target_error 1 (no error limit), with meshopt_SimplifyLockBorder for
 * meshes with a boundary, as isosurf keeps boundaries.
 *
 * usage: bench_decimate [--runs N] [--samples N] [--threads N] [--ratios R,R]
 * [FIELD:N ...] (default sphere:128 torus:128 metaballs:128 gyroid:96, ratios
 * 0.1 and 0.02). With --threads N > 1 (isosurf's threads; meshopt_simplify
 * is serial) every time is wall-clock time instead of CPU time.
 */
#include <math.h>
#include <meshoptimizer.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hausdorff.h"
#include "isosurf.h"

/* CPU time of this thread: both simplifiers are serial, and the machine
 * may be shared, so this is steadier than wall time. */
static int bench_threads = 1;

static double now(void)
{
    struct timespec ts;
    clock_gettime(bench_threads > 1 ? CLOCK_MONOTONIC : CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void die(const char *what, const isosurf_error *err)
{
    fprintf(stderr, "bench_decimate: %s: %s\n", what, err->message);
    exit(1);
}

static isosurf_mesh copy_mesh(const isosurf_mesh *src)
{
    isosurf_mesh m;
    isosurf_error err;
    if (isosurf_mesh_alloc(&m, src->vertex_count, src->triangle_count, 0, NULL, &err))
        die("alloc", &err);
    memcpy(m.positions, src->positions, src->vertex_count * 12);
    memcpy(m.indices, src->indices, src->triangle_count * 12);
    return m;
}

typedef struct result {
    size_t triangles;
    double seconds, hmax, hmean;
    int closed_manifold;
    long long euler;
} result;

static void measure(const isosurf_mesh *orig, const isosurf_mesh *simp, size_t samples,
                    result *r)
{
    distance_stats a = sampled_distance(orig, simp, samples, 1);
    distance_stats b = sampled_distance(simp, orig, samples, 2);
    r->hmax = fmax(a.max, b.max);
    r->hmean = 0.5 * (a.mean + b.mean);
    isosurf_mesh_report rep;
    isosurf_error err;
    if (isosurf_mesh_check(simp, &rep, NULL, &err))
        die("check", &err);
    r->closed_manifold = rep.boundary_edges == 0 && rep.nonmanifold_edges == 0 &&
                         rep.nonmanifold_vertices == 0 && rep.degenerate_triangles == 0;
    r->euler = rep.euler;
    r->triangles = simp->triangle_count;
}

static void run_isosurf(const isosurf_mesh *orig, double ratio, int runs, size_t samples,
                        result *r, isosurf_mesh *keep)
{
    r->seconds = INFINITY;
    for (int i = 0; i < runs; i++) {
        isosurf_mesh m = copy_mesh(orig);
        isosurf_decimate_options o = {.target_ratio = ratio, .threads = bench_threads};
        isosurf_error err;
        double t0 = now();
        if (isosurf_mesh_decimate(&m, &o, &err))
            die("decimate", &err);
        double t = now() - t0;
        r->seconds = fmin(r->seconds, t);
        if (i + 1 < runs)
            isosurf_mesh_free(&m);
        else
            *keep = m;
    }
    measure(orig, keep, samples, r);
}

static void run_meshopt(const isosurf_mesh *orig, size_t target_tris, int lock_border, int runs,
                        size_t samples, result *r)
{
    unsigned *dst = malloc(orig->triangle_count * 3 * sizeof *dst);
    size_t count = 0;
    r->seconds = INFINITY;
    for (int i = 0; i < runs; i++) {
        double t0 = now();
        count = meshopt_simplify(dst, orig->indices, orig->triangle_count * 3, orig->positions,
                                 orig->vertex_count, 12, target_tris * 3, 1.0f,
                                 lock_border ? meshopt_SimplifyLockBorder : 0, NULL);
        r->seconds = fmin(r->seconds, now() - t0);
    }
    isosurf_mesh m = copy_mesh(orig);
    memcpy(m.indices, dst, count * sizeof *dst);
    m.triangle_count = count / 3;
    free(dst);
    measure(orig, &m, samples, r);
    isosurf_mesh_free(&m);
}

int main(int argc, char **argv)
{
    int runs = 3;
    size_t samples = 200000;
    const char *def[] = {"sphere:128", "torus:128", "metaballs:128", "gyroid:96"};
    const char **specs = def;
    int nspecs = 4;
    const char *list[64];
    int nl = 0;
    double ratios[8] = {0.1, 0.02};
    size_t nratios = 2;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--runs") == 0 && i + 1 < argc)
            runs = atoi(argv[++i]);
        else if (strcmp(argv[i], "--samples") == 0 && i + 1 < argc)
            samples = (size_t)atol(argv[++i]);
        else if (strcmp(argv[i], "--threads") == 0 && i + 1 < argc)
            bench_threads = atoi(argv[++i]);
        else if (strcmp(argv[i], "--ratios") == 0 && i + 1 < argc) {
            nratios = 0;
            for (char *r = strtok(argv[++i], ","); r && nratios < 8; r = strtok(NULL, ","))
                ratios[nratios++] = atof(r);
        }
        else if (nl < 64)
            list[nl++] = argv[i];
    }
    if (nl) {
        specs = list;
        nspecs = nl;
    }
    printf("| mesh | triangles | ratio | tool | triangles out | %s | Hausdorff max | "
           "mean distance | closed+manifold, same Euler |\n",
           bench_threads > 1 ? "wall time (s)" : "CPU time (s)");
    printf("|---|---|---|---|---|---|---|---|---|\n");
    for (int s = 0; s < nspecs; s++) {
        char name[64];
        snprintf(name, sizeof name, "%s", specs[s]);
        char *colon = strchr(name, ':');
        size_t n = colon ? (size_t)atol(colon + 1) : 128;
        if (colon)
            *colon = '\0';
        isosurf_field_kind kind;
        if (!isosurf_field_parse(name, &kind)) {
            fprintf(stderr, "bench_decimate: unknown field '%s'\n", name);
            return 2;
        }
        isosurf_volume_data v;
        isosurf_mesh orig;
        isosurf_error err;
        isosurf_extract_options eo = {.flags = ISOSURF_EXTRACT_NO_NORMALS};
        if (isosurf_field_generate(kind, n, 0, &v, NULL, &err) ||
            isosurf_extract(&v.view, isosurf_field_get_info(kind)->level, &eo, &orig, &err))
            die(specs[s], &err);
        isosurf_volume_data_free(&v);
        isosurf_mesh_report r0;
        if (isosurf_mesh_check(&orig, &r0, NULL, &err))
            die("check", &err);
        int open = r0.boundary_edges > 0;
        for (size_t k = 0; k < nratios; k++) {
            result ri, rm;
            isosurf_mesh simp;
            run_isosurf(&orig, ratios[k], runs, samples, &ri, &simp);
            isosurf_mesh_free(&simp);
            run_meshopt(&orig, ri.triangles, open, runs, samples, &rm);
            const result *rs[2] = {&ri, &rm};
            char tool0[32];
            snprintf(tool0, sizeof tool0, bench_threads > 1 ? "isosurf, %d threads" : "isosurf",
                     bench_threads);
            const char *tools[2] = {tool0, "meshopt_simplify"};
            for (int t = 0; t < 2; t++)
                printf("| %s | %zu | %g | %s | %zu | %.4f | %.4g | %.3g | %s |\n", specs[s],
                       orig.triangle_count, ratios[k], tools[t], rs[t]->triangles,
                       rs[t]->seconds, rs[t]->hmax, rs[t]->hmean,
                       open ? (rs[t]->euler == r0.euler ? "open, same Euler" : "open, Euler changed")
                            : (rs[t]->closed_manifold && rs[t]->euler == r0.euler ? "yes" : "no"));
            fflush(stdout);
        }
        isosurf_mesh_free(&orig);
    }
    return 0;
}

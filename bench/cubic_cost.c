/*
 * cubic_cost.c - what ISOSURF_INTERP_CUBIC costs (issue 31): isosurf_extract
 * with interp linear and cubic, alternating in one process (so the load of
 * a shared machine falls on both alike), at 1 and 2 threads, normals on;
 * the median of CUBIC_COST_RUNS (default 5) runs each, wall and CPU time,
 * and the ratio cubic / linear. bench/cubic_cost.sh runs it on the bench
 * volumes.
 *   cubic_cost METHOD[,METHOD...] SPEC...
 * SPEC: gen:NAME:N (the field at its natural level) or PATH@LEVEL.
 */
#include <isosurf.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(clockid_t id)
{
    struct timespec t;
    clock_gettime(id, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static int load(const char *spec, isosurf_volume_data *d, double *level, char *name, size_t cap)
{
    isosurf_error err;
    if (strncmp(spec, "gen:", 4) == 0) {
        char kind_name[64];
        size_t n = 0;
        const char *colon = strrchr(spec + 4, ':');
        if (!colon || (size_t)(colon - spec - 4) >= sizeof kind_name)
            return 0;
        memcpy(kind_name, spec + 4, (size_t)(colon - spec - 4));
        kind_name[colon - spec - 4] = 0;
        n = (size_t)atol(colon + 1);
        isosurf_field_kind kind;
        if (!isosurf_field_parse(kind_name, &kind) ||
            isosurf_field_generate(kind, n, 0, d, NULL, &err) != ISOSURF_OK)
            return 0;
        *level = isosurf_field_get_info(kind)->level;
        snprintf(name, cap, "%s%zu", kind_name, n);
        return 1;
    }
    const char *at = strrchr(spec, '@');
    if (!at)
        return 0;
    char path[4096];
    snprintf(path, sizeof path, "%.*s", (int)(at - spec), spec);
    *level = atof(at + 1);
    if (isosurf_read_volume(path, NULL, d, &err) != ISOSURF_OK) {
        fprintf(stderr, "cubic_cost: %s\n", err.message);
        return 0;
    }
    const char *base = strrchr(path, '/');
    snprintf(name, cap, "%s@%g", base ? base + 1 : path, *level);
    return 1;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: cubic_cost METHOD[,METHOD...] SPEC...\n");
        return 2;
    }
    const char *env = getenv("CUBIC_COST_RUNS");
    int runs = env && *env ? atoi(env) : 5;
    if (runs < 1 || runs > 99)
        runs = 5;
    printf("| volume | method | threads | linear ms | cubic ms | ratio (wall) | ratio (CPU) |\n");
    printf("|---|---|---:|---:|---:|---:|---:|\n");
    for (int s = 2; s < argc; s++) {
        isosurf_volume_data d;
        double level;
        char name[256];
        if (!load(argv[s], &d, &level, name, sizeof name)) {
            fprintf(stderr, "cubic_cost: cannot load '%s'\n", argv[s]);
            return 1;
        }
        char methods[256];
        snprintf(methods, sizeof methods, "%s", argv[1]);
        for (char *m = strtok(methods, ","); m; m = strtok(NULL, ",")) {
            isosurf_method method;
            if (!isosurf_method_parse(m, &method)) {
                fprintf(stderr, "cubic_cost: unknown method '%s'\n", m);
                return 2;
            }
            for (int threads = 1; threads <= 2; threads++) {
                double wall[2][99], cpu[2][99];
                for (int r = 0; r < runs; r++)
                    for (int c = 0; c < 2; c++) {
                        /* alternate which goes first */
                        int interp = (r % 2) ? 1 - c : c;
                        isosurf_extract_options o = {0};
                        o.method = method;
                        o.threads = threads;
                        o.interp = (isosurf_interp)interp;
                        isosurf_mesh mesh;
                        isosurf_error err;
                        double w0 = now(CLOCK_MONOTONIC), c0 = now(CLOCK_PROCESS_CPUTIME_ID);
                        if (isosurf_extract(&d.view, level, &o, &mesh, &err) != ISOSURF_OK) {
                            fprintf(stderr, "cubic_cost: %s\n", err.message);
                            return 1;
                        }
                        wall[interp][r] = now(CLOCK_MONOTONIC) - w0;
                        cpu[interp][r] = now(CLOCK_PROCESS_CPUTIME_ID) - c0;
                        isosurf_mesh_free(&mesh);
                    }
                double wl = median(wall[0], runs), wc = median(wall[1], runs);
                double cl = median(cpu[0], runs), cc = median(cpu[1], runs);
                printf("| %s | %s | %d | %.1f | %.1f | %.2f | %.2f |\n", name, m, threads,
                       1e3 * wl, 1e3 * wc, wc / wl, cc / cl);
                fflush(stdout);
            }
        }
        isosurf_volume_data_free(&d);
    }
    return 0;
}

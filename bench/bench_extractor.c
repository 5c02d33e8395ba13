/* bench_extractor.c - isosurf_extractor's second level against its first
 * (issue 30): the first call of an extractor builds the volume index and
 * extracts level L1; every later call at another level L2 visits only the
 * blocks whose range contains L2. Built by bench/extractor.sh (or
 * bench/CMakeLists.txt).
 *
 *   bench_extractor INPUT L1 L2 [RUNS] [METHOD]
 *       INPUT: gen:NAME:N or a volume file. One thread. Per run (a new
 *       extractor each time): `first` = isosurf_extractor_new +
 *       extract(L1), `second` = extract(L2), and `plain` = isosurf_extract
 *       (L2) without the index, warm; prints the medians in ms and the
 *       ratios first/second and plain/second.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "isosurf.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: bench_extractor INPUT L1 L2 [RUNS] [METHOD]\n");
        return 2;
    }
    double l1 = atof(argv[2]), l2 = atof(argv[3]);
    int runs = argc > 4 ? atoi(argv[4]) : 9;
    isosurf_method method = ISOSURF_METHOD_MC33;
    if (argc > 5 && !isosurf_method_parse(argv[5], &method))
        return 2;
    isosurf_volume_data d;
    isosurf_error err = {0};
    isosurf_status st;
    if (strncmp(argv[1], "gen:", 4) == 0) {
        char name[64];
        unsigned n = 0;
        if (sscanf(argv[1] + 4, "%63[^:]:%u", name, &n) != 2)
            return 2;
        isosurf_field_kind kind;
        if (!isosurf_field_parse(name, &kind))
            return 2;
        st = isosurf_field_generate(kind, n, 0, &d, NULL, &err);
    } else {
        st = isosurf_read_volume(argv[1], NULL, &d, &err);
    }
    if (st != ISOSURF_OK) {
        fprintf(stderr, "bench_extractor: %s: %s\n", argv[1], err.message);
        return 1;
    }
    double *first = calloc((size_t)runs, sizeof(double)), *second = calloc((size_t)runs, sizeof(double));
    double *plain = calloc((size_t)runs, sizeof(double));
    size_t t1 = 0, t2 = 0;
    isosurf_extract_options o = {.threads = 1, .method = method};
    for (int r = 0; r < runs; r++) {
        isosurf_mesh m;
        double t0 = now();
        isosurf_extractor *x = NULL;
        if (isosurf_extractor_new(&d.view, &o, &x, &err) ||
            isosurf_extractor_extract(x, l1, &m, &err))
            goto fail;
        first[r] = now() - t0;
        t1 = m.triangle_count;
        isosurf_mesh_free(&m);
        t0 = now();
        if (isosurf_extractor_extract(x, l2, &m, &err))
            goto fail;
        second[r] = now() - t0;
        t2 = m.triangle_count;
        isosurf_mesh_free(&m);
        isosurf_extractor_free(x);
        t0 = now();
        if (isosurf_extract(&d.view, l2, &o, &m, &err))
            goto fail;
        plain[r] = now() - t0;
        isosurf_mesh_free(&m);
    }
    double f = median(first, runs), s = median(second, runs), p = median(plain, runs);
    printf("%s %s L1=%g (%zu triangles) L2=%g (%zu triangles): first %.2f ms, second %.2f ms, "
           "plain %.2f ms; first/second %.1fx, plain/second %.1fx (medians of %d, 1 thread)\n",
           argv[1], isosurf_method_name(method), l1, t1, l2, t2, 1e3 * f, 1e3 * s, 1e3 * p, f / s,
           p / s, runs);
    isosurf_volume_data_free(&d);
    return 0;
fail:
    fprintf(stderr, "bench_extractor: %s\n", err.message);
    return 1;
}

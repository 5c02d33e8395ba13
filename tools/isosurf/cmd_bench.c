/* cmd_bench.c - `isosurf bench INPUT ...`: times isosurf_extract in this
 * process. `first` is the first extraction of the process (page
 * faults on fresh output and scratch memory, thread start-up); `median` is
 * the median of --runs more. The "floor" is what any extractor must at least
 * do with the same input and thread count: one parallel read of every sample
 * (sum and min/max) plus one write of a buffer the size of the mesh
 * (positions + normals + indices). Its cold form reads first and writes fresh
 * pages; its warm form is the median over --runs of malloc + memset, which
 * meets the same allocator behaviour (GLIBC_TUNABLES) as the repeated
 * extractions. Peak memory: getrusage's ru_maxrss for the whole process, and
 * the first extraction's own peak above the loaded input from /proc/self/status
 * (VmHWM, reset through /proc/self/clear_refs). Each run frees its mesh. */
#define _DEFAULT_SOURCE /* MAP_ANONYMOUS with _POSIX_C_SOURCE */

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#ifdef __GLIBC__
#include <malloc.h> /* mallopt */
#endif
#include <sys/resource.h>

#include "cli.h"
#include "inputs.h"

#define BENCH_MAX_RUNS 100000
#define BENCH_DEFAULT_RUNS 5
#define BENCH_CHUNK ((size_t)1 << 20) /* floor write: bytes per parallel task */

typedef struct bench_args {
    const char *input;
    int have_level;
    double level;
    isosurf_method method;
    int threads, runs, json;
    int index; /* --index */
    unsigned flags;
    cli_input_options in;
} bench_args;

typedef struct bench_result {
    cli_input in;
    double level, t_load, first, median;
    double *seconds; /* the --runs times */
    int threads;
    size_t vertices, triangles, mesh_bytes;
    double read_cold, write_cold, read_warm, write_warm;
    double peak_rss_mib, rss_delta_mib; /* delta < 0: unknown */
    double checksum;                    /* of the read pass, so it is not optimised away */
    isosurf_volume_index *index;        /* --index */
    double t_index;                     /* seconds to build it */
} bench_result;

/* ---- the floor --------------------------------------------------------- */

/* One pass over contiguous samples: sum and min/max, split across threads
 * and vectorised, so it runs at memory bandwidth and not at the speed of a
 * scalar dependency chain. */
/* clang-format off */
#ifdef _OPENMP
#define BENCH_READ_PRAGMA \
    _Pragma("omp parallel for simd num_threads(threads) reduction(+:sum) reduction(min:lo) \
reduction(max:hi)")
#else
#define BENCH_READ_PRAGMA
#endif
/* clang-format on */
#define BENCH_READ_PASS(NAME, T)                                                                   \
    static double NAME(const void *data, size_t n, int threads)                                    \
    {                                                                                              \
        const T *s = data;                                                                         \
        double sum = 0;                                                                            \
        T lo = s[0], hi = s[0];                                                                    \
        (void)threads;                                                                             \
        BENCH_READ_PRAGMA                                                                          \
        for (size_t i = 0; i < n; i++) {                                                           \
            sum += (double)s[i];                                                                   \
            lo = s[i] < lo ? s[i] : lo;                                                            \
            hi = s[i] > hi ? s[i] : hi;                                                            \
        }                                                                                          \
        return sum + (double)lo + (double)hi;                                                      \
    }
BENCH_READ_PASS(read_u8, uint8_t)
BENCH_READ_PASS(read_i8, int8_t)
BENCH_READ_PASS(read_u16, uint16_t)
BENCH_READ_PASS(read_i16, int16_t)
BENCH_READ_PASS(read_u32, uint32_t)
BENCH_READ_PASS(read_i32, int32_t)
BENCH_READ_PASS(read_f32, float)
BENCH_READ_PASS(read_f64, double)

static double read_pass(const isosurf_volume_data *d, int threads)
{
    static double (*const fns[ISOSURF_DTYPE_COUNT])(const void *, size_t, int) = {
        read_u8, read_i8, read_u16, read_i16, read_u32, read_i32, read_f32, read_f64};
    size_t n = d->data_size / isosurf_dtype_size(d->view.dtype);
    return n ? fns[d->view.dtype](d->data, n, threads) : 0.0;
}

/* Called through a volatile pointer so the stores into a buffer that is
 * freed right after are not removed as dead. */
static void *(*volatile bench_memset)(void *, int, size_t) = memset;

static void write_pass(unsigned char *p, size_t bytes, int threads)
{
    long long chunks = (long long)((bytes + BENCH_CHUNK - 1) / BENCH_CHUNK);
    (void)threads;
#ifdef _OPENMP
#pragma omp parallel for num_threads(threads) schedule(static)
#endif
    for (long long c = 0; c < chunks; c++) {
        size_t at = (size_t)c * BENCH_CHUNK;
        bench_memset(p + at, 0xa5, bytes - at < BENCH_CHUNK ? bytes - at : BENCH_CHUNK);
    }
}

/* Cold: the first read pass, and a write into fresh anonymous pages (what a
 * fresh allocation of that size gets in a new process, whatever the
 * tunables), offered as 2 MiB-aligned transparent huge pages as the
 * library's default allocator does for its large blocks (src/core/alloc.c). */
#define BENCH_HUGE_PAGE ((size_t)2 << 20)

static int floor_cold(bench_result *r)
{
    double t0 = cli_now();
    r->checksum += read_pass(&r->in.data, r->threads);
    r->read_cold = cli_now() - t0;
    if (r->mesh_bytes == 0)
        return 0;
    t0 = cli_now();
    size_t rounded = (r->mesh_bytes + BENCH_HUGE_PAGE - 1) & ~(BENCH_HUGE_PAGE - 1);
    size_t mapped = rounded + BENCH_HUGE_PAGE;
    char *m = mmap(NULL, mapped, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (m == MAP_FAILED)
        return cli_fail("bench: cannot map %zu bytes for the floor", r->mesh_bytes);
    unsigned char *p =
        (unsigned char *)(((uintptr_t)m + BENCH_HUGE_PAGE - 1) & ~(uintptr_t)(BENCH_HUGE_PAGE - 1));
#ifdef MADV_HUGEPAGE
    madvise(p, rounded, MADV_HUGEPAGE); /* a hint: failure is harmless */
#endif
    write_pass(p, r->mesh_bytes, r->threads);
    r->write_cold = cli_now() - t0;
    munmap(m, mapped);
    return 0;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Sorts `v` in place; the mean of the two middle values when n is even. */
/* How the allocator keeps freed memory (keep_freed_memory). */
static const char *bench_malloc = "default";

static double median_of(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Warm: --runs timed passes of each, medians. `scratch` holds --runs doubles. */
static int floor_warm(bench_result *r, int runs, double *scratch)
{
    for (int i = 0; i < runs; i++) {
        double t0 = cli_now();
        r->checksum += read_pass(&r->in.data, r->threads);
        scratch[i] = cli_now() - t0;
    }
    r->read_warm = median_of(scratch, runs);
    /* One untimed pass first: the heap may have to grow once for a buffer
     * this size, which is the cold cost already measured. */
    for (int i = -1; i < runs && r->mesh_bytes; i++) {
        double t0 = cli_now();
        unsigned char *p = malloc(r->mesh_bytes);
        if (!p)
            return cli_fail("bench: cannot allocate %zu bytes for the floor", r->mesh_bytes);
        write_pass(p, r->mesh_bytes, r->threads);
        if (i >= 0)
            scratch[i] = cli_now() - t0;
        free(p);
    }
    r->write_warm = r->mesh_bytes ? median_of(scratch, runs) : 0.0;
    return 0;
}

/* ---- memory ------------------------------------------------------------ */

/* A "Name:  N kB" line of /proc/self/status in MiB; -1 if unreadable. */
static double proc_status_mib(const char *name)
{
    FILE *fp = fopen("/proc/self/status", "r");
    if (!fp)
        return -1;
    char line[256];
    double v = -1;
    size_t len = strlen(name);
    while (fgets(line, sizeof line, fp))
        if (strncmp(line, name, len) == 0 && line[len] == ':') {
            v = strtod(line + len + 1, NULL) / 1024.0;
            break;
        }
    fclose(fp);
    return v;
}

/* Resets VmHWM to the current RSS (Linux 4.0+). 1 on success. */
static int reset_hwm(void)
{
    FILE *fp = fopen("/proc/self/clear_refs", "w");
    if (!fp)
        return 0;
    int ok = fputs("5", fp) >= 0;
    return fclose(fp) == 0 && ok;
}

/* ---- the runs ---------------------------------------------------------- */

/* One timed extraction; later runs must give the first run's counts. */
static int extract_once(const bench_args *c, bench_result *r, int first, double *seconds)
{
    isosurf_extract_options opts;
    memset(&opts, 0, sizeof opts);
    opts.method = c->method;
    opts.threads = c->threads;
    opts.flags = c->flags;
    opts.index = r->index;
    if (c->method == ISOSURF_METHOD_DC || c->method == ISOSURF_METHOD_MDC)
        cli_input_exact_field(&r->in, &opts); /* as extract does */
    isosurf_mesh mesh = {0};
    isosurf_error err = {0};
    double t0 = cli_now();
    isosurf_status st = isosurf_extract(&r->in.data.view, r->level, &opts, &mesh, &err);
    *seconds = cli_now() - t0;
    if (st != ISOSURF_OK)
        return cli_fail_error(c->input, &err);
    if (!first && (mesh.vertex_count != r->vertices || mesh.triangle_count != r->triangles)) {
        isosurf_mesh_free(&mesh);
        return cli_fail("bench: %s: a repeated extraction gave a different mesh", c->input);
    }
    r->vertices = mesh.vertex_count;
    r->triangles = mesh.triangle_count;
    r->mesh_bytes = mesh.vertex_count * 3 * sizeof(float) * (mesh.normals ? 2 : 1) +
                    mesh.triangle_count * 3 * sizeof(uint32_t);
    isosurf_mesh_free(&mesh);
    return 0;
}

static int default_level(const bench_args *c, bench_result *r)
{
    cli_volume_summary s;
    const char *source;
    return cli_default_level(c->input, &r->in, &s, &r->level, &source);
}

static int run(const bench_args *c, bench_result *r)
{
    double t0 = cli_now();
    int rc = cli_input_open(c->input, &c->in, &r->in);
    if (rc)
        return rc;
    r->t_load = cli_now() - t0;
    r->level = c->level;
    if (!c->have_level && (rc = default_level(c, r)) != 0)
        return rc;
    r->threads = isosurf_thread_count(c->threads);
    if (c->index) {
        isosurf_error err = {0};
        double ti = cli_now();
        if (isosurf_volume_index_build(&r->in.data.view, c->threads, NULL, &r->index, &err))
            return cli_fail_error(c->input, &err);
        r->t_index = cli_now() - ti;
    }
    if (!(r->seconds = malloc((size_t)c->runs * sizeof *r->seconds)))
        return cli_fail("bench: out of memory");
    double rss_base = proc_status_mib("VmRSS"), hwm_base = proc_status_mib("VmHWM");
    int reset = reset_hwm();
    if ((rc = extract_once(c, r, 1, &r->first)) != 0)
        return rc;
    /* The first extraction's peak: later runs can place the mesh and the
     * scratch differently in the heap and so raise the peak without using
     * more. Without the reset, VmHWM may still be the peak of loading. */
    double hwm = proc_status_mib("VmHWM");
    r->rss_delta_mib = hwm < 0 || rss_base < 0 || (!reset && hwm <= hwm_base) ? -1 : hwm - rss_base;
    for (int i = 0; i < c->runs; i++)
        if ((rc = extract_once(c, r, 0, &r->seconds[i])) != 0)
            return rc;
    struct rusage ru;
    r->peak_rss_mib = getrusage(RUSAGE_SELF, &ru) == 0 ? (double)ru.ru_maxrss / 1024.0 : -1;
    double *scratch = malloc((size_t)c->runs * sizeof *scratch);
    if (!scratch)
        return cli_fail("bench: out of memory");
    memcpy(scratch, r->seconds, (size_t)c->runs * sizeof *scratch);
    r->median = median_of(scratch, c->runs);
    rc = floor_cold(r);
    if (!rc)
        rc = floor_warm(r, c->runs, scratch);
    free(scratch);
    return rc;
}

/* ---- output ------------------------------------------------------------ */

static double cells_of(const isosurf_volume *v)
{
    double cells = 1;
    for (int a = 0; a < 3; a++)
        cells *= v->dims[a] > 1 ? (double)(v->dims[a] - 1) : 0.0;
    return cells;
}

static double per_second(double count, double t)
{
    return t > 0 ? count / t : 0.0;
}

static void json_pair(cli_json *j, const char *key, const char *k1, double v1, const char *k2,
                      double v2)
{
    cli_json_key(j, key);
    cli_json_begin_object(j);
    cli_json_kv_double(j, k1, v1);
    cli_json_kv_double(j, k2, v2);
    cli_json_end_object(j);
}

static void print_json(const bench_args *c, const bench_result *r)
{
    const isosurf_volume *v = &r->in.data.view;
    double cells = cells_of(v), fw = r->read_warm + r->write_warm;
    double fc = r->read_cold + r->write_cold;
    cli_json j;
    cli_json_init(&j, stdout);
    cli_json_begin_object(&j);
    cli_json_kv_string(&j, "input", c->input);
    cli_json_kv_size3(&j, "dims", v->dims);
    cli_json_kv_string(&j, "dtype", isosurf_dtype_name(v->dtype));
    cli_json_kv_double(&j, "level", r->level);
    cli_json_kv_string(&j, "method", isosurf_method_name(c->method));
    cli_json_kv_int(&j, "threads", r->threads);
    cli_json_kv_bool(&j, "normals", !(c->flags & ISOSURF_EXTRACT_NO_NORMALS));
    cli_json_kv_int(&j, "runs", c->runs);
    cli_json_kv_uint(&j, "vertices", r->vertices);
    cli_json_kv_uint(&j, "triangles", r->triangles);
    cli_json_kv_uint(&j, "mesh_bytes", r->mesh_bytes);
    cli_json_kv_double(&j, "load", r->t_load);
    cli_json_kv_double(&j, "first", r->first);
    cli_json_kv_double(&j, "median", r->median);
    cli_json_key(&j, "seconds");
    cli_json_begin_array(&j);
    for (int i = 0; i < c->runs; i++)
        cli_json_double(&j, r->seconds[i]);
    cli_json_end_array(&j);
    json_pair(&j, "cells_per_second", "first", per_second(cells, r->first), "median",
              per_second(cells, r->median));
    json_pair(&j, "triangles_per_second", "first", per_second((double)r->triangles, r->first),
              "median", per_second((double)r->triangles, r->median));
    cli_json_kv_double(&j, "peak_rss_mib", r->peak_rss_mib >= 0 ? r->peak_rss_mib : NAN);
    cli_json_kv_string(&j, "malloc", bench_malloc);
    cli_json_kv_double(&j, "extract_rss_delta_mib", r->rss_delta_mib >= 0 ? r->rss_delta_mib : NAN);
    cli_json_key(&j, "floor");
    cli_json_begin_object(&j);
    cli_json_kv_double(&j, "read", r->read_warm);
    cli_json_kv_double(&j, "write", r->write_warm);
    cli_json_kv_double(&j, "total", fw);
    cli_json_kv_double(&j, "cold_read", r->read_cold);
    cli_json_kv_double(&j, "cold_write", r->write_cold);
    cli_json_kv_double(&j, "cold_total", fc);
    cli_json_end_object(&j);
    cli_json_key(&j, "index");
    if (r->index) {
        cli_json_begin_object(&j);
        cli_json_kv_double(&j, "seconds", r->t_index);
        cli_json_kv_uint(&j, "bytes", isosurf_volume_index_bytes(r->index));
        cli_json_end_object(&j);
    } else {
        cli_json_null(&j);
    }
    json_pair(&j, "ratio_to_floor", "first", fc > 0 ? r->first / fc : NAN, "median",
              fw > 0 ? r->median / fw : NAN);
    cli_json_end_object(&j);
    cli_json_finish(&j);
}

static void print_human(const bench_args *c, const bench_result *r)
{
    const isosurf_volume *v = &r->in.data.view;
    double cells = cells_of(v), fw = r->read_warm + r->write_warm;
    double fc = r->read_cold + r->write_cold;
    printf("%s: %zux%zux%zu %s, level %.6g, %s, %d thread%s, %s, %d runs\n", c->input, v->dims[0],
           v->dims[1], v->dims[2], isosurf_dtype_name(v->dtype), r->level,
           isosurf_method_name(c->method), r->threads, r->threads == 1 ? "" : "s",
           c->flags & ISOSURF_EXTRACT_NO_NORMALS ? "no normals" : "normals", c->runs);
    printf("mesh: %zu vertices, %zu triangles, %.1f MiB\n", r->vertices, r->triangles,
           (double)r->mesh_bytes / 1048576.0);
    printf("%-16s %12s %12s\n", "", "first", "median");
    printf("%-16s %12.2f %12.2f\n", "extract ms", r->first * 1e3, r->median * 1e3);
    printf("%-16s %12.4g %12.4g\n", "cells/s", per_second(cells, r->first),
           per_second(cells, r->median));
    printf("%-16s %12.4g %12.4g\n", "triangles/s", per_second((double)r->triangles, r->first),
           per_second((double)r->triangles, r->median));
    printf("%-16s %12.2f %12.2f\n", "floor read ms", r->read_cold * 1e3, r->read_warm * 1e3);
    printf("%-16s %12.2f %12.2f\n", "floor write ms", r->write_cold * 1e3, r->write_warm * 1e3);
    printf("%-16s %12.2f %12.2f\n", "floor ms", fc * 1e3, fw * 1e3);
    printf("%-16s %12.2f %12.2f\n", "ratio to floor", fc > 0 ? r->first / fc : NAN,
           fw > 0 ? r->median / fw : NAN);
    if (r->index)
        printf("index: built in %.2f ms, %.1f KiB\n", r->t_index * 1e3,
               (double)isosurf_volume_index_bytes(r->index) / 1024.0);
    printf("peak RSS: %.1f MiB", r->peak_rss_mib);
    if (r->rss_delta_mib >= 0)
        printf(" (extraction: %.1f MiB above the loaded input)", r->rss_delta_mib);
    printf("\n");
    printf("malloc: %s\n", strcmp(bench_malloc, "mallopt") == 0
                               ? "freed memory kept for the next run (mallopt, as "
                                 "GLIBC_TUNABLES=glibc.malloc.mmap_max=0:...)"
                           : strcmp(bench_malloc, "GLIBC_TUNABLES") == 0
                               ? "as GLIBC_TUNABLES sets it"
                               : "the system's default");
}

/* ---- arguments --------------------------------------------------------- */

static int parse_level(void *target, cli_args *a, const char *v)
{
    bench_args *c = target;
    (void)a;
    if (!cli_parse_double(v, &c->level))
        return cli_usage_error("bench", "-l: expected a finite number, got '%s'", v);
    c->have_level = 1;
    return 0;
}

static int parse_method(void *target, cli_args *a, const char *v)
{
    bench_args *c = target;
    (void)a;
    if (!isosurf_method_parse(v, &c->method))
        return cli_usage_error("bench", "-m: unknown method '%s' (known: mc33, mc, sn, mt, dc, "
                               "mdc)", v);
    return 0;
}

static int parse_threads(void *target, cli_args *a, const char *v)
{
    bench_args *c = target;
    return cli_parse_threads(a, v, &c->threads);
}

static int parse_runs(void *target, cli_args *a, const char *v)
{
    bench_args *c = target;
    long long n;
    (void)a;
    if (!cli_parse_int(v, 1, BENCH_MAX_RUNS, &n))
        return cli_usage_error("bench", "--runs: expected an integer in 1..%d, got '%s'",
                               BENCH_MAX_RUNS, v);
    c->runs = (int)n;
    return 0;
}

static const cli_option bench_options[] = {
    CLI_OPT_VALUE("--level", "-l", parse_level),
    CLI_OPT_VALUE("--method", "-m", parse_method),
    CLI_OPT_VALUE("--threads", NULL, parse_threads),
    CLI_OPT_VALUE("--runs", NULL, parse_runs),
    CLI_OPT_BITS("--no-normals", NULL, bench_args, flags, ISOSURF_EXTRACT_NO_NORMALS),
    CLI_OPT_SET("--json", NULL, bench_args, json),
    CLI_OPT_SET("--index", NULL, bench_args, index),
};

/* Returns -1 to go on, else the exit code. */
static int parse_args(bench_args *c, int argc, char **argv)
{
    cli_args a;
    cli_args_init(&a, "bench", argc, argv);
    memset(c, 0, sizeof *c);
    c->runs = BENCH_DEFAULT_RUNS;
    cli_option_table tables[] = {CLI_OPTION_TABLE(bench_options, c),
                                 cli_input_option_table(&c->in)};
    int rc = cli_parse_command(&a, "INPUT", &c->input, tables, sizeof tables / sizeof tables[0]);
    if (rc >= 0)
        return rc;
    if (!c->input)
        return cli_usage_error("bench", "missing INPUT");
    if (cli_input_check("bench", c->input, &c->in))
        return CLI_USAGE;
    return -1;
}

/* Warm runs need the allocator to keep what a run frees (else every run
 * maps and faults in fresh pages): what GLIBC_TUNABLES=glibc.malloc.mmap_max=0:
 * glibc.malloc.trim_threshold=68719476736 sets, here through mallopt unless
 * the user set GLIBC_TUNABLES. Returns how: "mallopt", "GLIBC_TUNABLES" (the
 * user's) or "default" (not glibc). */
static const char *keep_freed_memory(void)
{
    if (getenv("GLIBC_TUNABLES"))
        return "GLIBC_TUNABLES";
#ifdef __GLIBC__
    if (mallopt(M_MMAP_MAX, 0) == 1 && mallopt(M_TRIM_THRESHOLD, INT_MAX) == 1)
        return "mallopt";
#endif
    return "default";
}


int cli_cmd_bench(int argc, char **argv)
{
    bench_args c;
    int rc = parse_args(&c, argc, argv);
    if (rc >= 0)
        return rc;
    bench_malloc = keep_freed_memory();
    bench_result r;
    memset(&r, 0, sizeof r);
    rc = run(&c, &r);
    if (rc == 0) {
        if (c.json)
            print_json(&c, &r);
        else
            print_human(&c, &r);
    }
    free(r.seconds);
    isosurf_volume_index_free(r.index);
    cli_input_close(&r.in);
    return cli_finish_stdout(rc);
}

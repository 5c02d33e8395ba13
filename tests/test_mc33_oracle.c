/*
 * test_mc33_oracle.c - mc33 against an independent reference: on random
 * small grids (2^3 to 5^3 samples, padded by one layer of outside values),
 * the Euler characteristic and the number of components of the mc33 mesh
 * must equal those of the trilinear interpolant's level set, as counted on
 * the interpolant sampled 16x and 32x per cell (mc33_oracle.h). Grids whose
 * reference topology still changes between 16x and 32x are near-degenerate
 * and skipped (and counted). So are grids where mc33 disagrees with 32x and
 * 64x or 128x disagrees with 32x too: the reference had not converged (seen
 * next to samples exactly at the level, and at thin necks away from saddles,
 * where a feature thinner than 1/32 of a cell appears). A disagreement with
 * 32x = 64x = 128x is a mismatch. The same run on plain mc shows that the test can
 * fail: mc mismatches. mc33 with ISOSURF_INTERP_CUBIC (issue 31) must match too.
 *
 * Covered: every one of the 256 sign patterns with random magnitudes, random
 * grids of every size, and near-degenerate grids (samples exactly at the
 * level, face saddles exactly at the level). The mc33 and mc meshes must
 * have no self-intersecting pair (issue 28; exact, isosurf_mesh_self_intersections).
 * ISOSURF_ORACLE_GRIDS sets the
 * number of random grids (default 2000; `make oracle` runs 100000).
 */
#include "extract_util.h"
#include "mc33_oracle.h"

typedef struct oracle_stats {
    long grids, skipped, mismatch_mc33, mismatch_mc, mismatch_cubic;
    long pairs[3]; /* self-intersecting pairs: mc33, mc, mc33 cubic (issue 28) */
} oracle_stats;

static uint64_t rng(uint64_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

static double uniform(uint64_t *s) { return (double)(rng(s) >> 11) * (1.0 / 9007199254740992.0); }

/* Topology of one method's mesh of the padded grid. */
static oracle_topology mesh_topology(const double *v, const int n[3], isosurf_method method,
                                     isosurf_interp interp, long *pairs)
{
    size_t count = (size_t)n[0] * n[1] * n[2];
    float *f = malloc(sizeof(float) * count);
    for (size_t q = 0; q < count; q++)
        f[q] = (float)v[q];
    isosurf_volume vol;
    isosurf_volume_init(&vol, f, ISOSURF_F32, (size_t)n[0], (size_t)n[1], (size_t)n[2]);
    isosurf_extract_options o = {.method = method, .threads = 1,
                                 .flags = ISOSURF_EXTRACT_NO_NORMALS, .interp = interp};
    isosurf_mesh m;
    isosurf_mesh_report r;
    isosurf_error err;
    if (isosurf_extract(&vol, 0.0, &o, &m, &err) || isosurf_mesh_check(&m, &r, NULL, &err)) {
        fprintf(stderr, "mesh_topology: %s\n", err.message);
        exit(2);
    }
    isosurf_self_intersection_report si;
    if (isosurf_mesh_self_intersections(&m, 1, NULL, &si, &err)) {
        fprintf(stderr, "mesh_topology: %s\n", err.message);
        exit(2);
    }
    *pairs += (long)si.count;
    int sound = r.closed && r.oriented && r.nonmanifold_vertices == 0 &&
                r.degenerate_triangles == 0;
    if (!sound)
        fprintf(stderr, "%s mesh not closed/manifold (closed %d oriented %d nmv %zu deg %zu)\n",
                isosurf_method_name(method), r.closed, r.oriented, r.nonmanifold_vertices,
                r.degenerate_triangles);
    isosurf_mesh_free(&m);
    free(f);
    oracle_topology t = {sound ? r.euler : -9999, (long)r.components};
    return t;
}

/* Runs one grid (interior values given; padded here) through both methods. */
static void run_grid(const double *interior, const int m[3], const mc_table *table,
                     oracle_stats *st, int verbose)
{
    int n[3] = {m[0] + 2, m[1] + 2, m[2] + 2};
    double *v = malloc(sizeof(double) * (size_t)n[0] * n[1] * n[2]);
    for (int k = 0; k < n[2]; k++)
        for (int j = 0; j < n[1]; j++)
            for (int i = 0; i < n[0]; i++) {
                int border = !i || !j || !k || i == n[0] - 1 || j == n[1] - 1 || k == n[2] - 1;
                /* rounded to f32 once: mc33 reads f32 samples, and the
                 * reference must interpolate the very same values */
                v[((size_t)k * n[1] + j) * n[0] + i] =
                    border ? -1.0
                           : (double)(float)interior[((size_t)(k - 1) * m[1] + j - 1) * m[0] + i - 1];
            }
    oracle_topology r16 = oracle_refined(v, n, 16, table);
    oracle_topology r32 = oracle_refined(v, n, 32, table);
    st->grids++;
    oracle_topology a = {0, 0}, b = {0, 0}, c3 = {0, 0};
    int converged = r16.chi == r32.chi && r16.components == r32.components;
    if (converged) {
        a = mesh_topology(v, n, ISOSURF_METHOD_MC33, ISOSURF_INTERP_LINEAR, &st->pairs[0]);
        b = mesh_topology(v, n, ISOSURF_METHOD_MC, ISOSURF_INTERP_LINEAR, &st->pairs[1]);
        /* cubic edge placement (issue 31) moves only vertices */
        c3 = mesh_topology(v, n, ISOSURF_METHOD_MC33, ISOSURF_INTERP_CUBIC, &st->pairs[2]);
        if (a.chi != r32.chi || a.components != r32.components) {
            /* rare: a few seconds at 128x for a 7^3 grid */
            oracle_topology r64 = oracle_refined(v, n, 64, table);
            converged = r64.chi == r32.chi && r64.components == r32.components;
            if (converged) {
                oracle_topology r128 = oracle_refined(v, n, 128, table);
                converged = r128.chi == r32.chi && r128.components == r32.components;
            }
        }
    }
    if (!converged) {
        st->skipped++;
    } else {
        if (a.chi != r32.chi || a.components != r32.components) {
            st->mismatch_mc33++;
            if (verbose) {
                fprintf(stderr, "mc33 mismatch: %dx%dx%d chi %ld vs %ld, comps %ld vs %ld:", m[0],
                        m[1], m[2], a.chi, r32.chi, a.components, r32.components);
                for (int q = 0; q < m[0] * m[1] * m[2]; q++)
                    fprintf(stderr, " %.17g", interior[q]);
                fputc('\n', stderr);
            }
        }
        if (b.chi != r32.chi || b.components != r32.components)
            st->mismatch_mc++;
        if (c3.chi != r32.chi || c3.components != r32.components)
            st->mismatch_cubic++;
    }
    free(v);
}

static void merge(oracle_stats *into, const oracle_stats *s)
{
    into->grids += s->grids;
    into->skipped += s->skipped;
    into->mismatch_mc33 += s->mismatch_mc33;
    into->mismatch_mc += s->mismatch_mc;
    into->mismatch_cubic += s->mismatch_cubic;
    for (int q = 0; q < 3; q++)
        into->pairs[q] += s->pairs[q];
}

enum { SET_SIGN_PATTERNS, SET_RANDOM, SET_SAMPLES_AT_LEVEL, SET_SADDLES_AT_LEVEL };

/* Grid number `job` of a set: its interior size m and values v. Sign
 * patterns: one cell, pattern job / 8 with random magnitudes. Random: values
 * uniform in [-1, 1]; samples at the level: a quarter of them set to 0;
 * saddles at the level: dyadic values with a*c == b*d exactly on the bottom
 * face of the first interior cell, so its saddle sits exactly at the level. */
static void make_grid(int set, long job, int m[3], double v[125])
{
    uint64_t seed = 0x9e3779b97f4a7c15ull * (uint64_t)(job + 1) + (uint64_t)set * 7919;
    if (set == SET_SIGN_PATTERNS) {
        m[0] = m[1] = m[2] = 2;
        int code = (int)(job / 8);
        for (int c = 0; c < 8; c++) {
            double mag = 0.05 + 0.95 * uniform(&seed);
            v[c] = (code >> c) & 1 ? mag : -mag;
        }
        return;
    }
    for (int a = 0; a < 3; a++)
        m[a] = 2 + (int)(rng(&seed) % 4);
    int count3 = m[0] * m[1] * m[2];
    for (int q = 0; q < count3; q++)
        v[q] = 2 * uniform(&seed) - 1;
    if (set == SET_SAMPLES_AT_LEVEL) {
        for (int q = 0; q < count3; q++)
            if (rng(&seed) % 4 == 0)
                v[q] = 0.0;
    } else if (set == SET_SADDLES_AT_LEVEL) {
        for (int q = 0; q < count3; q++)
            v[q] = ((int)(rng(&seed) % 23) - 11) / 16.0;
        double a = rng(&seed) % 2 ? 0.5 : -0.5;
        double b = ((int)(rng(&seed) % 21) - 10) / 16.0, d = ((int)(rng(&seed) % 21) - 10) / 16.0;
        v[0] = a;
        v[1] = b;
        v[m[0]] = d;
        v[m[0] + 1] = b * d / a; /* exact: a is a power of two */
    }
}

static void run_set(int set, long count, const mc_table *t, oracle_stats *total)
{
    long grids = 0, skipped = 0, bad33 = 0, bad = 0, bad_cubic = 0, p33 = 0, pmc = 0, pcubic = 0;
#pragma omp parallel for schedule(dynamic, 8) \
    reduction(+ : grids, skipped, bad33, bad, bad_cubic, p33, pmc, pcubic)
    for (long job = 0; job < count; job++) {
        int m[3];
        double v[125];
        make_grid(set, job, m, v);
        oracle_stats one = {0};
        run_grid(v, m, t, &one, 1);
        grids += one.grids;
        skipped += one.skipped;
        bad33 += one.mismatch_mc33;
        bad += one.mismatch_mc;
        bad_cubic += one.mismatch_cubic;
        p33 += one.pairs[0];
        pmc += one.pairs[1];
        pcubic += one.pairs[2];
    }
    static const char *names[] = {"sign patterns", "random", "samples at the level",
                                  "saddles at the level"};
    printf("%s: %ld grids, %ld skipped, mc33 mismatches %ld (cubic %ld), mc mismatches %ld\n",
           names[set], grids, skipped, bad33, bad_cubic, bad);
    oracle_stats st = {grids, skipped, bad33, bad, bad_cubic, {p33, pmc, pcubic}};
    merge(total, &st);
}

int main(void)
{
    mc_table table;
    isosurf__mc_table_build(&table);
    const char *env = getenv("ISOSURF_ORACLE_GRIDS");
    long count = env && *env ? atol(env) : 2000;
    oracle_stats total = {0};
    long special = count / 10 > 100 ? count / 10 : 100;
    run_set(SET_SIGN_PATTERNS, 256 * 8, &table, &total);
    run_set(SET_RANDOM, count, &table, &total);
    run_set(SET_SAMPLES_AT_LEVEL, special, &table, &total);
    run_set(SET_SADDLES_AT_LEVEL, special, &table, &total);
    long compared = total.grids - total.skipped;
    printf("total: %ld grids, %ld skipped (%.2f%%), %ld compared; mc33 mismatches %ld (%.3f%%), "
           "mc mismatches %ld (%.3f%%)\n",
           total.grids, total.skipped, 100.0 * total.skipped / total.grids, compared,
           total.mismatch_mc33, 100.0 * total.mismatch_mc33 / compared, total.mismatch_mc,
           100.0 * total.mismatch_mc / compared);
    printf("self-intersecting pairs: mc33 %ld, mc %ld, mc33 cubic %ld (not checked: the "
           "plans are checked at the linear crossings)\n",
           total.pairs[0], total.pairs[1], total.pairs[2]);
    CHECK_MSG(total.pairs[0] == 0 && total.pairs[1] == 0, "mc33 or mc mesh crosses itself");
    CHECK_MSG(total.mismatch_mc33 == 0, "mc33 differs from the trilinear interpolant's topology");
    CHECK_MSG(total.mismatch_cubic == 0,
              "mc33 with cubic edges differs from the trilinear interpolant's topology");
    CHECK_MSG(total.mismatch_mc > 0, "mc never mismatches: the oracle cannot tell them apart");
    CHECK(total.skipped * 20 < total.grids);
    return test_finish("test_mc33_oracle");
}

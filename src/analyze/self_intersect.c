/*
 * self_intersect.c - pairs of triangles that intersect beyond what they
 * share (isosurf_mesh_self_intersections): the pairs CGAL's
 * Polygon_mesh_processing::self_intersections reports.
 *
 * Broad phase: a uniform grid over the mesh's bounding box. The cell size is
 * the mean of the triangles' largest bounding-box extents, grown until the
 * grid has at most 2 cells per triangle; each triangle is listed in every
 * cell its bounding box overlaps (counting sort into CSR, so each cell's
 * list is in increasing triangle order). A pair is tested only in the cell
 * holding the low corner of the intersection of the two boxes, so each pair
 * is tested once however many cells the two share. Narrow phase: boxes
 * overlap, then tri_tri.c's exact rule for two triangles of one mesh
 * (isosurf__tri_pair_intersect: disjoint triangles that touch, neighbours
 * through a vertex or an edge that cross or fold beyond it).
 *
 * Threads take cells in chunks; the count is a sum and every thread keeps
 * its smallest pairs, merged at the end, so the report does not depend on
 * the thread count. A cell stops its scan at a number of hits or pair tests
 * (a pile of overlapping triangles is quadratic in its size): which pairs a
 * cell tests depends on that cell alone, so a capped report is the same for
 * any thread count too. Memory: 24 bytes a triangle for boxes, 4 bytes a cell,
 * 4 bytes a (triangle, cell) entry.
 */
#include "common.h"
#include "index_check.h"
#include "tri_tri.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#define K ISOSURF_SELF_INTERSECTION_EXAMPLES
#define SI_MAX_TRIANGLES ((size_t)0x7fffffff)

typedef struct si_grid {
    double lo[3], inv_h;
    size_t g[3];
    uint32_t *offsets; /* cells + 1 */
    uint32_t *items;   /* triangles by cell */
} si_grid;

static size_t cell_coord(const si_grid *gr, int a, double x)
{
    double c = (x - gr->lo[a]) * gr->inv_h;
    if (!(c > 0))
        return 0;
    size_t i = (size_t)c;
    return i >= gr->g[a] ? gr->g[a] - 1 : i;
}

/* Boxes of every triangle (min xyz, max xyz); degenerate ones get an empty
 * box (min > max) so they never overlap anything. Returns the mesh's box and
 * the sum of largest extents. */
static double triangle_boxes(const isosurf_mesh *mesh, float *box, double lo[3], double hi[3],
                             size_t *live)
{
    const float *pos = mesh->positions;
    const uint32_t *idx = mesh->indices;
    double sum = 0;
    *live = 0;
    for (int a = 0; a < 3; a++) {
        lo[a] = INFINITY;
        hi[a] = -INFINITY;
    }
    for (size_t t = 0; t < mesh->triangle_count; t++) {
        const float *p[3] = {pos + 3 * (size_t)idx[3 * t], pos + 3 * (size_t)idx[3 * t + 1],
                             pos + 3 * (size_t)idx[3 * t + 2]};
        double t3[3][3];
        int finite = 1;
        for (int c = 0; c < 3; c++)
            for (int a = 0; a < 3; a++) {
                t3[c][a] = p[c][a];
                finite &= isfinite(p[c][a]);
            }
        float *b = box + 6 * t;
        if (!finite || isosurf__tri_degenerate(t3)) {
            b[0] = b[1] = b[2] = 1;
            b[3] = b[4] = b[5] = 0;
            continue;
        }
        double ext = 0;
        for (int a = 0; a < 3; a++) {
            float mn = fminf(p[0][a], fminf(p[1][a], p[2][a]));
            float mx = fmaxf(p[0][a], fmaxf(p[1][a], p[2][a]));
            b[a] = mn;
            b[3 + a] = mx;
            lo[a] = mn < lo[a] ? mn : lo[a];
            hi[a] = mx > hi[a] ? mx : hi[a];
            ext = fmax(ext, (double)mx - mn);
        }
        sum += ext;
        (*live)++;
    }
    return sum;
}

static int box_empty(const float *b)
{
    return b[0] > b[3];
}

static void choose_cells(si_grid *gr, const double lo[3], const double hi[3], double mean_ext,
                         size_t live)
{
    double h = mean_ext > 0 ? mean_ext : 1;
    double ext[3];
    for (int a = 0; a < 3; a++) {
        gr->lo[a] = lo[a];
        ext[a] = hi[a] - lo[a];
    }
    double budget = 2.0 * (double)live + 1;
    for (;;) {
        double cells = 1;
        for (int a = 0; a < 3; a++)
            cells *= floor(ext[a] / h) + 1;
        if (cells <= budget)
            break;
        h *= 1.25;
    }
    for (int a = 0; a < 3; a++)
        gr->g[a] = (size_t)floor(ext[a] / h) + 1;
    gr->inv_h = 1 / h;
}

static size_t cell_index(const si_grid *gr, size_t i, size_t j, size_t k)
{
    return (k * gr->g[1] + j) * gr->g[0] + i;
}

/* The cells r[0..2] to r[3..5] (inclusive) that triangle box b covers;
 * 0 for an empty box (a degenerate triangle, or one with a non-finite
 * corner, which takes part in no test). */
static int box_cells(const si_grid *gr, const float *b, size_t r[6])
{
    if (box_empty(b))
        return 0;
    for (int a = 0; a < 3; a++) {
        r[a] = cell_coord(gr, a, b[a]);
        r[3 + a] = cell_coord(gr, a, b[3 + a]);
    }
    return 1;
}

/* One pass of the counting sort over every (triangle, cell) entry: with
 * items NULL, counts each cell's entries into count[cell + 1]; otherwise
 * files triangle t at items[count[cell]++]. */
static void bin_triangles(const si_grid *gr, const float *box, size_t m, uint64_t *count,
                          uint32_t *items)
{
    size_t r[6];
    for (size_t t = 0; t < m; t++) {
        if (!box_cells(gr, box + 6 * t, r))
            continue;
        for (size_t k = r[2]; k <= r[5]; k++)
            for (size_t j = r[1]; j <= r[4]; j++)
                for (size_t i = r[0]; i <= r[3]; i++) {
                    size_t c = cell_index(gr, i, j, k);
                    if (items)
                        items[count[c]++] = (uint32_t)t;
                    else
                        count[c + 1]++;
                }
    }
}

/* Counting sort of (triangle, cell) entries; entries counted in 64 bits and
 * rejected past 2^32 - 1. */
static isosurf_status fill_grid(const isosurf_mesh *mesh, const float *box, si_grid *gr,
                                const isosurf_allocator *al, isosurf_error *err)
{
    size_t cells = gr->g[0] * gr->g[1] * gr->g[2], m = mesh->triangle_count;
    uint64_t *count = isosurf__calloc(al, cells + 1, sizeof *count);
    ISOSURF_RETURN_IF(!count, err, ISOSURF_ERR_NO_MEMORY,
                      "self-intersections: cannot allocate a grid of %zu cells", cells);
    bin_triangles(gr, box, m, count, NULL);
    for (size_t c = 0; c < cells; c++)
        count[c + 1] += count[c];
    if (count[cells] > UINT32_MAX) {
        isosurf__free(al, count);
        return isosurf__fail(err, ISOSURF_ERR_TOO_LARGE,
                            "self-intersections: %llu grid entries exceed 2^32-1",
                            (unsigned long long)count[cells]);
    }
    gr->offsets = isosurf__alloc(al, (cells + 1) * sizeof *gr->offsets);
    gr->items = isosurf__alloc(al, (count[cells] ? count[cells] : 1) * sizeof *gr->items);
    if (!gr->offsets || !gr->items) {
        isosurf__free(al, count);
        return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                            "self-intersections: cannot allocate %llu grid entries",
                            (unsigned long long)count[cells]);
    }
    for (size_t c = 0; c <= cells; c++)
        gr->offsets[c] = (uint32_t)count[c];
    bin_triangles(gr, box, m, count, gr->items);
    isosurf__free(al, count);
    return ISOSURF_OK;
}

static int boxes_overlap(const float *a, const float *b)
{
    return a[0] <= b[3] && b[0] <= a[3] && a[1] <= b[4] && b[1] <= a[4] && a[2] <= b[5] &&
           b[2] <= a[5];
}

static void load_triangle(const isosurf_mesh *mesh, uint32_t t, double out[3][3])
{
    for (int c = 0; c < 3; c++)
        for (int a = 0; a < 3; a++)
            out[c][a] = mesh->positions[3 * (size_t)mesh->indices[3 * (size_t)t + c] + a];
}

/* Boxes hold no NaN, so a plain compare (which inlines, unlike fmaxf). */
static float max_f(float a, float b)
{
    return a > b ? a : b;
}

/* Keeps the K smallest pairs, ascending, in ex[0..*n). */
static void keep_example(uint64_t *ex, size_t *n, uint64_t pair)
{
    if (*n == K && pair >= ex[K - 1])
        return;
    size_t i = *n < K ? (*n)++ : K - 1;
    for (; i > 0 && ex[i - 1] > pair; i--)
        ex[i] = ex[i - 1];
    ex[i] = pair;
}

/* Tests the pairs of one cell; returns how many intersect, and sets
 * *capped when the cell's scan stopped at a limit. */
static size_t test_cell(const isosurf_mesh *mesh, const float *box, const si_grid *gr, size_t c,
                        size_t ci, size_t cj, size_t ck, uint64_t *ex, size_t *nex, int *capped)
{
    const uint32_t *list = gr->items + gr->offsets[c];
    size_t len = gr->offsets[c + 1] - gr->offsets[c], hits = 0, tests = 0;
    for (size_t x = 0; x < len; x++) {
        /* Checked per row x, so the cap falls at the same pair on every run. */
        if (hits >= ISOSURF_SELF_INTERSECTION_CELL_HITS ||
            tests >= ISOSURF_SELF_INTERSECTION_CELL_TESTS) {
            *capped = 1;
            break;
        }
        uint32_t a = list[x];
        const float *ba = box + 6 * (size_t)a;
        const uint32_t *ta = mesh->indices + 3 * (size_t)a;
        double p[3][3];
        isosurf__plane pp;
        int loaded = 0;
        for (size_t y = x + 1; y < len; y++) {
            uint32_t b = list[y];
            const float *bb = box + 6 * (size_t)b;
            if (!boxes_overlap(ba, bb))
                continue;
            /* Test the pair only in the cell of its boxes' common low corner. */
            if (cell_coord(gr, 0, max_f(ba[0], bb[0])) != ci ||
                cell_coord(gr, 1, max_f(ba[1], bb[1])) != cj ||
                cell_coord(gr, 2, max_f(ba[2], bb[2])) != ck)
                continue;
            if (!loaded) {
                load_triangle(mesh, a, p);
                isosurf__plane_of(p, &pp);
                loaded = 1;
            }
            double q[3][3];
            tests++;
            load_triangle(mesh, b, q);
            if (isosurf__tri_pair_intersect_plane(p, ta, &pp, q, mesh->indices + 3 * (size_t)b)) {
                hits++;
                keep_example(ex, nex, (uint64_t)a << 32 | b);
            }
        }
    }
    return hits;
}

/* The progress callback (NULL: none) and whether it cancelled. */
typedef struct si_progress {
    isosurf_progress_fn fn;
    void *user;
    int cancelled;
} si_progress;

static size_t scan_cells(const isosurf_mesh *mesh, const float *box, const si_grid *gr,
                         int threads, uint64_t *ex_all, size_t *nex_all, si_progress *pr,
                         int *capped_out)
{
    size_t total = 0;
    int capped = 0;
    const long long cells = (long long)(gr->g[0] * gr->g[1] * gr->g[2]);
    /* Thread 0 reports where the cells it takes are, ~256 times at most;
     * after a cancel every thread skips its remaining chunks. */
    const long long every = cells / 256 + 1;
    (void)threads;
#pragma omp parallel num_threads(threads) reduction(+ : total) reduction(| : capped)
    {
        int tid = 0;
#ifdef _OPENMP
        tid = omp_get_thread_num();
#endif
        uint64_t *ex = ex_all + (size_t)tid * K;
        size_t nex = 0;
#pragma omp for schedule(dynamic, 256)
        for (long long c = 0; c < cells; c++) {
            if (pr->fn && c % 256 == 0) {
                int stop;
#pragma omp atomic read
                stop = pr->cancelled;
                if (stop)
                    continue;
                if (tid == 0 && c / every != (c + 256) / every &&
                    pr->fn(pr->user, (double)c / (double)cells)) {
#pragma omp atomic write
                    pr->cancelled = 1;
                }
            }
            size_t ci = (size_t)c % gr->g[0], cj = (size_t)c / gr->g[0] % gr->g[1],
                   ck = (size_t)c / gr->g[0] / gr->g[1];
            total += test_cell(mesh, box, gr, (size_t)c, ci, cj, ck, ex, &nex, &capped);
        }
        nex_all[tid] = nex;
    }
    *capped_out = capped;
    return total;
}

static isosurf_status validate(const isosurf_mesh *mesh, isosurf_error *err)
{
    ISOSURF_REQUIRE(mesh->triangle_count == 0 || mesh->indices != NULL, err);
    ISOSURF_REQUIRE(mesh->vertex_count == 0 || mesh->positions != NULL, err);
    ISOSURF_RETURN_IF(mesh->triangle_count > SI_MAX_TRIANGLES, err, ISOSURF_ERR_TOO_LARGE,
                      "mesh: %zu triangles exceed the limit of %zu", mesh->triangle_count,
                      SI_MAX_TRIANGLES);
    return isosurf__check_indices(mesh, ISOSURF_ERR_FORMAT, "mesh", err);
}

isosurf_status isosurf_mesh_self_intersections(const isosurf_mesh *mesh, int threads,
                                               const isosurf_allocator *allocator,
                                               isosurf_self_intersection_report *report,
                                               isosurf_error *err)
{
    isosurf_self_intersection_options o = {0};
    o.threads = threads;
    o.allocator = allocator;
    return isosurf_mesh_self_intersections_with(mesh, &o, report, err);
}

isosurf_status isosurf_mesh_self_intersections_with(const isosurf_mesh *mesh,
                                                    const isosurf_self_intersection_options *o,
                                                    isosurf_self_intersection_report *report,
                                                    isosurf_error *err)
{
    ISOSURF_REQUIRE(mesh != NULL && report != NULL && o != NULL, err);
    int threads = o->threads;
    const isosurf_allocator *allocator = o->allocator;
    si_progress pr = {o->progress, o->progress_user, 0};
    memset(report, 0, sizeof *report);
    isosurf_status st = validate(mesh, err);
    if (st != ISOSURF_OK || mesh->triangle_count < 2)
        return st;
    isosurf_allocator al = isosurf__allocator_resolve(allocator);
    int nthreads = isosurf_thread_count(threads);
    size_t m = mesh->triangle_count, live;
    si_grid gr;
    memset(&gr, 0, sizeof gr);
    float *box = isosurf__alloc(&al, 6 * m * sizeof *box);
    uint64_t *ex = isosurf__alloc(&al, (size_t)nthreads * K * sizeof *ex);
    size_t *nex = isosurf__calloc(&al, (size_t)nthreads, sizeof *nex);
    if (!box || !ex || !nex) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                          "self-intersections: cannot allocate boxes for %zu triangles", m);
        goto done;
    }
    double lo[3], hi[3];
    double sum = triangle_boxes(mesh, box, lo, hi, &live);
    if (live < 2)
        goto done;
    choose_cells(&gr, lo, hi, sum / (double)live, live);
    if ((st = fill_grid(mesh, box, &gr, &al, err)) != ISOSURF_OK)
        goto done;
    report->count = scan_cells(mesh, box, &gr, nthreads, ex, nex, &pr, &report->capped);
    if (pr.cancelled || (pr.fn && pr.fn(pr.user, 1.0))) {
        memset(report, 0, sizeof *report);
        st = isosurf__fail(err, ISOSURF_ERR_CANCELLED, "self-intersections: cancelled");
        goto done;
    }
    /* Merge the per-thread smallest pairs. */
    uint64_t best[K];
    size_t nbest = 0;
    for (int t = 0; t < nthreads; t++)
        for (size_t i = 0; i < nex[t]; i++)
            keep_example(best, &nbest, ex[(size_t)t * K + i]);
    report->example_count = nbest;
    for (size_t i = 0; i < nbest; i++) {
        report->examples[i][0] = (uint32_t)(best[i] >> 32);
        report->examples[i][1] = (uint32_t)best[i];
    }
done:
    isosurf__free(&al, box);
    isosurf__free(&al, ex);
    isosurf__free(&al, nex);
    isosurf__free(&al, gr.offsets);
    isosurf__free(&al, gr.items);
    return st;
}

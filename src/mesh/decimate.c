/*
 * decimate.c - quadric-error edge collapse (isosurf_mesh_decimate).
 *
 * M. Garland and P. Heckbert, "Surface simplification using quadric error
 * metrics", SIGGRAPH 1997. Each vertex starts with the sum over its
 * triangles of area * (plane quadric); an edge (u, v) costs the minimum of
 * (Q_u + Q_v) over space (or over the segment u-v when the 3x3 system is
 * ill-conditioned or its solution lies far from the edge), divided by the
 * summed area, so costs are mean squared distances. When boundary edges may
 * collapse, each boundary edge adds the plane through it perpendicular to
 * its triangle, weighted by BOUNDARY_WEIGHT * length^2 (the paper's
 * boundary-preserving penalty), to both its endpoints.
 *
 * Order: in passes rather than with one global heap (whose cache misses on
 * stale entries cost more than the collapses). Each pass costs every live
 * edge (reusing the cost of an edge whose endpoints no collapse changed
 * since: a clock counts the collapses), sorts the cheapest third of them (a
 * histogram of the top cost bits selects them, then a radix sort of the
 * cost bits), and walks them in order; an edge with an endpoint that an
 * earlier collapse of the pass changed is re-costed and taken only if it is
 * still no dearer than the next edge in line (the link and flip checks
 * always look at the current mesh). Passes repeat until the target is
 * reached or a pass collapses nothing. Ties in cost go to the edge found
 * first (corner order), so the result is deterministic.
 *
 * Deviations: only edges are collapsed (no virtual pairs, so no gaps are
 * closed); a collapse must pass the link condition (Dey et al. 1999, with
 * the boundary closed by a virtual vertex: an interior edge's endpoints
 * share exactly the two vertices opposite it and no edge of both links (the
 * tetrahedron case), and are not both on the boundary; a boundary edge's
 * endpoints share exactly its one opposite vertex, and the triangle is not
 * a whole component), which keeps the surface manifold, its topology and
 * its number of boundary loops; no triangle may flip (turn by more than 90
 * degrees, or face away from the summed normals of the original triangles
 * its corners stand for) or lose nearly all its area; endpoints on
 * non-manifold edges (and, unless asked, on boundary edges) are locked.
 *
 * Connectivity: per vertex a singly linked list of its corners (corner id =
 * 4 * triangle + slot; slot 3 repeats slot 0, so the next corner's vertex
 * is always at c + 1 and no corner arithmetic divides by 3). Collapsing v
 * into u kills the triangles of the edge, renames v's corners to u and
 * splices them into u's list; dead corners are unlinked whenever a list is
 * walked.
 */
#include "adjacency.h"
#include "decimate_sort.h"
#include "sort.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NIL UINT32_MAX
#define TRI_OF(c) ((c) >> 2)

/* Vertex flags. */
#define FLAG_LOCKED 1u
#define FLAG_DEAD 2u
#define FLAG_BORDER 4u /* on a boundary edge, which may collapse */

/* The weight of a boundary edge's perpendicular plane, per squared length,
 * against the surface planes' weight of one per unit area. */
#define BOUNDARY_WEIGHT 10.0

/* xx xy xz xw yy yz yw zz zw ww, and the summed area. */
typedef struct quadric {
    double q[10];
    double w;
} quadric;

typedef struct dec_work {
    isosurf_allocator alloc;
    void *block;                 /* every array below but neighbours (work_layout) */
    size_t vertex_count, triangle_count;
    size_t live;                 /* triangles not yet collapsed away */
    int boundary;                /* boundary edges may collapse */
    double *pos;
    uint32_t *idx;               /* working copy of the triangles, 4 slots each (a b c a) */
    uint8_t *dead_t;             /* per triangle */
    uint32_t *live_triangles;    /* the triangles live at the last gather, in order */
    size_t live_triangle_count;
    uint8_t *flags;              /* per vertex: FLAG_* */
    uint32_t *head, *next;       /* corner lists */
    quadric *quadrics;           /* per vertex */
    double *normal_sums;         /* per vertex: summed area normals of the original triangles
                                    merged in */
    uint64_t *keys, *keys_tmp;   /* cost bits << 32 | corner, 3m each */
    uint32_t *histogram;         /* ISOSURF__DECIMATE_HISTOGRAM counters */
    uint32_t clock;              /* collapses so far */
    uint32_t *corner_cost;       /* per corner: its edge's cost bits, computed at clock
                                    corner_cost_time - 1 */
    uint32_t *corner_cost_time;  /* per corner: 0 (none) or 1 + the clock when its cost was
                                    computed */
    uint32_t *changed;           /* per vertex: the clock when a collapse last moved it */
    uint32_t *mark;              /* per vertex: link-condition marks (stamps) */
    uint32_t stamp;
    uint32_t *neighbours;        /* neighbour scratch of classify_vertices */
    size_t neighbour_capacity;
    int threads;                 /* for the costing (gather_costs) and init_quadrics */
    int hit_max_error;           /* the last pass met a candidate dearer than max_error */
    size_t collapses;            /* so far */
    size_t progress_step, progress_next; /* collapses between progress calls, the next call */
    size_t progress_total;       /* collapses to the target */
    isosurf_progress_fn progress;
    void *progress_user;
    int cancelled;
} dec_work;

/* Adds w * the plane's products (xx xy xz xw yy yz yw zz zw ww) and `area`. */
static void quadric_add(quadric *q, const double pl[10], double w, double area)
{
    for (int k = 0; k < 10; k++)
        q->q[k] += w * pl[k];
    q->w += area;
}

static void plane_products(const double n[3], double d, double pl[10])
{
    double p[4] = {n[0], n[1], n[2], d};
    int k = 0;
    for (int i = 0; i < 4; i++)
        for (int j = i; j < 4; j++)
            pl[k++] = p[i] * p[j];
}

static double dist2(const double a[3], const double b[3])
{
    double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return dx * dx + dy * dy + dz * dz;
}

/* Best position and cost of collapsing the edge (u, v). The quadric is
 * x.A x + 2 b.x + c; at the minimiser (A x = -b) its value is c + b.x. */
static double edge_cost(const dec_work *w, uint32_t u, uint32_t v, double p[3])
{
    const double *qu = w->quadrics[u].q, *qv = w->quadrics[v].q;
    double c[10];
    for (int k = 0; k < 10; k++)
        c[k] = qu[k] + qv[k];
    double area = w->quadrics[u].w + w->quadrics[v].w;
    double a00 = c[0], a01 = c[1], a02 = c[2], a11 = c[4], a12 = c[5], a22 = c[7];
    double b0 = c[3], b1 = c[6], b2 = c[8];
    const double *pu = w->pos + 3 * (size_t)u, *pv = w->pos + 3 * (size_t)v;
    double m00 = a11 * a22 - a12 * a12, m01 = a02 * a12 - a01 * a22, m02 = a01 * a12 - a02 * a11;
    double det = a00 * m00 + a01 * m01 + a02 * m02;
    double s = (a00 + a11 + a22) / 3;
    double e;
    if (fabs(det) > 1e-6 * s * s * s && s > 0) {
        double m11 = a00 * a22 - a02 * a02, m12 = a01 * a02 - a00 * a12;
        double m22 = a00 * a11 - a01 * a01, inv = -1 / det;
        p[0] = (m00 * b0 + m01 * b1 + m02 * b2) * inv;
        p[1] = (m01 * b0 + m11 * b1 + m12 * b2) * inv;
        p[2] = (m02 * b0 + m12 * b1 + m22 * b2) * inv;
        double mid[3] = {(pu[0] + pv[0]) / 2, (pu[1] + pv[1]) / 2, (pu[2] + pv[2]) / 2};
        if (dist2(p, mid) <= dist2(pu, pv)) {
            e = c[9] + b0 * p[0] + b1 * p[1] + b2 * p[2];
            goto done;
        }
    }
    /* On the segment pu + t d: Q = Q(pu) + 2 t d.r + t^2 d.A d, r = A pu + b. */
    {
        double d0 = pv[0] - pu[0], d1 = pv[1] - pu[1], d2 = pv[2] - pu[2];
        double r0 = a00 * pu[0] + a01 * pu[1] + a02 * pu[2] + b0;
        double r1 = a01 * pu[0] + a11 * pu[1] + a12 * pu[2] + b1;
        double r2 = a02 * pu[0] + a12 * pu[1] + a22 * pu[2] + b2;
        double q0 = pu[0] * (r0 + b0) + pu[1] * (r1 + b1) + pu[2] * (r2 + b2) + c[9];
        double g = d0 * r0 + d1 * r1 + d2 * r2;
        double h = d0 * (a00 * d0 + a01 * d1 + a02 * d2) + d1 * (a01 * d0 + a11 * d1 + a12 * d2) +
                   d2 * (a02 * d0 + a12 * d1 + a22 * d2);
        double t = 0.5;
        if (h > 0)
            t = -g / h;
        else if (g != 0)
            t = g < 0 ? 1 : 0;
        t = t < 0 ? 0 : t > 1 ? 1 : t;
        e = q0 + t * (2 * g + t * h);
        p[0] = pu[0] + t * d0;
        p[1] = pu[1] + t * d1;
        p[2] = pu[2] + t * d2;
    }
done:
    e = e > 0 ? e : 0;
    return area > 0 ? e / area : e;
}

/* The sort key of a cost: rounded up to float, whose bits order like the
 * values for costs >= 0. */
static uint32_t cost_bits(double cost)
{
    float f = (float)cost;
    uint32_t bits;
    memcpy(&bits, &f, sizeof bits);
    if ((double)f < cost)
        bits++; /* the next float up (f is finite here) */
    return bits;
}

static double key_cost(uint64_t key)
{
    uint32_t bits = (uint32_t)(key >> 32);
    float f;
    memcpy(&f, &bits, sizeof f);
    return f;
}

/* ---- corner lists ---- */

/* Unlinks the dead corners of v's list. */
static void prune(dec_work *w, uint32_t v)
{
    uint32_t *link = &w->head[v];
    while (*link != NIL) {
        uint32_t c = *link;
        if (w->dead_t[TRI_OF(c)])
            *link = w->next[c];
        else
            link = &w->next[c];
    }
}

/* Room for `need` entries in the neighbour scratch; 0 when out of memory. */
static int neighbours_reserve(dec_work *w, size_t need)
{
    if (need <= w->neighbour_capacity)
        return 1;
    size_t cap = w->neighbour_capacity * 2 > need ? w->neighbour_capacity * 2 : need;
    uint32_t *nb = isosurf__alloc(&w->alloc, cap * sizeof *nb);
    if (!nb)
        return 0;
    memcpy(nb, w->neighbours, w->neighbour_capacity * sizeof *nb);
    isosurf__free(&w->alloc, w->neighbours);
    w->neighbours = nb;
    w->neighbour_capacity = cap;
    return 1;
}

static uint32_t corner_next(const dec_work *w, uint32_t c)
{
    return w->idx[c + 1];
}

static uint32_t corner_prev(const dec_work *w, uint32_t c)
{
    /* slot 0 -> 2, 1 -> 0, 2 -> 1, from the 2-bit fields of 0x12 */
    return w->idx[(c & ~3u) | ((0x12u >> (2 * (c & 3))) & 3)];
}

static int tri_has(const dec_work *w, uint32_t t, uint32_t x)
{
    const uint32_t *i = w->idx + 4 * (size_t)t;
    return i[0] == x || i[1] == x || i[2] == x;
}

/* 1 if exactly one live triangle holds the edge (a, b). */
static int edge_is_boundary(const dec_work *w, uint32_t a, uint32_t b)
{
    int count = 0;
    for (uint32_t c = w->head[a]; c != NIL; c = w->next[c])
        count += !w->dead_t[TRI_OF(c)] && tri_has(w, TRI_OF(c), b);
    return count == 1;
}

/* ---- the checks ---- */

static void tri_normal(const double *a, const double *b, const double *c, double n[3])
{
    double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
}

/* Moving x to p must not flip or flatten x's triangles other than those
 * containing `other`: each must turn by less than 90 degrees, keep some
 * area, and face the same side as the original surface it stands for (the
 * summed original normals of its corners, `other`'s merged into x's). */
static int fan_ok(const dec_work *w, uint32_t x, uint32_t other, const double p[3])
{
    /* With b, d fixed, the normal (b - q) x (d - q) = b x d + q x (b - d) is
     * affine in q: n1 = n0 + (p - x) x (b - d). */
    const double *px = w->pos + 3 * (size_t)x;
    double rx[3], dl[3] = {p[0] - px[0], p[1] - px[1], p[2] - px[2]};
    for (int a = 0; a < 3; a++)
        rx[a] = w->normal_sums[3 * (size_t)x + a] + w->normal_sums[3 * (size_t)other + a];
    for (uint32_t c = w->head[x]; c != NIL; c = w->next[c]) {
        uint32_t t = TRI_OF(c);
        if (tri_has(w, t, other))
            continue;
        uint32_t ib = corner_next(w, c), id = corner_prev(w, c);
        const double *b = w->pos + 3 * (size_t)ib, *d = w->pos + 3 * (size_t)id;
        const double *rb = w->normal_sums + 3 * (size_t)ib, *rd = w->normal_sums + 3 * (size_t)id;
        double n0[3], e[3] = {b[0] - d[0], b[1] - d[1], b[2] - d[2]};
        tri_normal(px, b, d, n0);
        double n1[3] = {n0[0] + dl[1] * e[2] - dl[2] * e[1], n0[1] + dl[2] * e[0] - dl[0] * e[2],
                        n0[2] + dl[0] * e[1] - dl[1] * e[0]};
        double dot = n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2];
        double l0 = n0[0] * n0[0] + n0[1] * n0[1] + n0[2] * n0[2];
        double l1 = n1[0] * n1[0] + n1[1] * n1[1] + n1[2] * n1[2];
        double side = n1[0] * (rx[0] + rb[0] + rd[0]) + n1[1] * (rx[1] + rb[1] + rd[1]) +
                      n1[2] * (rx[2] + rb[2] + rd[2]);
        if (!(dot > 0) || l1 < 1e-8 * l0 || !(side > 0))
            return 0;
    }
    return 1;
}

/* A fresh stamp s for the marks (s and s + 1 unused so far). */
static uint32_t next_stamp(dec_work *w)
{
    if (w->stamp >= UINT32_MAX - 2) {
        memset(w->mark, 0, w->vertex_count * sizeof *w->mark);
        w->stamp = 0;
    }
    w->stamp += 2;
    return w->stamp - 1;
}

/* The link condition for the edge (u, v) (see the top of the file):
 * returns 1 if the collapse is allowed. */
static int link_ok(dec_work *w, uint32_t u, uint32_t v)
{
    /* Mark N(u) with s; note the triangles of the edge and their third
     * vertices. */
    uint32_t s = next_stamp(w);
    uint32_t opp[2] = {NIL, NIL}, count = 0;
    for (uint32_t c = w->head[u]; c != NIL; c = w->next[c]) {
        uint32_t x = corner_next(w, c), y = corner_prev(w, c);
        w->mark[x] = s;
        w->mark[y] = s;
        if (x == v || y == v) {
            if (count == 2)
                return 0;
            opp[count++] = x == v ? y : x;
        }
    }
    int both_border = (w->flags[u] & w->flags[v] & FLAG_BORDER) != 0;
    if (count == 2) {
        if (opp[0] == opp[1] || both_border)
            return 0;
    } else if (count != 1 || !both_border) {
        return 0;
    }
    /* Count the distinct neighbours of v in N(u) (marking them s + 1). */
    uint32_t shared = 0;
    for (uint32_t c = w->head[v]; c != NIL; c = w->next[c]) {
        uint32_t x = corner_next(w, c), y = corner_prev(w, c);
        if (w->mark[x] == s) {
            w->mark[x] = s + 1;
            shared++;
        }
        if (w->mark[y] == s) {
            w->mark[y] = s + 1;
            shared++;
        }
    }
    if (shared != count)
        return 0;
    if (count == 1) /* the edges u-o and v-o both on the boundary: a lone triangle */
        return !(edge_is_boundary(w, u, opp[0]) && edge_is_boundary(w, v, opp[0]));
    /* The edge a-b in both links: triangles (u, a, b) and (v, a, b) both
     * exist (the tetrahedron case), and the collapse would fold them. */
    int both = 1;
    for (int e = 0; e < 2 && both; e++) {
        uint32_t x = e ? v : u;
        int found = 0;
        for (uint32_t c = w->head[x]; c != NIL && !found; c = w->next[c])
            found = tri_has(w, TRI_OF(c), opp[0]) && tri_has(w, TRI_OF(c), opp[1]);
        both = found;
    }
    return !both;
}

/* ---- the collapse ---- */

/* Merges `gone` into `keep` at p. */
static void do_collapse(dec_work *w, uint32_t keep, uint32_t gone, const double p[3])
{
    memcpy(w->pos + 3 * (size_t)keep, p, 3 * sizeof *p);
    /* The vertices opposite the edge, whose lists lose a dead triangle. */
    uint32_t opp[2] = {NIL, NIL}, nopp = 0;
    for (uint32_t c = w->head[gone]; c != NIL; c = w->next[c])
        if (tri_has(w, TRI_OF(c), keep) && nopp < 2) {
            uint32_t x = corner_next(w, c);
            opp[nopp++] = x == keep ? corner_prev(w, c) : x;
            w->dead_t[TRI_OF(c)] = 1;
            w->live--;
        }
    quadric *qk = &w->quadrics[keep];
    const quadric *qg = &w->quadrics[gone];
    for (int k = 0; k < 10; k++)
        qk->q[k] += qg->q[k];
    qk->w += qg->w;
    for (int a = 0; a < 3; a++)
        w->normal_sums[3 * (size_t)keep + (size_t)a] +=
            w->normal_sums[3 * (size_t)gone + (size_t)a];
    w->changed[keep] = ++w->clock;
    w->flags[keep] |= w->flags[gone] & FLAG_BORDER;
    /* Rename gone's live corners and splice them in front of keep's list. */
    uint32_t c = w->head[gone];
    while (c != NIL) {
        uint32_t nx = w->next[c];
        if (!w->dead_t[TRI_OF(c)]) {
            w->idx[c] = keep;
            if ((c & 3) == 0)
                w->idx[c + 3] = keep;
            w->next[c] = w->head[keep];
            w->head[keep] = c;
        }
        c = nx;
    }
    w->head[gone] = NIL;
    prune(w, keep);
    w->flags[gone] = FLAG_DEAD;
    for (uint32_t k = 0; k < nopp; k++)
        prune(w, opp[k]);
}

/* Brings the costs of triangle t's candidate corners up to date (a corner's
 * cost is reused while neither endpoint changed since it was computed) and
 * returns them as bits 0..2 of a mask. Writes only t's corners, so
 * gather_costs may run it on threads. */
static unsigned cost_triangle(dec_work *w, uint32_t t)
{
    const uint32_t *tri = w->idx + 4 * (size_t)t;
    unsigned emit = 0;
    for (int e = 0; e < 3; e++) {
        uint32_t a = tri[e], b = tri[e + 1];
        if (a > b && !w->boundary)
            continue;
        unsigned fa = w->flags[a], fb = w->flags[b];
        if ((fa | fb) & (FLAG_LOCKED | FLAG_DEAD))
            continue;
        if (a > b && !((fa & fb & FLAG_BORDER) && edge_is_boundary(w, a, b)))
            continue;
        size_t c = 4 * (size_t)t + (size_t)e;
        uint32_t ct = w->corner_cost_time[c];
        if (!(ct > w->changed[a] && ct > w->changed[b])) {
            double p[3];
            w->corner_cost[c] = cost_bits(a < b ? edge_cost(w, a, b, p) : edge_cost(w, b, a, p));
            w->corner_cost_time[c] = w->clock + 1;
        }
        emit |= 1u << e;
    }
    return emit;
}

/* The costing of gather_candidates first, on w->threads threads: each
 * triangle's corners are its own, so the costs do not depend on the thread
 * count, and gather_candidates then finds them all fresh. */
static void gather_costs(dec_work *w)
{
    long long count = (long long)w->live_triangle_count;
    (void)count;
#pragma omp parallel for schedule(dynamic, 4096) num_threads(w->threads) if (count > 65536)
    for (long long i = 0; i < count; i++)
        if (!w->dead_t[w->live_triangles[i]])
            cost_triangle(w, w->live_triangles[i]);
}

/* The candidates of a pass into keys: every live edge between unlocked
 * vertices, from the triangles' directed edges a -> b with a < b (once per
 * edge on a consistently wound mesh; on an inconsistent one an edge may
 * come twice, which is harmless, or not at all, which only leaves it
 * uncollapsed), and boundary edges either way. A corner's cost is reused
 * while neither endpoint changed since it was computed. Returns the count. */
static size_t gather_candidates(dec_work *w)
{
    if (w->threads > 1)
        gather_costs(w); /* then every cost below is fresh */
    size_t count = 0, kept = 0;
    for (size_t i = 0; i < w->live_triangle_count; i++) {
        uint32_t t = w->live_triangles[i];
        if (w->dead_t[t])
            continue;
        w->live_triangles[kept++] = t;
        unsigned emit = cost_triangle(w, t);
        for (unsigned e = 0; e < 3; e++)
            if (emit >> e & 1) {
                size_t c = 4 * (size_t)t + e;
                w->keys[count++] = (uint64_t)w->corner_cost[c] << 32 | (uint64_t)c;
            }
    }
    w->live_triangle_count = kept;
    return count;
}

#define PREFETCH_FAR 16
#define PREFETCH_NEAR 6

static void prefetch_vertex(const dec_work *w, uint32_t v)
{
    __builtin_prefetch(w->flags + v);
    __builtin_prefetch(w->changed + v);
    __builtin_prefetch(w->head + v);
    __builtin_prefetch(w->quadrics + v);
    __builtin_prefetch((const char *)(w->quadrics + v) + 64);
    __builtin_prefetch(w->pos + 3 * (size_t)v);
}

static void prefetch_edge(const dec_work *w, uint32_t c)
{
    __builtin_prefetch(w->corner_cost_time + c);
    __builtin_prefetch(w->dead_t + TRI_OF(c));
    prefetch_vertex(w, w->idx[c]);
    prefetch_vertex(w, w->idx[c + 1]);
}

/* One pass: the cheapest third of the candidates in order of cost, each
 * applied if allowed; one whose endpoint an earlier collapse of the pass
 * moved only if its new cost is still no dearer than the next in line.
 * Returns the number of collapses. */
static size_t run_pass(dec_work *w, size_t target, double max_cost)
{
    w->hit_max_error = 0;
    size_t count = gather_candidates(w);
    size_t limit = count / 3 + 1;
    size_t sorted =
        isosurf__decimate_sort_cheapest(&w->keys, &w->keys_tmp, w->histogram, count, limit + 1);
    size_t collapses = 0;
    /* The candidates come in cost order, so each touches memory far from the
     * last: the walk is bound by cache misses, not arithmetic. Prefetch the
     * triangle of the candidate PREFETCH_FAR ahead and the endpoint data
     * (flags, clocks, quadrics, positions, list heads) of the one
     * PREFETCH_NEAR ahead, whose triangle arrived meanwhile. */
    for (size_t i = 0; i < sorted && i < limit && w->live > target; i++) {
        if (i + PREFETCH_FAR < sorted)
            __builtin_prefetch(w->idx + ((uint32_t)w->keys[i + PREFETCH_FAR] & ~3u));
        if (i + PREFETCH_NEAR < sorted)
            prefetch_edge(w, (uint32_t)w->keys[i + PREFETCH_NEAR]);
        uint32_t c = (uint32_t)w->keys[i];
        if (w->dead_t[TRI_OF(c)])
            continue;
        uint32_t a = w->idx[c], b = corner_next(w, c);
        uint32_t u = a < b ? a : b, v = a < b ? b : a;
        if ((w->flags[u] | w->flags[v]) & (FLAG_LOCKED | FLAG_DEAD))
            continue;
        double p[3], cost;
        if (!(w->corner_cost_time[c] > w->changed[u] && w->corner_cost_time[c] > w->changed[v])) {
            /* A collapse of this pass moved an endpoint: take the edge only
             * if it is still no dearer than the next in line. */
            cost = edge_cost(w, u, v, p);
            w->corner_cost[c] = cost_bits(cost);
            w->corner_cost_time[c] = w->clock + 1;
            double next = i + 1 < sorted ? key_cost(w->keys[i + 1]) : INFINITY;
            if (cost > max_cost)
                w->hit_max_error = 1;
            if (cost > next || cost > max_cost || !link_ok(w, u, v))
                continue;
        } else {
            /* The cost is exact (to float rounding); the position is
             * computed again (it is not kept per candidate) once the link
             * condition holds. */
            if (key_cost(w->keys[i]) > max_cost) {
                w->hit_max_error = 1;
                break;
            }
            if (!link_ok(w, u, v))
                continue;
            cost = edge_cost(w, u, v, p);
            if (cost > max_cost) {
                w->hit_max_error = 1;
                break;
            }
        }
        if (!fan_ok(w, u, v, p) || !fan_ok(w, v, u, p))
            continue;
        do_collapse(w, u, v, p);
        collapses++;
        if (++w->collapses >= w->progress_next && w->progress) {
            w->progress_next += w->progress_step;
            double f = (double)w->collapses / (double)w->progress_total;
            if (w->progress(w->progress_user, f < 1 ? f : 1)) {
                w->cancelled = 1;
                break;
            }
        }
    }
    return collapses;
}

static isosurf_status check_options(const isosurf_decimate_options *o, size_t m, size_t *target,
                                    double *max_cost, isosurf_error *err)
{
    ISOSURF_RETURN_IF(!o || (o->target_ratio == 0 && o->target_triangles == 0 &&
                             o->max_error == 0),
                      err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "decimate: no target (target_ratio, target_triangles or max_error)");
    ISOSURF_RETURN_IF(!(o->target_ratio >= 0 && o->target_ratio <= 1), err,
                      ISOSURF_ERR_INVALID_ARGUMENT,
                      "decimate: target_ratio %g is not in (0, 1]", o->target_ratio);
    ISOSURF_RETURN_IF(!(o->max_error >= 0 && isfinite(o->max_error)), err,
                      ISOSURF_ERR_INVALID_ARGUMENT,
                      "decimate: max_error %g is not a finite distance >= 0", o->max_error);
    *target = 0;
    if (o->target_ratio > 0)
        *target = (size_t)ceil(o->target_ratio * (double)m);
    if (o->target_triangles > *target)
        *target = o->target_triangles;
    *max_cost = o->max_error > 0 ? o->max_error * o->max_error : INFINITY;
    return ISOSURF_OK;
}

static void work_free(dec_work *w)
{
    isosurf__free(&w->alloc, w->block);
    isosurf__free(&w->alloc, w->neighbours);
}

/* Points the work arrays into `base` (64-byte aligned each; the ones that
 * start zeroed first, so one memset clears them) and returns the bytes they
 * take, and in *zeroed the bytes of the zeroed group. With base NULL only
 * the sizes are computed. */
static size_t work_layout(dec_work *w, char *base, size_t *zeroed)
{
    size_t n = w->vertex_count ? w->vertex_count : 1;
    size_t m = w->triangle_count ? w->triangle_count : 1, at = 0;
#define TAKE(field, count)                                                                         \
    do {                                                                                           \
        at = (at + 63) & ~(size_t)63;                                                              \
        if (base)                                                                                  \
            w->field = (void *)(base + at);                                                        \
        at += (count) * sizeof *w->field;                                                          \
    } while (0)
    TAKE(quadrics, n);
    TAKE(normal_sums, 3 * n);
    TAKE(corner_cost_time, 4 * m);
    TAKE(changed, n);
    TAKE(mark, n);
    TAKE(dead_t, m);
    TAKE(flags, n);
    *zeroed = at;
    TAKE(pos, 3 * n);
    TAKE(idx, 4 * m);
    TAKE(live_triangles, m);
    TAKE(head, n);
    TAKE(next, 4 * m);
    TAKE(keys, 3 * m);
    TAKE(keys_tmp, 3 * m);
    TAKE(histogram, ISOSURF__DECIMATE_HISTOGRAM);
    TAKE(corner_cost, 4 * m);
#undef TAKE
    return at;
}

/* The work arrays come from one block rather than seventeen: from 2 MiB up
 * the default allocator maps it on transparent huge pages, so its first
 * touch faults once per 2 MiB instead of once per 4 KiB page. */
static int work_alloc(dec_work *w)
{
    size_t zeroed;
    size_t bytes = work_layout(w, NULL, &zeroed);
    w->block = isosurf__alloc(&w->alloc, bytes);
    w->neighbour_capacity = 64;
    w->neighbours = isosurf__alloc(&w->alloc, w->neighbour_capacity * sizeof *w->neighbours);
    if (!w->block || !w->neighbours)
        return 0;
    work_layout(w, w->block, &zeroed);
    memset(w->block, 0, zeroed);
    return 1;
}

/* The boundary plane of the edge a -> b of a triangle with normal n (not
 * unit), added to both endpoints. */
static void add_boundary_plane(dec_work *w, uint32_t a, uint32_t b, const double n[3])
{
    const double *pa = w->pos + 3 * (size_t)a, *pb = w->pos + 3 * (size_t)b;
    double e[3] = {pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
    double m[3] = {e[1] * n[2] - e[2] * n[1], e[2] * n[0] - e[0] * n[2],
                   e[0] * n[1] - e[1] * n[0]};
    double len = sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
    if (!(len > 0))
        return;
    for (int k = 0; k < 3; k++)
        m[k] /= len;
    double pl[10];
    plane_products(m, -(m[0] * pa[0] + m[1] * pa[1] + m[2] * pa[2]), pl);
    double wt = BOUNDARY_WEIGHT * (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    quadric_add(&w->quadrics[a], pl, wt, 0);
    quadric_add(&w->quadrics[b], pl, wt, 0);
}

/* Each edge (v, x) is used by as many triangles as x appears among the
 * other corners of v's triangles. A vertex on an edge used three times or
 * more is locked; one on an edge used once (a boundary edge) is locked
 * unless boundary edges may collapse and it has exactly two of them, when
 * it is a border vertex and its boundary edges add their planes (from the
 * smaller endpoint's side, so once each). Returns 0 when out of memory. */
static int classify_vertices(dec_work *w)
{
    for (uint32_t v = 0; v < w->vertex_count; v++) {
        /* Fast path, the common interior vertex: the next corners are
         * distinct and the previous corners are the same vertices, so every
         * edge is used exactly twice. */
        uint32_t s = next_stamp(w);
        int plain = 1;
        for (uint32_t c = w->head[v]; c != NIL && plain; c = w->next[c]) {
            uint32_t x = corner_next(w, c);
            plain = w->mark[x] != s;
            w->mark[x] = s;
        }
        for (uint32_t c = w->head[v]; c != NIL && plain; c = w->next[c]) {
            uint32_t y = corner_prev(w, c);
            plain = w->mark[y] == s;
            w->mark[y] = s + 1;
        }
        if (plain)
            continue;
        size_t k = 0;
        for (uint32_t c = w->head[v]; c != NIL; c = w->next[c]) {
            if (!neighbours_reserve(w, k + 2))
                return 0;
            w->neighbours[k++] = corner_next(w, c);
            w->neighbours[k++] = corner_prev(w, c);
        }
        uint32_t *x = w->neighbours;
        isosurf_sort_small_u32(x, k);
        unsigned once = 0, many = 0;
        for (size_t g = 0; g < k;) {
            size_t e = g;
            while (e < k && x[e] == x[g])
                e++;
            once += e - g == 1;
            many += e - g > 2;
            g = e;
        }
        if (many || (once && (!w->boundary || once != 2)))
            w->flags[v] |= FLAG_LOCKED;
        else if (once)
            w->flags[v] |= FLAG_BORDER;
    }
    if (!w->boundary)
        return 1;
    for (size_t t = 0; t < w->triangle_count; t++) {
        const uint32_t *i = w->idx + 4 * t;
        for (int e = 0; e < 3; e++) {
            uint32_t a = i[e], b = i[e + 1];
            if ((w->flags[a] & w->flags[b] & FLAG_BORDER) && edge_is_boundary(w, a, b)) {
                double n[3];
                tri_normal(w->pos + 3 * (size_t)i[0], w->pos + 3 * (size_t)i[1],
                           w->pos + 3 * (size_t)i[2], n);
                add_boundary_plane(w, a, b, n);
            }
        }
    }
    return 1;
}

/* The working copy, the corner lists and the quadrics. Returns 0 when out
 * of memory. */
static int init_work(dec_work *w, const isosurf_mesh *mesh)
{
    for (size_t i = 0; i < 3 * w->vertex_count; i++)
        w->pos[i] = mesh->positions[i];
    for (size_t t = 0; t < w->triangle_count; t++) {
        memcpy(w->idx + 4 * t, mesh->indices + 3 * t, 3 * sizeof *w->idx);
        w->idx[4 * t + 3] = w->idx[4 * t];
    }
    for (size_t v = 0; v < w->vertex_count; v++)
        w->head[v] = NIL;
    for (size_t c = 4 * w->triangle_count; c-- > 0;) {
        if ((c & 3) == 3)
            continue;
        w->next[c] = w->head[w->idx[c]];
        w->head[w->idx[c]] = (uint32_t)c;
    }
    w->live = w->live_triangle_count = w->triangle_count;
    for (size_t t = 0; t < w->triangle_count; t++) {
        w->live_triangles[t] = (uint32_t)t;
        const uint32_t *i = w->idx + 4 * t;
        double n[3];
        tri_normal(w->pos + 3 * (size_t)i[0], w->pos + 3 * (size_t)i[1],
                   w->pos + 3 * (size_t)i[2], n);
        double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (i[0] == i[1] || i[1] == i[2] || i[0] == i[2]) {
            /* Degenerate input: lock its vertices rather than reason about it. */
            w->flags[i[0]] = w->flags[i[1]] = w->flags[i[2]] = FLAG_LOCKED;
            continue;
        }
        if (len == 0)
            continue;
        double u[3] = {n[0] / len, n[1] / len, n[2] / len}, pl[10];
        const double *p0 = w->pos + 3 * (size_t)i[0];
        plane_products(u, -(u[0] * p0[0] + u[1] * p0[1] + u[2] * p0[2]), pl);
        for (int k = 0; k < 3; k++) {
            quadric_add(&w->quadrics[i[k]], pl, 0.5 * len, 0.5 * len);
            for (int a = 0; a < 3; a++)
                w->normal_sums[3 * (size_t)i[k] + (size_t)a] += n[a];
        }
    }
    return classify_vertices(w);
}

/* Writes the result back into the mesh (whose buffers are large enough). */
static void write_back(dec_work *w, isosurf_mesh *mesh, uint32_t *scratch)
{
    for (size_t i = 0; i < 3 * w->vertex_count; i++)
        mesh->positions[i] = (float)w->pos[i];
    size_t k = 0;
    for (size_t t = 0; t < w->triangle_count; t++)
        if (!w->dead_t[t])
            memcpy(mesh->indices + 3 * k++, w->idx + 4 * t, 3 * sizeof *w->idx);
    mesh->triangle_count = k;
    isosurf__mesh_drop_unreferenced(mesh, scratch);
}

isosurf_status isosurf_mesh_decimate(isosurf_mesh *mesh, const isosurf_decimate_options *options,
                                     isosurf_error *err)
{
    isosurf_status st = isosurf__mesh_validate(mesh, err);
    if (st != ISOSURF_OK)
        return st;
    size_t target = 0;
    double max_cost = 0;
    if ((st = check_options(options, mesh->triangle_count, &target, &max_cost, err)))
        return st;
    isosurf_decimate_report *report = options->report;
    if (report) {
        memset(report, 0, sizeof *report);
        report->triangles_before = report->triangles = mesh->triangle_count;
        report->target_triangles = target;
        report->stopped = ISOSURF_DECIMATE_STOP_TARGET;
    }
    if (mesh->triangle_count <= target)
        return ISOSURF_OK;
    dec_work w;
    memset(&w, 0, sizeof w);
    w.alloc = isosurf__mesh_scratch_allocator(mesh, options->allocator);
    w.vertex_count = mesh->vertex_count;
    w.triangle_count = mesh->triangle_count;
    w.boundary = options->collapse_boundary != 0;
    w.threads = isosurf_thread_count(options->threads);
    w.progress = options->progress;
    w.progress_user = options->progress_user;
    /* Each collapse removes about two triangles. */
    w.progress_total = (mesh->triangle_count - target) / 2 + 1;
    w.progress_step = w.progress_total / 200 + 1;
    w.progress_next = w.progress_step;
    mesh_vertex_triangles vt = {0};
    if (!work_alloc(&w) ||
        (mesh->normals && isosurf__mesh_vertex_triangles_build(mesh, &w.alloc, &vt, err)) ||
        !init_work(&w, mesh)) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                          "decimate: cannot allocate work space for %zu vertices, %zu triangles",
                          w.vertex_count, w.triangle_count);
        goto done;
    }
    while (w.live > target && !w.cancelled)
        if (run_pass(&w, target, max_cost) == 0)
            break;
    if (w.cancelled) {
        st = isosurf__fail(err, ISOSURF_ERR_CANCELLED, "decimate: cancelled");
        goto done;
    }
    if (report) {
        report->collapses = w.collapses;
        report->stopped = w.live <= target     ? ISOSURF_DECIMATE_STOP_TARGET
                          : w.hit_max_error ? ISOSURF_DECIMATE_STOP_MAX_ERROR
                                            : ISOSURF_DECIMATE_STOP_NO_COLLAPSE;
    }
    write_back(&w, mesh, w.mark);
    if (report)
        report->triangles = mesh->triangle_count;
    if (mesh->normals) {
        isosurf__mesh_vertex_triangles_fill(mesh, &vt);
        isosurf__mesh_normals_from_adjacency(mesh, &vt, 1);
    }
done:
    isosurf__mesh_vertex_triangles_free(&w.alloc, &vt);
    work_free(&w);
    return st;
}

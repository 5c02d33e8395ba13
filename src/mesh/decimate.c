/*
 * decimate.c - quadric-error edge collapse (isosurf_mesh_decimate).
 *
 * M. Garland and P. Heckbert, "Surface simplification using quadric error
 * metrics", SIGGRAPH 1997. Each vertex starts with the sum over its
 * triangles of area * (plane quadric); an edge (u, v) costs the minimum of
 * (Q_u + Q_v) over space (or over u, v and the midpoint when the 3x3 system
 * is ill-conditioned or its solution lies far from the edge), divided by the
 * summed area, so costs are mean squared distances.
 *
 * Order: in passes rather than with one global heap (whose cache misses on
 * stale entries cost more than the collapses). Each pass costs every live
 * edge, sorts them (radix sort of cost bits), and walks the cheapest third
 * in order; an edge whose neighbourhood an earlier collapse of the pass
 * changed is re-costed and taken only if it is still no dearer than the
 * next edge in line. Passes repeat until the target is reached or a pass
 * collapses nothing. Ties in cost go to the edge found first (vertex
 * order), so the result is deterministic.
 *
 * Deviations: only edges are collapsed (no virtual pairs, so no gaps are
 * closed); a collapse must pass the link condition (the endpoints share
 * exactly the two vertices opposite the edge, and the two fans do not both
 * hold a triangle on those two: the tetrahedron case), which
 * keeps the surface manifold and its topology; no triangle may flip (turn by
 * more than 90 degrees, or face away from the summed normals of the original
 * triangles its corners stand for) or lose nearly all its area; endpoints on
 * boundary or non-manifold edges are locked.
 *
 * Connectivity: per vertex a singly linked list of its corners (corner id =
 * 3 * triangle + slot). Collapsing u into v kills the two triangles of the
 * edge, renames u's corners to v and splices them into v's list; dead
 * corners are unlinked whenever a list is walked.
 */
#include "adjacency.h"

#include <float.h>
#include <math.h>
#include <string.h>

#define NIL UINT32_MAX

/* xx xy xz xw yy yz yw zz zw ww, and the summed area. */
typedef struct quadric {
    double q[10];
    double w;
} quadric;

typedef struct collapse {
    double cost;
    double p[3];
    uint32_t u, v; /* u < v */
} collapse;

typedef struct dec_work {
    isosurf_allocator a;
    size_t n, m, live;
    double *pos;
    uint32_t *idx;   /* working copy of the triangles */
    uint8_t *dead_t; /* per triangle */
    uint8_t *flags;  /* per vertex: 1 locked, 2 dead */
    uint32_t *head, *next; /* corner lists */
    quadric *q;
    double *rn;      /* per vertex: summed area normals of the original triangles merged in */
    collapse *cand;  /* the candidate collapses of one pass */
    uint64_t *keys;  /* float cost bits << 32 | candidate index, sorted */
    size_t cand_cap;
    uint32_t *touched; /* per vertex: the last pass that changed its neighbourhood */
    uint32_t *nb;    /* neighbour scratch */
    size_t nb_cap;
} dec_work;

static void quadric_add_plane(quadric *q, const double n[3], double d, double w)
{
    double p[4] = {n[0], n[1], n[2], d};
    int k = 0;
    for (int i = 0; i < 4; i++)
        for (int j = i; j < 4; j++)
            q->q[k++] += w * p[i] * p[j];
    q->w += w;
}

static void quadric_sum(const quadric *a, const quadric *b, quadric *o)
{
    for (int k = 0; k < 10; k++)
        o->q[k] = a->q[k] + b->q[k];
    o->w = a->w + b->w;
}

static double quadric_eval(const quadric *q, const double p[3])
{
    const double *c = q->q;
    double x = p[0], y = p[1], z = p[2];
    double e = c[0] * x * x + 2 * c[1] * x * y + 2 * c[2] * x * z + 2 * c[3] * x + c[4] * y * y +
               2 * c[5] * y * z + 2 * c[6] * y + c[7] * z * z + 2 * c[8] * z + c[9];
    return e > 0 ? e : 0;
}

/* The minimiser of q, or 0 when the system is ill-conditioned. */
static int quadric_solve(const quadric *q, double p[3])
{
    const double *c = q->q;
    double a00 = c[0], a01 = c[1], a02 = c[2], a11 = c[4], a12 = c[5], a22 = c[7];
    double b0 = -c[3], b1 = -c[6], b2 = -c[8];
    double m00 = a11 * a22 - a12 * a12, m01 = a02 * a12 - a01 * a22, m02 = a01 * a12 - a02 * a11;
    double det = a00 * m00 + a01 * m01 + a02 * m02;
    double s = (a00 + a11 + a22) / 3;
    if (!(fabs(det) > 1e-6 * s * s * s) || s <= 0)
        return 0;
    double m11 = a00 * a22 - a02 * a02, m12 = a01 * a02 - a00 * a12, m22 = a00 * a11 - a01 * a01;
    p[0] = (m00 * b0 + m01 * b1 + m02 * b2) / det;
    p[1] = (m01 * b0 + m11 * b1 + m12 * b2) / det;
    p[2] = (m02 * b0 + m12 * b1 + m22 * b2) / det;
    return 1;
}

static double dist2(const double a[3], const double b[3])
{
    double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return dx * dx + dy * dy + dz * dz;
}

/* Best position and cost of collapsing the edge (u, v). */
static double edge_cost(const dec_work *w, uint32_t u, uint32_t v, double p[3])
{
    quadric q;
    quadric_sum(&w->q[u], &w->q[v], &q);
    const double *pu = w->pos + 3 * (size_t)u, *pv = w->pos + 3 * (size_t)v;
    double mid[3] = {(pu[0] + pv[0]) / 2, (pu[1] + pv[1]) / 2, (pu[2] + pv[2]) / 2};
    double best = INFINITY;
    if (quadric_solve(&q, p) && dist2(p, mid) <= dist2(pu, pv)) {
        best = quadric_eval(&q, p);
    } else {
        const double *cand[3] = {mid, pu, pv};
        for (int i = 0; i < 3; i++) {
            double e = quadric_eval(&q, cand[i]);
            if (e < best) {
                best = e;
                memcpy(p, cand[i], 3 * sizeof *p);
            }
        }
    }
    return q.w > 0 ? best / q.w : best;
}

/* Sort key of a candidate: the cost rounded up to float (whose bits order
 * like the values for costs >= 0), then the candidate's index, so ties go
 * to the earlier candidate and the order is deterministic. */
static uint64_t cand_key(double cost, size_t id)
{
    float f = (float)cost;
    if ((double)f < cost)
        f = nextafterf(f, INFINITY);
    uint32_t bits;
    memcpy(&bits, &f, sizeof bits);
    return (uint64_t)bits << 32 | (uint64_t)id;
}

/* ---- corner lists ---- */

/* Unlinks the dead corners of v's list. */
static void prune(dec_work *w, uint32_t v)
{
    uint32_t *link = &w->head[v];
    while (*link != NIL) {
        uint32_t c = *link;
        if (w->dead_t[c / 3])
            *link = w->next[c];
        else
            link = &w->next[c];
    }
}

/* Room for `need` entries in the neighbour scratch; 0 when out of memory. */
static int nb_reserve(dec_work *w, size_t need)
{
    if (need <= w->nb_cap)
        return 1;
    size_t cap = w->nb_cap * 2 > need ? w->nb_cap * 2 : need;
    uint32_t *nb = isosurf_alloc(&w->a, cap * sizeof *nb);
    if (!nb)
        return 0;
    memcpy(nb, w->nb, w->nb_cap * sizeof *nb);
    isosurf_free(&w->a, w->nb);
    w->nb = nb;
    w->nb_cap = cap;
    return 1;
}

/* Appends x to nb[0, *count) unless it is there. */
static int nb_add(dec_work *w, size_t *count, uint32_t x)
{
    for (size_t i = 0; i < *count; i++)
        if (w->nb[i] == x)
            return 1;
    if (!nb_reserve(w, *count + 1))
        return 0;
    w->nb[(*count)++] = x;
    return 1;
}

static uint32_t corner_next(const dec_work *w, uint32_t c)
{
    return w->idx[c - c % 3 + (c % 3 + 1) % 3];
}

static uint32_t corner_prev(const dec_work *w, uint32_t c)
{
    return w->idx[c - c % 3 + (c % 3 + 2) % 3];
}

static int tri_has(const dec_work *w, uint32_t t, uint32_t x)
{
    const uint32_t *i = w->idx + 3 * (size_t)t;
    return i[0] == x || i[1] == x || i[2] == x;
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
    for (uint32_t c = w->head[x]; c != NIL; c = w->next[c]) {
        uint32_t t = c / 3;
        if (tri_has(w, t, other))
            continue;
        uint32_t ib = corner_next(w, c), id = corner_prev(w, c);
        const double *b = w->pos + 3 * (size_t)ib, *d = w->pos + 3 * (size_t)id;
        double n0[3], n1[3], r[3];
        tri_normal(w->pos + 3 * (size_t)x, b, d, n0);
        tri_normal(p, b, d, n1);
        for (int a = 0; a < 3; a++)
            r[a] = w->rn[3 * (size_t)x + a] + w->rn[3 * (size_t)other + a] +
                   w->rn[3 * (size_t)ib + a] + w->rn[3 * (size_t)id + a];
        double dot = n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2];
        double l0 = n0[0] * n0[0] + n0[1] * n0[1] + n0[2] * n0[2];
        double l1 = n1[0] * n1[0] + n1[1] * n1[1] + n1[2] * n1[2];
        if (!(dot > 0) || l1 < 1e-8 * l0 || !(n1[0] * r[0] + n1[1] * r[1] + n1[2] * r[2] > 0))
            return 0;
    }
    return 1;
}

/* The link condition for the edge (u, v): returns 1 if allowed, 0 if not,
 * -1 when out of memory. */
static int link_ok(dec_work *w, uint32_t u, uint32_t v)
{
    /* The triangles of the edge and their third vertices. */
    uint32_t opp[2], count = 0;
    for (uint32_t c = w->head[u]; c != NIL; c = w->next[c]) {
        if (!tri_has(w, c / 3, v))
            continue;
        if (count == 2)
            return 0;
        uint32_t nx = corner_next(w, c), pv = corner_prev(w, c);
        opp[count++] = nx == v ? pv : nx;
    }
    if (count != 2 || opp[0] == opp[1])
        return 0;
    /* N(u) into nb[0, nu); then each distinct neighbour of v (other than
     * u) is appended once, counting those found in N(u). */
    size_t nu = 0, total, shared = 0;
    for (uint32_t c = w->head[u]; c != NIL; c = w->next[c])
        if (!nb_add(w, &nu, corner_next(w, c)) || !nb_add(w, &nu, corner_prev(w, c)))
            return -1;
    total = nu;
    for (uint32_t c = w->head[v]; c != NIL; c = w->next[c]) {
        uint32_t xs[2] = {corner_next(w, c), corner_prev(w, c)};
        for (int k = 0; k < 2; k++) {
            uint32_t x = xs[k];
            int seen = 0, in_u = 0;
            for (size_t i = nu; i < total && !seen; i++)
                seen = w->nb[i] == x;
            if (seen || x == u)
                continue;
            for (size_t i = 0; i < nu && !in_u; i++)
                in_u = w->nb[i] == x;
            shared += (size_t)in_u;
            if (!nb_reserve(w, total + 1))
                return -1;
            w->nb[total++] = x;
        }
    }
    if (shared != 2)
        return 0;
    /* The edge a-b in both links: triangles (u, a, b) and (v, a, b) both
     * exist (the tetrahedron case), and the collapse would fold them. */
    int both = 1;
    for (int e = 0; e < 2 && both; e++) {
        uint32_t x = e ? v : u;
        int found = 0;
        for (uint32_t c = w->head[x]; c != NIL && !found; c = w->next[c])
            found = tri_has(w, c / 3, opp[0]) && tri_has(w, c / 3, opp[1]);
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
        if (tri_has(w, c / 3, keep) && nopp < 2) {
            uint32_t x = corner_next(w, c);
            opp[nopp++] = x == keep ? corner_prev(w, c) : x;
        }
    quadric_sum(&w->q[keep], &w->q[gone], &w->q[keep]);
    for (int a = 0; a < 3; a++)
        w->rn[3 * (size_t)keep + (size_t)a] += w->rn[3 * (size_t)gone + (size_t)a];
    for (uint32_t c = w->head[gone]; c != NIL; c = w->next[c]) {
        uint32_t t = c / 3;
        if (tri_has(w, t, keep)) {
            w->dead_t[t] = 1;
            w->live--;
        }
    }
    /* Rename gone's live corners and splice them in front of keep's list. */
    uint32_t c = w->head[gone];
    while (c != NIL) {
        uint32_t nx = w->next[c];
        if (!w->dead_t[c / 3]) {
            w->idx[c] = keep;
            w->next[c] = w->head[keep];
            w->head[keep] = c;
        }
        c = nx;
    }
    w->head[gone] = NIL;
    prune(w, keep);
    w->flags[gone] = 2;
    for (uint32_t k = 0; k < nopp; k++)
        prune(w, opp[k]);
}

/* v and its neighbours are changed in pass `pass`. */
static void touch_ring(dec_work *w, uint32_t v, uint32_t pass)
{
    w->touched[v] = pass;
    for (uint32_t c = w->head[v]; c != NIL; c = w->next[c]) {
        w->touched[corner_next(w, c)] = pass;
        w->touched[corner_prev(w, c)] = pass;
    }
}

/* The candidates of a pass: every live edge between unlocked vertices, with
 * its best position and cost, taken from the triangles' directed edges
 * a -> b with a < b: once per edge on a consistently wound mesh (on an
 * inconsistent one an edge may come twice, which is harmless, or not at
 * all, which only leaves it uncollapsed). Returns the count. */
static size_t gather_candidates(dec_work *w)
{
    size_t count = 0;
    for (size_t t = 0; t < w->m; t++) {
        if (w->dead_t[t])
            continue;
        const uint32_t *tri = w->idx + 3 * t;
        for (int e = 0; e < 3; e++) {
            uint32_t a = tri[e], b = tri[(e + 1) % 3];
            if (a >= b || (w->flags[a] | w->flags[b]) || count == w->cand_cap)
                continue;
            collapse *c = &w->cand[count];
            c->u = a;
            c->v = b;
            c->cost = edge_cost(w, a, b, c->p);
            w->keys[count] = cand_key(c->cost, count);
            count++;
        }
    }
    return count;
}

/* One pass: the cheapest third of the candidates in order of cost, each
 * applied if allowed and if no earlier collapse of the pass changed its
 * neighbourhood (so its position and cost are still exact). Returns the
 * number of collapses, or -1 when out of memory. */
static long run_pass(dec_work *w, uint32_t pass, size_t target, double max_cost)
{
    size_t count = gather_candidates(w);
    if (mesh_sort_u64(w->keys, count, &w->a, NULL) != ISOSURF_OK)
        return -1;
    size_t limit = count / 3 + 1;
    long collapses = 0;
    for (size_t i = 0; i < count && i < limit && w->live > target; i++) {
        collapse *c = &w->cand[(uint32_t)w->keys[i]];
        if (c->cost > max_cost)
            break;
        if (w->flags[c->u] || w->flags[c->v])
            continue;
        if (w->touched[c->u] == pass || w->touched[c->v] == pass) {
            /* A collapse of this pass changed the neighbourhood: re-cost the
             * edge and take it only if it is still no dearer than the next
             * candidate in line. */
            c->cost = edge_cost(w, c->u, c->v, c->p);
            double next = i + 1 < count ? w->cand[(uint32_t)w->keys[i + 1]].cost : INFINITY;
            if (c->cost > next || c->cost > max_cost)
                continue;
        }
        int link = link_ok(w, c->u, c->v);
        if (link < 0)
            return -1;
        if (!link || !fan_ok(w, c->u, c->v, c->p) || !fan_ok(w, c->v, c->u, c->p))
            continue;
        touch_ring(w, c->u, pass);
        touch_ring(w, c->v, pass);
        do_collapse(w, c->u, c->v, c->p);
        collapses++;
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
    isosurf_free(&w->a, w->pos);
    isosurf_free(&w->a, w->idx);
    isosurf_free(&w->a, w->dead_t);
    isosurf_free(&w->a, w->flags);
    isosurf_free(&w->a, w->head);
    isosurf_free(&w->a, w->next);
    isosurf_free(&w->a, w->q);
    isosurf_free(&w->a, w->rn);
    isosurf_free(&w->a, w->keys);
    isosurf_free(&w->a, w->cand);
    isosurf_free(&w->a, w->touched);
    isosurf_free(&w->a, w->nb);
}

static int work_alloc(dec_work *w)
{
    size_t n = w->n ? w->n : 1, m = w->m ? w->m : 1;
    w->pos = isosurf_alloc(&w->a, 3 * n * sizeof *w->pos);
    w->idx = isosurf_alloc(&w->a, 3 * m * sizeof *w->idx);
    w->dead_t = isosurf_calloc(&w->a, m, 1);
    w->flags = isosurf_calloc(&w->a, n, 1);
    w->head = isosurf_alloc(&w->a, n * sizeof *w->head);
    w->next = isosurf_alloc(&w->a, 3 * m * sizeof *w->next);
    w->q = isosurf_calloc(&w->a, n, sizeof *w->q);
    w->rn = isosurf_calloc(&w->a, 3 * n, sizeof *w->rn);
    w->cand_cap = 3 * m;
    w->keys = isosurf_alloc(&w->a, w->cand_cap * sizeof *w->keys);
    w->cand = isosurf_alloc(&w->a, w->cand_cap * sizeof *w->cand);
    w->touched = isosurf_calloc(&w->a, n, sizeof *w->touched);
    w->nb_cap = 64;
    w->nb = isosurf_alloc(&w->a, w->nb_cap * sizeof *w->nb);
    return w->pos && w->idx && w->dead_t && w->flags && w->head && w->next && w->q &&
           w->rn && w->keys && w->cand && w->touched && w->nb;
}

static void init_work(dec_work *w, const isosurf_mesh *mesh, const mesh_neighbours *nb)
{
    for (size_t i = 0; i < 3 * w->n; i++)
        w->pos[i] = mesh->positions[i];
    memcpy(w->idx, mesh->indices, 3 * w->m * sizeof *w->idx);
    for (size_t v = 0; v < w->n; v++) {
        w->head[v] = NIL;
        w->flags[v] = nb->on_rim[v] ? 1 : 0;
    }
    for (size_t c = 3 * w->m; c-- > 0;) {
        w->next[c] = w->head[w->idx[c]];
        w->head[w->idx[c]] = (uint32_t)c;
    }
    w->live = w->m;
    for (size_t t = 0; t < w->m; t++) {
        const uint32_t *i = w->idx + 3 * t;
        double n[3];
        tri_normal(w->pos + 3 * (size_t)i[0], w->pos + 3 * (size_t)i[1],
                   w->pos + 3 * (size_t)i[2], n);
        double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (i[0] == i[1] || i[1] == i[2] || i[0] == i[2]) {
            /* Degenerate input: lock its vertices rather than reason about it. */
            w->flags[i[0]] = w->flags[i[1]] = w->flags[i[2]] = 1;
            continue;
        }
        if (len == 0)
            continue;
        double u[3] = {n[0] / len, n[1] / len, n[2] / len};
        const double *p0 = w->pos + 3 * (size_t)i[0];
        double d = -(u[0] * p0[0] + u[1] * p0[1] + u[2] * p0[2]);
        for (int k = 0; k < 3; k++) {
            quadric_add_plane(&w->q[i[k]], u, d, 0.5 * len);
            for (int a = 0; a < 3; a++)
                w->rn[3 * (size_t)i[k] + (size_t)a] += n[a];
        }
    }
}

/* Writes the result back into the mesh (whose buffers are large enough). */
static void write_back(dec_work *w, isosurf_mesh *mesh, uint32_t *scratch)
{
    for (size_t i = 0; i < 3 * w->n; i++)
        mesh->positions[i] = (float)w->pos[i];
    size_t k = 0;
    for (size_t t = 0; t < w->m; t++)
        if (!w->dead_t[t])
            memcpy(mesh->indices + 3 * k++, w->idx + 3 * t, 3 * sizeof *w->idx);
    mesh->triangle_count = k;
    mesh_drop_unreferenced(mesh, scratch);
}

isosurf_status isosurf_mesh_decimate(isosurf_mesh *mesh, const isosurf_decimate_options *options,
                                     isosurf_error *err)
{
    isosurf_status st = mesh_validate(mesh, err);
    if (st != ISOSURF_OK)
        return st;
    size_t target = 0;
    double max_cost = 0;
    if ((st = check_options(options, mesh->triangle_count, &target, &max_cost, err)))
        return st;
    if (mesh->triangle_count <= target)
        return ISOSURF_OK;
    dec_work w;
    memset(&w, 0, sizeof w);
    w.a = mesh_scratch_allocator(mesh, options->allocator);
    w.n = mesh->vertex_count;
    w.m = mesh->triangle_count;
    mesh_neighbours nb;
    mesh_vertex_triangles vt = {0};
    if ((st = mesh_neighbours_build(mesh, &w.a, &nb, err)) != ISOSURF_OK)
        return st;
    if (!work_alloc(&w) || (mesh->normals && mesh_vertex_triangles_build(mesh, &w.a, &vt, err))) {
        st = isosurf_fail(err, ISOSURF_ERR_NO_MEMORY,
                          "decimate: cannot allocate work space for %zu vertices, %zu triangles",
                          w.n, w.m);
        goto done;
    }
    init_work(&w, mesh, &nb);
    for (uint32_t pass = 1; w.live > target; pass++) {
        long done_now = run_pass(&w, pass, target, max_cost);
        if (done_now < 0)
            goto no_memory;
        if (done_now == 0)
            break;
    }
    write_back(&w, mesh, nb.offsets);
    if (mesh->normals) {
        mesh_vertex_triangles_fill(mesh, &vt);
        mesh_normals_from_adjacency(mesh, &vt, 1);
    }
    goto done;
no_memory:
    st = isosurf_fail(err, ISOSURF_ERR_NO_MEMORY, "decimate: out of memory after %zu collapses",
                      (w.m - w.live) / 2);
done:
    mesh_neighbours_free(&w.a, &nb);
    mesh_vertex_triangles_free(&w.a, &vt);
    work_free(&w);
    return st;
}

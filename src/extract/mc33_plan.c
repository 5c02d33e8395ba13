/*
 * mc33_plan.c - triangles for one cell of topologically correct marching
 * cubes, from the pieces that mc33_topology.c found.
 *
 * A piece bounded by one cycle is a disk: the cycle is triangulated without
 * diagonals in a cube face (isosurf__mc_triangulate_polygon), or, where that is
 * impossible, fanned around one interior vertex. A piece bounded by two
 * cycles is a tunnel: a band of triangles zips the two cycles together,
 * again without any chord in a cube face, choosing the shortest band; where
 * no such band exists, a ring of interior vertices is put between them. Every
 * interior vertex is moved onto the trilinear interpolant's level set.
 *
 * Winding: each cycle runs counter-clockwise seen from outside, so it is the
 * piece's boundary in the piece's own orientation. A band therefore walks one
 * cycle forwards and the other backwards.
 */
#include "mc33.h"
#include "mc_table.h"
#include "../core/tri_tri.h"

#include <math.h>
#include <string.h>

/* The trilinear interpolant of r at local point p, and its gradient. */
static double trilinear(const double r[8], const double p[3], double g[3])
{
    double f = 0;
    g[0] = g[1] = g[2] = 0;
    for (int c = 0; c < 8; c++) {
        double w[3], dw[3];
        for (int a = 0; a < 3; a++) {
            int bit = (c >> a) & 1;
            w[a] = bit ? p[a] : 1 - p[a];
            dw[a] = bit ? 1 : -1;
        }
        f += r[c] * w[0] * w[1] * w[2];
        g[0] += r[c] * dw[0] * w[1] * w[2];
        g[1] += r[c] * w[0] * dw[1] * w[2];
        g[2] += r[c] * w[0] * w[1] * dw[2];
    }
    return f;
}

/* Newton steps along the gradient onto f = 0, kept in the cell. Corner
 * values are clamped as the topology's are (NaN outside, |r| <= 1e150), so
 * infinite samples cannot make inf - inf; a step that still leaves the
 * finite numbers is not taken (the fuzzer found NaN vertices here). */
static void project_to_level(const double r_in[8], double p[3])
{
    double r[8];
    for (int c = 0; c < 8; c++)
        r[c] = r_in[c] != r_in[c] ? -1.0 : fmax(-1e150, fmin(1e150, r_in[c]));
    for (int it = 0; it < 16; it++) {
        double g[3], f = trilinear(r, p, g);
        double g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
        if (!(g2 > 1e-300) || !isfinite(g2) || !(fabs(f) >= 1e-12))
            break;
        double next[3];
        for (int a = 0; a < 3; a++) {
            next[a] = p[a] - f * g[a] / g2;
            next[a] = next[a] < 0.01 ? 0.01 : next[a] > 0.99 ? 0.99 : next[a];
        }
        if (!(isfinite(next[0]) && isfinite(next[1]) && isfinite(next[2])))
            break;
        memcpy(p, next, sizeof next);
    }
}

static int add_interior(mc33_plan *out, const double p[3], const double r[8])
{
    if (out->interior_count >= MC33_MAX_INTERIOR)
        return -1;
    double *q = out->interior[out->interior_count];
    memcpy(q, p, sizeof(double) * 3);
    project_to_level(r, q);
    /* With huge or infinite corners the projection can run two vertices of
     * a ring into the same clamped corner of the cell (zero-area triangles,
     * found by the fuzzer); then this one stays where it started. */
    for (int i = 0; i < out->interior_count; i++) {
        const double *o = out->interior[i];
        if (fabs(o[0] - q[0]) + fabs(o[1] - q[1]) + fabs(o[2] - q[2]) < 1e-3) {
            memcpy(q, p, sizeof(double) * 3);
            break;
        }
    }
    return 12 + out->interior_count++;
}

static void add_triangle(mc33_plan *out, int a, int b, int c)
{
    if (out->triangle_count >= MC33_MAX_TRIANGLES)
        return;
    uint8_t *t = out->triangles[out->triangle_count++];
    t[0] = (uint8_t)a;
    t[1] = (uint8_t)b;
    t[2] = (uint8_t)c;
}

static void centroid(const uint8_t *cyc, int m, const double pos[12][3], double c[3])
{
    c[0] = c[1] = c[2] = 0;
    for (int i = 0; i < m; i++)
        for (int a = 0; a < 3; a++)
            c[a] += pos[cyc[i]][a] / m;
}

static void build_disk(const uint8_t *cyc, int m, const double r[8], const double pos[12][3],
                       mc33_plan *out)
{
    uint8_t tri[36];
    int n = isosurf__mc_triangulate_polygon(cyc, m, tri);
    if (n >= 0) {
        for (int q = 0; q < n; q++)
            add_triangle(out, tri[3 * q], tri[3 * q + 1], tri[3 * q + 2]);
        return;
    }
    double c[3];
    centroid(cyc, m, pos, c);
    int v = add_interior(out, c, r);
    for (int i = 0; i < m; i++)
        add_triangle(out, cyc[i], cyc[(i + 1) % m], v);
}

static double dist(const double *a, const double *b, const double sp[3])
{
    double s = 0;
    for (int k = 0; k < 3; k++) {
        double d = (a[k] - b[k]) * sp[k];
        s += d * d;
    }
    return sqrt(s);
}

/* Vertex positions of refs (edge or interior). */
static const double *ref_pos(int ref, const double pos[12][3], const mc33_plan *out)
{
    return ref < 12 ? pos[ref] : out->interior[ref - 12];
}

#define BAND_MAX 16

typedef struct band_path {
    double cost;
    int steps[2 * BAND_MAX]; /* 1: advance on A, 2: advance on B (backwards) */
    int count;
} band_path;

/* Cheapest monotone path over rungs (i, j) = (A[i % m], B[(s - j) % n]) from
 * (0, 0) to (m, n), avoiding disallowed rungs and the nodes in `banned`. */
static int band_dp(const int *A, int m, const int *B, int n, int s, const double pos[12][3],
                   const double sp[3], const mc33_plan *out,
                   const unsigned char banned[BAND_MAX + 1][BAND_MAX + 1], band_path *path)
{
    double cost[BAND_MAX + 1][BAND_MAX + 1];
    unsigned char from[BAND_MAX + 1][BAND_MAX + 1];
    for (int i = 0; i <= m; i++)
        for (int j = 0; j <= n; j++) {
            int a = A[i % m], b = B[((s - j) % n + n) % n];
            int allowed = !banned[i][j] && (a >= 12 || b >= 12 || !isosurf__mc_edges_share_face(a, b));
            double here = allowed ? dist(ref_pos(a, pos, out), ref_pos(b, pos, out), sp)
                                  : INFINITY;
            if (i == 0 && j == 0) {
                cost[0][0] = here;
                continue;
            }
            double via_a = i > 0 ? cost[i - 1][j] : INFINITY;
            double via_b = j > 0 ? cost[i][j - 1] : INFINITY;
            from[i][j] = via_a <= via_b ? 1 : 2;
            cost[i][j] = here + (via_a <= via_b ? via_a : via_b);
        }
    if (!(cost[m][n] < INFINITY))
        return 0;
    path->cost = cost[m][n];
    path->count = 0;
    int rev[2 * BAND_MAX], i = m, j = n, k = 0;
    while (i > 0 || j > 0) {
        rev[k] = from[i][j];
        if (rev[k++] == 1)
            i--;
        else
            j--;
    }
    while (k > 0)
        path->steps[path->count++] = rev[--k];
    return 1;
}

/* A path that walks all of A at one j (or all of B at one i) would use the
 * rung at its two ends twice; returns the node to ban, or 0 if none. */
static int band_wrap(const band_path *p, int m, int n, int *bi, int *bj)
{
    int i = 0, j = 0, run_a = 0, run_b = 0;
    for (int k = 0; k < p->count; k++) {
        if (p->steps[k] == 1) {
            i++;
            run_a++;
            run_b = 0;
        } else {
            j++;
            run_b++;
            run_a = 0;
        }
        if (run_a == m || run_b == n) {
            *bi = i;
            *bj = j;
            return 1;
        }
    }
    return 0;
}

/*
 * Zips cycle A (forwards) to cycle B (backwards) with the shortest band
 * whose every rung (a_i, b_j) is allowed: never two edges of one cube face,
 * never the same rung twice. Rungs to interior vertices are always allowed.
 * Returns 0 if no band exists.
 */
static int build_band(const int *A, int m, const int *B, int n, const double pos[12][3],
                      const double sp[3], mc33_plan *out)
{
    if (m > BAND_MAX || n > BAND_MAX)
        return 0;
    band_path best = {INFINITY, {0}, 0};
    int best_s = -1;
    for (int s = 0; s < n; s++) {
        unsigned char banned[BAND_MAX + 1][BAND_MAX + 1] = {{0}};
        band_path p;
        for (int tries = 0; tries <= m + n; tries++) {
            if (!band_dp(A, m, B, n, s, pos, sp, out, banned, &p))
                break;
            int bi, bj;
            if (!band_wrap(&p, m, n, &bi, &bj)) {
                if (p.cost < best.cost) {
                    best = p;
                    best_s = s;
                }
                break;
            }
            banned[bi][bj] = 1;
        }
    }
    if (best_s < 0)
        return 0;
    int i = 0, j = 0;
    for (int k = 0; k < best.count; k++) {
        int bj = ((best_s - j) % n + n) % n;
        if (best.steps[k] == 1) {
            add_triangle(out, A[i % m], A[(i + 1) % m], B[bj]);
            i++;
        } else {
            int bprev = ((best_s - j - 1) % n + n) % n;
            add_triangle(out, B[bprev], B[bj], A[i % m]);
            j++;
        }
    }
    return 1;
}

/* A band chosen other than by build_band: shift s and its steps (bit k
 * set: step k advances on B), with its cost (the sum of its rungs). */
typedef struct band_choice {
    double cost;
    uint32_t steps;
    uint8_t s, count;
} band_choice;

static void emit_band(const int *A, int m, const int *B, int n, const band_choice *c,
                      mc33_plan *out)
{
    int i = 0, j = 0;
    for (int k = 0; k < c->count; k++) {
        int bj = ((c->s - j) % n + n) % n;
        if (!((c->steps >> k) & 1)) {
            add_triangle(out, A[i % m], A[(i + 1) % m], B[bj]);
            i++;
        } else {
            int bprev = ((c->s - j - 1) % n + n) % n;
            add_triangle(out, B[bprev], B[bj], A[i % m]);
            j++;
        }
    }
}

/* Which tube to build otherwise, and how (isosurf__mc33_plan_build_checked). */
typedef struct tube_override {
    int tube;                /* the tube's number in the plan's order */
    int ring;                /* 1: through a ring of interior vertices */
    const band_choice *band; /* the band A -> B (or R -> B with ring); NULL: build_band's */
    /* filled by plan_build_ex: the tube's cycles and ring */
    int A[12], m, B[12], n, R[12];
} tube_override;

/* Ring variants tried by isosurf__mc33_plan_build_checked: where on the
 * way from each vertex of the first cycle to the other's centroid the ring
 * starts, and whether it is moved onto the level set. */
static const double ring_at[3] = {0.5, 0.3, 0.7};
#define RING_VARIANTS 12 /* 3 places, projected or not, from either cycle */

static void build_tube(const uint8_t *ca, int m, const uint8_t *cb, int n, const double r[8],
                       const double pos[12][3], const double sp[3], tube_override *ov,
                       mc33_plan *out)
{
    int A[12], B[12];
    for (int i = 0; i < m; i++)
        A[i] = ca[i];
    for (int j = 0; j < n; j++)
        B[j] = cb[j];
    if (ov) {
        memcpy(ov->A, A, sizeof(int) * (size_t)m);
        memcpy(ov->B, B, sizeof(int) * (size_t)n);
        ov->m = m;
        ov->n = n;
        if (!ov->ring && ov->band) {
            emit_band(A, m, B, n, ov->band, out);
            return;
        }
    }
    if ((!ov || !ov->ring) && build_band(A, m, B, n, pos, sp, out))
        return;
    int variant = ov && ov->ring ? ov->ring - 1 : 0;
    int first_triangle = out->triangle_count;
    if (variant >= 6) {
        /* the ring from B: the tube built from B forwards to A backwards,
         * every triangle turned over (the same boundary, the same winding) */
        const uint8_t *cx = ca;
        ca = cb;
        cb = cx;
        int x = m;
        m = n;
        n = x;
        for (int i = 0; i < m; i++)
            A[i] = ca[i];
        for (int j = 0; j < n; j++)
            B[j] = cb[j];
        if (ov) {
            memcpy(ov->A, A, sizeof(int) * (size_t)m);
            memcpy(ov->B, B, sizeof(int) * (size_t)n);
            ov->m = m;
            ov->n = n;
        }
    }
    double lambda = ring_at[variant % 3];
    int project = (variant / 3) % 2 == 0;
    /* A ring R of interior vertices between the cycles: a band A -> R of
     * quads, then the band R -> B, whose rungs are all allowed. */
    double cb_c[3];
    centroid(cb, n, pos, cb_c);
    int R[12];
    for (int i = 0; i < m; i++) {
        double p[3];
        for (int a = 0; a < 3; a++)
            p[a] = (1 - lambda) * pos[A[i]][a] + lambda * cb_c[a];
        if (project) {
            R[i] = add_interior(out, p, r);
        } else if (out->interior_count < MC33_MAX_INTERIOR) {
            memcpy(out->interior[out->interior_count], p, sizeof p);
            R[i] = 12 + out->interior_count++;
        } else {
            R[i] = -1;
        }
        if (R[i] < 0)
            return;
    }
    if (ov)
        memcpy(ov->R, R, sizeof(int) * (size_t)m);
    for (int i = 0; i < m; i++) {
        int i1 = (i + 1) % m;
        add_triangle(out, A[i], A[i1], R[i1]);
        add_triangle(out, A[i], R[i1], R[i]);
    }
    if (ov && ov->band)
        emit_band(R, m, B, n, ov->band, out);
    else
        build_band(R, m, B, n, pos, sp, out);
    if (variant >= 6)
        for (int q = first_triangle; q < out->triangle_count; q++) {
            uint8_t x = out->triangles[q][1];
            out->triangles[q][1] = out->triangles[q][2];
            out->triangles[q][2] = x;
        }
}

/* The plan, with tube number ov->tube built as ov says (ov NULL: none);
 * returns the number of tubes. */
static int plan_build_ex(const mc33_topology *t, const double r[8], const double pos[12][3],
                         const double sp[3], tube_override *ov, mc33_plan *out)
{
    memset(out, 0, sizeof *out);
    const mc_cycles *cy = &t->cycles;
    int done[MC_MAX_CYCLES] = {0}, tubes = 0;
    for (int c = 0; c < cy->count; c++) {
        if (done[c])
            continue;
        done[c] = 1;
        int partner = -1;
        for (int d = c + 1; d < cy->count; d++)
            if (!done[d] && t->piece_of[d] == t->piece_of[c]) {
                partner = d;
                break;
            }
        if (partner < 0) {
            build_disk(cy->edges[c], cy->length[c], r, pos, out);
        } else {
            /* A trilinear piece has at most two boundary cycles; any third
             * (possible only through rounding) is given its own disk. */
            done[partner] = 1;
            build_tube(cy->edges[c], cy->length[c], cy->edges[partner], cy->length[partner], r,
                       pos, sp, ov && ov->tube == tubes ? ov : NULL, out);
            tubes++;
        }
    }
    return tubes;
}

void isosurf__mc33_plan_build(const mc33_topology *t, const double r[8], const double pos[12][3],
                     const double sp[3], mc33_plan *out)
{
    plan_build_ex(t, r, pos, sp, NULL, out);
}

/* At most this many bands of one tube are tried (the cheapest first). */
#define BAND_CHOICES 512
#define RING_BANDS 64 /* ... and of each ring variant */

typedef struct band_walk {
    const int *A, *B;
    int m, n, s;
    const double (*pos)[3];
    const double *sp;
    const mc33_plan *out;
    band_choice *list;
    int count;
} band_walk;

static double rung_cost(const band_walk *w, int i, int j)
{
    int a = w->A[i % w->m], b = w->B[((w->s - j) % w->n + w->n) % w->n];
    if (a < 12 && b < 12 && isosurf__mc_edges_share_face(a, b))
        return -1;
    return dist(ref_pos(a, w->pos, w->out), ref_pos(b, w->pos, w->out), w->sp);
}

/* Every monotone path from (i, j) to (m, n) over allowed rungs, without a
 * run of m steps on A or n on B (band_wrap), depth first. */
static void band_walk_from(band_walk *w, int i, int j, int k, uint32_t steps, double cost,
                           int run_a, int run_b)
{
    if (w->count >= BAND_CHOICES)
        return;
    if (i == w->m && j == w->n) {
        band_choice *c = &w->list[w->count++];
        c->cost = cost;
        c->steps = steps;
        c->s = (uint8_t)w->s;
        c->count = (uint8_t)k;
        return;
    }
    if (i < w->m && run_a + 1 < w->m) {
        double h = rung_cost(w, i + 1, j);
        if (h >= 0)
            band_walk_from(w, i + 1, j, k + 1, steps, cost + h, run_a + 1, 0);
    }
    if (j < w->n && run_b + 1 < w->n) {
        double h = rung_cost(w, i, j + 1);
        if (h >= 0)
            band_walk_from(w, i, j + 1, k + 1, steps | 1u << k, cost + h, 0, run_b + 1);
    }
}

static int band_choice_order(const band_choice *a, const band_choice *b)
{
    if (a->cost != b->cost)
        return a->cost < b->cost ? -1 : 1;
    if (a->s != b->s)
        return a->s < b->s ? -1 : 1;
    return a->steps < b->steps ? -1 : a->steps > b->steps;
}

/* The bands from A to B, cheapest first (ties in a fixed order). */
static int band_choices(const int *A, int m, const int *B, int n, const double pos[12][3],
                        const double sp[3], const mc33_plan *out, band_choice *list)
{
    band_walk w = {A, B, m, n, 0, pos, sp, out, list, 0};
    if (m + n > 32)
        return 0;
    for (w.s = 0; w.s < n; w.s++) {
        double h = rung_cost(&w, 0, 0);
        if (h >= 0)
            band_walk_from(&w, 0, 0, 0, 0, h, 0, 0);
    }
    /* insertion sort: a few hundred at most, and stable */
    for (int q = 1; q < w.count; q++) {
        band_choice x = list[q];
        int p = q;
        while (p > 0 && band_choice_order(&x, &list[p - 1]) < 0) {
            list[p] = list[p - 1];
            p--;
        }
        list[p] = x;
    }
    return w.count;
}

/* The position of ref v as the mesh will hold it (f), or in the cell's
 * local coordinates (f NULL). */
static void frame_pos(const mc33_frame *f, const double pos[12][3], const mc33_plan *p, int v,
                      double out[3])
{
    const double *local = v < 12 ? pos[v] : p->interior[v - 12];
    if (!f) {
        memcpy(out, local, sizeof(double) * 3);
    } else if (v < 12) {
        memcpy(out, f->edge[v], sizeof(double) * 3);
    } else {
        for (int a = 0; a < 3; a++)
            out[a] = (float)(f->origin[a] + (f->cell[a] + local[a]) * f->spacing[a]);
    }
}

int isosurf__mc33_plan_crosses(const mc33_plan *p, const double pos[12][3], const mc33_frame *f)
{
    double w[12 + MC33_MAX_INTERIOR][3];
    for (int v = 0; v < 12 + p->interior_count; v++)
        frame_pos(f, pos, p, v, w[v]);
    double t[MC33_MAX_TRIANGLES][3][3];
    uint32_t id[MC33_MAX_TRIANGLES][3];
    for (int q = 0; q < p->triangle_count; q++) {
        for (int c = 0; c < 3; c++) {
            id[q][c] = p->triangles[q][c];
            memcpy(t[q][c], w[id[q][c]], sizeof(double) * 3);
        }
        if (isosurf__tri_degenerate(t[q]))
            return 1;
    }
    /* boxes first: most pairs of a cell are apart */
    double lo[MC33_MAX_TRIANGLES][3], hi[MC33_MAX_TRIANGLES][3];
    for (int q = 0; q < p->triangle_count; q++)
        for (int a = 0; a < 3; a++) {
            lo[q][a] = fmin(t[q][0][a], fmin(t[q][1][a], t[q][2][a]));
            hi[q][a] = fmax(t[q][0][a], fmax(t[q][1][a], t[q][2][a]));
        }
    for (int a = 0; a < p->triangle_count; a++)
        for (int b = a + 1; b < p->triangle_count; b++) {
            if (lo[a][0] > hi[b][0] || lo[b][0] > hi[a][0] || lo[a][1] > hi[b][1] ||
                lo[b][1] > hi[a][1] || lo[a][2] > hi[b][2] || lo[b][2] > hi[a][2])
                continue;
            if (isosurf__tri_pair_intersect(t[a], id[a], t[b], id[b]))
                return 1;
        }
    return 0;
}

/*
 * The plan of isosurf__mc33_plan_build where its triangles do not cross at
 * the positions of `frame` (NULL: the local ones, pos and the interior
 * vertices as they are); else, tube by tube, the other bands of the
 * tube (cheapest first), the ring of interior vertices, and the ring with
 * the other bands from it, until one does not cross. Only cells with a
 * tube are checked: disks are the mc table's triangulations of their
 * cycles (test_mc33_plan_intersections.c). If nothing helps, the first
 * plan stays.
 */
void isosurf__mc33_plan_build_checked(const mc33_topology *t, const double r[8],
                                      const double pos[12][3], const double sp[3],
                                      const mc33_frame *frame, mc33_plan *out)
{
    int tubes = plan_build_ex(t, r, pos, sp, NULL, out);
    if (!tubes || !isosurf__mc33_plan_crosses(out, pos, frame))
        return;
    mc33_plan first = *out;
    band_choice list[BAND_CHOICES];
    for (int tube = 0; tube < tubes; tube++) {
        tube_override ov = {.tube = tube};
        plan_build_ex(t, r, pos, sp, &ov, out); /* the cycles */
        int count = band_choices(ov.A, ov.m, ov.B, ov.n, pos, sp, out, list);
        for (int q = 0; q < count; q++) {
            ov.band = &list[q];
            plan_build_ex(t, r, pos, sp, &ov, out);
            if (!isosurf__mc33_plan_crosses(out, pos, frame))
                return;
        }
        for (int ring = 1; ring <= RING_VARIANTS; ring++) {
            ov.ring = ring;
            ov.band = NULL;
            plan_build_ex(t, r, pos, sp, &ov, out);
            if (!isosurf__mc33_plan_crosses(out, pos, frame))
                return;
            count = band_choices(ov.R, ov.m, ov.B, ov.n, pos, sp, out, list);
            for (int q = 0; q < count && q < RING_BANDS; q++) {
                ov.band = &list[q];
                plan_build_ex(t, r, pos, sp, &ov, out);
                if (!isosurf__mc33_plan_crosses(out, pos, frame))
                    return;
            }
        }
    }
    *out = first;
}

/*
 * cubic.h - the type-independent arithmetic of cubic edge placement
 * (ISOSURF_INTERP_CUBIC, cubic.c): the window of samples along a grid line,
 * the interpolant's root inside an edge, its weights, and the derivative
 * stencils across it. The per-type loads that feed it are cubic_kernel.h's.
 */
#ifndef ISOSURF_CUBIC_H
#define ISOSURF_CUBIC_H

#include <stddef.h>
#include <stdint.h>

/* Edges per batch (MC_EDGE_BATCH, mc.h). */
#define CUBIC_BATCH 64

/* The samples of a line used for an edge from node 0 to node 1: nodes
 * first .. first + count - 1 (count 2..4), as centred as the line allows:
 * -1 .. 2 inside, one-sided where `back` (nodes available before 0) or
 * `ahead` (after 0, >= 1) are short. */
typedef struct cubic_window {
    int first, count;
} cubic_window;

static inline cubic_window cubic_window_of(size_t back, size_t ahead)
{
    size_t avail = back + ahead + 1;
    cubic_window w;
    w.count = avail < 4 ? (int)avail : 4;
    w.first = back >= 1 ? -1 : 0;
    if ((size_t)(w.first + w.count - 1) > ahead)
        w.first = (int)ahead - (w.count - 1);
    return w;
}

/*
 * The crossing of the interpolant through g[q] (value minus level at node
 * w.first + q) inside [0, 1], where the values at nodes 0 and 1 straddle
 * the level: the root nearest the linear one, t_linear; the raw fraction,
 * unclamped (grid_edge_clamp does that). Returns t_linear where the
 * interpolant has no root there (it always has one with finite values; NaN
 * in, t_linear out). Writes the interpolant's slope there (per node step)
 * to *slope.
 */
double isosurf__cubic_root(const double *g, cubic_window w, double t_linear, double *slope);

/* Lagrange weights at u of the nodes w.first .. w.first + w.count - 1. */
void isosurf__cubic_weights(cubic_window w, double u, double *weight);

/* The derivative at node 0 (per node step) of the samples f[q] at nodes
 * w.first + q: the fourth-order central difference where w is -2 .. 2 (five
 * nodes, count 5), else the derivative of the interpolant through them. */
double isosurf__cubic_node_slope(const double *f, cubic_window w);

/* The fast route of a batch of n <= CUBIC_BATCH inner edges
 * (cubic_kernel.h): from v[r][q], sample r - 1 of edge q's line minus the
 * level, the root t[q] (raw, unclamped) of the cubic through them and its
 * slope there, by four Newton steps from the linear root; fail[q] is 1
 * where the cubic is not monotone on the edge or the steps did not
 * converge (the edge then takes the robust route), else 0 (doubles, so
 * that the loop is one vector type). */
void isosurf__cubic_batch_roots(const double (*v)[CUBIC_BATCH], size_t n, double *t,
                                double *slope, double *fail);

/* The unit gradient directions of the batch at t[q] (clamped): along the
 * edge slope[q] * scale[0]; across it (axes o0, o1) dx[o][r][q], 12 times
 * the fourth-order difference at sample r - 1 of the line, blended with the
 * Lagrange weights at t[q], times scale[1 + o]. Into g[0] (along), g[1],
 * g[2] (o0, o1); fail[q] 1 where there is none, else 0. */
void isosurf__cubic_batch_normals(const double (*dx)[4][CUBIC_BATCH], const double *t,
                                  const double *slope, size_t n, const double scale[3],
                                  double (*g)[CUBIC_BATCH], double *fail);

/* The derivative stencil's window at a sample `i` of `n` along an axis:
 * -2 .. 2 where the line has them, else the cubic_window_of around it
 * reaching node 0 (count 2..4). */
static inline cubic_window cubic_slope_window(size_t i, size_t n)
{
    if (i >= 2 && i + 2 < n) {
        cubic_window w = {-2, 5};
        return w;
    }
    /* a window holding node 0: the edge window of node 0 or of node -1 */
    size_t back = i, ahead = n - 1 - i;
    if (ahead >= 1)
        return cubic_window_of(back, ahead);
    cubic_window w = cubic_window_of(back - 1, 1);
    w.first -= 1;
    return w;
}

#endif /* ISOSURF_CUBIC_H */

/*
 * cubic.c - the arithmetic of cubic edge placement (cubic.h): the root of
 * the Lagrange interpolant of up to four samples along a grid line inside
 * one edge, and the derivative stencils of the normals.
 *
 * The root: the interpolant's critical points split [0, 1] into at most
 * three monotone pieces; each piece whose ends straddle the level holds one
 * root, found by Newton steps kept inside the piece's bracket (bisection
 * where a step leaves it), and the root nearest the linear estimate is
 * taken, so the vertex stays on the edge's crossing the linear placement
 * sees when the cubic wiggles. Plain IEEE arithmetic in a fixed order: the
 * same bits on every thread and in every part.
 */
#include "cubic.h"
#include "common.h"

#include <float.h>
#include <math.h>

#define CUBIC_NEWTON_STEPS 64

typedef struct poly3 {
    double c[4]; /* c[0] + c[1] u + c[2] u^2 + c[3] u^3 */
} poly3;

static double poly_value(const poly3 *p, double u)
{
    return ((p->c[3] * u + p->c[2]) * u + p->c[1]) * u + p->c[0];
}

static double poly_slope(const poly3 *p, double u)
{
    return (3.0 * p->c[3] * u + 2.0 * p->c[2]) * u + p->c[1];
}

/* The interpolant through g at nodes w.first + q in monomial form: Newton's
 * divided differences (unit node steps), expanded. */
static poly3 interpolant(const double *g, cubic_window w)
{
    double dd[4];
    int m = w.count;
    for (int q = 0; q < m; q++)
        dd[q] = g[q];
    for (int l = 1; l < m; l++)
        for (int q = m - 1; q >= l; q--)
            dd[q] = (dd[q] - dd[q - 1]) / (double)l;
    poly3 p = {{dd[m - 1], 0, 0, 0}};
    for (int q = m - 2; q >= 0; q--) {
        double x = (double)(w.first + q);
        /* p = p * (u - x) + dd[q] */
        for (int e = 3; e >= 1; e--)
            p.c[e] = p.c[e - 1] - x * p.c[e];
        p.c[0] = dd[q] - x * p.c[0];
    }
    return p;
}

/* The root of p in (lo, hi), where p(lo) = flo and p(hi) = fhi have
 * opposite signs and p is monotone. */
static double bracketed_root(const poly3 *p, double lo, double hi, double flo, double fhi)
{
    double u = lo + (hi - lo) * (flo / (flo - fhi)); /* regula falsi start */
    if (!(u > lo && u < hi))
        u = 0.5 * (lo + hi);
    for (int it = 0; it < CUBIC_NEWTON_STEPS; it++) {
        double f = poly_value(p, u);
        if (f == 0)
            break;
        if ((f < 0) == (flo < 0))
            lo = u;
        else
            hi = u;
        double d = poly_slope(p, u), next = u - f / d;
        if (!(next > lo && next < hi))
            next = 0.5 * (lo + hi);
        if (next == u || hi - lo <= 1e-15)
            break;
        double step = next - u;
        u = next;
        if (fabs(step) <= 1e-15)
            break;
    }
    return u;
}

double isosurf__cubic_root(const double *g, cubic_window w, double t_linear, double *slope)
{
    double g0 = g[-w.first], g1 = g[1 - w.first];
    *slope = g1 - g0;
    if (w.count < 3)
        return t_linear;
    for (int q = 0; q < w.count; q++)
        if (!isfinite(g[q]))
            return t_linear;
    poly3 p = interpolant(g, w);
    double t;
    if (g0 == 0) {
        t = 0;
    } else if (g1 == 0) {
        t = 1;
    } else {
        /* the critical points inside (0, 1): roots of 3 c3 u^2 + 2 c2 u + c1 */
        double breaks[4] = {0, 0, 0, 1}, a = 3.0 * p.c[3], b = 2.0 * p.c[2], cc = p.c[1];
        int nb = 1;
        double r[2];
        int nr = 0;
        if (a == 0) {
            if (b != 0)
                r[nr++] = -cc / b;
        } else {
            double disc = b * b - 4.0 * a * cc;
            if (disc > 0) {
                double q = -0.5 * (b + copysign(sqrt(disc), b));
                r[nr++] = q / a;
                if (q != 0)
                    r[nr++] = cc / q;
            }
        }
        if (nr == 2 && r[1] < r[0]) {
            double x = r[0];
            r[0] = r[1];
            r[1] = x;
        }
        for (int q = 0; q < nr; q++)
            if (r[q] > 0 && r[q] < 1)
                breaks[nb++] = r[q];
        breaks[nb] = 1;
        double best = t_linear, best_gap = INFINITY, vl = g0;
        for (int q = 0; q < nb; q++) {
            double lo = breaks[q], hi = breaks[q + 1];
            double vr = q + 1 == nb ? g1 : poly_value(&p, hi), root = NAN;
            if (vl == 0)
                root = lo;
            else if (vr != 0 && (vl < 0) != (vr < 0))
                root = bracketed_root(&p, lo, hi, vl, vr);
            if (root == root && fabs(root - t_linear) < best_gap) {
                best_gap = fabs(root - t_linear);
                best = root;
            }
            vl = vr;
        }
        t = best;
    }
    double s = poly_slope(&p, t);
    if (isfinite(s))
        *slope = s;
    return t;
}

void isosurf__cubic_weights(cubic_window w, double u, double *weight)
{
    for (int q = 0; q < w.count; q++) {
        double x = (double)(w.first + q), v = 1.0;
        for (int r = 0; r < w.count; r++)
            if (r != q)
                v *= (u - (double)(w.first + r)) / (x - (double)(w.first + r));
        weight[q] = v;
    }
}

/* Derivative weights at node 0 of the interpolants through nodes first ..
 * first + count - 1 (count 2..4), first = 0, -1, .. : row [count][-first]. */
static const double node_slope_weights[5][4][4] = {
    [2] = {{-1, 1}, {-1, 1}},
    [3] = {{-1.5, 2, -0.5}, {-0.5, 0, 0.5}, {0.5, -2, 1.5}},
    [4] = {{-11.0 / 6, 3, -1.5, 1.0 / 3},
           {-1.0 / 3, -0.5, 1, -1.0 / 6},
           {1.0 / 6, -1, 0.5, 1.0 / 3},
           {-1.0 / 3, 1.5, -3, 11.0 / 6}},
};

double isosurf__cubic_node_slope(const double *f, cubic_window w)
{
    if (w.count == 5) /* nodes -2 .. 2 */
        return (f[0] - 8.0 * f[1] + 8.0 * f[3] - f[4]) * (1.0 / 12.0);
    const double *wt = node_slope_weights[w.count][-w.first];
    double sum = 0;
    for (int q = 0; q < w.count; q++)
        sum += f[q] * wt[q];
    return sum;
}

/* The two batch kernels are static clones called through plain functions
 * below: clang does not resolve a call from another file to a function with
 * target_clones (fuzz/ builds with it), as in mc_edges.c. */
ISOSURF_HOT static void batch_roots(const double (*v)[CUBIC_BATCH], size_t n, double *t,
                                    double *slope, double *fail)
{
    for (size_t q = 0; q < n; q++) {
        double A = v[0][q], B = v[1][q], C = v[2][q], D = v[3][q];
        /* the Lagrange cubic through nodes -1, 0, 1, 2 */
        double c0 = B, c1 = (C - A / 3.0) - (B / 2.0 + D / 6.0);
        double c2 = (A + C) / 2.0 - B, c3 = (D - A) / 6.0 + (B - C) / 2.0;
        double u = -B / (C - B), last = 1.0;
        for (int it = 0; it < 4; it++) {
            double f = ((c3 * u + c2) * u + c1) * u + c0;
            double d = (3.0 * c3 * u + 2.0 * c2) * u + c1;
            last = f / d;
            u -= last;
        }
        /* monotone on [0, 1]: the derivative keeps its sign at both ends
         * and at its own extremum between them */
        double d0 = c1, d1 = c1 + 2.0 * c2 + 3.0 * c3;
        /* selects, not fmin/fmax (which do not vectorise); a NaN (c3 = 0)
         * fails the first compare: the extremum is then 0 */
        double um = -c2 / (3.0 * c3);
        um = um > 0 ? um : 0.0;
        um = um < 1 ? um : 1.0;
        double dm = (3.0 * c3 * um + 2.0 * c2) * um + c1;
        int mono = ((d0 > 0) & (d1 > 0) & (dm > 0)) | ((d0 < 0) & (d1 < 0) & (dm < 0));
        int ok = mono & (u >= 0.0) & (u <= 1.0) & (fabs(last) <= 1e-9);
        fail[q] = ok ? 0.0 : 1.0;
        t[q] = ok ? u : 0.5;
        slope[q] = (3.0 * c3 * u + 2.0 * c2) * u + c1;
    }
}

ISOSURF_HOT static void batch_normals(const double (*dx)[4][CUBIC_BATCH], const double *t,
                                      const double *slope, size_t n, const double scale[3],
                                      double (*g)[CUBIC_BATCH], double *fail)
{
    const double s0 = scale[0], s1 = scale[1], s2 = scale[2];
    for (size_t q = 0; q < n; q++) {
        double u = t[q];
        double wm = -u * (u - 1.0) * (u - 2.0) / 6.0, w0 = (u + 1.0) * (u - 1.0) * (u - 2.0) / 2.0;
        double w1 = -(u + 1.0) * u * (u - 2.0) / 2.0, w2 = (u + 1.0) * u * (u - 1.0) / 6.0;
        double ga = slope[q] * s0;
        double g0 = (wm * dx[0][0][q] + w0 * dx[0][1][q] + w1 * dx[0][2][q] + w2 * dx[0][3][q]) * s1;
        double g1 = (wm * dx[1][0][q] + w0 * dx[1][1][q] + w1 * dx[1][2][q] + w2 * dx[1][3][q]) * s2;
        double len2 = ga * ga + g0 * g0 + g1 * g1;
        int usable = (len2 > 0) & (len2 <= DBL_MAX);
        double inv = 1.0 / sqrt(usable ? len2 : 1.0);
        g[0][q] = ga * inv;
        g[1][q] = g0 * inv;
        g[2][q] = g1 * inv;
        fail[q] = usable ? 0.0 : 1.0;
    }
}

/* isosurf__cubic_batch_roots (cubic.h). */
void isosurf__cubic_batch_roots(const double (*v)[CUBIC_BATCH], size_t n, double *t, double *slope,
                                double *fail)
{
    batch_roots(v, n, t, slope, fail);
}

/* isosurf__cubic_batch_normals (cubic.h). */
void isosurf__cubic_batch_normals(const double (*dx)[4][CUBIC_BATCH], const double *t,
                                  const double *slope, size_t n, const double scale[3],
                                  double (*g)[CUBIC_BATCH], double *fail)
{
    batch_normals(dx, t, slope, n, scale, g, fail);
}

/* hausdorff.c - see hausdorff.h. Closest point on a triangle: the region
 * tests of Ericson, Real-Time Collision Detection (2005), 5.1.5. */
#include "hausdorff.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef struct tri_grid {
    double lo[3], h;
    long g[3];
    uint32_t *start, *items;
    const isosurf_mesh *mesh;
} tri_grid;

static void vsub(const double *a, const double *b, double *o)
{
    o[0] = a[0] - b[0];
    o[1] = a[1] - b[1];
    o[2] = a[2] - b[2];
}

static double vdot(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* Squared distance from p to the triangle abc. */
static double point_triangle2(const double p[3], const double a[3], const double b[3],
                              const double c[3])
{
    double ab[3], ac[3], ap[3], q[3];
    vsub(b, a, ab);
    vsub(c, a, ac);
    vsub(p, a, ap);
    double d1 = vdot(ab, ap), d2 = vdot(ac, ap);
    if (d1 <= 0 && d2 <= 0) {
        memcpy(q, a, sizeof q);
        goto done;
    }
    double bp[3];
    vsub(p, b, bp);
    double d3 = vdot(ab, bp), d4 = vdot(ac, bp);
    if (d3 >= 0 && d4 <= d3) {
        memcpy(q, b, sizeof q);
        goto done;
    }
    double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        double v = d1 / (d1 - d3);
        for (int k = 0; k < 3; k++)
            q[k] = a[k] + v * ab[k];
        goto done;
    }
    double cp[3];
    vsub(p, c, cp);
    double d5 = vdot(ab, cp), d6 = vdot(ac, cp);
    if (d6 >= 0 && d5 <= d6) {
        memcpy(q, c, sizeof q);
        goto done;
    }
    double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        double w = d2 / (d2 - d6);
        for (int k = 0; k < 3; k++)
            q[k] = a[k] + w * ac[k];
        goto done;
    }
    double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        for (int k = 0; k < 3; k++)
            q[k] = b[k] + w * (c[k] - b[k]);
        goto done;
    }
    {
        double denom = 1 / (va + vb + vc), v = vb * denom, w = vc * denom;
        for (int k = 0; k < 3; k++)
            q[k] = a[k] + ab[k] * v + ac[k] * w;
    }
done:;
    double d[3];
    vsub(p, q, d);
    return vdot(d, d);
}

static void corner(const isosurf_mesh *m, size_t t, int c, double out[3])
{
    const float *p = m->positions + 3 * (size_t)m->indices[3 * t + (size_t)c];
    out[0] = p[0];
    out[1] = p[1];
    out[2] = p[2];
}

static long clampl(long x, long lo, long hi)
{
    return x < lo ? lo : x > hi ? hi : x;
}

static void grid_build(tri_grid *g, const isosurf_mesh *m)
{
    g->mesh = m;
    double hi[3];
    for (int a = 0; a < 3; a++) {
        g->lo[a] = INFINITY;
        hi[a] = -INFINITY;
    }
    for (size_t v = 0; v < m->vertex_count; v++)
        for (int a = 0; a < 3; a++) {
            double x = m->positions[3 * v + (size_t)a];
            g->lo[a] = fmin(g->lo[a], x);
            hi[a] = fmax(hi[a], x);
        }
    double vol = 1;
    for (int a = 0; a < 3; a++)
        vol *= fmax(hi[a] - g->lo[a], 1e-9);
    g->h = cbrt(vol / (double)(m->triangle_count + 1)) * 1.5;
    size_t cells = 1;
    for (int a = 0; a < 3; a++) {
        g->g[a] = (long)((hi[a] - g->lo[a]) / g->h) + 1;
        cells *= (size_t)g->g[a];
    }
    size_t *count = calloc(cells + 1, sizeof *count);
    long r[6];
    for (int pass = 0; pass < 2; pass++) {
        for (size_t t = 0; t < m->triangle_count; t++) {
            double p[3][3];
            for (int c = 0; c < 3; c++)
                corner(m, t, c, p[c]);
            for (int a = 0; a < 3; a++) {
                double mn = fmin(p[0][a], fmin(p[1][a], p[2][a]));
                double mx = fmax(p[0][a], fmax(p[1][a], p[2][a]));
                r[a] = clampl((long)((mn - g->lo[a]) / g->h), 0, g->g[a] - 1);
                r[3 + a] = clampl((long)((mx - g->lo[a]) / g->h), 0, g->g[a] - 1);
            }
            for (long k = r[2]; k <= r[5]; k++)
                for (long j = r[1]; j <= r[4]; j++)
                    for (long i = r[0]; i <= r[3]; i++) {
                        size_t cell = ((size_t)k * (size_t)g->g[1] + (size_t)j) * (size_t)g->g[0] +
                                      (size_t)i;
                        if (pass == 0)
                            count[cell + 1]++;
                        else
                            g->items[count[cell]++] = (uint32_t)t;
                    }
        }
        if (pass == 0) {
            for (size_t c = 0; c < cells; c++)
                count[c + 1] += count[c];
            g->start = malloc((cells + 1) * sizeof *g->start);
            for (size_t c = 0; c <= cells; c++)
                g->start[c] = (uint32_t)count[c];
            g->items = malloc((count[cells] + 1) * sizeof *g->items);
        }
    }
    free(count);
}

/* Nearest distance from p: shells of cells around p's cell until the next
 * shell is farther than the best found. */
static double grid_distance(const tri_grid *g, const double p[3])
{
    long c[3];
    for (int a = 0; a < 3; a++)
        c[a] = clampl((long)floor((p[a] - g->lo[a]) / g->h), 0, g->g[a] - 1);
    double best = INFINITY;
    long maxr = g->g[0] + g->g[1] + g->g[2];
    for (long r = 0; r <= maxr; r++) {
        /* Any triangle in shell r is at least (r - 1) * h away. */
        if (r > 0 && (double)(r - 1) * g->h > sqrt(best))
            break;
        for (long k = c[2] - r; k <= c[2] + r; k++)
            for (long j = c[1] - r; j <= c[1] + r; j++)
                for (long i = c[0] - r; i <= c[0] + r; i++) {
                    if (labs(k - c[2]) != r && labs(j - c[1]) != r && labs(i - c[0]) != r)
                        continue;
                    if (i < 0 || j < 0 || k < 0 || i >= g->g[0] || j >= g->g[1] ||
                        k >= g->g[2])
                        continue;
                    size_t cell = ((size_t)k * (size_t)g->g[1] + (size_t)j) * (size_t)g->g[0] +
                                  (size_t)i;
                    for (uint32_t x = g->start[cell]; x < g->start[cell + 1]; x++) {
                        double a[3], b[3], d[3];
                        corner(g->mesh, g->items[x], 0, a);
                        corner(g->mesh, g->items[x], 1, b);
                        corner(g->mesh, g->items[x], 2, d);
                        double e = point_triangle2(p, a, b, d);
                        best = e < best ? e : best;
                    }
                }
    }
    return sqrt(best);
}

static double next_unit(unsigned long long *s)
{
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(*s >> 11) / 9007199254740992.0;
}

distance_stats sampled_distance(const isosurf_mesh *from, const isosurf_mesh *to, size_t samples,
                                unsigned long long seed)
{
    tri_grid g;
    grid_build(&g, to);
    size_t m = from->triangle_count;
    double *cum = malloc((m + 1) * sizeof *cum);
    cum[0] = 0;
    for (size_t t = 0; t < m; t++) {
        double a[3], b[3], c[3], e1[3], e2[3];
        corner(from, t, 0, a);
        corner(from, t, 1, b);
        corner(from, t, 2, c);
        vsub(b, a, e1);
        vsub(c, a, e2);
        double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
        cum[t + 1] = cum[t] + 0.5 * sqrt(vdot(n, n));
    }
    distance_stats s = {0, 0};
    size_t count = 0;
    for (size_t v = 0; v < from->vertex_count; v++) {
        double p[3] = {from->positions[3 * v], from->positions[3 * v + 1],
                       from->positions[3 * v + 2]};
        double d = grid_distance(&g, p);
        s.max = fmax(s.max, d);
        s.mean += d;
        count++;
    }
    for (size_t i = 0; i < samples && m > 0; i++) {
        double x = next_unit(&seed) * cum[m];
        size_t lo = 0, hi = m;
        while (hi - lo > 1) {
            size_t mid = (lo + hi) / 2;
            if (cum[mid] <= x)
                lo = mid;
            else
                hi = mid;
        }
        double u = next_unit(&seed), w = next_unit(&seed);
        if (u + w > 1) {
            u = 1 - u;
            w = 1 - w;
        }
        double a[3], b[3], c[3], p[3];
        corner(from, lo, 0, a);
        corner(from, lo, 1, b);
        corner(from, lo, 2, c);
        for (int k = 0; k < 3; k++)
            p[k] = a[k] + u * (b[k] - a[k]) + w * (c[k] - a[k]);
        double d = grid_distance(&g, p);
        s.max = fmax(s.max, d);
        s.mean += d;
        count++;
    }
    s.mean /= (double)(count ? count : 1);
    free(cum);
    free(g.start);
    free(g.items);
    return s;
}

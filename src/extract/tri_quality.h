/*
 * tri_quality.h - the shape measure by which the dual methods split a quad
 * into two triangles.
 */
#ifndef ISOSURF_TRI_QUALITY_H
#define ISOSURF_TRI_QUALITY_H

/* Squared quality of triangle abc, the quality being area over the sum of
 * squared sides (0 when degenerate, largest for an equilateral triangle);
 * squared to save the square root, which keeps the order. The split of
 * a quad into two triangles (sn, dc, mdc, the octree, label maps) takes the
 * diagonal whose worse triangle is better. */
static inline double tri_quality(const float *a, const float *b, const float *c)
{
    double u[3], w[3], x[3], l2 = 0;
    for (int d = 0; d < 3; d++) {
        u[d] = (double)b[d] - a[d];
        w[d] = (double)c[d] - a[d];
        x[d] = (double)c[d] - b[d];
        l2 += u[d] * u[d] + w[d] * w[d] + x[d] * x[d];
    }
    double n0 = u[1] * w[2] - u[2] * w[1], n1 = u[2] * w[0] - u[0] * w[2],
           n2 = u[0] * w[1] - u[1] * w[0];
    double area2sq = n0 * n0 + n1 * n1 + n2 * n2;
    return l2 > 0 ? area2sq / (l2 * l2) : 0.0;
}

#endif /* ISOSURF_TRI_QUALITY_H */

/*
 * predicates.h - exact orientation signs for points whose coordinates are
 * floats (held in doubles): the one geometric primitive behind the
 * self-intersection check (src/analyze/self_intersect.c) and the
 * intersection-free cell triangulations of mc, mc33 and mt
 * (src/extract/cell_repair.c).
 *
 * Each sign is first computed in double with a forward error bound of the
 * kind Shewchuk derives ("Adaptive precision floating-point arithmetic and
 * fast robust geometric predicates", Discrete Comput. Geom. 18, 1997):
 * when the value exceeds the bound its sign is certain. Otherwise the
 * determinant is evaluated exactly as an expansion (predicates.c): every
 * difference of two coordinates is a sum of two doubles (two-sum), every
 * product of doubles a sum of two (fma), and the terms are summed without
 * rounding (grow-expansion); the sign is that of the largest component.
 * With float inputs nothing underflows or overflows, so the sign is exact
 * for every input (for general doubles only while products stay normal).
 */
#ifndef ISOSURF_CORE_PREDICATES_H
#define ISOSURF_CORE_PREDICATES_H

#include <math.h>

/* The exact signs, without the filter (predicates.c). */
int isosurf__orient3d_exact(const double a[3], const double b[3], const double c[3],
                            const double d[3]);
int isosurf__orient2d_exact(double ax, double ay, double bx, double by, double cx, double cy);

/* The sign of a 3x3 determinant of coordinate differences computed in
 * double (three differences, 2x2 minors, their dot product with the third
 * row) when its forward error bound decides it, else 2. perm: the same sum
 * with every product and difference taken by magnitude. Shewchuk's
 * o3derrboundA is (7 + 56 eps) eps, eps = 2^-53; 1e-15 is a little more.
 * perm == 0 means every product has an exactly zero factor (float inputs
 * neither underflow nor round a nonzero difference to zero). */
static inline int isosurf__orient3d_filter(double det, double perm)
{
    double bound = 1e-15 * perm;
    if (det > bound)
        return 1;
    if (-det > bound)
        return -1;
    return perm == 0 ? 0 : 2;
}

/* Sign (-1, 0, 1) of det[b - a; c - a; d - a] = ((b - a) x (c - a)) . (d - a):
 * positive when d lies on the side of the plane abc that the right-hand
 * normal of a, b, c points to. */
static inline int isosurf__orient3d(const double a[3], const double b[3], const double c[3],
                                    const double d[3])
{
    double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
    double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
    double wx = d[0] - a[0], wy = d[1] - a[1], wz = d[2] - a[2];
    double m1 = vy * wz, m2 = vz * wy, m3 = vz * wx, m4 = vx * wz, m5 = vx * wy, m6 = vy * wx;
    double det = ux * (m1 - m2) + uy * (m3 - m4) + uz * (m5 - m6);
    double perm = fabs(ux) * (fabs(m1) + fabs(m2)) + fabs(uy) * (fabs(m3) + fabs(m4)) +
                  fabs(uz) * (fabs(m5) + fabs(m6));
    int sign = isosurf__orient3d_filter(det, perm);
    return sign != 2 ? sign : isosurf__orient3d_exact(a, b, c, d);
}

/* Sign of (b - a) x (c - a) in the plane: positive when a, b, c turn
 * counter-clockwise. */
static inline int isosurf__orient2d(double ax, double ay, double bx, double by, double cx,
                                    double cy)
{
    double l = (bx - ax) * (cy - ay), r = (by - ay) * (cx - ax);
    double det = l - r, bound = 5e-16 * (fabs(l) + fabs(r)); /* (3 + 16 eps) eps */
    if (det > bound)
        return 1;
    if (-det > bound)
        return -1;
    if (l == 0 && r == 0)
        return 0;
    return isosurf__orient2d_exact(ax, ay, bx, by, cx, cy);
}

/* A triangle's plane, for many signs against one triangle: its first corner,
 * the normal (t1 - t0) x (t2 - t0) rounded, and for each component the sum
 * of the magnitudes of its two products (the error bound's weights). */
typedef struct isosurf__plane {
    double o[3], n[3], m[3];
} isosurf__plane;

static inline void isosurf__plane_of(const double t[3][3], isosurf__plane *pl)
{
    double ux = t[1][0] - t[0][0], uy = t[1][1] - t[0][1], uz = t[1][2] - t[0][2];
    double vx = t[2][0] - t[0][0], vy = t[2][1] - t[0][1], vz = t[2][2] - t[0][2];
    double a = uy * vz, b = uz * vy, c = uz * vx, d = ux * vz, e = ux * vy, f = uy * vx;
    pl->n[0] = a - b;
    pl->n[1] = c - d;
    pl->n[2] = e - f;
    pl->m[0] = fabs(a) + fabs(b);
    pl->m[1] = fabs(c) + fabs(d);
    pl->m[2] = fabs(e) + fabs(f);
    for (int k = 0; k < 3; k++)
        pl->o[k] = t[0][k];
}

/* isosurf__orient3d(t[0], t[1], t[2], d) through t's plane pl: the same
 * determinant with the minors of the first two rows (the same error bound). */
static inline int isosurf__plane_side(const isosurf__plane *pl, const double t[3][3],
                                      const double d[3])
{
    double wx = d[0] - pl->o[0], wy = d[1] - pl->o[1], wz = d[2] - pl->o[2];
    double det = pl->n[0] * wx + pl->n[1] * wy + pl->n[2] * wz;
    double perm = pl->m[0] * fabs(wx) + pl->m[1] * fabs(wy) + pl->m[2] * fabs(wz);
    int sign = isosurf__orient3d_filter(det, perm);
    return sign != 2 ? sign : isosurf__orient3d_exact(t[0], t[1], t[2], d);
}

#endif /* ISOSURF_CORE_PREDICATES_H */

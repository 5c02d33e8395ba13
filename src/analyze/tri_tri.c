/*
 * tri_tri.c - does a pair of triangles intersect?
 *
 * T. Moeller, "A fast triangle-triangle intersection test", Journal of
 * Graphics Tools 2(2), 1997: reject when one triangle lies strictly on one
 * side of the other's plane; otherwise both triangles cut the line where the
 * planes meet in an interval each, and they intersect iff the intervals
 * overlap. Coplanar pairs are tested in 2-D, on the axis plane where the
 * normal is largest: an edge of one crosses an edge of the other, or one
 * lies inside the other.
 *
 * Deviations: the plane sides are signs of orientation determinants computed
 * in double from coordinates taken relative to p[0] (float input converts
 * exactly, so only the products round); a zero is an exact zero, no epsilon.
 * The interval ends are computed from the crossing points themselves (each
 * vertex on the plane, each edge whose ends are strictly on opposite sides)
 * rather than Moeller's case table, which handles touching at a vertex and
 * an edge lying in the plane alike. Touching counts as intersecting.
 */
#include "tri_tri.h"
#include "vec3.h"

#include <math.h>

/* Signed distances (times |n|) of t's vertices from the plane (o, n). */
static void plane_sides(const double n[3], const double o[3], const double t[3][3], double d[3])
{
    for (int i = 0; i < 3; i++) {
        double v[3];
        vec3_sub(t[i], o, v);
        d[i] = vec3_dot(n, v);
    }
}

static int one_side(const double d[3])
{
    return (d[0] > 0 && d[1] > 0 && d[2] > 0) || (d[0] < 0 && d[1] < 0 && d[2] < 0);
}

/* The interval of line parameters (along dir) where triangle t meets the
 * other plane, given its vertices' sides d. */
static void interval(const double t[3][3], const double d[3], const double dir[3], double *lo,
                     double *hi)
{
    double s[3] = {vec3_dot(dir, t[0]), vec3_dot(dir, t[1]), vec3_dot(dir, t[2])};
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int i = 0; i < 3; i++) {
        int j = (i + 1) % 3;
        double x;
        if (d[i] == 0) {
            x = s[i];
        } else if ((d[i] > 0 && d[j] < 0) || (d[i] < 0 && d[j] > 0)) {
            x = s[i] + (s[j] - s[i]) * (d[i] / (d[i] - d[j]));
        } else {
            continue;
        }
        *lo = x < *lo ? x : *lo;
        *hi = x > *hi ? x : *hi;
    }
}

static double orient2d(const double a[2], const double b[2], const double c[2])
{
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

static int sign(double x)
{
    return (x > 0) - (x < 0);
}

/* c on the closed segment ab, given that the three are collinear. */
static int on_segment(const double a[2], const double b[2], const double c[2])
{
    return fmin(a[0], b[0]) <= c[0] && c[0] <= fmax(a[0], b[0]) && fmin(a[1], b[1]) <= c[1] &&
           c[1] <= fmax(a[1], b[1]);
}

static int segments_meet(const double a[2], const double b[2], const double c[2],
                         const double d[2])
{
    int o1 = sign(orient2d(a, b, c)), o2 = sign(orient2d(a, b, d));
    int o3 = sign(orient2d(c, d, a)), o4 = sign(orient2d(c, d, b));
    if (o1 * o2 < 0 && o3 * o4 < 0)
        return 1; /* a proper crossing */
    return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) ||
           (o3 == 0 && on_segment(c, d, a)) || (o4 == 0 && on_segment(c, d, b));
}

/* c inside or on the triangle t (2-D, any winding). */
static int point_in_triangle(const double t[3][2], const double c[2])
{
    int s0 = sign(orient2d(t[0], t[1], c)), s1 = sign(orient2d(t[1], t[2], c)),
        s2 = sign(orient2d(t[2], t[0], c));
    return !((s0 < 0 || s1 < 0 || s2 < 0) && (s0 > 0 || s1 > 0 || s2 > 0));
}

static int coplanar(const double p[3][3], const double q[3][3], const double n[3])
{
    /* Drop the axis where the normal is largest. */
    int drop = 0;
    if (fabs(n[1]) > fabs(n[drop]))
        drop = 1;
    if (fabs(n[2]) > fabs(n[drop]))
        drop = 2;
    int u = drop == 0 ? 1 : 0, v = drop == 2 ? 1 : 2;
    double a[3][2], b[3][2];
    for (int i = 0; i < 3; i++) {
        a[i][0] = p[i][u];
        a[i][1] = p[i][v];
        b[i][0] = q[i][u];
        b[i][1] = q[i][v];
    }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            if (segments_meet(a[i], a[(i + 1) % 3], b[j], b[(j + 1) % 3]))
                return 1;
    return point_in_triangle(a, b[0]) || point_in_triangle(b, a[0]);
}

int isosurf__tri_tri_intersect(const double p_in[3][3], const double q_in[3][3])
{
    /* Everything relative to p[0]: smaller numbers, smaller rounding. */
    double p[3][3], q[3][3];
    for (int i = 0; i < 3; i++) {
        vec3_sub(p_in[i], p_in[0], p[i]);
        vec3_sub(q_in[i], p_in[0], q[i]);
    }
    double e1[3], e2[3], n1[3], n2[3], dp[3], dq[3];
    vec3_sub(p[1], p[0], e1);
    vec3_sub(p[2], p[0], e2);
    vec3_cross(e1, e2, n1);
    plane_sides(n1, p[0], q, dq);
    if (one_side(dq))
        return 0;
    vec3_sub(q[1], q[0], e1);
    vec3_sub(q[2], q[0], e2);
    vec3_cross(e1, e2, n2);
    plane_sides(n2, q[0], p, dp);
    if (one_side(dp))
        return 0;
    if ((dq[0] == 0 && dq[1] == 0 && dq[2] == 0) || (dp[0] == 0 && dp[1] == 0 && dp[2] == 0))
        return coplanar(p, q, n1);
    double dir[3], plo, phi, qlo, qhi;
    vec3_cross(n1, n2, dir);
    interval(p, dp, dir, &plo, &phi);
    interval(q, dq, dir, &qlo, &qhi);
    return fmax(plo, qlo) <= fmin(phi, qhi);
}

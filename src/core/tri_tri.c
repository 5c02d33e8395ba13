/*
 * tri_tri.c - do two triangles, or a segment and a triangle, intersect?
 * Exactly, for float coordinates (predicates.h), closed sets (touching
 * counts).
 *
 * Two closed triangles meet iff an edge of one meets the other: their
 * common part is a convex set whose extreme points lie on the boundary of
 * one of them (on the line where the planes meet when they are not
 * coplanar; a polygon in the common plane otherwise, and a triangle inside
 * the other has its edges inside it). The triangles are first rejected when
 * one lies strictly on one side of the other's plane (three signs each,
 * which settles almost every pair), then the six edges are tested.
 *
 * A segment ab meets triangle t when its ends are not strictly on one side
 * of t's plane and the line ab passes through t: the three signs
 * orient(a, b, t_i, t_i+1) do not disagree (the Pluecker test). A segment
 * in t's plane is tested in 2-D, on the axis plane where t's projection
 * has nonzero area (the projection is then one-to-one on the plane):
 * an end inside t or a crossing with an edge of t.
 */
#include "tri_tri.h"
#include "predicates.h"

/* The axes (u, v) of a projection on which t keeps nonzero area; -1 when
 * t is degenerate. */
static int projection(const double t[3][3], int *u, int *v)
{
    static const int axes[3][2] = {{0, 1}, {1, 2}, {2, 0}};
    for (int k = 0; k < 3; k++) {
        int a = axes[k][0], b = axes[k][1];
        if (isosurf__orient2d(t[0][a], t[0][b], t[1][a], t[1][b], t[2][a], t[2][b]) != 0) {
            *u = a;
            *v = b;
            return k;
        }
    }
    return -1;
}

int isosurf__tri_degenerate(const double t[3][3])
{
    int u, v;
    return projection(t, &u, &v) < 0;
}

static int o2(const double a[3], const double b[3], const double c[3], int u, int v)
{
    return isosurf__orient2d(a[u], a[v], b[u], b[v], c[u], c[v]);
}

/* c on the closed segment ab, given that the three are collinear. */
static int on_segment(const double a[3], const double b[3], const double c[3], int u, int v)
{
    return ((a[u] <= c[u] && c[u] <= b[u]) || (b[u] <= c[u] && c[u] <= a[u])) &&
           ((a[v] <= c[v] && c[v] <= b[v]) || (b[v] <= c[v] && c[v] <= a[v]));
}

static int segments_meet(const double a[3], const double b[3], const double c[3],
                         const double d[3], int u, int v)
{
    int o1 = o2(a, b, c, u, v), o2_ = o2(a, b, d, u, v);
    int o3 = o2(c, d, a, u, v), o4 = o2(c, d, b, u, v);
    if (o1 * o2_ < 0 && o3 * o4 < 0)
        return 1; /* a proper crossing */
    return (o1 == 0 && on_segment(a, b, c, u, v)) || (o2_ == 0 && on_segment(a, b, d, u, v)) ||
           (o3 == 0 && on_segment(c, d, a, u, v)) || (o4 == 0 && on_segment(c, d, b, u, v));
}

static int no_disagreement(int s0, int s1, int s2)
{
    return !((s0 < 0 || s1 < 0 || s2 < 0) && (s0 > 0 || s1 > 0 || s2 > 0));
}

/* c inside or on the triangle t, in the projection (u, v). */
static int point_in_triangle(const double t[3][3], const double c[3], int u, int v)
{
    return no_disagreement(o2(t[0], t[1], c, u, v), o2(t[1], t[2], c, u, v),
                           o2(t[2], t[0], c, u, v));
}

/* Segment ab in the plane of t. */
static int coplanar_seg_tri(const double a[3], const double b[3], const double t[3][3])
{
    int u, v;
    if (projection(t, &u, &v) < 0)
        return 0;
    if (point_in_triangle(t, a, u, v) || point_in_triangle(t, b, u, v))
        return 1;
    for (int i = 0; i < 3; i++)
        if (segments_meet(a, b, t[i], t[(i + 1) % 3], u, v))
            return 1;
    return 0;
}

/* Segment ab against t, given the sides sa, sb of a and b of t's plane. */
static int seg_tri_sides(const double a[3], const double b[3], const double t[3][3], int sa,
                         int sb)
{
    if (sa * sb > 0)
        return 0;
    if (sa == 0 && sb == 0)
        return coplanar_seg_tri(a, b, t);
    return no_disagreement(isosurf__orient3d(a, b, t[0], t[1]),
                           isosurf__orient3d(a, b, t[1], t[2]),
                           isosurf__orient3d(a, b, t[2], t[0]));
}

int isosurf__seg_tri_intersect(const double a[3], const double b[3], const double t[3][3])
{
    isosurf__plane pl;
    isosurf__plane_of(t, &pl);
    return seg_tri_sides(a, b, t, isosurf__plane_side(&pl, t, a), isosurf__plane_side(&pl, t, b));
}

static int one_side(const int s[3])
{
    return (s[0] > 0 && s[1] > 0 && s[2] > 0) || (s[0] < 0 && s[1] < 0 && s[2] < 0);
}

/* Disjoint triangles, given p's plane and the sides sq of q's corners. */
static int tri_tri_sides(const double p[3][3], const double q[3][3], const int sq[3])
{
    if (one_side(sq))
        return 0;
    isosurf__plane pq;
    isosurf__plane_of(q, &pq);
    int sp[3];
    for (int i = 0; i < 3; i++)
        sp[i] = isosurf__plane_side(&pq, q, p[i]);
    if (one_side(sp))
        return 0;
    for (int i = 0; i < 3; i++) {
        int j = (i + 1) % 3;
        if (seg_tri_sides(q[i], q[j], p, sq[i], sq[j]) ||
            seg_tri_sides(p[i], p[j], q, sp[i], sp[j]))
            return 1;
    }
    return 0;
}

int isosurf__tri_tri_intersect(const double p[3][3], const double q[3][3])
{
    isosurf__plane pp;
    isosurf__plane_of(p, &pp);
    int sq[3];
    for (int i = 0; i < 3; i++)
        sq[i] = isosurf__plane_side(&pp, p, q[i]);
    return tri_tri_sides(p, q, sq);
}

int isosurf__tri_pair_intersect_plane(const double p[3][3], const uint32_t ip[3],
                                      const isosurf__plane *pp, const double q[3][3],
                                      const uint32_t iq[3])
{
    int shared = 0, pi = 0, qi = 0, pj = 0, qj = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            if (ip[i] == iq[j]) {
                if (shared == 0) {
                    pi = i;
                    qi = j;
                } else {
                    pj = i;
                    qj = j;
                }
                shared++;
            }
    if (shared == 0) {
        int sq[3];
        for (int i = 0; i < 3; i++)
            sq[i] = isosurf__plane_side(pp, p, q[i]);
        return tri_tri_sides(p, q, sq);
    }
    if (shared == 1) {
        /* The common corner p[pi] = q[qi]; the opposite edges c d of q, a b of p. */
        const double *c = q[(qi + 1) % 3], *d = q[(qi + 2) % 3];
        const double *a = p[(pi + 1) % 3], *b = p[(pi + 2) % 3];
        int sc = isosurf__plane_side(pp, p, c), sd = isosurf__plane_side(pp, p, d);
        if (sc * sd <= 0 && seg_tri_sides(c, d, p, sc, sd))
            return 1;
        isosurf__plane pq;
        isosurf__plane_of(q, &pq);
        int sa = isosurf__plane_side(&pq, q, a), sb = isosurf__plane_side(&pq, q, b);
        return sa * sb <= 0 && seg_tri_sides(a, b, q, sa, sb);
    }
    if (shared >= 3)
        return 1;
    /* The common edge p[pi] p[pj]; the opposite corners r of p, s of q. */
    const double *r = p[3 - pi - pj], *s = q[3 - qi - qj];
    if (isosurf__plane_side(pp, p, s) != 0)
        return 0;
    int u, v;
    if (projection(p, &u, &v) < 0)
        return 0;
    return o2(p[pi], p[pj], r, u, v) == o2(p[pi], p[pj], s, u, v);
}

int isosurf__tri_pair_intersect(const double p[3][3], const uint32_t ip[3],
                                const double q[3][3], const uint32_t iq[3])
{
    isosurf__plane pp;
    isosurf__plane_of(p, &pp);
    return isosurf__tri_pair_intersect_plane(p, ip, &pp, q, iq);
}

/*
 * tri_tri.h - the triangle-triangle intersection test of the
 * self-intersection check (tri_tri.c), exposed for its unit test.
 */
#ifndef ISOSURF_TRI_TRI_H
#define ISOSURF_TRI_TRI_H

/* 1 if the closed triangles p and q (three points each) share a point. Both
 * must have nonzero area. */
int isosurf__tri_tri_intersect(const double p[3][3], const double q[3][3]);

#endif /* ISOSURF_TRI_TRI_H */

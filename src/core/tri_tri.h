/*
 * tri_tri.h - exact intersection tests of closed triangles and segments
 * (tri_tri.c, on the orientation signs of predicates.h), and the rule that
 * decides whether two triangles of one mesh cross: the self-intersection
 * check (src/analyze/self_intersect.c) and the cell triangulations of the
 * extractors (src/extract/cell_repair.c) use the same one. Coordinates are
 * floats held in doubles; every answer is exact.
 */
#ifndef ISOSURF_TRI_TRI_H
#define ISOSURF_TRI_TRI_H

#include "predicates.h"

#include <stdint.h>

/* 1 if the corners of t are collinear (zero area), exactly. */
int isosurf__tri_degenerate(const double t[3][3]);

/* 1 if the closed triangles p and q share a point (touching counts). Both
 * must have nonzero area. */
int isosurf__tri_tri_intersect(const double p[3][3], const double q[3][3]);

/* 1 if the closed segment ab (a != b) meets the closed triangle t (nonzero
 * area). */
int isosurf__seg_tri_intersect(const double a[3], const double b[3], const double t[3][3]);

/*
 * Two triangles of one mesh, p with vertex ids ip and q with iq (both of
 * nonzero area): 1 if they intersect beyond what they share, the rule of
 * CGAL's Polygon_mesh_processing::self_intersections (5.5):
 * - no common id: the closed triangles meet (tri_tri_intersect);
 * - one common vertex: the edge of either opposite it meets the other
 *   triangle (so they meet somewhere else than at that vertex);
 * - two (a common edge): all four points coplanar and the two opposite
 *   corners on the same side of the edge (the triangles fold onto each
 *   other);
 * - three: always (the same triangle twice).
 */
int isosurf__tri_pair_intersect(const double p[3][3], const uint32_t ip[3],
                                const double q[3][3], const uint32_t iq[3]);

/* The same with p's plane computed once (isosurf__plane_of), for the many
 * pairs of one triangle. */
int isosurf__tri_pair_intersect_plane(const double p[3][3], const uint32_t ip[3],
                                      const isosurf__plane *pp, const double q[3][3],
                                      const uint32_t iq[3]);

#endif /* ISOSURF_TRI_TRI_H */

/*
 * mc_table.h - the marching-cubes case table, generated in code from one
 * rule per cube face (see mc_table.c).
 *
 * Cell numbering used by every cube method:
 *   corner c = x + 2y + 4z, with x, y, z in {0, 1}; bit c of a case code is
 *   set when corner c is inside (f >= level).
 *   edge e = 4 * axis + r; the edge runs along `axis` (0 x, 1 y, 2 z) and its
 *   other two coordinates, in increasing axis order, are (r & 1, r >> 1).
 */
#ifndef ISOSURF_MC_TABLE_H
#define ISOSURF_MC_TABLE_H

#include <stdint.h>

#define MC_MAX_TRIANGLES 12 /* generous: the face rule needs at most 5 */
#define MC_MAX_CYCLES 4

typedef struct mc_table {
    uint8_t triangle_count[256];
    uint8_t triangles[256][MC_MAX_TRIANGLES * 3]; /* edge numbers, outward winding */
    uint16_t crossed_edges[256];                   /* bit e set if edge e is crossed */
} mc_table;

/* The closed boundary polygons of one case: each a cycle of crossed edges,
 * oriented counter-clockwise seen from outside. */
typedef struct mc_cycles {
    int count;
    int length[MC_MAX_CYCLES];
    uint8_t edges[MC_MAX_CYCLES][12];
} mc_cycles;

/* Inline, with their tables, because mc33's slow cells (mc33_topology.c)
 * ask for them many times per cell. */

/* The two corners of edge e (corner 0 has the smaller coordinate): edge
 * 4 * axis + r has its other two coordinates, in increasing axis order, at
 * (r & 1, r >> 1). */
static inline void mc_edge_corners(int edge, int *c0, int *c1)
{
    static const int8_t low[12] = {0, 2, 4, 6, 0, 1, 4, 5, 0, 1, 2, 3};
    *c0 = low[edge];
    *c1 = low[edge] | 1 << (edge >> 2);
}

/* Corners of face (axis, side), counter-clockwise seen from outside the
 * cell: with u = axis + 1, v = axis + 2 (mod 3), side 1 runs (0,0), (1,0),
 * (1,1), (0,1) in (u, v) and side 0 the reverse from (0,0). Face number
 * f = 2 * axis + side. */
static const int8_t mc_face_corner_table[3][2][4] = {
    {{0, 4, 6, 2}, {1, 3, 7, 5}},
    {{0, 1, 5, 4}, {2, 6, 7, 3}},
    {{0, 2, 3, 1}, {4, 5, 7, 6}},
};

static inline void mc_face_corners(int axis, int side, int out[4])
{
    for (int q = 0; q < 4; q++)
        out[q] = mc_face_corner_table[axis][side][q];
}

/* The edge joining two corners that differ in exactly one coordinate. */
int isosurf__mc_edge_between(int ca, int cb);

/* Does face (axis, side) have two diagonal corners inside, two outside? */
static inline int mc_face_is_ambiguous(unsigned code, int axis, int side)
{
    const int8_t *q = mc_face_corner_table[axis][side];
    unsigned s0 = (code >> q[0]) & 1, s1 = (code >> q[1]) & 1;
    unsigned s2 = (code >> q[2]) & 1, s3 = (code >> q[3]) & 1;
    return s0 == s2 && s1 == s3 && s0 != s1;
}

/* Traces the polygons of case `code`. On an ambiguous face f whose bit is
 * set in `join` the inside corners are joined (its outside corners cut off);
 * elsewhere the inside corners are cut off, the rule of the mc table. */
void isosurf__mc_trace_cycles(unsigned code, unsigned join, mc_cycles *out);
/* isosurf__mc_trace_cycles with no joins: the polygons of the mc table. */
void isosurf__mc_case_cycles(unsigned code, mc_cycles *out);

/* Do edges a and b lie on a common cube face? */
int isosurf__mc_edges_share_face(int a, int b);

/* Triangulates the polygon p[0..m-1] (edge numbers, m <= 12) without any
 * diagonal joining two edges of one cube face, keeping the polygon's
 * winding. Writes 3 * (m - 2) edge numbers and returns m - 2, or returns -1
 * if no such triangulation exists. */
int isosurf__mc_triangulate_polygon(const uint8_t *p, int m, uint8_t *out);

/* Fills the whole table (256 cases); takes a few microseconds. */
void isosurf__mc_table_build(mc_table *table);

#endif /* ISOSURF_MC_TABLE_H */

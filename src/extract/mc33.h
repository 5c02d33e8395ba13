/*
 * mc33.h - topologically correct marching cubes: the per-cell analysis that
 * gives a cell the topology of the trilinear interpolant's level set.
 */
#ifndef ISOSURF_MC33_H
#define ISOSURF_MC33_H

#include "mc_table.h"

#include <stdint.h>

#define MC33_MAX_TRIANGLES 48
#define MC33_MAX_INTERIOR 16 /* vertices inside the cell */
#define MC33_MAX_PIECES 4

/* The level set in one cell, before geometry: boundary cycles (as in
 * mc_cycles) and which cycles bound the same surface piece. */
typedef struct mc33_topology {
    unsigned code;      /* inside corners */
    unsigned face_join; /* bit f: on ambiguous face f the inside corners join */
    mc_cycles cycles;
    int piece_of[MC_MAX_CYCLES]; /* piece index of each cycle */
    int piece_count;
} mc33_topology;

/* Triangles of one cell. Vertex refs 0..11 are the cell's edge vertices,
 * 12 + n its n-th interior vertex (local coordinates in [0,1]^3). */
typedef struct mc33_plan {
    int triangle_count;
    uint8_t triangles[MC33_MAX_TRIANGLES][3];
    int interior_count;
    double interior[MC33_MAX_INTERIOR][3];
} mc33_plan;

/*
 * Values r[c] of the eight corners relative to the level, signed so that
 * inside is r > 0, and r == 0 inside iff `ties_inside`. `code` must be the
 * inside bits. Values are sanitised (NaN outside, infinities clamped).
 */
void isosurf__mc33_topology_compute(const double r[8], unsigned code, int ties_inside,
                           mc33_topology *out);

/* The same in two steps, for caching: isosurf__mc33_decisions returns the value
 * dependent choices (bits 0-5: the inside joins on the ambiguous faces;
 * 6-9: the slice deciders of the sweep, inside and outside), a number below
 * MC33_DECISIONS, and the topology follows from code and decisions alone. */
#define MC33_DECISIONS 1024u
unsigned isosurf__mc33_decisions(const double r[8], unsigned code, int ties_inside);

/* What the decisions of a case need from its code alone, worked out once
 * (isosurf__mc33_case_build) so that isosurf__mc33_joins_for and isosurf__mc33_links_for are left with
 * the arithmetic:
 * the ambiguous faces (number, and corners a, c inside, b, d outside) and,
 * per side (inside, outside), the diagonal pairs of z edges that a slice
 * decider can join. */
typedef struct mc33_case_pair {
    uint8_t g;           /* pair of the sweep: (0, 3) or (1, 2) */
    uint8_t on_bottom;   /* joined already if the bottom face joins */
    uint8_t on_top;      /* ... or the top face */
    uint8_t end_kind[2]; /* per end: 0 on this side at both ends, 1 at the bottom only, 2 top */
} mc33_case_pair;

typedef struct mc33_case {
    uint8_t amb;         /* bit f: face f is ambiguous */
    uint8_t face_count;
    uint8_t face[6][5];  /* f, a, c, b, d */
    uint8_t pair_count[2];
    mc33_case_pair pair[2][2];
} mc33_case;

void isosurf__mc33_case_build(unsigned code, mc33_case *out);
/* isosurf__mc33_decisions for the case built from its code, in two parts: the face
 * joins (bits 0-5), with the sanitised values in `rs`, and from those the
 * slice deciders (bits 6-9). The latter only matter where the face joins
 * leave two cycles or more (isosurf__mc33_topology_from_decisions ignores them
 * otherwise). */
unsigned isosurf__mc33_joins_for(const mc33_case *cs, const double r[8], int ties_inside, double rs[8]);
unsigned isosurf__mc33_links_for(const mc33_case *cs, const double rs[8], unsigned joins, int ties_inside);
void isosurf__mc33_topology_from_decisions(unsigned code, unsigned decisions, mc33_topology *out);

/* On ambiguous face (axis, side) of a cell with values r and inside bits
 * `code`: 1 if the inside corners join, as isosurf__mc33_decisions decides it. */
int isosurf__mc33_face_joins(const double r[8], unsigned code, int axis, int side, int ties);

/* Does the case need the analysis at all? (No ambiguous face and at most one
 * cycle: the plain marching-cubes triangulation is already correct.) */
int isosurf__mc33_case_is_simple(unsigned code);

/* Builds the triangles for a topology. `edge_pos[e]` is edge e's vertex in
 * local cell coordinates scaled by the spacing (used to pick short diagonals
 * and to place interior vertices); `spacing` scales local to world lengths. */
void isosurf__mc33_plan_build(const mc33_topology *t, const double r[8], const double edge_pos[12][3],
                     const double spacing[3], mc33_plan *out);

/* Where a cell's vertices will be in the mesh: the crossed edges' vertices
 * as the mesh's floats (in doubles), and what maps an interior vertex p
 * (local) there: (float)(origin + (cell + p) * spacing), as
 * isosurf__mc33_interior_vertex writes it. */
typedef struct mc33_frame {
    double edge[12][3];
    double origin[3], cell[3], spacing[3];
} mc33_frame;

/* 1 if two triangles of plan p intersect beyond what they share
 * (isosurf__tri_pair_intersect, exact) at the positions of frame f, or one
 * has zero area; f NULL: at the local positions (edge_pos and the interior
 * vertices, unrounded). */
int isosurf__mc33_plan_crosses(const mc33_plan *p, const double edge_pos[12][3],
                               const mc33_frame *f);

/* isosurf__mc33_plan_build, but a plan with a tube whose triangles cross at
 * `frame`'s positions (NULL: the local ones) is built again with other
 * triangulations of the same cycles (mc33_plan.c). Deterministic. */
void isosurf__mc33_plan_build_checked(const mc33_topology *t, const double r[8],
                                      const double edge_pos[12][3], const double spacing[3],
                                      const mc33_frame *frame, mc33_plan *out);

#endif /* ISOSURF_MC33_H */

/*
 * unstructured_cells.h - the surface inside one cell of an unstructured grid
 * (unstructured_cells.c), for the driver (unstructured_extract.c).
 *
 * Every cell but a tetrahedron is read as a hexahedron in marching cubes'
 * corner order (mc_table.h: corner c = x + 2y + 4z): a hexahedron as it is,
 * a wedge and a pyramid with collapsed edges (two corners on one point).
 * A cell's triangles refer to its crossed edges (a tetrahedron's six, a
 * hexahedron's twelve mc edges) or to vertices inside it (mc33's).
 */
#ifndef ISOSURF_UNSTRUCTURED_CELLS_H
#define ISOSURF_UNSTRUCTURED_CELLS_H

#include "../extract/mc33.h"
#include "common.h"

/* The tables every cell reads, built once per call. */
typedef struct ucell_tables {
    mc_table table;       /* the marching-cubes table (mc33's simple cases) */
    uint8_t simple[256];  /* isosurf__mc33_case_is_simple */
    mc33_case cases[256]; /* what mc33's face decisions need */
    uint8_t tet_count[16];
    uint8_t tet_triangles[16][6]; /* tetrahedron edge numbers (below) */
} ucell_tables;

void isosurf__ucell_tables_build(ucell_tables *t);

/* A tetrahedron's edges: (0,1) (0,2) (0,3) (1,2) (1,3) (2,3). */
extern const uint8_t isosurf__tet_edges[6][2];

/* One cell, ready to triangulate. */
typedef struct ucell {
    int is_tet;
    int64_t node[8]; /* tetra: 4 nodes; else the 8 mc corners */
    double value[8];
    unsigned code; /* bit c: corner c inside */
} ucell;

/* The triangles of one cell: refs below 12 are edges (tetra: 0..5; else mc
 * edges), 12 + n the n-th interior vertex (local coordinates). */
#define UCELL_MAX_TRIANGLES MC33_MAX_TRIANGLES
typedef struct ucell_plan {
    int triangle_count;
    uint8_t triangles[UCELL_MAX_TRIANGLES][3];
    int interior_count;
    double interior[MC33_MAX_INTERIOR][3];
} ucell_plan;

/* Loads cell `c` of the grid: its nodes in corner order, their values and
 * its case code (inside: value >= level, or < level when `invert`); with
 * `values` NULL the nodes only (value and code unset and 0). */
void isosurf__ucell_load(const isosurf_unstructured_grid *g, const double *values, size_t c,
                         double level, int invert, ucell *cell);

/* The two corners of edge `e` of a cell (the ref space of ucell_plan). */
void isosurf__ucell_edge_corners(const ucell *cell, int e, int *c0, int *c1);
/* The two nodes of edge `e` of a cell. */
void isosurf__ucell_edge_nodes(const ucell *cell, int e, int64_t *a, int64_t *b);

/* The cell's triangles. `points` gives the geometry mc33 needs (the
 * hexahedron's edge lengths); `level` and `invert` as for load. */
void isosurf__ucell_plan(const ucell_tables *t, const isosurf_unstructured_grid *g,
                         const ucell *cell, double level, int invert, ucell_plan *plan);

/* The world position of local point p of a hexahedral cell (trilinear). */
void isosurf__ucell_interior_point(const isosurf_unstructured_grid *g, const ucell *cell,
                                   const double p[3], double out[3]);

/* The trilinear mix at local point p of a hexahedral cell of `comps`
 * values per point (data[comps * node + k]) into out[comps]. */
void isosurf__ucell_interior_mix(const double *data, unsigned comps, const ucell *cell,
                                 const double p[3], double *out);

/* The nodes of a cell type (0: not a type the extraction knows) and its name. */
int isosurf__ucell_node_count(unsigned type);
const char *isosurf__ucell_type_name(unsigned type);

#endif /* ISOSURF_UNSTRUCTURED_CELLS_H */

/*
 * dc_octree.h - adaptive dual contouring (Ju, Losasso, Schaefer & Warren,
 * "Dual contouring of Hermite data", SIGGRAPH 2002, section 4): an octree
 * over the grid's cells whose nodes collapse into one vertex where the
 * summed QEF fits well and the topology-safety test allows, contoured
 * without cracks between levels. dual_contouring.c calls it for dc when
 * options->dc.adaptive_tolerance is set (see dc_octree.c).
 */
#ifndef ISOSURF_DC_OCTREE_H
#define ISOSURF_DC_OCTREE_H

#include "dual_grid.h"
#include "qef.h"

/* The QEF of cell (i, j, k) (case code `code`, crossed edges `edges`):
 * points relative to the cell's first corner, in world units, and the sum
 * of the Hermite normals. Must be callable from several threads. */
typedef void (*dc_cell_qef_fn)(const dual_ctx *c, size_t i, size_t j, size_t k, unsigned code,
                               unsigned edges, qef *q, double nsum[3]);

typedef struct dc_octree_params {
    double tolerance; /* collapse where the merged QEF's residual is below it (world units^2) */
    double threshold; /* isosurf__qef_solve's relative singular-value threshold */
    int clamp;        /* keep each vertex inside its node (shrunk by ISOSURF_EDGE_MARGIN) */
    dc_cell_qef_fn cell_qef;
} dc_octree_params;

/* Extracts with the octree: c->method and c->place set up by the caller
 * (c->mc is set up here). For an estimate (call->estimate) it fills the
 * estimate and leaves `out` zeroed. */
isosurf_status isosurf__dc_octree_run(dual_ctx *c, const dc_octree_params *p, const isosurf_volume *v,
                             double level, const extract_call *call, isosurf_mesh *out,
                             isosurf_error *err);

#endif /* ISOSURF_DC_OCTREE_H */

/*
 * dual_grid.h - the grid driver the dual methods share (surface_nets.c):
 * one vertex per active cell, one quad per crossed grid edge whose four
 * cells are in the grid, split along the better diagonal, on the slab
 * driver. A method supplies only where a cell's vertex goes (surface nets:
 * the mean of the edge crossings; dual contouring: the QEF minimizer).
 */
#ifndef ISOSURF_DUAL_GRID_H
#define ISOSURF_DUAL_GRID_H

#include "mc.h"

struct dual_ctx;

/* The vertex of active cell (i, j, k) with case code `code` (bit q set when
 * corner q = x + 2y + 4z is inside): p in cell units ([0, 1]^3 is the cell;
 * a method may leave it), and, when `normal` is not NULL, its outward unit
 * normal. Must give the same bits on every call for the same cell (a slab
 * recomputes the layer below it) and may be called from several threads. */
typedef void (*dual_place_fn)(const struct dual_ctx *c, size_t i, size_t j, size_t k,
                              unsigned code, double p[3], float normal[3]);

typedef struct dual_ctx {
    mc_ctx mc; /* grid, threshold, kernel; the mc-only fields stay unused */
    dual_place_fn place;
    const void *method; /* the method's own read-only state */
} dual_ctx;

/* Sets up c->mc from the view (mc_ctx_setup) and runs the driver with
 * c->place; an empty mesh when every sample is on one side. */
isosurf_status dual_grid_run(dual_ctx *c, const isosurf_volume *v, double level,
                             const isosurf_extract_options *o, isosurf_mesh *out,
                             isosurf_error *err);

#endif /* ISOSURF_DUAL_GRID_H */

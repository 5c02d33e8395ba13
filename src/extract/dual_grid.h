/*
 * dual_grid.h - the grid driver the dual methods share (dual_grid.c):
 * one vertex per active cell, one quad per crossed grid edge whose four
 * cells are in the grid, split along the better diagonal, on the slab
 * driver. A method supplies only where a cell's vertex goes (surface nets:
 * the mean of the edge crossings; dual contouring: the QEF minimizer), and,
 * optionally, several vertices per cell, one per surface piece (mdc); an
 * edge whose crossing lies in two pieces of one cell then gives a polygon of
 * five or more vertices (triangulated as a fan) instead of a quad.
 */
#ifndef ISOSURF_DUAL_GRID_H
#define ISOSURF_DUAL_GRID_H

#include "mc.h"

struct dual_ctx;

/* A vertex of active cell (i, j, k) with case code `code` (bit q set when
 * corner q = x + 2y + 4z is inside), the one that serves the crossed edges
 * in the mask `edges` (edge numbers of mc_table.h; all of the cell's
 * crossed edges, 0xfff, with one vertex per cell): p in cell units
 * ([0, 1]^3 is the cell; a method may leave it), and, when `normal` is not
 * NULL, its outward unit normal. Must give the same bits on every call for
 * the same vertex (a slab recomputes the layer below it) and may be called
 * from several threads. */
typedef void (*dual_place_fn)(const struct dual_ctx *c, size_t i, size_t j, size_t k,
                              unsigned code, unsigned edges, double p[3], float normal[3]);

/* Several vertices per cell (manifold dual contouring): for each case code,
 * the number of surface pieces in a cell, the crossed edges of each, and,
 * for each crossed edge, the pieces on its two sides: of_edge_u holds the
 * surface's segment at the edge on the cell face through the edge normal to
 * axis u = a + 1, of_edge_v the one on the face normal to v = a + 2 (mod 3),
 * a the edge's axis. They differ only where a piece was split from another
 * along a chord ending at that edge's crossing (two_pieces): that edge's
 * dual polygon gets both pieces, one vertex more than a quad. The pieces of a
 * cell are numbered in order; at most MC_MAX_CYCLES. */
typedef struct dual_components {
    uint8_t count[256];
    uint16_t edges[256][MC_MAX_CYCLES];
    uint8_t of_edge_u[256][12];
    uint8_t of_edge_v[256][12];
    uint16_t two_pieces[256]; /* bit e: edge e's crossing is in two pieces */
    /* each piece's crossings in order around it (a cut piece closes along
     * its chord), for the cells at the grid border (below) */
    uint8_t cycle_length[256][MC_MAX_CYCLES];
    uint8_t cycle[256][MC_MAX_CYCLES][12];
} dual_components;

/* At the grid border a crossing on the grid's boundary faces has no dual
 * polygon, so a piece whose other crossings fall into several runs (around
 * the piece) would be a vertex with several separate fans: such a piece gets
 * one vertex per run instead (placed by the run's crossings and the
 * unused ones beside it), and a piece with no run gets none. Vertex slots
 * per cell: MC_MAX_CYCLES is enough for that too (counted over all 256 cases
 * at all 64 border positions when this was written; the driver asserts it). */
#define DUAL_MAX_SLOTS MC_MAX_CYCLES

typedef struct dual_ctx {
    mc_ctx mc; /* grid, threshold, kernel; the mc-only fields stay unused */
    dual_place_fn place;
    const void *method; /* the method's own read-only state */
    const dual_components *components; /* NULL: one vertex per active cell */
} dual_ctx;

/* ---- Several vertices per cell (dual_pieces.c; with components only) ---- */

/* Which grid boundaries cell (i, j, k) touches: bit 2a at the low end of
 * axis a, bit 2a + 1 at the high end; 0 for an interior cell. */
unsigned isosurf__dual_border_mask(const dual_ctx *c, size_t i, size_t j, size_t k);

/* The vertex slots of one cell: their crossed edges (for placement) and, per
 * crossed edge with a dual polygon, the slot on its u and v side
 * (dual_components' of_edge_u, of_edge_v). */
typedef struct dual_cell_slots {
    int count;
    uint16_t edges[DUAL_MAX_SLOTS];
    uint8_t slot_u[12], slot_v[12];
} dual_cell_slots;

/* The slots of a cell with case `code` and border mask `border`: for an
 * interior cell (border 0) one per piece, in order. */
void isosurf__dual_cell_slots_of(const dual_components *d, unsigned code, unsigned border,
                        dual_cell_slots *s);
/* The number of vertex slots of cell (i, j, k) with case `code`. */
int isosurf__dual_cell_vertex_count(const dual_ctx *c, size_t i, size_t j, size_t k, unsigned code);
/* Extra triangles (beyond two per crossed edge) from the crossings of cell
 * (i, j, k) that lie in two pieces: added to *here for the edges whose
 * triangles are layer k's, to *above for layer k+1's. */
void isosurf__dual_count_split_edges(const dual_ctx *c, size_t i, size_t j, size_t k, unsigned code,
                            size_t *here, size_t *above);

/* Sets up c->mc from the view (isosurf__grid_setup) and runs the driver with
 * c->place; an empty mesh when every sample is on one side (dual_grid.c). */
isosurf_status isosurf__dual_grid_run(dual_ctx *c, const isosurf_volume *v, double level,
                             const extract_call *call, isosurf_mesh *out, isosurf_error *err);

/* What surface nets' relaxation allocates after the driver for a mesh of
 * that size, 0 without relaxation (surface_nets.c; the driver's after_bytes,
 * slab.h). */
size_t isosurf__sn_relax_bytes(const void *ctx, const isosurf_extract_options *o, size_t vertices,
                      size_t triangles);

#endif /* ISOSURF_DUAL_GRID_H */

/*
 * mc_edges.h - marching cubes' edge ids and vertices of pass 2 (mc_edges.c).
 */
#ifndef ISOSURF_MC_EDGES_H
#define ISOSURF_MC_EDGES_H

#include "mc.h"

/* Crossed edges along one axis waiting for their vertices, handed to the
 * kernel a batch at a time (a batch spans rows, so the kernel's vector
 * loops run long). The list numbers its edges: they take consecutive ids
 * from `next`, so a batch's vertices are one run of slots. */
typedef struct edge_list {
    uint32_t i[MC_EDGE_BATCH], j[MC_EDGE_BATCH];
    size_t n;
    size_t next;  /* id of the next edge pushed */
    size_t limit; /* pass 1's end of the run's ids: no vertex is written at or past it */
} edge_list;

/* Numbers the crossed x edges of plane k (inside mask m as bit rows, row
 * kinds `kind`) from `first` and then its y edges, each in raster order,
 * and writes their vertices if `write`. The id of sample (i, j)'s edges
 * goes to xid / yid[MC_ID_STRIDE * (j * nx + i)]; pending[0] and [1] are
 * the x and y edges' lists. Returns 0 where the plane has other crossings
 * than pass 1 counted (plane_x, plane_xy: the input changed; no vertex is
 * then written past those counts), else 1. */
int isosurf__mc_plane_edge_ids(const mc_ctx *c, const uint64_t *m, const uint8_t *kind,
                       edge_list pending[2], size_t k, uint32_t *xid, uint32_t *yid,
                       size_t first, int write, isosurf_mesh *mesh);

/* The z edges of layer k (samples that differ between planes k and k + 1,
 * masks m0, m1 with row kinds k0, k1) from `first` on in raster order:
 * their vertices, and their ids into zid[MC_ID_STRIDE * (j * nx + i)].
 * Returns 0 where they are not the layer_z that pass 1 counted, else 1. */
int isosurf__mc_layer_edge_ids(const mc_ctx *c, const uint64_t *m0, const uint64_t *m1,
                       const uint8_t *k0, const uint8_t *k1, edge_list *out, size_t k,
                       uint32_t *zid, size_t first, isosurf_mesh *mesh);

#endif /* ISOSURF_MC_EDGES_H */

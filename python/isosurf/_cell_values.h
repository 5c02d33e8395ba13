/*
 * _cell_values.h - the algorithm behind isosurf.marching_cubes' per-vertex
 * `values` and its mask (skimage's semantics), kept apart from the thin
 * wrappers of _isosurf.c; compiled into the same extension.
 */
#ifndef ISOSURF_PY_CELL_VALUES_H
#define ISOSURF_PY_CELL_VALUES_H

#include "isosurf.h"

/*
 * For each triangle of `mesh` (positions in index units of `volume`), the
 * cell that holds it (the floor of its centroid) and that cell's range
 * max(0, max(c - level)) - min(0, min(c - level)) over its corners c;
 * values[v] becomes the largest range over the kept triangles that use v
 * (values[] must start zeroed). With `mask` (a u8 volume shaped like
 * `volume`), keep[t] says whether the mask is set at the cell's far corner
 * (i+1, j+1, k+1) and only kept triangles count; without it, keep is unused
 * and may be NULL. `threads` as isosurf_thread_count resolves it. The result
 * is the same for every thread count. Every triangle index must be below the
 * mesh's vertex count (the caller checks it: isosurf__check_indices). Runs
 * without the GIL.
 */
void cell_values_compute(const isosurf_volume *volume, const isosurf_volume *mask,
                        const isosurf_mesh *mesh, double level, float *values,
                        unsigned char *keep, int threads);

#endif /* ISOSURF_PY_CELL_VALUES_H */

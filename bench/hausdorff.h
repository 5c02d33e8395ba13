/*
 * hausdorff.h - sampled one-sided and symmetric Hausdorff distance between
 * two triangle meshes, for bench_decimate.c: points sampled uniformly by
 * area on one mesh (plus all its vertices) and, for each, the exact
 * distance to the nearest triangle of the other, found through a uniform
 * grid of that mesh's triangles searched in growing shells.
 */
#ifndef ISOSURF_BENCH_HAUSDORFF_H
#define ISOSURF_BENCH_HAUSDORFF_H

#include "isosurf.h"

typedef struct distance_stats {
    double max, mean;
} distance_stats;

/* Distances from `samples` points on `from` (and its vertices) to `to`. */
distance_stats sampled_distance(const isosurf_mesh *from, const isosurf_mesh *to, size_t samples,
                                unsigned long long seed);

#endif

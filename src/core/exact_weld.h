/*
 * exact_weld.h - finding points at exactly the same position, the one
 * primitive behind the STL readers' soup welding (src/io/mesh/stl.c) and
 * isosurf_mesh_weld's tolerance 0 (src/mesh/weld.c).
 */
#ifndef ISOSURF_CORE_EXACT_WELD_H
#define ISOSURF_CORE_EXACT_WELD_H

#include "common.h"

/* A point with a NaN or infinite coordinate is never welded
 * (isosurf_mesh_weld's rule: |a - b| is then within no distance). Without
 * the flag, points whose bits are equal weld, non-finite ones included (STL). */
#define ISOSURF_WELD_NONFINITE_APART 1u

/*
 * For `count` points (3 floats each), first[i] receives the index of the
 * first point bitwise equal to point i (i itself for the first occurrence),
 * with -0.0 and +0.0 counted as equal; *unique_count the number of distinct
 * points. `points` is not changed; `allocator` is resolved. No messages:
 * TOO_LARGE when count >= 2^32-1; NO_MEMORY with *unique_count 0 when the
 * first table cannot be allocated, else the distinct points found before a
 * larger table could not be (callers word their own messages).
 */
isosurf_status isosurf__weld_exact(const float *points, size_t count, unsigned flags,
                                  const isosurf_allocator *allocator, uint32_t *first,
                                  size_t *unique_count);

#endif /* ISOSURF_CORE_EXACT_WELD_H */

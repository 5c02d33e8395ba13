/*
 * weld.h - welding of a triangle soup by exact position, for readers of
 * formats that store every triangle's corners separately (STL).
 */
#ifndef ISOSURF_CORE_EXACT_WELD_H
#define ISOSURF_CORE_EXACT_WELD_H

#include "common.h"

/*
 * Welds `count` points (3 floats each) whose coordinates are bitwise equal,
 * with -0.0 and +0.0 counted as equal. In place: the distinct points move to
 * the front of `points` in order of first appearance (each keeps the bits of
 * its first occurrence), remap[i] receives the new index of point i, and
 * *unique_count their number. `allocator` is resolved. Errors: TOO_LARGE
 * (count above 2^32-1), NO_MEMORY; `name` is used in messages.
 */
isosurf_status isosurf_weld_soup(const char *name, float *points, size_t count,
                                 const isosurf_allocator *allocator, uint32_t *remap,
                                 size_t *unique_count, isosurf_error *err);

#endif /* ISOSURF_CORE_EXACT_WELD_H */

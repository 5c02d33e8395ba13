/*
 * decimate_sort.h - the partial sort of decimate.c's passes (decimate_sort.c).
 */
#ifndef ISOSURF_DECIMATE_SORT_H
#define ISOSURF_DECIMATE_SORT_H

#include <stddef.h>
#include <stdint.h>

/* The counters isosurf__decimate_sort_cheapest needs. */
#define ISOSURF__DECIMATE_HISTOGRAM (3u << 11)

/* Sorts at least the `want` smallest of (*keys)[0, count) (cost bits << 32 |
 * corner) to the front of *keys and returns how many are sorted there;
 * *keys_tmp, of the same size, is scratch, and the two pointers may be
 * swapped. The keys come in corner order and every step is stable, so equal
 * costs stay in corner order. */
size_t isosurf__decimate_sort_cheapest(uint64_t **keys, uint64_t **keys_tmp, uint32_t *histogram,
                                       size_t count, size_t want);

#endif

/*
 * sort.h - the sorts of short lists that the mesh code runs per vertex (link
 * and neighbour lists of about 6 to 12 entries): insertion sort, with qsort
 * for the rare high-valence vertex; and the sorted copy of a triangle's three
 * indices. All ascending.
 */
#ifndef ISOSURF_SORT_H
#define ISOSURF_SORT_H

#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

static inline int isosurf_cmp_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return (x > y) - (x < y);
}

static inline int isosurf_cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

/* Lists longer than this go to qsort. */
#define ISOSURF_SORT_SMALL_MAX 32

/* Defines `name(type *x, size_t n)`, the ascending sort of x[0, n): one
 * body for every key type. */
#define ISOSURF_DEFINE_SORT_SMALL(name, type, cmp)                                                 \
    static inline void name(type *x, size_t n)                                                     \
    {                                                                                              \
        if (n > ISOSURF_SORT_SMALL_MAX) {                                                          \
            qsort(x, n, sizeof *x, cmp);                                                           \
            return;                                                                                \
        }                                                                                          \
        for (size_t i = 1; i < n; i++) {                                                           \
            type v = x[i];                                                                         \
            size_t j = i;                                                                          \
            for (; j > 0 && x[j - 1] > v; j--)                                                     \
                x[j] = x[j - 1];                                                                   \
            x[j] = v;                                                                              \
        }                                                                                          \
    }

ISOSURF_DEFINE_SORT_SMALL(isosurf_sort_small_u32, uint32_t, isosurf_cmp_u32)
ISOSURF_DEFINE_SORT_SMALL(isosurf_sort_small_u64, uint64_t, isosurf_cmp_u64)

/* s = the three indices of triangle t in ascending order (a sorting network). */
static inline void isosurf_sorted_triple(const uint32_t *t, uint32_t s[3])
{
    uint32_t a = t[0], b = t[1], c = t[2], x;
    if (a > b) { x = a; a = b; b = x; }
    if (b > c) { x = b; b = c; c = x; }
    if (a > b) { x = a; a = b; b = x; }
    s[0] = a;
    s[1] = b;
    s[2] = c;
}

#endif /* ISOSURF_SORT_H */

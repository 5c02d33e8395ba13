/*
 * union_find.h - disjoint sets over uint32_t ids (Tarjan 1975) with path
 * halving. Union links the larger root under the smaller, so every root is the
 * smallest id of its set: the result does not depend on the order of the
 * unions, which keeps the mesh checks and component filters deterministic.
 * parent[x] = x for every x starts each id in a set of its own.
 */
#ifndef ISOSURF_UNION_FIND_H
#define ISOSURF_UNION_FIND_H

#include <stdint.h>

static inline uint32_t isosurf_uf_find(uint32_t *parent, uint32_t x)
{
    while (parent[x] != x) {
        parent[x] = parent[parent[x]]; /* path halving */
        x = parent[x];
    }
    return x;
}

static inline void isosurf_uf_union(uint32_t *parent, uint32_t a, uint32_t b)
{
    a = isosurf_uf_find(parent, a);
    b = isosurf_uf_find(parent, b);
    if (a < b)
        parent[b] = a;
    else if (b < a)
        parent[a] = b;
}

#endif /* ISOSURF_UNION_FIND_H */

/*
 * dc_octree_tree.h - the adaptive dual-contouring octree shared by its two
 * halves: dc_octree_build.c builds and simplifies it, dc_octree.c contours
 * it (the design is described at the top of dc_octree.c).
 */
#ifndef ISOSURF_DC_OCTREE_TREE_H
#define ISOSURF_DC_OCTREE_TREE_H

#include "dc_octree.h"
#include "methods.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#define OT_MAX_LEVEL 21 /* Morton codes of 3 x 21 bits */

/* The cross-check of the contouring against the grid's crossed edges (the
 * header comment) costs about as much as the contouring: it runs in the
 * sanitizer build that `make test` runs the suite in, or on request. */
#if defined(__SANITIZE_ADDRESS__) || defined(ISOSURF_DC_OCTREE_CHECK)
#define OT_CROSS_CHECK 1
#else
#define OT_CROSS_CHECK 0
#endif
#define OT_NO_VERTEX UINT32_MAX

typedef struct ot_node {
    uint64_t key;      /* Morton code of `at` */
    size_t parent;     /* index in the next level, when that was built */
    size_t first;      /* its first child's index in the level below (level > 0) */
    uint32_t at[3];    /* coordinates at its level: first cell at[a] << level */
    uint32_t vid;      /* its vertex, when it is a leaf of the final tree */
    uint8_t code;      /* inside bits of its corners (corner q = x + 2y + 4z) */
    uint8_t collapsed; /* one vertex for the whole node (every level-0 node) */
    uint8_t rim;       /* holds an active cell on the grid's outer faces */
    uint8_t children;  /* its active children there, consecutive from `first` */
    qef q;             /* origin at the node's first corner, world units */
    double nsum[3];    /* sum of the Hermite normals */
    double rel[3];     /* the vertex relative to sample (0, 0, 0), world units */
} ot_node;

typedef struct octree {
    const dual_ctx *c;
    const dc_octree_params *p;
    const isosurf_allocator *alloc;
    size_t n[3];      /* samples per axis */
    uint64_t *inside; /* bit i + n0 (j + n1 k): sample (i, j, k) is inside */
    ot_node *node[OT_MAX_LEVEL + 1];
    size_t count[OT_MAX_LEVEL + 1];
    int levels;             /* levels built */
    uint32_t *cell_vid;     /* per level-0 node: its leaf's vertex (the cross-check) */
    const ot_node **vertex; /* per vertex: its leaf */
    size_t vertices;
    uint8_t manifold[256];    /* configuration test 1 and 2 */
    size_t work, peak, limit; /* bytes allocated now and at most; the limit (0: none) */
} octree;

static inline int ot_inside_at(const octree *t, size_t i, size_t j, size_t k)
{
    size_t b = i + t->n[0] * (j + t->n[1] * k);
    return (int)((t->inside[b >> 6] >> (b & 63)) & 1);
}

/* The 21 low bits of x spread to every third bit. */
static inline uint64_t ot_spread3(uint64_t x)
{
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffull;
    x = (x | x << 16) & 0x1f0000ff0000ffull;
    x = (x | x << 8) & 0x100f00f00f00f00full;
    x = (x | x << 4) & 0x10c30c30c30c30c3ull;
    x = (x | x << 2) & 0x1249249249249249ull;
    return x;
}

static inline uint64_t ot_morton(size_t i, size_t j, size_t k)
{
    return ot_spread3(i) | ot_spread3(j) << 1 | ot_spread3(k) << 2;
}

/* qsort order of nodes: by Morton code. */
int isosurf__ot_by_key(const void *a, const void *b);
/* `count` zeroed items of `size` bytes, counted against t->limit; NULL with
 * *st and err set (TOO_LARGE or NO_MEMORY). */
void *isosurf__ot_alloc(octree *t, size_t count, size_t size, isosurf_error *err, isosurf_status *st);
/* Tests 1 and 2 of the topology-safety test: one polygon, no ambiguous face. */
int isosurf__ot_code_is_manifold(unsigned code);
/* Level 0: the grid's active cells (unsorted) and the inside bits. */
isosurf_status isosurf__ot_build_cells(octree *t, isosurf_error *err);
/* The level-0 nodes' QEFs, in parallel (each cell alone). */
void isosurf__ot_cell_qefs(octree *t, int threads);
/* Level l + 1 from level l, collapsing the nodes that pass; counts them. */
isosurf_status isosurf__ot_build_level(octree *t, int l, size_t *collapsed, isosurf_error *err);
/* Numbers the leaves of the final tree (t->vertex, leaf->vid). */
void isosurf__ot_number_leaves(octree *t);
void isosurf__ot_free(octree *t);

#endif /* ISOSURF_DC_OCTREE_TREE_H */

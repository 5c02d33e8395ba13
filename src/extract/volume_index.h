/*
 * volume_index.h - the volume index's layout (volume_index.c builds it) and
 * the block test the mask kernels (mc_kernel.h) make with it.
 *
 * Block (w, by, bz) holds the samples x in [64w, 64w + 64), y in
 * [4by, 4by + 4), z in [4bz, 4bz + 4), clipped to the grid: mask word w of
 * row j in plane k lies in block (w, j / 4, k / 4).
 */
#ifndef ISOSURF_VOLUME_INDEX_H
#define ISOSURF_VOLUME_INDEX_H

#include "common.h"

#define VOLUME_INDEX_BX 64
#define VOLUME_INDEX_BY 4
#define VOLUME_INDEX_BZ 4

struct isosurf_volume_index {
    /* the view it was built from (checked by isosurf_extract) */
    const void *data;
    isosurf_dtype dtype;
    size_t dims[3];
    ptrdiff_t strides[3];
    size_t blocks[3]; /* per axis */
    /* Per block b, two keys for each side convention, so that a block's
     * class is two compares (volume_index_class): for "inside is v >= t",
     * up[2b] = the largest non-NaN sample and up[2b+1] = the smallest, or
     * -inf when the block holds a NaN (never inside); for "inside is
     * v <= t", down[] holds the same of -v, tested against -t. A block of
     * NaN only has keys -inf, -inf: outside. */
    double *up, *down;
    double min, max; /* over the volume, NaN left out */
    isosurf_allocator allocator;
};

/* What a block is for one threshold: every sample outside, every sample
 * inside, or some of each (its samples must be read). */
enum { BLOCK_OUTSIDE = 0, BLOCK_INSIDE = 1, BLOCK_MIXED = 2 };
/* A band (isosurf__volume_index_bands) at least half of whose blocks are mixed: its
 * rows are cheaper masked whole than block by block. */
enum { BAND_DENSE = 3 };

/* The keys of one extraction's side convention (inside is v >= thr, or
 * v <= thr with flip), and the threshold to test them against. */
static inline const double *volume_index_keys(const struct isosurf_volume_index *x, int flip,
                                              double thr, double *t)
{
    *t = flip ? -thr : thr;
    return flip ? x->down : x->up;
}

/* The class of block b for keys and t from volume_index_keys. */
static inline int volume_index_class(const double *keys, size_t b, double t)
{
    if (keys[2 * b] < t)
        return BLOCK_OUTSIDE;
    return keys[2 * b + 1] >= t ? BLOCK_INSIDE : BLOCK_MIXED;
}

/* First block of row j in plane k (the row's words follow it). */
static inline size_t volume_index_row(const struct isosurf_volume_index *x, size_t j, size_t k)
{
    return ((k / VOLUME_INDEX_BZ) * x->blocks[1] + j / VOLUME_INDEX_BY) * x->blocks[0];
}

/* The class of every band (the blocks w = 0 .. of one (by, bz): 4 rows of
 * a 4-plane slab) into band[bz * blocks[1] + by], and of every slab (all
 * blocks of one bz) into slab[bz], for keys and t from volume_index_keys:
 * BLOCK_OUTSIDE or BLOCK_INSIDE where every block is, else BLOCK_MIXED (a
 * band BAND_DENSE where at least half of its blocks are mixed).
 * One pass over the keys; a mask row or a layer in a band or slab on one
 * side is then set without a test per block. */
void isosurf__volume_index_bands(const struct isosurf_volume_index *x, const double *keys, double t,
                        uint8_t *band, uint8_t *slab);

/* The class of band (j / 4, k / 4), row j of plane k, from
 * isosurf__volume_index_bands's array. */
static inline int volume_index_band_of(const struct isosurf_volume_index *x, const uint8_t *band,
                                       size_t j, size_t k)
{
    return band[(k / VOLUME_INDEX_BZ) * x->blocks[1] + j / VOLUME_INDEX_BY];
}

/* 1 if `x` was built from a view with v's data, dims, strides and type. */
int isosurf__volume_index_matches(const struct isosurf_volume_index *x, const isosurf_volume *v);

#endif /* ISOSURF_VOLUME_INDEX_H */

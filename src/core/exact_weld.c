/*
 * exact_weld.c - exact-position welding (isosurf__weld_exact).
 *
 * An open-addressed hash table over a power of two holds, per slot, the index
 * of the first occurrence of a distinct point (UINT32_MAX = empty); linear
 * probing. Keys are the three coordinates' bit patterns with -0.0 folded into
 * +0.0 (so the two zeros weld, as in meshoptimizer's vertex remapper). The
 * table is kept at most half full, doubling as distinct points arrive, so
 * probes stay short and always end at a free slot.
 */
#include "exact_weld.h"

#include <math.h>
#include <string.h>

#define WELD_EMPTY UINT32_MAX

static uint32_t key_bits(float v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    return u == 0x80000000u ? 0u : u; /* -0.0 -> +0.0 */
}

static uint32_t hash_point(const float *p)
{
    /* Multiplicative mixing of the three words (murmur-style finaliser). */
    uint32_t h = key_bits(p[0]) * 0x9e3779b1u;
    h ^= key_bits(p[1]) * 0x85ebca77u;
    h ^= key_bits(p[2]) * 0xc2b2ae3du;
    h ^= h >> 15;
    h *= 0x2c1b3c6du;
    h ^= h >> 13;
    return h;
}

static bool same_point(const float *a, const float *b)
{
    return key_bits(a[0]) == key_bits(b[0]) && key_bits(a[1]) == key_bits(b[1]) &&
           key_bits(a[2]) == key_bits(b[2]);
}

static bool has_nonfinite(const float *p)
{
    return !isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2]);
}

/* A table of `slots` (a power of two) empty slots. */
static uint32_t *table_alloc(const isosurf_allocator *allocator, size_t slots)
{
    size_t bytes;
    if (!isosurf_mul_size(slots, sizeof(uint32_t), &bytes))
        return NULL;
    uint32_t *table = isosurf__alloc(allocator, bytes);
    if (table)
        memset(table, 0xff, bytes);
    return table;
}

/* Doubles the table and re-inserts its distinct points (no comparisons
 * needed: they are distinct). */
static uint32_t *table_grow(const isosurf_allocator *allocator, uint32_t *table, size_t *slots,
                            const float *points)
{
    size_t bigger = *slots * 2, mask = bigger - 1;
    uint32_t *t = table_alloc(allocator, bigger);
    if (t) {
        for (size_t old = 0; old < *slots; old++) {
            if (table[old] == WELD_EMPTY)
                continue;
            size_t s = hash_point(points + 3 * (size_t)table[old]) & mask;
            while (t[s] != WELD_EMPTY)
                s = (s + 1) & mask;
            t[s] = table[old];
        }
        *slots = bigger;
    }
    isosurf__free(allocator, table);
    return t;
}

isosurf_status isosurf__weld_exact(const float *points, size_t count, unsigned flags,
                                  const isosurf_allocator *allocator, uint32_t *first,
                                  size_t *unique_count)
{
    *unique_count = 0;
    if (count >= WELD_EMPTY)
        return ISOSURF_ERR_TOO_LARGE;
    bool nonfinite_apart = (flags & ISOSURF_WELD_NONFINITE_APART) != 0;
    /* A closed triangle soup has about count / 6 distinct points; start with
     * room for count / 6 at a load of 1/2 and double when half full, so the
     * table stays small (fewer page faults and cache misses) yet every probe
     * sequence ends at a free slot. */
    size_t slots = 16;
    while (slots < count / 3)
        slots *= 2;
    uint32_t *table = table_alloc(allocator, slots);
    if (!table)
        return ISOSURF_ERR_NO_MEMORY;

    size_t unique = 0;
    for (size_t i = 0; i < count; i++) {
        const float *p = points + 3 * i;
        if (nonfinite_apart && has_nonfinite(p)) { /* equal to nothing: not in the table */
            first[i] = (uint32_t)i;
            unique++;
            continue;
        }
        size_t mask = slots - 1, s = hash_point(p) & mask;
        while (table[s] != WELD_EMPTY && !same_point(points + 3 * (size_t)table[s], p))
            s = (s + 1) & mask;
        if (table[s] == WELD_EMPTY) {
            table[s] = (uint32_t)i;
            unique++;
        }
        first[i] = table[s];
        if (unique * 2 > slots) {
            table = table_grow(allocator, table, &slots, points);
            if (!table) {
                *unique_count = unique;
                return ISOSURF_ERR_NO_MEMORY;
            }
        }
    }
    isosurf__free(allocator, table);
    *unique_count = unique;
    return ISOSURF_OK;
}

/*
 * weld.c - merging coincident vertices (isosurf_mesh_weld).
 *
 * Tolerance 0 is exact welding (src/core/exact_weld.c: -0 folded into 0,
 * non-finite coordinates never weld): a vertex joins the first vertex at its
 * position. Otherwise vertices are bucketed in a uniform grid of cells
 * `tolerance` wide, held in an open-addressed hash table over a power of two.
 * A vertex within the tolerance (Chebyshev) of a kept vertex lies in one of
 * the 27 cells around its own; it joins the lowest-numbered such kept vertex,
 * else it is kept. Serial, one pass in index order, so the result is
 * deterministic.
 */
#include "adjacency.h"
#include "exact_weld.h"

#include <math.h>
#include <string.h>

typedef struct weld_slot {
    int64_t key[3];
    uint32_t head; /* first kept vertex in the cell, UINT32_MAX: empty slot */
} weld_slot;

typedef struct weld_table {
    weld_slot *slots;
    uint32_t *next; /* per vertex: the next kept vertex in the same cell */
    size_t mask;
} weld_table;

static uint64_t hash_key(const int64_t k[3])
{
    uint64_t h = (uint64_t)k[0] * 0x9E3779B97F4A7C15ull;
    h ^= (uint64_t)k[1] * 0xC2B2AE3D27D4EB4Full + (h >> 29);
    h ^= (uint64_t)k[2] * 0x165667B19E3779F9ull + (h >> 32);
    return h ^ (h >> 31);
}

static weld_slot *find_slot(const weld_table *t, const int64_t k[3])
{
    size_t i = (size_t)hash_key(k) & t->mask;
    for (;;) {
        weld_slot *s = &t->slots[i];
        if (s->head == UINT32_MAX ||
            (s->key[0] == k[0] && s->key[1] == k[1] && s->key[2] == k[2]))
            return s;
        i = (i + 1) & t->mask;
    }
}

/* Grid cell of a coordinate; coordinates too far out for the tolerance (or
 * not finite) are reported by returning 0. */
static int cell_of(float x, double tol, int64_t *out)
{
    double c = floor((double)x / tol);
    if (!(fabs(c) < 4e18))
        return 0;
    *out = (int64_t)c;
    return 1;
}

static int within(const float *p, const float *q, double tol)
{
    for (int a = 0; a < 3; a++)
        if (!(fabs((double)p[a] - (double)q[a]) <= tol))
            return 0;
    return 1;
}

/* The kept vertex `v` joins, or UINT32_MAX. */
static uint32_t find_partner(const weld_table *t, const float *pos, uint32_t v,
                             const int64_t cell[3], double tol)
{
    uint32_t best = UINT32_MAX;
    for (int dz = -1; dz <= 1; dz++)
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++) {
                int64_t k[3] = {cell[0] + dx, cell[1] + dy, cell[2] + dz};
                const weld_slot *s = find_slot(t, k);
                for (uint32_t u = s->head; u != UINT32_MAX; u = t->next[u])
                    if (u < best && within(pos + 3 * (size_t)u, pos + 3 * (size_t)v, tol))
                        best = u;
            }
    return best;
}

isosurf_status isosurf_mesh_weld(isosurf_mesh *mesh, double tolerance,
                                 const isosurf_allocator *allocator,
                                 isosurf_clean_report *report, isosurf_error *err)
{
    isosurf_status st = isosurf__mesh_validate(mesh, err);
    if (st != ISOSURF_OK)
        return st;
    ISOSURF_RETURN_IF(!(tolerance >= 0 && isfinite(tolerance)), err,
                      ISOSURF_ERR_INVALID_ARGUMENT,
                      "weld: tolerance %g is not a finite distance >= 0", tolerance);
    size_t n = mesh->vertex_count;
    const float *pos = mesh->positions;
    /* Check the grid keys before changing anything. */
    if (tolerance > 0)
        for (size_t v = 0; v < 3 * n; v++) {
            int64_t c;
            ISOSURF_RETURN_IF(!cell_of(pos[v], tolerance, &c), err, ISOSURF_ERR_INVALID_ARGUMENT,
                              "weld: vertex %zu coordinate %g is not finite or too large for "
                              "tolerance %g", v / 3, (double)pos[v], tolerance);
        }
    isosurf_allocator a = isosurf__mesh_scratch_allocator(mesh, allocator);
    weld_table t = {0};
    uint32_t *remap = isosurf__alloc(&a, (n ? n : 1) * sizeof *remap);
    size_t welded = 0;
    if (tolerance == 0) {
        size_t unique = 0;
        st = remap ? isosurf__weld_exact(pos, n, ISOSURF_WELD_NONFINITE_APART, &a, remap, &unique)
                   : ISOSURF_ERR_NO_MEMORY;
        if (st != ISOSURF_OK) {
            st = isosurf__fail(err, st,
                              "weld: cannot allocate a table for %zu vertices", n);
            goto done;
        }
        welded = n - unique;
    } else {
        size_t cap = 16;
        while (cap < 2 * n)
            cap *= 2;
        t.mask = cap - 1;
        t.slots = isosurf__alloc(&a, cap * sizeof *t.slots);
        t.next = isosurf__alloc(&a, (n ? n : 1) * sizeof *t.next);
        if (!t.slots || !t.next || !remap) {
            st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                              "weld: cannot allocate a table for %zu vertices", n);
            goto done;
        }
        for (size_t i = 0; i < cap; i++)
            t.slots[i].head = UINT32_MAX;
        for (size_t v = 0; v < n; v++) {
            int64_t cell[3];
            for (int k = 0; k < 3; k++)
                cell_of(pos[3 * v + (size_t)k], tolerance, &cell[k]);
            uint32_t u = find_partner(&t, pos, (uint32_t)v, cell, tolerance);
            if (u != UINT32_MAX) {
                remap[v] = u;
                welded++;
                continue;
            }
            remap[v] = (uint32_t)v;
            weld_slot *s = find_slot(&t, cell);
            if (s->head == UINT32_MAX)
                memcpy(s->key, cell, sizeof cell);
            t.next[v] = s->head;
            s->head = (uint32_t)v;
        }
    }
    for (size_t h = 0; h < 3 * mesh->triangle_count; h++)
        mesh->indices[h] = remap[mesh->indices[h]];
    /* Every merged vertex is now unused; the rest of `unused` were unused
     * before. */
    size_t unused = isosurf__mesh_drop_unreferenced(mesh, remap);
    if (report) {
        report->welded_vertices += welded;
        report->unreferenced_vertices += unused - welded;
    }
done:
    isosurf__free(&a, t.slots);
    isosurf__free(&a, t.next);
    isosurf__free(&a, remap);
    return st;
}

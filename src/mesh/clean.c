/*
 * clean.c - removal of degenerate and duplicate triangles
 * (isosurf_mesh_remove_degenerate). Duplicates are found with an
 * open-addressed hash table over a power of two, keyed by the sorted vertex
 * triple; triangles are visited in order, so the first copy is kept.
 */
#include "adjacency.h"
#include "sort.h"

#include <string.h>

static int zero_area(const float *pos, const uint32_t *t)
{
    const float *p0 = pos + 3 * (size_t)t[0], *p1 = pos + 3 * (size_t)t[1],
                *p2 = pos + 3 * (size_t)t[2];
    double e1[3] = {(double)p1[0] - p0[0], (double)p1[1] - p0[1], (double)p1[2] - p0[2]};
    double e2[3] = {(double)p2[0] - p0[0], (double)p2[1] - p0[1], (double)p2[2] - p0[2]};
    double c0 = e1[1] * e2[2] - e1[2] * e2[1];
    double c1 = e1[2] * e2[0] - e1[0] * e2[2];
    double c2 = e1[0] * e2[1] - e1[1] * e2[0];
    return c0 == 0 && c1 == 0 && c2 == 0;
}

static uint64_t hash_triple(const uint32_t s[3])
{
    uint64_t h = (uint64_t)s[0] * 0x9E3779B97F4A7C15ull;
    h ^= ((uint64_t)s[1] << 32 | s[2]) * 0xC2B2AE3D27D4EB4Full;
    return h ^ (h >> 29);
}

isosurf_status isosurf_mesh_remove_degenerate(isosurf_mesh *mesh,
                                              const isosurf_allocator *allocator,
                                              isosurf_clean_report *report, isosurf_error *err)
{
    isosurf_status st = isosurf__mesh_validate(mesh, err);
    if (st != ISOSURF_OK)
        return st;
    size_t m = mesh->triangle_count;
    isosurf_allocator a = isosurf__mesh_scratch_allocator(mesh, allocator);
    size_t cap = 16;
    while (cap < 2 * m)
        cap *= 2;
    /* slot: 1 + index of the kept triangle (in the compacted array); 0 empty */
    uint32_t *slots = isosurf__calloc(&a, cap, sizeof *slots);
    ISOSURF_RETURN_IF(!slots, err, ISOSURF_ERR_NO_MEMORY,
                      "mesh: cannot allocate a table for %zu triangles", m);
    uint32_t *idx = mesh->indices;
    size_t kept = 0, degenerate = 0, duplicate = 0;
    for (size_t t = 0; t < m; t++) {
        uint32_t *tri = idx + 3 * t, s[3];
        if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0] ||
            zero_area(mesh->positions, tri)) {
            degenerate++;
            continue;
        }
        isosurf_sorted_triple(tri, s);
        size_t i = (size_t)hash_triple(s) & (cap - 1);
        int dup = 0;
        for (; slots[i]; i = (i + 1) & (cap - 1)) {
            uint32_t o[3];
            isosurf_sorted_triple(idx + 3 * (size_t)(slots[i] - 1), o);
            if (o[0] == s[0] && o[1] == s[1] && o[2] == s[2]) {
                dup = 1;
                break;
            }
        }
        if (dup) {
            duplicate++;
            continue;
        }
        memmove(idx + 3 * kept, tri, 3 * sizeof *tri);
        slots[i] = (uint32_t)kept + 1;
        kept++;
    }
    isosurf__free(&a, slots);
    mesh->triangle_count = kept;
    if (report) {
        report->degenerate_triangles += degenerate;
        report->duplicate_triangles += duplicate;
    }
    return ISOSURF_OK;
}

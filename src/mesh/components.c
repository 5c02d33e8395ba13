/*
 * components.c - keeping the largest components and dropping small ones
 * (isosurf_mesh_filter_components). Components are triangles joined through
 * shared vertices (as in isosurf_mesh_check), found with a union-find over
 * vertices whose roots are the smallest vertex of each set.
 */
#include "adjacency.h"
#include "union_find.h"

#include <stdlib.h>
#include <string.h>

typedef struct component {
    uint32_t root, first; /* root vertex, first triangle */
    size_t triangles;
} component;

/* Most triangles first; ties: the earlier first triangle. */
static int cmp_component(const void *pa, const void *pb)
{
    const component *a = pa, *b = pb;
    if (a->triangles != b->triangles)
        return a->triangles > b->triangles ? -1 : 1;
    return (a->first > b->first) - (a->first < b->first);
}

isosurf_status isosurf_mesh_filter_components(isosurf_mesh *mesh, size_t min_triangles,
                                              size_t keep_largest,
                                              const isosurf_allocator *allocator,
                                              isosurf_clean_report *report, isosurf_error *err)
{
    isosurf_status st = isosurf__mesh_validate(mesh, err);
    if (st != ISOSURF_OK)
        return st;
    size_t n = mesh->vertex_count, m = mesh->triangle_count;
    if (m == 0)
        return ISOSURF_OK;
    isosurf_allocator a = isosurf__mesh_scratch_allocator(mesh, allocator);
    uint32_t *parent = isosurf__alloc(&a, n * sizeof *parent);
    uint32_t *slot = isosurf__alloc(&a, n * sizeof *slot); /* root -> component */
    component *comps = isosurf__alloc(&a, m * sizeof *comps);
    if (!parent || !slot || !comps) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                          "mesh: cannot allocate components for %zu vertices, %zu triangles", n,
                          m);
        goto done;
    }
    uint32_t *idx = mesh->indices;
    for (size_t v = 0; v < n; v++)
        parent[v] = (uint32_t)v;
    for (size_t t = 0; t < m; t++) {
        isosurf_uf_union(parent, idx[3 * t], idx[3 * t + 1]);
        isosurf_uf_union(parent, idx[3 * t], idx[3 * t + 2]);
    }
    size_t count = 0;
    for (size_t v = 0; v < n; v++)
        slot[v] = UINT32_MAX;
    for (size_t t = 0; t < m; t++) {
        uint32_t r = isosurf_uf_find(parent, idx[3 * t]);
        if (slot[r] == UINT32_MAX) {
            slot[r] = (uint32_t)count;
            comps[count++] = (component){.root = r, .first = (uint32_t)t, .triangles = 0};
        }
        comps[slot[r]].triangles++;
    }
    qsort(comps, count, sizeof *comps, cmp_component);
    /* slot[root] becomes 1 for a kept component, 0 for a dropped one. */
    size_t removed = 0, removed_tris = 0;
    for (size_t c = 0; c < count; c++) {
        int keep = comps[c].triangles >= min_triangles && (keep_largest == 0 || c < keep_largest);
        slot[comps[c].root] = (uint32_t)keep;
        if (!keep) {
            removed++;
            removed_tris += comps[c].triangles;
        }
    }
    size_t kept = 0;
    for (size_t t = 0; t < m; t++)
        if (slot[isosurf_uf_find(parent, idx[3 * t])])
            memmove(idx + 3 * kept++, idx + 3 * t, 3 * sizeof *idx);
    mesh->triangle_count = kept;
    size_t unused = isosurf__mesh_drop_unreferenced(mesh, parent);
    if (report) {
        report->removed_components += removed;
        report->removed_triangles += removed_tris;
        report->unreferenced_vertices += unused;
    }
done:
    isosurf__free(&a, parent);
    isosurf__free(&a, slot);
    isosurf__free(&a, comps);
    return st;
}

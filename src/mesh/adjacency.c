/*
 * adjacency.c - input check and CSR adjacency for the mesh processing
 * functions: vertex -> triangles, vertex -> edge neighbours with the rim
 * (boundary or non-manifold) flag, removal of unreferenced vertices, and a
 * radix sort of 64-bit keys. Everything here is serial and deterministic.
 */
#include "adjacency.h"
#include "index_check.h"
#include "sort.h"

#include <stdlib.h>
#include <string.h>

isosurf_status isosurf__mesh_validate(const isosurf_mesh *mesh, isosurf_error *err)
{
    ISOSURF_REQUIRE(mesh != NULL, err);
    ISOSURF_REQUIRE(mesh->triangle_count == 0 || mesh->indices != NULL, err);
    ISOSURF_REQUIRE(mesh->vertex_count == 0 || mesh->positions != NULL, err);
    ISOSURF_RETURN_IF(mesh->vertex_count > UINT32_MAX, err, ISOSURF_ERR_TOO_LARGE,
                      "mesh: %zu vertices exceed 2^32-1", mesh->vertex_count);
    ISOSURF_RETURN_IF(mesh->triangle_count > MESH_MAX_TRIANGLES, err, ISOSURF_ERR_TOO_LARGE,
                      "mesh: %zu triangles exceed the limit of %zu", mesh->triangle_count,
                      MESH_MAX_TRIANGLES);
    return isosurf__check_indices(mesh, ISOSURF_ERR_FORMAT, "mesh", err);
}

isosurf_allocator isosurf__mesh_scratch_allocator(const isosurf_mesh *mesh,
                                         const isosurf_allocator *allocator)
{
    return isosurf__allocator_resolve(allocator ? allocator : &mesh->allocator);
}

static isosurf_status no_memory(isosurf_error *err, const char *what, const isosurf_mesh *m)
{
    return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                        "mesh: cannot allocate %s for %zu vertices, %zu triangles", what,
                        m->vertex_count, m->triangle_count);
}

void isosurf__mesh_vertex_triangles_fill(const isosurf_mesh *mesh, mesh_vertex_triangles *vt)
{
    size_t n = mesh->vertex_count, corners = 3 * mesh->triangle_count;
    const uint32_t *idx = mesh->indices;
    memset(vt->offsets, 0, (n + 1) * sizeof *vt->offsets);
    for (size_t h = 0; h < corners; h++)
        vt->offsets[idx[h] + 1]++;
    for (size_t v = 0; v < n; v++)
        vt->offsets[v + 1] += vt->offsets[v];
    /* Scatter with offsets[v] as the cursor, then shift back by one. */
    for (size_t h = 0; h < corners; h++)
        vt->tris[vt->offsets[idx[h]]++] = (uint32_t)(h / 3);
    memmove(vt->offsets + 1, vt->offsets, n * sizeof *vt->offsets);
    vt->offsets[0] = 0;
}

isosurf_status isosurf__mesh_vertex_triangles_build(const isosurf_mesh *mesh, const isosurf_allocator *a,
                                           mesh_vertex_triangles *out, isosurf_error *err)
{
    size_t n = mesh->vertex_count, corners = 3 * mesh->triangle_count;
    out->offsets = isosurf__alloc(a, (n + 1) * sizeof *out->offsets);
    out->tris = isosurf__alloc(a, (corners ? corners : 1) * sizeof *out->tris);
    if (!out->offsets || !out->tris) {
        isosurf__mesh_vertex_triangles_free(a, out);
        return no_memory(err, "vertex adjacency", mesh);
    }
    isosurf__mesh_vertex_triangles_fill(mesh, out);
    return ISOSURF_OK;
}

void isosurf__mesh_vertex_triangles_free(const isosurf_allocator *a, mesh_vertex_triangles *vt)
{
    isosurf__free(a, vt->offsets);
    isosurf__free(a, vt->tris);
    vt->offsets = vt->tris = NULL;
}

/*
 * Every triangle (a, b, c) lists b and c at a, and so on: 2 entries per
 * corner. After sorting each vertex's list, a neighbour w appears once per
 * triangle that has the edge {v, w}; a run of length 1 or >= 3 marks a rim
 * edge. The runs are then compacted to distinct neighbours in place.
 */
isosurf_status isosurf__mesh_neighbours_build(const isosurf_mesh *mesh, const isosurf_allocator *a,
                                     mesh_neighbours *out, isosurf_error *err)
{
    size_t n = mesh->vertex_count, m = mesh->triangle_count;
    const uint32_t *idx = mesh->indices;
    memset(out, 0, sizeof *out);
    out->offsets = isosurf__calloc(a, n + 1, sizeof *out->offsets);
    out->adj = isosurf__alloc(a, 6 * m * sizeof *out->adj);
    out->on_rim = isosurf__calloc(a, n ? n : 1, 1);
    if (!out->offsets || !out->adj || !out->on_rim) {
        isosurf__mesh_neighbours_free(a, out);
        return no_memory(err, "neighbour lists", mesh);
    }
    uint32_t *off = out->offsets, *adj = out->adj;
    for (size_t t = 0; t < m; t++)
        for (int c = 0; c < 3; c++) {
            uint32_t v = idx[3 * t + (size_t)c];
            uint32_t p = idx[3 * t + (size_t)(c + 1) % 3], q = idx[3 * t + (size_t)(c + 2) % 3];
            off[v + 1] += (p != v) + (q != v);
        }
    for (size_t v = 0; v < n; v++)
        off[v + 1] += off[v];
    for (size_t t = 0; t < m; t++)
        for (int c = 0; c < 3; c++) {
            uint32_t v = idx[3 * t + (size_t)c];
            uint32_t p = idx[3 * t + (size_t)(c + 1) % 3], q = idx[3 * t + (size_t)(c + 2) % 3];
            if (p != v)
                adj[off[v]++] = p;
            if (q != v)
                adj[off[v]++] = q;
        }
    memmove(off + 1, off, n * sizeof *off);
    off[0] = 0;
    /* Sort, flag rims and compact; `w` is the write cursor over all lists. */
    uint32_t w = 0;
    for (size_t v = 0; v < n; v++) {
        uint32_t begin = off[v], end = off[v + 1];
        isosurf_sort_small_u32(adj + begin, end - begin);
        off[v] = w;
        for (uint32_t g = begin; g < end;) {
            uint32_t e = g;
            while (e < end && adj[e] == adj[g])
                e++;
            if (e - g != 2) {
                out->on_rim[v] = 1;
                out->on_rim[adj[g]] = 1;
            }
            adj[w++] = adj[g];
            g = e;
        }
    }
    off[n] = w;
    return ISOSURF_OK;
}

void isosurf__mesh_neighbours_free(const isosurf_allocator *a, mesh_neighbours *nb)
{
    isosurf__free(a, nb->offsets);
    isosurf__free(a, nb->adj);
    isosurf__free(a, nb->on_rim);
    memset(nb, 0, sizeof *nb);
}

size_t isosurf__mesh_drop_unreferenced(isosurf_mesh *mesh, uint32_t *remap)
{
    size_t n = mesh->vertex_count, corners = 3 * mesh->triangle_count;
    for (size_t v = 0; v < n; v++)
        remap[v] = UINT32_MAX;
    for (size_t h = 0; h < corners; h++)
        remap[mesh->indices[h]] = 0;
    uint32_t kept = 0;
    for (size_t v = 0; v < n; v++) {
        if (remap[v] == UINT32_MAX)
            continue;
        remap[v] = kept;
        if (kept != v) {
            memcpy(mesh->positions + 3 * (size_t)kept, mesh->positions + 3 * v, 3 * sizeof(float));
            if (mesh->normals)
                memcpy(mesh->normals + 3 * (size_t)kept, mesh->normals + 3 * v, 3 * sizeof(float));
            for (size_t a = 0; a < mesh->attribute_count; a++) { /* they follow their vertex */
                size_t c = mesh->attributes[a].components;
                float *val = mesh->attributes[a].values;
                memmove(val + c * (size_t)kept, val + c * v, c * sizeof(float));
            }
        }
        kept++;
    }
    for (size_t h = 0; h < corners; h++)
        mesh->indices[h] = remap[mesh->indices[h]];
    mesh->vertex_count = kept;
    return n - kept;
}

isosurf_status isosurf__mesh_sort_u64(uint64_t *keys, size_t n, const isosurf_allocator *a,
                             isosurf_error *err)
{
    if (n < 2)
        return ISOSURF_OK;
    /* n keys of scratch, then the 65537 digit counters. */
    uint64_t *tmp = isosurf__alloc(a, (n + 65537) * sizeof *tmp);
    ISOSURF_RETURN_IF(!tmp, err, ISOSURF_ERR_NO_MEMORY, "mesh: cannot allocate %zu sort keys", n);
    uint64_t *src = keys, *dst = tmp, *count = tmp + n;
    for (int shift = 0; shift < 64; shift += 16) {
        memset(count, 0, 65537 * sizeof *count);
        for (size_t i = 0; i < n; i++)
            count[((src[i] >> shift) & 0xffff) + 1]++;
        if (count[1 + ((src[0] >> shift) & 0xffff)] == n)
            continue; /* every key has this digit: nothing to do */
        for (size_t d = 0; d < 65536; d++)
            count[d + 1] += count[d];
        for (size_t i = 0; i < n; i++)
            dst[count[(src[i] >> shift) & 0xffff]++] = src[i];
        uint64_t *s = src;
        src = dst;
        dst = s;
    }
    if (src != keys)
        memcpy(keys, src, n * sizeof *keys);
    isosurf__free(a, tmp);
    return ISOSURF_OK;
}

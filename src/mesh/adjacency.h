/*
 * adjacency.h - what the mesh processing files share: the input check and
 * adjacency built once as offset + data arrays (CSR).
 */
#ifndef ISOSURF_MESH_ADJACENCY_H
#define ISOSURF_MESH_ADJACENCY_H

#include "common.h"

/* Largest triangle count the processing code handles (corner ids in 32 bits). */
#define MESH_MAX_TRIANGLES ((size_t)0x7fffffff / 3)

/* Checks pointers, the size limits and that every index is in range. */
isosurf_status isosurf__mesh_validate(const isosurf_mesh *mesh, isosurf_error *err);

/* The scratch allocator of a call: `allocator` if given, else the mesh's. */
isosurf_allocator isosurf__mesh_scratch_allocator(const isosurf_mesh *mesh,
                                         const isosurf_allocator *allocator);

/* Vertex -> triangle incidence: the triangles of v are
 * tris[offsets[v] .. offsets[v+1]) in increasing order (a triangle with a
 * repeated index appears once per corner). */
typedef struct mesh_vertex_triangles {
    uint32_t *offsets; /* vertex_count + 1 */
    uint32_t *tris;    /* 3 * triangle_count */
} mesh_vertex_triangles;

isosurf_status isosurf__mesh_vertex_triangles_build(const isosurf_mesh *mesh, const isosurf_allocator *a,
                                           mesh_vertex_triangles *out, isosurf_error *err);
/* Fills arrays allocated for at least this mesh's counts. */
void isosurf__mesh_vertex_triangles_fill(const isosurf_mesh *mesh, mesh_vertex_triangles *vt);
void isosurf__mesh_vertex_triangles_free(const isosurf_allocator *a, mesh_vertex_triangles *vt);

/* Vertex -> distinct edge neighbours, sorted by index, and a flag per
 * vertex: 1 if it lies on an edge used by one triangle or by three or more
 * (a boundary or non-manifold edge). */
typedef struct mesh_neighbours {
    uint32_t *offsets; /* vertex_count + 1 */
    uint32_t *adj;     /* neighbours of v at adj[offsets[v] .. offsets[v+1]) */
    uint8_t *on_rim;   /* vertex_count */
} mesh_neighbours;

isosurf_status isosurf__mesh_neighbours_build(const isosurf_mesh *mesh, const isosurf_allocator *a,
                                     mesh_neighbours *out, isosurf_error *err);
void isosurf__mesh_neighbours_free(const isosurf_allocator *a, mesh_neighbours *nb);

/* Fills mesh->normals (allocated) with area-weighted normals from `vt`,
 * built for the mesh's current triangles. (normals.c) */
void isosurf__mesh_normals_from_adjacency(isosurf_mesh *mesh, const mesh_vertex_triangles *vt,
                                 int threads);

/* Removes the vertices no triangle uses, keeping the order of the others,
 * and renumbers the triangles; `scratch` holds vertex_count entries. Returns
 * the number removed. The buffers (positions, normals, the attributes' values)
 * are compacted in place (not reallocated), so attributes follow their vertex. */
size_t isosurf__mesh_drop_unreferenced(isosurf_mesh *mesh, uint32_t *scratch);

/* Sorts n uint64 keys ascending (LSD radix sort, scratch of n keys). */
isosurf_status isosurf__mesh_sort_u64(uint64_t *keys, size_t n, const isosurf_allocator *a,
                             isosurf_error *err);

#endif /* ISOSURF_MESH_ADJACENCY_H */

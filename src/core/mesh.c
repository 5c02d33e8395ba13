/* mesh.c - allocation and release of library-owned meshes. */
#include "common.h"

#include <string.h>

isosurf_status isosurf_mesh_alloc(isosurf_mesh *out, size_t vertex_count, size_t triangle_count,
                                  int with_normals, const isosurf_allocator *allocator,
                                  isosurf_error *err)
{
    return isosurf__mesh_alloc_spare(out, vertex_count, triangle_count, with_normals, allocator, 0,
                                     0, err);
}

/* isosurf__mesh_alloc_spare (common.h). */
isosurf_status isosurf__mesh_alloc_spare(isosurf_mesh *out, size_t vertex_count,
                                         size_t triangle_count, int with_normals,
                                         const isosurf_allocator *allocator, size_t spare_vertices,
                                         size_t spare_triangles, isosurf_error *err)
{
    ISOSURF_REQUIRE(out != NULL, err);
    memset(out, 0, sizeof *out);
    ISOSURF_RETURN_IF(vertex_count > UINT32_MAX, err, ISOSURF_ERR_TOO_LARGE,
                      "mesh: %zu vertices exceed the 2^32-1 that 32-bit indices address",
                      vertex_count);
    size_t vbytes, tbytes;
    ISOSURF_RETURN_IF(!isosurf_mul_size(isosurf_add_size_sat(vertex_count, spare_vertices),
                                        3 * sizeof(float), &vbytes) ||
                          !isosurf_mul_size(isosurf_add_size_sat(triangle_count, spare_triangles),
                                            3 * sizeof(uint32_t), &tbytes),
                      err, ISOSURF_ERR_TOO_LARGE, "mesh: %zu vertices, %zu triangles overflow",
                      vertex_count, triangle_count);
    out->allocator = isosurf__allocator_resolve(allocator);
    out->positions = isosurf__alloc(&out->allocator, vbytes);
    out->indices = isosurf__alloc(&out->allocator, tbytes);
    if (with_normals)
        out->normals = isosurf__alloc(&out->allocator, vbytes);
    if (!out->positions || !out->indices || (with_normals && !out->normals)) {
        isosurf_mesh_free(out);
        return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                            "mesh: cannot allocate %zu vertices and %zu triangles", vertex_count,
                            triangle_count);
    }
    out->vertex_count = vertex_count;
    out->triangle_count = triangle_count;
    return ISOSURF_OK;
}

void isosurf_mesh_free(isosurf_mesh *mesh)
{
    if (!mesh)
        return;
    isosurf_allocator a = isosurf__allocator_resolve(&mesh->allocator);
    isosurf__free(&a, mesh->positions);
    isosurf__free(&a, mesh->normals);
    isosurf__free(&a, mesh->indices);
    for (size_t i = 0; i < mesh->attribute_count; i++)
        isosurf__free(&a, mesh->attributes[i].values);
    isosurf__free(&a, mesh->attributes);
    memset(mesh, 0, sizeof *mesh);
}

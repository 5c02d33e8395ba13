/* label_surface.c - the surface of one label out of a mesh whose triangles
 * carry label pairs (isosurf_extract_labels, or a PLY read back). */
#include "common.h"
#include "index_check.h"

#include <string.h>

isosurf_status isosurf_label_surface(const isosurf_mesh *mesh, const int32_t *triangle_labels,
                                     int32_t label, const isosurf_allocator *allocator,
                                     isosurf_mesh *out, isosurf_error *err)
{
    ISOSURF_REQUIRE(mesh != NULL && out != NULL, err);
    ISOSURF_REQUIRE(triangle_labels != NULL || mesh->triangle_count == 0, err);
    memset(out, 0, sizeof *out);
    isosurf_allocator a = isosurf__allocator_resolve(allocator);
    isosurf_status valid = isosurf__check_indices(mesh, ISOSURF_ERR_FORMAT, "mesh", err);
    if (valid != ISOSURF_OK)
        return valid;
    size_t nt = 0;
    for (size_t t = 0; t < mesh->triangle_count; t++)
        nt += triangle_labels[2 * t] == label || triangle_labels[2 * t + 1] == label;
    uint32_t *remap = isosurf__alloc(&a, (mesh->vertex_count ? mesh->vertex_count : 1) *
                                            sizeof *remap);
    ISOSURF_RETURN_IF(!remap, err, ISOSURF_ERR_NO_MEMORY, "label surface: out of memory");
    for (size_t v = 0; v < mesh->vertex_count; v++)
        remap[v] = UINT32_MAX;
    for (size_t t = 0; t < mesh->triangle_count; t++)
        if (triangle_labels[2 * t] == label || triangle_labels[2 * t + 1] == label)
            for (int c = 0; c < 3; c++)
                remap[mesh->indices[3 * t + c]] = 0;
    size_t nv = 0;
    for (size_t v = 0; v < mesh->vertex_count; v++)
        if (remap[v] == 0)
            remap[v] = (uint32_t)nv++;
    isosurf_status st = isosurf_mesh_alloc(out, nv, nt, 0, &a, err);
    if (st != ISOSURF_OK) {
        isosurf__free(&a, remap);
        return st;
    }
    for (size_t v = 0; v < mesh->vertex_count; v++)
        if (remap[v] != UINT32_MAX)
            memcpy(out->positions + 3 * (size_t)remap[v], mesh->positions + 3 * v,
                   3 * sizeof(float));
    size_t o = 0;
    for (size_t t = 0; t < mesh->triangle_count; t++) {
        int front = triangle_labels[2 * t] == label, back = triangle_labels[2 * t + 1] == label;
        if (!front && !back)
            continue;
        const uint32_t *tri = mesh->indices + 3 * t;
        uint32_t *dst = out->indices + 3 * o++;
        dst[0] = remap[tri[0]];
        dst[1] = remap[front && !back ? tri[2] : tri[1]];
        dst[2] = remap[front && !back ? tri[1] : tri[2]];
    }
    isosurf__free(&a, remap);
    return ISOSURF_OK;
}

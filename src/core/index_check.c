/* index_check.c - see index_check.h. */
#include "index_check.h"

isosurf_status isosurf__check_indices(const isosurf_mesh *mesh, isosurf_status status,
                                     const char *what, isosurf_error *err)
{
    const uint32_t *idx = mesh->indices;
    size_t n = mesh->vertex_count, corners = 3 * mesh->triangle_count;
    for (size_t h = 0; h < corners; h++)
        ISOSURF_RETURN_IF(idx[h] >= n, err, status,
                          "%s: triangle %zu has index %u but there are %zu vertices", what, h / 3,
                          (unsigned)idx[h], n);
    return ISOSURF_OK;
}

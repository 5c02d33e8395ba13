/*
 * label_mesh_io.c - label meshes (isosurf_extract_labels) from files: PLY
 * with face properties label_front and label_back; the other formats give
 * the geometry only. They are written by the one mesh writer (mesh_write.c:
 * PLY and VTP store the labels).
 */
#include "mesh_formats.h"

#include <stdlib.h>

static int cmp_i32(const void *x, const void *y)
{
    int32_t a = *(const int32_t *)x, b = *(const int32_t *)y;
    return (a > b) - (a < b);
}

isosurf_status isosurf_read_label_mesh(const char *path, const isosurf_allocator *allocator,
                                       isosurf_label_mesh *out, isosurf_error *err)
{
    ISOSURF_REQUIRE(out != NULL, err);
    memset(out, 0, sizeof *out);
    isosurf_allocator alloc = isosurf__allocator_resolve(allocator);
    isosurf_status st = isosurf__read_mesh_file(path, ISOSURF_MESH_FORMAT_AUTO, allocator,
                                               &out->mesh, &out->triangle_labels, err);
    if (st != ISOSURF_OK || !out->triangle_labels)
        return st;
    /* every label of the file, ascending */
    size_t n = 2 * out->mesh.triangle_count, u = 0;
    int32_t *all = isosurf__alloc(&alloc, (n ? n : 1) * sizeof *all);
    if (!all) {
        isosurf_label_mesh_free(out);
        return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", path);
    }
    memcpy(all, out->triangle_labels, n * sizeof *all);
    qsort(all, n, sizeof *all, cmp_i32);
    for (size_t i = 0; i < n; i++)
        if (u == 0 || all[u - 1] != all[i])
            all[u++] = all[i];
    out->labels = all;
    out->label_count = u;
    return ISOSURF_OK;
}

/*
 * label_mesh_io.c - label meshes (isosurf_extract_labels) to and from files:
 * PLY with face properties label_front and label_back, VTP with cell data
 * arrays of the same names; the other formats get the geometry only.
 */
#include "mesh_formats.h"

#include <stdlib.h>

isosurf_status isosurf_write_label_mesh(const char *path, const isosurf_label_mesh *mesh,
                                        isosurf_mesh_format format, unsigned flags,
                                        isosurf_error *err)
{
    ISOSURF_REQUIRE(path != NULL && mesh != NULL, err);
    const isosurf_mesh *m = &mesh->mesh;
    ISOSURF_REQUIRE(mesh->triangle_labels != NULL || m->triangle_count == 0, err);
    isosurf_mesh_format fmt = format ? format : isosurf_mesh_format_from_path(path);
    if (fmt != ISOSURF_MESH_FORMAT_PLY && fmt != ISOSURF_MESH_FORMAT_VTP)
        return isosurf_write_mesh(path, m, format, flags, err); /* geometry only */
    ISOSURF_RETURN_IF(flags & ISOSURF_WRITE_GZIP, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: gzip output is not supported for meshes", path);
    ISOSURF_REQUIRE(m->positions != NULL || m->vertex_count == 0, err);
    ISOSURF_REQUIRE(m->indices != NULL || m->triangle_count == 0, err);
    ISOSURF_RETURN_IF(m->vertex_count > UINT32_MAX, err, ISOSURF_ERR_TOO_LARGE,
                      "%s: %zu vertices exceed the 2^32-1 that 32-bit indices address", path,
                      m->vertex_count);
    for (size_t i = 0; i < 3 * m->triangle_count; i++)
        ISOSURF_RETURN_IF(m->indices[i] >= m->vertex_count, err, ISOSURF_ERR_FORMAT,
                          "%s: triangle %zu has index %u but there are %zu vertices", path, i / 3,
                          (unsigned)m->indices[i], m->vertex_count);

    isosurf_allocator alloc = isosurf_allocator_resolve(&m->allocator);
    unsigned char *buf = isosurf_alloc(&alloc, ISOSURF_OUT_CHUNK);
    ISOSURF_RETURN_IF(!buf, err, ISOSURF_ERR_NO_MEMORY, "%s: cannot allocate %zu bytes", path,
                      ISOSURF_OUT_CHUNK);
    isosurf_atomic_file file;
    isosurf_status st = isosurf_atomic_open(&file, path, flags, err);
    if (st == ISOSURF_OK) {
        isosurf_out o = {&file, buf, 0, err};
        st = fmt == ISOSURF_MESH_FORMAT_PLY
                 ? isosurf_ply_write_labeled(&o, path, m, (flags & ISOSURF_WRITE_ASCII) != 0,
                                             mesh->triangle_labels)
                 : isosurf_vtp_write_labeled(&o, path, m, mesh->triangle_labels);
        if (st == ISOSURF_OK)
            st = isosurf_out_flush(&o);
        if (st == ISOSURF_OK)
            st = isosurf_atomic_commit(&file, err);
        else
            isosurf_atomic_abort(&file);
    }
    isosurf_free(&alloc, buf);
    return st;
}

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
    ISOSURF_REQUIRE(path != NULL, err);
    isosurf_allocator alloc = isosurf_allocator_resolve(allocator);
    void *data;
    size_t size;
    isosurf_status st = isosurf_read_file(path, SIZE_MAX, &alloc, &data, &size, err);
    if (st != ISOSURF_OK)
        return st;
    int ply = isosurf_mesh_format_from_path(path) == ISOSURF_MESH_FORMAT_PLY ||
              (isosurf_mesh_format_from_path(path) == ISOSURF_MESH_FORMAT_AUTO && size >= 4 &&
               memcmp(data, "ply", 3) == 0);
    if (ply)
        st = isosurf_ply_read_labeled(path, data, size, &alloc, &out->mesh,
                                      &out->triangle_labels, err);
    else
        st = isosurf_read_mesh_memory(path, data, size, ISOSURF_MESH_FORMAT_AUTO, &alloc,
                                      &out->mesh, err);
    isosurf_free(&alloc, data);
    if (st != ISOSURF_OK || !out->triangle_labels)
        return st;
    /* every label of the file, ascending */
    size_t n = 2 * out->mesh.triangle_count, u = 0;
    int32_t *all = isosurf_alloc(&alloc, (n ? n : 1) * sizeof *all);
    if (!all) {
        isosurf_label_mesh_free(out);
        return isosurf_fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", path);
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

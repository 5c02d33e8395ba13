/*
 * mesh_write.c - isosurf_write_mesh and isosurf_write_label_mesh: one front
 * end for both. It picks the format (argument or file extension), validates
 * the mesh before any file exists, and runs that format's writer over a
 * buffered stream (out_buffer.h) into an atomic file (temporary name,
 * renamed only when every byte was written).
 *
 * The formats come from the table of mesh_format_table.c: per format its
 * name, extension, sniffer, reader and writer, and whether the writer
 * stores per-triangle labels or needs 32-bit triangle counts. An unknown
 * format is an error, never a default. A new format is one row there (and
 * its own file); nothing here changes.
 */
#include "index_check.h"
#include "mesh_formats.h"

#include <string.h>

/* The table row of `format`, or of the path's extension when AUTO. */
static isosurf_status resolve_format(const char *path, isosurf_mesh_format format,
                                     const isosurf_mesh_format_entry **out, isosurf_error *err)
{
    if (format == ISOSURF_MESH_FORMAT_AUTO) {
        format = isosurf_mesh_format_from_path(path);
        ISOSURF_RETURN_IF(format == ISOSURF_MESH_FORMAT_AUTO, err, ISOSURF_ERR_UNSUPPORTED,
                          "%s: unknown mesh file extension (supported: %s)", path,
                          ISOSURF_MESH_WRITE_EXTENSIONS);
    }
    *out = isosurf__mesh_format_find(format);
    ISOSURF_RETURN_IF(*out == NULL, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "%s: unknown mesh format %d", path, (int)format);
    return ISOSURF_OK;
}

/* 1 when an attribute's name can be a PLY property, an XML attribute value
 * and a JSON key as it is: 1 to 63 letters, digits, '_', '-' or '.'. */
static int attribute_name_ok(const char *name)
{
    size_t n = 0;
    for (; n < 64 && name[n]; n++) {
        char ch = name[n];
        int ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
                 ch == '_' || ch == '-' || ch == '.';
        if (!ok)
            return 0;
    }
    return n > 0 && n < 64;
}

/* Everything a writer relies on, checked before a file is created. */
static isosurf_status validate_mesh(const char *path, const isosurf_mesh *mesh, isosurf_error *err)
{
    ISOSURF_REQUIRE(mesh->positions != NULL || mesh->vertex_count == 0, err);
    ISOSURF_REQUIRE(mesh->indices != NULL || mesh->triangle_count == 0, err);
    ISOSURF_RETURN_IF(mesh->vertex_count > UINT32_MAX, err, ISOSURF_ERR_TOO_LARGE,
                      "%s: %zu vertices exceed the 2^32-1 that 32-bit indices address", path,
                      mesh->vertex_count);
    size_t n;
    ISOSURF_RETURN_IF(!isosurf_mul_size(mesh->triangle_count, 3, &n), err, ISOSURF_ERR_TOO_LARGE,
                      "%s: %zu triangles overflow", path, mesh->triangle_count);
    for (size_t i = 0; i < mesh->attribute_count; i++) {
        const isosurf_vertex_attribute *a = &mesh->attributes[i];
        ISOSURF_REQUIRE(mesh->attributes != NULL, err);
        ISOSURF_REQUIRE(a->values != NULL || mesh->vertex_count == 0, err);
        ISOSURF_RETURN_IF(a->components < 1 || a->components > 4, err, ISOSURF_ERR_INVALID_ARGUMENT,
                          "%s: attribute '%.63s' has %u components (1 to 4 are written)", path,
                          a->name, a->components);
        ISOSURF_RETURN_IF(!attribute_name_ok(a->name), err, ISOSURF_ERR_INVALID_ARGUMENT,
                          "%s: attribute name '%.63s': only letters, digits, '_', '-' and '.' "
                          "are written (1 to 63 of them)",
                          path, a->name);
    }
    return isosurf__check_indices(mesh, ISOSURF_ERR_FORMAT, path, err);
}

/* The front end of both writers: `labels` (2 per triangle) go to the
 * formats that store them, the others write the geometry only. */
static isosurf_status write_mesh_file(const char *path, const isosurf_mesh *mesh,
                                      const int32_t *labels, isosurf_mesh_format format,
                                      unsigned flags, isosurf_error *err)
{
    const isosurf_mesh_format_entry *fmt = NULL;
    isosurf_status st = resolve_format(path, format, &fmt, err);
    if (st != ISOSURF_OK)
        return st;
    ISOSURF_RETURN_IF(flags & ISOSURF_WRITE_GZIP, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: gzip output is not supported for meshes", path);
    ISOSURF_RETURN_IF(fmt->u32_triangles && mesh->triangle_count > UINT32_MAX, err,
                      ISOSURF_ERR_TOO_LARGE,
                      "%s: %zu triangles exceed the 2^32-1 that binary and ASCII STL hold", path,
                      mesh->triangle_count);
    st = validate_mesh(path, mesh, err);
    if (st != ISOSURF_OK)
        return st;

    isosurf_allocator alloc = isosurf__allocator_resolve(&mesh->allocator);
    unsigned char *buf = isosurf__alloc(&alloc, ISOSURF_OUT_CHUNK);
    ISOSURF_RETURN_IF(!buf, err, ISOSURF_ERR_NO_MEMORY, "%s: cannot allocate %zu bytes", path,
                      ISOSURF_OUT_CHUNK);
    isosurf_atomic_file file;
    st = isosurf__atomic_open(&file, path, flags, err);
    if (st == ISOSURF_OK) {
        isosurf_out o = {&file, buf, 0, err};
        st = fmt->write(&o, path, mesh, (flags & ISOSURF_WRITE_ASCII) != 0,
                        fmt->stores_labels ? labels : NULL);
        if (st == ISOSURF_OK)
            st = isosurf__out_flush(&o);
        if (st == ISOSURF_OK)
            st = isosurf__atomic_commit(&file, err);
        else
            isosurf__atomic_abort(&file);
    }
    isosurf__free(&alloc, buf);
    return st;
}

isosurf_status isosurf_write_mesh(const char *path, const isosurf_mesh *mesh,
                                  isosurf_mesh_format format, unsigned flags, isosurf_error *err)
{
    ISOSURF_REQUIRE(path != NULL, err);
    ISOSURF_REQUIRE(mesh != NULL, err);
    return write_mesh_file(path, mesh, NULL, format, flags, err);
}

isosurf_status isosurf_write_label_mesh(const char *path, const isosurf_label_mesh *mesh,
                                        isosurf_mesh_format format, unsigned flags,
                                        isosurf_error *err)
{
    ISOSURF_REQUIRE(path != NULL && mesh != NULL, err);
    ISOSURF_REQUIRE(mesh->triangle_labels != NULL || mesh->mesh.triangle_count == 0, err);
    return write_mesh_file(path, &mesh->mesh, mesh->triangle_labels, format, flags, err);
}

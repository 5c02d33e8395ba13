/*
 * mesh_read.c - isosurf_read_mesh: reads the whole file, picks the format
 * (argument, extension, then magic bytes) and runs that reader on the bytes
 * in memory.
 *
 * The formats come from the table of mesh_format_table.c: per format its
 * name, extension, sniffer (tried in table order on files whose extension
 * says nothing), reader (NULL for formats that are written only) and
 * writer. An unknown format is an error. A new format is one row there
 * (and its own file); nothing here changes.
 */
#include "mesh_formats.h"

#include <string.h>

/* ---- dispatch ------------------------------------------------------------------- */

static isosurf_status choose_format(const char *name, const unsigned char *data, size_t size,
                                    isosurf_mesh_format format,
                                    const isosurf_mesh_format_entry **out, isosurf_error *err)
{
    *out = NULL;
    if (format != ISOSURF_MESH_FORMAT_AUTO) {
        const isosurf_mesh_format_entry *e = isosurf__mesh_format_find(format);
        ISOSURF_RETURN_IF(e == NULL || e->read == NULL, err, ISOSURF_ERR_INVALID_ARGUMENT,
                          "%s: unknown mesh format %d", name, (int)format);
        *out = e;
        return ISOSURF_OK;
    }
    const isosurf_mesh_format_entry *e =
        isosurf__mesh_format_find(isosurf_mesh_format_from_path(name));
    ISOSURF_RETURN_IF(e != NULL && e->read == NULL, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: .%s files are written, not read (readable: %s)", name, e->name,
                      ISOSURF_MESH_EXTENSIONS);
    for (size_t i = 0; !e && i < isosurf__mesh_format_count; i++)
        if (isosurf__mesh_formats[i].sniff && isosurf__mesh_formats[i].read &&
            isosurf__mesh_formats[i].sniff(data, size))
            e = &isosurf__mesh_formats[i];
    ISOSURF_RETURN_IF(e == NULL, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: unknown mesh file extension and contents (supported: %s)", name,
                      ISOSURF_MESH_EXTENSIONS);
    *out = e;
    return ISOSURF_OK;
}

isosurf_status isosurf__read_mesh_memory(const char *name, const void *data, size_t size,
                                        isosurf_mesh_format format,
                                        const isosurf_allocator *allocator, isosurf_mesh *out,
                                        isosurf_error *err)
{
    ISOSURF_REQUIRE(out != NULL, err);
    memset(out, 0, sizeof *out);
    ISOSURF_REQUIRE(name != NULL, err);
    ISOSURF_REQUIRE(data != NULL || size == 0, err);
    static const unsigned char empty[1] = {0};
    const unsigned char *bytes = data ? data : empty;
    isosurf_allocator alloc = isosurf__allocator_resolve(allocator);
    const isosurf_mesh_format_entry *fmt = NULL;
    isosurf_status st = choose_format(name, bytes, size, format, &fmt, err);
    if (st != ISOSURF_OK)
        return st;
    st = fmt->read(name, bytes, size, &alloc, out, err);
    if (st != ISOSURF_OK)
        isosurf_mesh_free(out);
    return st;
}

/* A PLY file for the label reader: by extension, or by "ply" at the start
 * when the extension says nothing. */
static bool label_ply(const char *path, const void *data, size_t size)
{
    isosurf_mesh_format by_name = isosurf_mesh_format_from_path(path);
    return by_name == ISOSURF_MESH_FORMAT_PLY ||
           (by_name == ISOSURF_MESH_FORMAT_AUTO && size >= 4 && memcmp(data, "ply", 3) == 0);
}

isosurf_status isosurf__read_mesh_file(const char *path, isosurf_mesh_format format,
                                      const isosurf_allocator *allocator, isosurf_mesh *out,
                                      int32_t **labels, isosurf_error *err)
{
    ISOSURF_REQUIRE(out != NULL, err);
    memset(out, 0, sizeof *out);
    ISOSURF_REQUIRE(path != NULL, err);
    isosurf_allocator alloc = isosurf__allocator_resolve(allocator);
    void *data;
    size_t size;
    isosurf_status st = isosurf__read_file(path, SIZE_MAX, &alloc, &data, &size, err);
    if (st != ISOSURF_OK)
        return st;
    if (labels && label_ply(path, data, size))
        st = isosurf__ply_read_labeled(path, data, size, &alloc, out, labels, err);
    else
        st = isosurf__read_mesh_memory(path, data, size, format, &alloc, out, err);
    isosurf__free(&alloc, data);
    return st;
}

isosurf_status isosurf_read_mesh(const char *path, isosurf_mesh_format format,
                                 const isosurf_allocator *allocator, isosurf_mesh *out,
                                 isosurf_error *err)
{
    return isosurf__read_mesh_file(path, format, allocator, out, NULL, err);
}

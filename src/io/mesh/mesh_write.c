/*
 * mesh_write.c - isosurf_write_mesh: picks the format (argument or file
 * extension), validates the mesh before any file exists, and runs the
 * STL, OBJ or PLY writer over a buffered stream into an atomic file
 * (temporary name, renamed only when every byte was written).
 */
#include "mesh_formats.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

/* ---- buffered output ----------------------------------------------------- */

isosurf_status isosurf_out_flush(isosurf_out *o)
{
    isosurf_status st = isosurf_atomic_write(o->file, o->buf, o->len, o->err);
    o->len = 0;
    return st;
}

unsigned char *isosurf_out_reserve(isosurf_out *o, size_t n)
{
    ISOSURF_ASSERT(n <= ISOSURF_OUT_CHUNK);
    if (ISOSURF_OUT_CHUNK - o->len < n && isosurf_out_flush(o) != ISOSURF_OK)
        return NULL;
    unsigned char *p = o->buf + o->len;
    o->len += n;
    return p;
}

isosurf_status isosurf_out_write(isosurf_out *o, const void *data, size_t n)
{
    const unsigned char *src = data;
    if (n >= ISOSURF_OUT_CHUNK) { /* a big block goes to the file as it is, not chunk by chunk */
        isosurf_status st = isosurf_out_flush(o);
        return st != ISOSURF_OK ? st : isosurf_atomic_write(o->file, src, n, o->err);
    }
    while (n > 0) {
        if (o->len == ISOSURF_OUT_CHUNK) {
            isosurf_status st = isosurf_out_flush(o);
            if (st != ISOSURF_OK)
                return st;
        }
        size_t room = ISOSURF_OUT_CHUNK - o->len;
        size_t k = n < room ? n : room;
        memcpy(o->buf + o->len, src, k);
        o->len += k;
        src += k;
        n -= k;
    }
    return ISOSURF_OK;
}

isosurf_status isosurf_out_printf(isosurf_out *o, const char *fmt, ...)
{
    for (int attempt = 0; attempt < 2; attempt++) {
        size_t room = ISOSURF_OUT_CHUNK - o->len;
        va_list ap;
        va_start(ap, fmt);
        int n = vsnprintf((char *)o->buf + o->len, room, fmt, ap);
        va_end(ap);
        if (n < 0)
            return isosurf_fail(o->err, ISOSURF_ERR_IO, "%s: cannot format output",
                                o->file->final_path);
        if ((size_t)n < room) {
            o->len += (size_t)n;
            return ISOSURF_OK;
        }
        isosurf_status st = isosurf_out_flush(o);
        if (st != ISOSURF_OK)
            return st;
    }
    return isosurf_fail(o->err, ISOSURF_ERR_IO, "%s: output line longer than %zu bytes",
                        o->file->final_path, ISOSURF_OUT_CHUNK);
}

isosurf_status isosurf_out_le32(isosurf_out *o, const void *values, size_t n)
{
    if (isosurf_host_little_endian())
        return isosurf_out_write(o, values, 4 * n);
    const unsigned char *src = values;
    const size_t batch = ISOSURF_OUT_CHUNK / 4;
    for (size_t i = 0; i < n; i += batch) {
        size_t k = n - i < batch ? n - i : batch;
        unsigned char *p = isosurf_out_reserve(o, 4 * k);
        if (!p)
            return ISOSURF_ERR_IO;
        for (size_t q = 0; q < k; q++) {
            uint32_t v;
            memcpy(&v, src + 4 * (i + q), 4);
            isosurf_put_u32le(p + 4 * q, v);
        }
    }
    return ISOSURF_OK;
}

/* ---- format choice --------------------------------------------------------- */

const char *isosurf_mesh_format_name(isosurf_mesh_format format)
{
    switch (format) {
    case ISOSURF_MESH_FORMAT_STL: return "stl";
    case ISOSURF_MESH_FORMAT_OBJ: return "obj";
    case ISOSURF_MESH_FORMAT_PLY: return "ply";
    case ISOSURF_MESH_FORMAT_GLB: return "glb";
    case ISOSURF_MESH_FORMAT_VTP: return "vtp";
    case ISOSURF_MESH_FORMAT_GIFTI: return "gii";
    default: return NULL;
    }
}

isosurf_mesh_format isosurf_mesh_format_from_path(const char *path)
{
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    const char *dot = strrchr(base, '.');
    if (!dot)
        return ISOSURF_MESH_FORMAT_AUTO;
    if (strcasecmp(dot, ".stl") == 0)
        return ISOSURF_MESH_FORMAT_STL;
    if (strcasecmp(dot, ".obj") == 0)
        return ISOSURF_MESH_FORMAT_OBJ;
    if (strcasecmp(dot, ".ply") == 0)
        return ISOSURF_MESH_FORMAT_PLY;
    if (strcasecmp(dot, ".glb") == 0)
        return ISOSURF_MESH_FORMAT_GLB;
    if (strcasecmp(dot, ".vtp") == 0)
        return ISOSURF_MESH_FORMAT_VTP;
    if (strcasecmp(dot, ".gii") == 0)
        return ISOSURF_MESH_FORMAT_GIFTI;
    return ISOSURF_MESH_FORMAT_AUTO;
}

static isosurf_status resolve_format(const char *path, isosurf_mesh_format format,
                                     isosurf_mesh_format *out, isosurf_error *err)
{
    if (format == ISOSURF_MESH_FORMAT_AUTO) {
        *out = isosurf_mesh_format_from_path(path);
        ISOSURF_RETURN_IF(*out == ISOSURF_MESH_FORMAT_AUTO, err, ISOSURF_ERR_UNSUPPORTED,
                          "%s: unknown mesh file extension (supported: %s)", path,
                          ISOSURF_MESH_WRITE_EXTENSIONS);
        return ISOSURF_OK;
    }
    ISOSURF_RETURN_IF(isosurf_mesh_format_name(format) == NULL, err, ISOSURF_ERR_INVALID_ARGUMENT, "%s: unknown mesh format %d", path,
                      (int)format);
    *out = format;
    return ISOSURF_OK;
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
    for (size_t i = 0; i < n; i++)
        ISOSURF_RETURN_IF(mesh->indices[i] >= mesh->vertex_count, err, ISOSURF_ERR_FORMAT,
                          "%s: triangle %zu has index %u but there are %zu vertices", path, i / 3,
                          (unsigned)mesh->indices[i], mesh->vertex_count);
    return ISOSURF_OK;
}

static isosurf_status run_writer(isosurf_out *o, const char *path, const isosurf_mesh *mesh,
                                 isosurf_mesh_format format, int ascii)
{
    isosurf_status st;
    switch (format) {
    case ISOSURF_MESH_FORMAT_STL:
        st = isosurf_stl_write(o, path, mesh, ascii);
        break;
    case ISOSURF_MESH_FORMAT_OBJ:
        st = isosurf_obj_write(o, path, mesh);
        break;
    case ISOSURF_MESH_FORMAT_GLB:
        st = isosurf_glb_write(o, path, mesh);
        break;
    case ISOSURF_MESH_FORMAT_VTP:
        st = isosurf_vtp_write(o, path, mesh);
        break;
    case ISOSURF_MESH_FORMAT_GIFTI:
        st = isosurf_gifti_write(o, path, mesh);
        break;
    default:
        st = isosurf_ply_write(o, path, mesh, ascii);
        break;
    }
    return st != ISOSURF_OK ? st : isosurf_out_flush(o);
}

isosurf_status isosurf_write_mesh(const char *path, const isosurf_mesh *mesh,
                                  isosurf_mesh_format format, unsigned flags, isosurf_error *err)
{
    ISOSURF_REQUIRE(path != NULL, err);
    ISOSURF_REQUIRE(mesh != NULL, err);
    isosurf_mesh_format fmt = ISOSURF_MESH_FORMAT_AUTO;
    isosurf_status st = resolve_format(path, format, &fmt, err);
    if (st != ISOSURF_OK)
        return st;
    ISOSURF_RETURN_IF(flags & ISOSURF_WRITE_GZIP, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: gzip output is not supported for meshes", path);
    ISOSURF_RETURN_IF(fmt == ISOSURF_MESH_FORMAT_STL && mesh->triangle_count > UINT32_MAX, err,
                      ISOSURF_ERR_TOO_LARGE,
                      "%s: %zu triangles exceed the 2^32-1 that binary and ASCII STL hold", path,
                      mesh->triangle_count);
    st = validate_mesh(path, mesh, err);
    if (st != ISOSURF_OK)
        return st;

    isosurf_allocator alloc = isosurf_allocator_resolve(&mesh->allocator);
    unsigned char *buf = isosurf_alloc(&alloc, ISOSURF_OUT_CHUNK);
    ISOSURF_RETURN_IF(!buf, err, ISOSURF_ERR_NO_MEMORY, "%s: cannot allocate %zu bytes", path,
                      ISOSURF_OUT_CHUNK);
    isosurf_atomic_file file;
    st = isosurf_atomic_open(&file, path, flags, err);
    if (st == ISOSURF_OK) {
        isosurf_out o = {&file, buf, 0, err};
        st = run_writer(&o, path, mesh, fmt, (flags & ISOSURF_WRITE_ASCII) != 0);
        if (st == ISOSURF_OK)
            st = isosurf_atomic_commit(&file, err);
        else
            isosurf_atomic_abort(&file);
    }
    isosurf_free(&alloc, buf);
    return st;
}

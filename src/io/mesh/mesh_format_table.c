/*
 * mesh_format_table.c - the mesh formats, one row each: the format's enum
 * value, its name (isosurf_mesh_format_name), the file extension that picks
 * it, a sniffer for files whose extension says nothing, its reader (NULL:
 * written only) and its writer, and what the writer can store (per-triangle
 * labels, a triangle count above 2^32-1). isosurf_read_mesh, isosurf_write_mesh
 * and isosurf_write_label_mesh (mesh_read.c, mesh_write.c) only walk this
 * table. The rows are in sniffing order: PLY's magic line before STL's
 * size test, which a PLY file may happen to pass.
 *
 * To add a format: write its reader and/or writer in a file of its own (with
 * the signatures of mesh_formats.h), add its enum value to isosurf.h, add one
 * row here, and add its extension to ISOSURF_MESH_(WRITE_)EXTENSIONS.
 */
#include "mesh_formats.h"

#include <strings.h>

/* The writers without labels or without a text variant, to the table's
 * writer signature. */
static isosurf_status write_stl(isosurf_out *o, const char *path, const isosurf_mesh *mesh,
                                int ascii, const int32_t *labels)
{
    (void)labels;
    return isosurf__stl_write(o, path, mesh, ascii);
}

static isosurf_status write_obj(isosurf_out *o, const char *path, const isosurf_mesh *mesh,
                                int ascii, const int32_t *labels)
{
    (void)ascii, (void)labels;
    return isosurf__obj_write(o, path, mesh);
}

static isosurf_status write_glb(isosurf_out *o, const char *path, const isosurf_mesh *mesh,
                                int ascii, const int32_t *labels)
{
    (void)ascii, (void)labels;
    return isosurf__glb_write(o, path, mesh);
}

static isosurf_status write_vtp(isosurf_out *o, const char *path, const isosurf_mesh *mesh,
                                int ascii, const int32_t *labels)
{
    (void)ascii;
    return isosurf__vtp_write_labeled(o, path, mesh, labels);
}

static isosurf_status write_gifti(isosurf_out *o, const char *path, const isosurf_mesh *mesh,
                                  int ascii, const int32_t *labels)
{
    (void)ascii, (void)labels;
    return isosurf__gifti_write(o, path, mesh);
}

static isosurf_status write_off(isosurf_out *o, const char *path, const isosurf_mesh *mesh,
                                int ascii, const int32_t *labels)
{
    (void)ascii, (void)labels;
    return isosurf__off_write(o, path, mesh);
}

static isosurf_status write_vtk(isosurf_out *o, const char *path, const isosurf_mesh *mesh,
                                int ascii, const int32_t *labels)
{
    (void)labels;
    return isosurf__vtk_poly_write(o, path, mesh, ascii);
}

const isosurf_mesh_format_entry isosurf__mesh_formats[] = {
    {.format = ISOSURF_MESH_FORMAT_PLY, .name = "ply", .extension = ".ply",
     .sniff = isosurf__ply_sniff, .read = isosurf__ply_read, .write = isosurf__ply_write_labeled,
     .stores_labels = true},
    {.format = ISOSURF_MESH_FORMAT_STL, .name = "stl", .extension = ".stl",
     .sniff = isosurf__stl_sniff, .read = isosurf__stl_read, .write = write_stl,
     .u32_triangles = true},
    {.format = ISOSURF_MESH_FORMAT_OBJ, .name = "obj", .extension = ".obj",
     .read = isosurf__obj_read, .write = write_obj},
    {.format = ISOSURF_MESH_FORMAT_GLB, .name = "glb", .extension = ".glb", .write = write_glb},
    {.format = ISOSURF_MESH_FORMAT_VTP, .name = "vtp", .extension = ".vtp", .write = write_vtp,
     .stores_labels = true},
    {.format = ISOSURF_MESH_FORMAT_GIFTI, .name = "gii", .extension = ".gii",
     .write = write_gifti},
    {.format = ISOSURF_MESH_FORMAT_OFF, .name = "off", .extension = ".off",
     .sniff = isosurf__off_sniff, .read = isosurf__off_read, .write = write_off},
    {.format = ISOSURF_MESH_FORMAT_VTK, .name = "vtk", .extension = ".vtk",
     .sniff = isosurf__vtk_poly_sniff, .read = isosurf__vtk_poly_read, .write = write_vtk},
};
const size_t isosurf__mesh_format_count =
    sizeof isosurf__mesh_formats / sizeof isosurf__mesh_formats[0];

const isosurf_mesh_format_entry *isosurf__mesh_format_find(isosurf_mesh_format format)
{
    for (size_t i = 0; i < isosurf__mesh_format_count; i++)
        if (isosurf__mesh_formats[i].format == format)
            return &isosurf__mesh_formats[i];
    return NULL;
}

const char *isosurf_mesh_format_name(isosurf_mesh_format format)
{
    const isosurf_mesh_format_entry *e = isosurf__mesh_format_find(format);
    return e ? e->name : NULL;
}

isosurf_mesh_format isosurf_mesh_format_from_path(const char *path)
{
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    const char *dot = strrchr(base, '.');
    if (!dot)
        return ISOSURF_MESH_FORMAT_AUTO;
    for (size_t i = 0; i < isosurf__mesh_format_count; i++)
        if (strcasecmp(dot, isosurf__mesh_formats[i].extension) == 0)
            return isosurf__mesh_formats[i].format;
    return ISOSURF_MESH_FORMAT_AUTO;
}

/*
 * vtp_write.c - VTK XML PolyData (.vtp) output, for ParaView and VTK:
 * Points, point Normals (when the mesh has normals) and Polys
 * (connectivity and offsets), all in one appended raw block (VTK's
 * "AppendedData encoding=raw"): each array is a UInt64 byte count followed
 * by its bytes, the DataArray's offset counting from the byte after the '_'
 * marker. Little endian; connectivity and offsets are Int64, so any vertex
 * and triangle count fits. A label mesh (isosurf_write_label_mesh) adds
 * CellData: Int32 arrays label_front and label_back, one value per triangle.
 * A mesh's attributes are PointData Float32 arrays of their names, after
 * everything else in the appended block.
 */
#include "mesh_formats.h"

#include <stdio.h>

/* n Int64 values: index[i], or (i + 1) * 3 for the offsets (index NULL). */
static isosurf_status put_i64s(isosurf_out *o, const uint32_t *index, size_t n)
{
    for (size_t i = 0, k; i < n; i += k) {
        unsigned char *p = isosurf_out_records(o, n - i, 8, &k);
        if (!p)
            return ISOSURF_ERR_IO;
        for (size_t q = 0; q < k; q++, p += 8)
            isosurf_put_u64le(p, index ? index[i + q] : 3 * (uint64_t)(i + q + 1));
    }
    return ISOSURF_OK;
}

/* One of the two labels of every triangle, Int32 little endian. */
static isosurf_status put_labels(isosurf_out *o, const int32_t *labels, size_t nt, int which)
{
    for (size_t i = 0, k; i < nt; i += k) {
        unsigned char *p = isosurf_out_records(o, nt - i, 4, &k);
        if (!p)
            return ISOSURF_ERR_IO;
        for (size_t q = 0; q < k; q++)
            isosurf_put_u32le(p + 4 * q, (uint32_t)labels[2 * (i + q) + which]);
    }
    return ISOSURF_OK;
}

/* PointData with the normals (when the mesh has them, at at_normals) and
 * the attributes, Float32 arrays of their names, appended from at_attr on
 * in the mesh's order; the first one-component attribute is the Scalars. */
static isosurf_status point_data(isosurf_out *o, const isosurf_mesh *mesh, uint64_t at_normals,
                                 uint64_t at_attr)
{
    const char *scalars = NULL;
    for (size_t i = 0; i < mesh->attribute_count && !scalars; i++)
        if (mesh->attributes[i].components == 1)
            scalars = mesh->attributes[i].name;
    isosurf_status st = isosurf__out_printf(
        o, "      <PointData%s%s%s%s>\n", mesh->normals ? " Normals=\"Normals\"" : "",
        scalars ? " Scalars=\"" : "", scalars ? scalars : "", scalars ? "\"" : "");
    if (!st && mesh->normals)
        st = isosurf__out_printf(o,
                                "        <DataArray type=\"Float32\" Name=\"Normals\" "
                                "NumberOfComponents=\"3\" format=\"appended\" offset=\"%llu\"/>\n",
                                (unsigned long long)at_normals);
    for (size_t i = 0; i < mesh->attribute_count && !st; i++) {
        const isosurf_vertex_attribute *a = &mesh->attributes[i];
        st = isosurf__out_printf(o,
                                "        <DataArray type=\"Float32\" Name=\"%s\" "
                                "NumberOfComponents=\"%u\" format=\"appended\" offset=\"%llu\"/>\n",
                                a->name, a->components, (unsigned long long)at_attr);
        at_attr += 8 + 4 * (uint64_t)a->components * mesh->vertex_count;
    }
    return st ? st : isosurf__out_printf(o, "      </PointData>\n");
}

isosurf_status isosurf__vtp_write_labeled(isosurf_out *o, const char *path,
                                         const isosurf_mesh *mesh, const int32_t *labels)
{
    (void)path;
    uint64_t nv = mesh->vertex_count, nt = mesh->triangle_count;
    uint64_t points = 12 * nv, normals = mesh->normals ? 12 * nv : 0;
    uint64_t conn = 24 * nt, offs = 8 * nt;
    uint64_t at_normals = 8 + points, at_conn = at_normals + (mesh->normals ? 8 + normals : 0);
    uint64_t at_offs = at_conn + 8 + conn, at_front = at_offs + 8 + offs;
    uint64_t at_back = at_front + 8 + 4 * nt;
    uint64_t at_attr = labels ? at_back + 8 + 4 * nt : at_front; /* the attributes' first */
    /* The convention as Slicer writes it: a one-string array "SPACE" in the
     * field data (VTK's ascii strings: the character codes, then 0). */
    const char *space = isosurf_mesh_space_tag(mesh);
    char field_data[256] = "";
    if (space)
        snprintf(field_data, sizeof field_data,
                 "    <FieldData>\n"
                 "      <Array type=\"String\" Name=\"SPACE\" NumberOfTuples=\"1\" "
                 "format=\"ascii\">\n"
                 "        %d %d %d 0\n"
                 "      </Array>\n"
                 "    </FieldData>\n",
                 space[0], space[1], space[2]);
    isosurf_status st = isosurf__out_printf(
        o,
        "<?xml version=\"1.0\"?>\n"
        "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
        "header_type=\"UInt64\">\n"
        "  <PolyData>\n"
        "%s"
        "    <Piece NumberOfPoints=\"%llu\" NumberOfVerts=\"0\" NumberOfLines=\"0\" "
        "NumberOfStrips=\"0\" NumberOfPolys=\"%llu\">\n"
        "      <Points>\n"
        "        <DataArray type=\"Float32\" Name=\"Points\" NumberOfComponents=\"3\" "
        "format=\"appended\" offset=\"0\"/>\n"
        "      </Points>\n",
        field_data, (unsigned long long)nv, (unsigned long long)nt);
    if (!st && mesh->normals && !mesh->attribute_count)
        st = isosurf__out_printf(o,
                                "      <PointData Normals=\"Normals\">\n"
                                "        <DataArray type=\"Float32\" Name=\"Normals\" "
                                "NumberOfComponents=\"3\" format=\"appended\" offset=\"%llu\"/>\n"
                                "      </PointData>\n",
                                (unsigned long long)at_normals);
    if (!st && mesh->attribute_count)
        st = point_data(o, mesh, at_normals, at_attr);
    if (!st)
        st = isosurf__out_printf(o,
                                "      <Polys>\n"
                                "        <DataArray type=\"Int64\" Name=\"connectivity\" "
                                "format=\"appended\" offset=\"%llu\"/>\n"
                                "        <DataArray type=\"Int64\" Name=\"offsets\" "
                                "format=\"appended\" offset=\"%llu\"/>\n"
                                "      </Polys>\n",
                                (unsigned long long)at_conn, (unsigned long long)at_offs);
    if (!st && labels)
        st = isosurf__out_printf(o,
                                "      <CellData Scalars=\"label_back\">\n"
                                "        <DataArray type=\"Int32\" Name=\"label_front\" "
                                "format=\"appended\" offset=\"%llu\"/>\n"
                                "        <DataArray type=\"Int32\" Name=\"label_back\" "
                                "format=\"appended\" offset=\"%llu\"/>\n"
                                "      </CellData>\n",
                                (unsigned long long)at_front, (unsigned long long)at_back);
    if (!st)
        st = isosurf__out_printf(o,
                                "    </Piece>\n"
                                "  </PolyData>\n"
                                "  <AppendedData encoding=\"raw\">\n   _");
    if (!st) st = isosurf_out_u64le(o, points);
    if (!st) st = isosurf__out_le32(o, mesh->positions, 3 * mesh->vertex_count);
    if (!st && mesh->normals) {
        st = isosurf_out_u64le(o, normals);
        if (!st)
            st = isosurf__out_le32(o, mesh->normals, 3 * mesh->vertex_count);
    }
    if (!st) st = isosurf_out_u64le(o, conn);
    if (!st) st = put_i64s(o, mesh->indices, 3 * mesh->triangle_count);
    if (!st) st = isosurf_out_u64le(o, offs);
    if (!st) st = put_i64s(o, NULL, mesh->triangle_count);
    for (int which = 0; labels && which < 2 && !st; which++) {
        st = isosurf_out_u64le(o, 4 * nt);
        if (!st)
            st = put_labels(o, labels, mesh->triangle_count, which);
    }
    for (size_t i = 0; i < mesh->attribute_count && !st; i++) {
        const isosurf_vertex_attribute *a = &mesh->attributes[i];
        st = isosurf_out_u64le(o, 4 * (uint64_t)a->components * nv);
        if (!st)
            st = isosurf__out_le32(o, a->values, (size_t)a->components * mesh->vertex_count);
    }
    if (!st)
        st = isosurf__out_printf(o, "\n  </AppendedData>\n</VTKFile>\n");
    return st;
}

/*
 * ply_part.c - the binary PLY file of a mesh made in parts (isosurf.h,
 * isosurf_ply_part_*): the header text and the records of any range of a
 * part's vertices and triangles, byte for byte those isosurf_write_mesh and
 * the mesh stream write for the whole mesh (ply_write.c, mesh_stream.c), so
 * that writers elsewhere (MPI-IO, one writer per process) can place each
 * part's records at their offsets in one file.
 */
#include "mesh_formats.h"

size_t isosurf_ply_part_header(char *buf, size_t size, size_t vertex_count, size_t triangle_count,
                               int with_normals, int space)
{
    /* isosurf__ply_header reads the mesh's counts, whether it has normals
     * and its space only. */
    static float one;
    isosurf_mesh m = {0};
    m.vertex_count = vertex_count;
    m.triangle_count = triangle_count;
    m.normals = with_normals ? &one : NULL;
    m.space = space;
    return isosurf__ply_header(buf, size, &m, 0, NULL);
}

size_t isosurf_ply_part_vertex_bytes(const isosurf_mesh *mesh)
{
    return mesh->normals ? 24 : 12;
}

void isosurf_ply_part_vertices(const isosurf_mesh *mesh, size_t v0, size_t v1, void *out)
{
    unsigned char *p = out;
    if (!mesh->normals && isosurf_host_little_endian()) {
        memcpy(p, mesh->positions + 3 * v0, 12 * (v1 - v0));
        return;
    }
    size_t record = isosurf_ply_part_vertex_bytes(mesh);
    for (size_t v = v0; v < v1; v++, p += record) {
        for (int k = 0; k < 3; k++)
            isosurf_put_f32le(p + 4 * k, mesh->positions[3 * v + k]);
        for (int k = 0; mesh->normals && k < 3; k++)
            isosurf_put_f32le(p + 12 + 4 * k, mesh->normals[3 * v + k]);
    }
}

void isosurf_ply_part_faces(const isosurf_mesh *mesh, size_t t0, size_t t1, uint32_t index_offset,
                            void *out)
{
    unsigned char *p = out;
    const uint32_t *v = mesh->indices + 3 * t0;
    for (size_t t = t0; t < t1; t++, p += ISOSURF_PLY_PART_FACE_BYTES, v += 3) {
        p[0] = 3;
        for (int k = 0; k < 3; k++)
            isosurf_put_u32le(p + 1 + 4 * k, v[k] + index_offset);
    }
}

/*
 * fuzz_mesh.h - the mesh readers' targets: the input is a whole file in
 * memory, read through isosurf__read_mesh_memory (the same code path as
 * isosurf_read_mesh after its bounded whole-file read). A mesh that comes
 * back must have every index in range and must be measurable.
 */
#ifndef ISOSURF_FUZZ_MESH_H
#define ISOSURF_FUZZ_MESH_H

#include "fuzz_util.h"
#include "mesh_formats.h"

static inline void fuzz_check_mesh_indices(const isosurf_mesh *m)
{
    FUZZ_ASSERT(m->vertex_count == 0 || m->positions, "no positions for %zu vertices",
                m->vertex_count);
    FUZZ_ASSERT(m->triangle_count == 0 || m->indices, "no indices for %zu triangles",
                m->triangle_count);
    for (size_t i = 0; i < 3 * m->triangle_count; i++)
        FUZZ_ASSERT(m->indices[i] < m->vertex_count, "index %u of %zu vertices",
                    (unsigned)m->indices[i], m->vertex_count);
}

static inline void fuzz_read_mesh(const char *name, const uint8_t *data, size_t size,
                                  isosurf_mesh_format format)
{
    isosurf_mesh m;
    isosurf_error err;
    isosurf_status st = isosurf__read_mesh_memory(name, data, size, format, NULL, &m, &err);
    if (st != ISOSURF_OK) {
        fuzz_check_error(st, &err, 0);
        FUZZ_ASSERT(m.positions == NULL && m.indices == NULL, "failed read left buffers");
        return;
    }
    fuzz_check_mesh_indices(&m);
    float sum = 0;
    for (size_t i = 0; i < 3 * m.vertex_count; i++)
        sum += m.positions[i] + (m.normals ? m.normals[i] : 0.0f);
    (void)sum;
    isosurf_mesh_report r;
    st = isosurf_mesh_check(&m, &r, NULL, &err);
    FUZZ_ASSERT(st == ISOSURF_OK, "check of a read mesh: %s", err.message);
    isosurf_mesh_free(&m);
}

#endif /* ISOSURF_FUZZ_MESH_H */

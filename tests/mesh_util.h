/*
 * mesh_util.h - helpers for the mesh processing tests: a field extracted
 * into a mesh, copies, meshes built from literal arrays, and the check
 * report in one call.
 */
#ifndef ISOSURF_MESH_UTIL_H
#define ISOSURF_MESH_UTIL_H

#include "extract_util.h"

/* Extracts gen:KIND:N at the field's level with the default method. */
static inline isosurf_mesh field_mesh(isosurf_field_kind kind, size_t n)
{
    isosurf_volume_data v = make_field(kind, n, 0);
    isosurf_mesh m;
    isosurf_error err;
    isosurf_extract_options o = {.method = ISOSURF_METHOD_MC33};
    if (isosurf_extract(&v.view, isosurf_field_get_info(kind)->level, &o, &m, &err)) {
        fprintf(stderr, "field_mesh: %s\n", err.message);
        exit(2);
    }
    isosurf_volume_data_free(&v);
    return m;
}

static inline isosurf_mesh mesh_copy(const isosurf_mesh *src)
{
    isosurf_mesh m;
    isosurf_error err;
    if (isosurf_mesh_alloc(&m, src->vertex_count, src->triangle_count, src->normals != NULL,
                           NULL, &err)) {
        fprintf(stderr, "mesh_copy: %s\n", err.message);
        exit(2);
    }
    memcpy(m.positions, src->positions, src->vertex_count * 3 * sizeof(float));
    memcpy(m.indices, src->indices, src->triangle_count * 3 * sizeof(uint32_t));
    if (src->normals)
        memcpy(m.normals, src->normals, src->vertex_count * 3 * sizeof(float));
    return m;
}

/* A mesh from literal arrays (no normals). */
static inline isosurf_mesh mesh_from(const float *pos, size_t nv, const uint32_t *idx, size_t nt)
{
    isosurf_mesh m;
    isosurf_error err;
    if (isosurf_mesh_alloc(&m, nv, nt, 0, NULL, &err)) {
        fprintf(stderr, "mesh_from: %s\n", err.message);
        exit(2);
    }
    memcpy(m.positions, pos, nv * 3 * sizeof(float));
    memcpy(m.indices, idx, nt * 3 * sizeof(uint32_t));
    return m;
}

/* Concatenates two meshes (b's indices shifted); normals kept if both have them. */
static inline isosurf_mesh mesh_concat(const isosurf_mesh *a, const isosurf_mesh *b)
{
    isosurf_mesh m;
    isosurf_error err;
    int normals = a->normals && b->normals;
    if (isosurf_mesh_alloc(&m, a->vertex_count + b->vertex_count,
                           a->triangle_count + b->triangle_count, normals, NULL, &err)) {
        fprintf(stderr, "mesh_concat: %s\n", err.message);
        exit(2);
    }
    memcpy(m.positions, a->positions, a->vertex_count * 3 * sizeof(float));
    memcpy(m.positions + 3 * a->vertex_count, b->positions, b->vertex_count * 3 * sizeof(float));
    if (normals) {
        memcpy(m.normals, a->normals, a->vertex_count * 3 * sizeof(float));
        memcpy(m.normals + 3 * a->vertex_count, b->normals, b->vertex_count * 3 * sizeof(float));
    }
    memcpy(m.indices, a->indices, a->triangle_count * 3 * sizeof(uint32_t));
    for (size_t h = 0; h < 3 * b->triangle_count; h++)
        m.indices[3 * a->triangle_count + h] = b->indices[h] + (uint32_t)a->vertex_count;
    return m;
}

static inline isosurf_mesh_report mesh_report(const isosurf_mesh *m)
{
    isosurf_mesh_report r;
    isosurf_error err;
    if (isosurf_mesh_check(m, &r, NULL, &err)) {
        fprintf(stderr, "mesh_report: %s\n", err.message);
        exit(2);
    }
    return r;
}

#endif /* ISOSURF_MESH_UTIL_H */

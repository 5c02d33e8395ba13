/*
 * normals.c - area-weighted vertex normals: the normalised sum of the cross
 * products (twice the area times the unit normal) of a vertex's triangles.
 * Each vertex gathers over its own triangles in increasing order (CSR built
 * once), so the sums, and the output, are the same for every thread count.
 */
#include "adjacency.h"

#include <math.h>

static void triangle_cross(const float *pos, const uint32_t *tri, double n[3])
{
    const float *p0 = pos + 3 * (size_t)tri[0], *p1 = pos + 3 * (size_t)tri[1],
                *p2 = pos + 3 * (size_t)tri[2];
    double e1[3] = {(double)p1[0] - p0[0], (double)p1[1] - p0[1], (double)p1[2] - p0[2]};
    double e2[3] = {(double)p2[0] - p0[0], (double)p2[1] - p0[1], (double)p2[2] - p0[2]};
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
}

void isosurf__mesh_normals_from_adjacency(isosurf_mesh *mesh, const mesh_vertex_triangles *vt,
                                 int threads)
{
    const long long n = (long long)mesh->vertex_count;
    const float *pos = mesh->positions;
    const uint32_t *idx = mesh->indices;
    float *out = mesh->normals;
    (void)threads;
#pragma omp parallel for schedule(static) num_threads(threads)
    for (long long v = 0; v < n; v++) {
        double s[3] = {0, 0, 0};
        uint32_t prev = UINT32_MAX;
        for (uint32_t k = vt->offsets[v]; k < vt->offsets[v + 1]; k++) {
            uint32_t t = vt->tris[k];
            if (t == prev) /* a degenerate triangle listed twice for v */
                continue;
            prev = t;
            double c[3];
            triangle_cross(pos, idx + 3 * (size_t)t, c);
            s[0] += c[0];
            s[1] += c[1];
            s[2] += c[2];
        }
        double len = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
        double inv = len > 0 ? 1.0 / len : 0.0;
        for (int a = 0; a < 3; a++)
            out[3 * v + a] = (float)(s[a] * inv);
    }
}

isosurf_status isosurf_mesh_compute_normals(isosurf_mesh *mesh, int threads,
                                            const isosurf_allocator *allocator,
                                            isosurf_error *err)
{
    isosurf_status st = isosurf__mesh_validate(mesh, err);
    if (st != ISOSURF_OK)
        return st;
    isosurf_allocator a = isosurf__mesh_scratch_allocator(mesh, allocator);
    mesh_vertex_triangles vt = {0};
    if ((st = isosurf__mesh_vertex_triangles_build(mesh, &a, &vt, err)) != ISOSURF_OK)
        return st;
    if (!mesh->normals) {
        isosurf_allocator own = isosurf__allocator_resolve(&mesh->allocator);
        mesh->normals = isosurf__alloc(&own, (mesh->vertex_count ? mesh->vertex_count : 1) * 3 *
                                                sizeof(float));
        if (!mesh->normals) {
            isosurf__mesh_vertex_triangles_free(&a, &vt);
            return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                                "mesh: cannot allocate normals for %zu vertices",
                                mesh->vertex_count);
        }
    }
    isosurf__mesh_normals_from_adjacency(mesh, &vt, isosurf_thread_count(threads));
    isosurf__mesh_vertex_triangles_free(&a, &vt);
    return ISOSURF_OK;
}

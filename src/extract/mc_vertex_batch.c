/*
 * mc_vertex_batch.c - the arithmetic of marching cubes' edge vertices for a
 * batch of edges of one row along one axis (mc.h, loaded by mc_kernel.h):
 * where the level crosses each edge, the vertex there, and the normal from
 * the gradients at the edge's ends.
 *
 * Each step is its own loop over the batch, with selects instead of
 * branches, so -O3 turns them into vector loops (4 doubles per instruction
 * in the AVX2 clone): a vertex's square root and division no longer wait
 * for the previous vertex's. The operations and their order are those of
 * the scalar vertex_at/edge_normal in mc_kernel.h (IEEE arithmetic,
 * correctly rounded, no contraction in ISO C), so every clone writes the
 * same bits.
 */
#include "mc.h"

#include <float.h>
#include <math.h>

ISOSURF_HOT static void edge_batch_write(const mc_ctx *c, int axis, size_t k, const uint32_t *is,
                                         const uint32_t *js, size_t first, size_t n,
                                         const mc_edge_batch *b, isosurf_mesh *mesh)
{
    double t[MC_EDGE_BATCH];

    /* Fraction of the way from a to b (grid_edge_clamp). */
    for (size_t q = 0; q < n; q++)
        t[q] = grid_edge_clamp((c->level - b->a[q]) / (b->b[q] - b->a[q]));
    /* x and y vary per edge, z is the plane's; the edge's axis adds t. */
    float x[MC_EDGE_BATCH], y[MC_EDGE_BATCH];
    const double o0 = c->origin[0], h0 = c->spacing[0], o1 = c->origin[1], h1 = c->spacing[1];
    const double o2 = c->origin[2], h2 = c->spacing[2], kd = (double)k;
    for (size_t q = 0; q < n; q++) {
        x[q] = (float)(o0 + ((double)is[q] + (axis == 0 ? t[q] : 0.0)) * h0);
        y[q] = (float)(o1 + ((double)js[q] + (axis == 1 ? t[q] : 0.0)) * h1);
    }
    float z[MC_EDGE_BATCH];
    if (axis == 2)
        for (size_t q = 0; q < n; q++)
            z[q] = (float)(o2 + (kd + t[q]) * h2);
    const float z_plane = (float)(o2 + kd * h2);
    float *pos = mesh->positions + 3 * first;
    for (size_t q = 0; q < n; q++) {
        float *p = pos + 3 * q;
        p[0] = x[q];
        p[1] = y[q];
        p[2] = axis == 2 ? z[q] : z_plane;
    }
    if (!c->with_normals)
        return;

    float nrm[3][MC_EDGE_BATCH];
    unsigned char flat[MC_EDGE_BATCH];
    const double sign = c->normal_sign;
    for (size_t q = 0; q < n; q++) {
        double v[3];
        for (int a = 0; a < 3; a++)
            v[a] = sign * (b->g0[a][q] + t[q] * (b->g1[a][q] - b->g0[a][q]));
        double len2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        int usable = (len2 > 0) & (len2 <= DBL_MAX); /* positive and finite */
        double inv = 1.0 / sqrt(usable ? len2 : 1.0);
        for (int a = 0; a < 3; a++)
            nrm[a][q] = (float)(v[a] * inv);
        flat[q] = (unsigned char)!usable;
    }
    /* Written without a test per vertex; the rare flat ones are redone. */
    float *out = mesh->normals + 3 * first;
    size_t flats = 0;
    for (size_t q = 0; q < n; q++) {
        float *p = out + 3 * q;
        p[0] = nrm[0][q];
        p[1] = nrm[1][q];
        p[2] = nrm[2][q];
        flats += flat[q];
    }
    for (size_t q = 0; flats && q < n; q++) {
        if (!flat[q])
            continue;
        /* No usable gradient: along the edge, from its inside end to its
         * outside end. */
        float *p = out + 3 * q;
        int first_inside = c->flip ? b->a[q] <= c->thr_value : b->a[q] >= c->thr_value;
        p[0] = p[1] = p[2] = 0.0f;
        p[axis] = first_inside ? 1.0f : -1.0f;
        flats--;
    }
}

/* The clones are static and called from here: clang does not resolve a call
 * from another file to a function with target_clones (fuzz/ builds with it). */
void isosurf__mc_edge_batch_write(const mc_ctx *c, int axis, size_t k, const uint32_t *is,
                         const uint32_t *js, size_t first, size_t n, const mc_edge_batch *b,
                         isosurf_mesh *mesh)
{
    edge_batch_write(c, axis, k, is, js, first, n, b, mesh);
}

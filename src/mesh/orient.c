/*
 * orient.c - consistent winding per component (isosurf_mesh_orient).
 *
 * A breadth-first walk over triangles joined through manifold edges (edges
 * of exactly two triangles), started at the lowest unvisited triangle. A
 * triangle's winding is fixed when it is first reached: a neighbour that
 * uses the shared edge in the same direction as the current triangle is
 * flipped (two indices swapped) before it is queued. An already visited
 * neighbour that disagrees marks the component non-orientable. Afterwards a
 * closed component (every edge manifold) with negative signed volume is
 * flipped as a whole. Edge neighbours come from the vertex -> triangle CSR:
 * the triangles of edge {a, b} are those of a that also contain b.
 */
#include "adjacency.h"

#include <string.h>

/* Position of vertex v in triangle t, or -1. */
static int slot_of(const uint32_t *t, uint32_t v)
{
    return t[0] == v ? 0 : t[1] == v ? 1 : t[2] == v ? 2 : -1;
}

/* The one other triangle on edge {a, b}, UINT32_MAX if none, or
 * UINT32_MAX - 1 if there are several (a non-manifold edge). */
static uint32_t edge_neighbour(const mesh_vertex_triangles *vt, const uint32_t *idx, uint32_t t,
                               uint32_t a, uint32_t b)
{
    uint32_t found = UINT32_MAX, prev = UINT32_MAX;
    for (uint32_t k = vt->offsets[a]; k < vt->offsets[a + 1]; k++) {
        uint32_t u = vt->tris[k];
        if (u == t || u == prev)
            continue;
        prev = u;
        if (slot_of(idx + 3 * (size_t)u, b) < 0)
            continue;
        if (found != UINT32_MAX)
            return UINT32_MAX - 1;
        found = u;
    }
    return found;
}

/* 1 if triangle u has the directed edge a -> b. */
static int has_directed(const uint32_t *u, uint32_t a, uint32_t b)
{
    int s = slot_of(u, a);
    return s >= 0 && u[(s + 1) % 3] == b;
}

static void flip(uint32_t *t)
{
    uint32_t x = t[1];
    t[1] = t[2];
    t[2] = x;
}

static double signed_volume6(const float *pos, const uint32_t *t, const float *o)
{
    double q[3][3];
    for (int c = 0; c < 3; c++)
        for (int a = 0; a < 3; a++)
            q[c][a] = (double)pos[3 * (size_t)t[c] + (size_t)a] - o[a];
    return q[0][0] * (q[1][1] * q[2][2] - q[1][2] * q[2][1]) +
           q[0][1] * (q[1][2] * q[2][0] - q[1][0] * q[2][2]) +
           q[0][2] * (q[1][0] * q[2][1] - q[1][1] * q[2][0]);
}

typedef struct orient_work {
    mesh_vertex_triangles vt;
    uint32_t *queue;   /* triangles of the current component, in BFS order */
    uint8_t *state;    /* bit 0: visited, bit 1: flipped an odd number of times */
} orient_work;

/* Walks the component of `seed`; returns its triangle count in the queue. */
static size_t walk(isosurf_mesh *mesh, orient_work *w, uint32_t seed, int *closed,
                   int *orientable)
{
    uint32_t *idx = mesh->indices;
    size_t head = 0, tail = 0;
    w->queue[tail++] = seed;
    w->state[seed] |= 1;
    *closed = 1;
    *orientable = 1;
    while (head < tail) {
        uint32_t t = w->queue[head++];
        const uint32_t *tri = idx + 3 * (size_t)t;
        for (int e = 0; e < 3; e++) {
            uint32_t a = tri[e], b = tri[(e + 1) % 3];
            if (a == b)
                continue;
            uint32_t u = edge_neighbour(&w->vt, idx, t, a, b);
            if (u >= UINT32_MAX - 1) {
                *closed = 0;
                continue;
            }
            uint32_t *ut = idx + 3 * (size_t)u;
            int same = has_directed(ut, a, b);
            if (w->state[u] & 1) {
                if (same)
                    *orientable = 0;
                continue;
            }
            if (same) {
                flip(ut);
                w->state[u] ^= 2;
            }
            w->state[u] |= 1;
            w->queue[tail++] = u;
        }
    }
    return tail;
}

isosurf_status isosurf_mesh_orient(isosurf_mesh *mesh, const isosurf_allocator *allocator,
                                   isosurf_clean_report *report, isosurf_error *err)
{
    isosurf_status st = isosurf__mesh_validate(mesh, err);
    if (st != ISOSURF_OK)
        return st;
    size_t m = mesh->triangle_count;
    if (m == 0)
        return ISOSURF_OK;
    isosurf_allocator a = isosurf__mesh_scratch_allocator(mesh, allocator);
    orient_work w;
    memset(&w, 0, sizeof w);
    w.queue = isosurf__alloc(&a, m * sizeof *w.queue);
    w.state = isosurf__calloc(&a, m, 1);
    if (!w.queue || !w.state) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                          "orient: cannot allocate work space for %zu triangles", m);
        goto done;
    }
    if ((st = isosurf__mesh_vertex_triangles_build(mesh, &a, &w.vt, err)) != ISOSURF_OK)
        goto done;
    size_t nonorientable = 0, flipped = 0;
    for (size_t s = 0; s < m; s++) {
        if (w.state[s] & 1)
            continue;
        int closed, orientable;
        size_t count = walk(mesh, &w, (uint32_t)s, &closed, &orientable);
        nonorientable += !orientable;
        if (!closed || !orientable)
            continue;
        const float *origin = mesh->positions + 3 * (size_t)mesh->indices[3 * s];
        double vol = 0;
        for (size_t k = 0; k < count; k++)
            vol += signed_volume6(mesh->positions, mesh->indices + 3 * (size_t)w.queue[k], origin);
        if (vol < 0)
            for (size_t k = 0; k < count; k++) {
                flip(mesh->indices + 3 * (size_t)w.queue[k]);
                w.state[w.queue[k]] ^= 2;
            }
    }
    for (size_t t = 0; t < m; t++)
        flipped += (w.state[t] >> 1) & 1;
    if (flipped && mesh->normals)
        isosurf__mesh_normals_from_adjacency(mesh, &w.vt, 1);
    if (report) {
        report->flipped_triangles += flipped;
        report->nonorientable_components += nonorientable;
    }
done:
    isosurf__mesh_vertex_triangles_free(&a, &w.vt);
    isosurf__free(&a, w.queue);
    isosurf__free(&a, w.state);
    return st;
}

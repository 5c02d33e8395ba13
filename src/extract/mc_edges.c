/*
 * mc_edges.c - marching cubes' edge vertices in pass 2 (mc.c): the ids of
 * the crossed x and y edges of a plane and of the z edges of a layer, in the
 * output order of mc.c's header, and their vertices, written a batch at a
 * time by the per-type kernel (mc_kernel.h, mc_vertex_batch.c).
 */
#include "bit_rows.h"
#include "mc_cells.h"
#include "mc_edges.h"

/* What the edge loops below are specialised for: each is inlined once per
 * combination, with the flags a constant there. */
enum edge_loop_flags {
    LOOP_WRITE = 1u,   /* write the vertices, not only number them */
    LOOP_NORMALS = 2u, /* the vertices have normals */
};

static void edge_list_flush(const mc_ctx *c, edge_list *l, int axis, size_t k,
                            isosurf_mesh *mesh)
{
    if (l->n && l->next <= l->limit) /* past it: more crossings than counted */
        c->kernel->edge_vertices(c, axis, k, l->i, l->j, l->next - l->n, l->n, mesh);
    l->n = 0;
}

/* Appends edge (i, j, k) -> +axis and returns its vertex id. `normals` is a
 * constant where it is inlined. */
static ISOSURF_ALWAYS_INLINE uint32_t edge_list_push(const mc_ctx *c, edge_list *l, int axis,
                                                     size_t k, size_t i, size_t j, int normals,
                                                     isosurf_mesh *mesh)
{
    l->i[l->n] = (uint32_t)i;
    l->j[l->n] = (uint32_t)j;
    /* The normal's gradients will read the planes on both sides of the
     * edge's ends, which the cell loop has not touched for a layer or more
     * (out of L1 and L2): their lines are requested now, a batch ahead of
     * the reads, so the misses overlap. */
    if (normals) {
        const char *p = c->base + (ptrdiff_t)i * c->stride[0] + (ptrdiff_t)j * c->stride[1] +
                        (ptrdiff_t)k * c->stride[2];
        ptrdiff_t s2 = c->stride[2], e = c->stride[axis];
        /* an x edge's far end is (nearly always) on the same lines, a z
         * edge's far end is on plane k + 1 and reads k and k + 2 */
        __builtin_prefetch(p - s2);
        __builtin_prefetch(axis == 2 ? p + 2 * s2 : p + s2);
        if (axis == 1) {
            __builtin_prefetch(p + e - s2);
            __builtin_prefetch(p + e + s2);
        }
    }
    uint32_t id = (uint32_t)l->next++;
    if (++l->n == MC_EDGE_BATCH)
        edge_list_flush(c, l, axis, k, mesh);
    return id;
}

/* The ids of the crossed edges along `axis` (0: x, 1: y) of plane k, from
 * l->next on in raster order, into ids[MC_ID_STRIDE * (j * nx + i)]; their
 * vertices are written (a batch at a time) with LOOP_WRITE in `flags`, with
 * normals if LOOP_NORMALS too. */
static ISOSURF_ALWAYS_INLINE void number_plane_edges(const mc_ctx *c, edge_list *l, int axis,
                                                     size_t k, const uint64_t *m,
                                                     const uint8_t *kind, uint32_t *ids,
                                                     unsigned flags, isosurf_mesh *mesh)
{
    const int write = (flags & LOOP_WRITE) != 0, normals = (flags & LOOP_NORMALS) != 0;
    size_t nx = c->nx, ny = c->ny, rw = bit_row_words(nx);
    for (size_t j = 0; j + (size_t)axis < ny; j++) {
        if (axis == 0 ? kind[j] != ROW_MIXED : rows_same_side(kind[j], kind[j + 1]))
            continue; /* nothing crossed */
        const uint64_t *r = m + j * rw;
        uint32_t *row = ids + MC_ID_STRIDE * j * nx;
        for (size_t w = 0; w + 1 < rw; w++) {
            uint64_t e = axis == 0 ? bit_x_crossings(r, w, bit_cell_mask(nx, w)) : r[w] ^ r[w + rw];
            for (; e; e &= e - 1) {
                size_t i = 64 * w + bit_lowest(e);
                row[MC_ID_STRIDE * i] = write ? edge_list_push(c, l, axis, k, i, j, normals, mesh)
                                              : (uint32_t)l->next++;
            }
        }
    }
    edge_list_flush(c, l, axis, k, mesh);
}

/* The clones below are static and called through the plain functions at
 * the end of the file: clang does not resolve a call from another file to a
 * function with target_clones (fuzz/ builds with it). */
ISOSURF_HOT static int plane_edge_ids(const mc_ctx *c, const uint64_t *m, const uint8_t *kind,
                                      edge_list pending[2], size_t k, uint32_t *xid,
                                      uint32_t *yid, size_t first, int write, isosurf_mesh *mesh)
{
    edge_list *xs = &pending[0], *ys = &pending[1];
    xs->next = first;
    ys->next = xs->limit = first + c->plane_x[k];
    ys->limit = first + c->plane_xy[k];
    if (!write) {
        number_plane_edges(c, xs, 0, k, m, kind, xid, 0, mesh);
        number_plane_edges(c, ys, 1, k, m, kind, yid, 0, mesh);
    } else if (c->with_normals) {
        number_plane_edges(c, xs, 0, k, m, kind, xid, LOOP_WRITE | LOOP_NORMALS, mesh);
        number_plane_edges(c, ys, 1, k, m, kind, yid, LOOP_WRITE | LOOP_NORMALS, mesh);
    } else {
        number_plane_edges(c, xs, 0, k, m, kind, xid, LOOP_WRITE, mesh);
        number_plane_edges(c, ys, 1, k, m, kind, yid, LOOP_WRITE, mesh);
    }
    return xs->next == xs->limit && ys->next == ys->limit;
}

/* The z edges of layer k (samples that differ between planes k and k + 1)
 * from out->next on in raster order: their vertices, and their ids into
 * zid[MC_ID_STRIDE * (j * nx + i)]. `flags`: LOOP_NORMALS or 0. */
static ISOSURF_ALWAYS_INLINE void number_layer_z(const mc_ctx *c, edge_list *out, size_t k,
                                                 const uint64_t *m0, const uint64_t *m1,
                                                 const uint8_t *k0, const uint8_t *k1,
                                                 uint32_t *zid, unsigned flags, isosurf_mesh *mesh)
{
    const int normals = (flags & LOOP_NORMALS) != 0;
    size_t nx = c->nx, rw = bit_row_words(nx);
    for (size_t j = 0; j < c->ny; j++) {
        if (rows_same_side(k0[j], k1[j]))
            continue;
        uint32_t *row = zid + MC_ID_STRIDE * j * nx;
        for (size_t w = 0; w + 1 < rw; w++)
            for (uint64_t zs = m0[j * rw + w] ^ m1[j * rw + w]; zs; zs &= zs - 1) {
                size_t i = 64 * w + bit_lowest(zs);
                row[MC_ID_STRIDE * i] = edge_list_push(c, out, 2, k, i, j, normals, mesh);
            }
    }
    edge_list_flush(c, out, 2, k, mesh);
}

ISOSURF_HOT static int layer_edge_ids(const mc_ctx *c, const uint64_t *m0, const uint64_t *m1,
                                      const uint8_t *k0, const uint8_t *k1, edge_list *out,
                                      size_t k, uint32_t *zid, size_t first, isosurf_mesh *mesh)
{
    out->next = first;
    out->limit = first + c->layer_z[k];
    if (c->with_normals)
        number_layer_z(c, out, k, m0, m1, k0, k1, zid, LOOP_NORMALS, mesh);
    else
        number_layer_z(c, out, k, m0, m1, k0, k1, zid, 0, mesh);
    return out->next == out->limit;
}

/* isosurf__mc_plane_edge_ids (mc_edges.h). */
int isosurf__mc_plane_edge_ids(const mc_ctx *c, const uint64_t *m, const uint8_t *kind,
                               edge_list pending[2], size_t k, uint32_t *xid, uint32_t *yid,
                               size_t first, int write, isosurf_mesh *mesh)
{
    return plane_edge_ids(c, m, kind, pending, k, xid, yid, first, write, mesh);
}

/* isosurf__mc_layer_edge_ids (mc_edges.h). */
int isosurf__mc_layer_edge_ids(const mc_ctx *c, const uint64_t *m0, const uint64_t *m1,
                               const uint8_t *k0, const uint8_t *k1, edge_list *out, size_t k,
                               uint32_t *zid, size_t first, isosurf_mesh *mesh)
{
    return layer_edge_ids(c, m0, m1, k0, k1, out, k, zid, first, mesh);
}

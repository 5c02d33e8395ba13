/*
 * surface_nets.c - surface nets (S. F. F. Gibson, "Constrained elastic
 * surface nets: generating smooth surfaces from binary segmented data",
 * MICCAI 1998) on the slab driver, with the per-type kernels of marching
 * cubes (mc_kernel.h).
 *
 * One vertex per active cell (a cell whose eight corners are not all on one
 * side), placed at the mean of the crossings on the cell's crossed edges
 * (linear interpolation, kept ISOSURF_EDGE_MARGIN off the samples as in mc).
 * The cells, the quads of the crossed edges (split along the better
 * diagonal) and the output order are the dual grid driver's (dual_grid.c):
 * surface nets supplies where a cell's vertex goes (sn_place).
 *
 * Constrained relaxation (options->sn.relax_iterations, 0: none) runs after
 * extraction over the whole mesh (sn_relax below): each iteration moves
 * every vertex to the mean of its net neighbours (the vertices it shares a
 * quad edge with: the cells face-adjacent to its own whose vertices a quad
 * joins it to; a quad's split diagonal is not a link), then clamps it into
 * its own cell's box shrunk by ISOSURF_EDGE_MARGIN of the spacing on every
 * side. Jacobi style (every new position from the previous iteration's), so
 * the result does not depend on the order or the thread count. Triangles
 * (and so the split diagonals chosen from the unrelaxed positions) and the
 * gradient normals stay as extracted.
 *
 * Gibson meant it for binary data (vertices starting at cell centres). On a
 * smooth field the mean crossings are already close to the level set, and
 * relaxing shrinks convex parts towards the cells' inner walls (a sphere of
 * radius 17.6 cells loses about 0.02 cell of radius per iteration), so it
 * trades accuracy for smoothness there.
 *
 * Deviations from the paper: the relaxation is the plain constrained
 * Laplacian (no energy threshold or adaptive stopping; a fixed number of
 * iterations). A cell whose surface has several pieces (an ambiguous face or
 * body) still gets one vertex, so such meshes can have non-manifold
 * vertices and edges; smooth fields sampled finely enough have none.
 */
#include "cell_rows.h"
#include "dual_grid.h"
#include "methods.h"

#include <math.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

/* The vertex of active cell (i, j, k) with case code `code`: the mean of its
 * edge crossings, as a point p in [0, 1]^3 of the cell. The crossings are
 * strictly inside the cell's box, and so is their mean: if every crossed edge
 * lay on one face, the opposite face's corners and this face's would all be
 * on one side. `cubic` (a constant where inlined): the crossings of
 * ISOSURF_INTERP_CUBIC (the kernel's edge_crossing), else linear. */
static ISOSURF_ALWAYS_INLINE void cell_point(const dual_ctx *c, size_t i, size_t j, size_t k,
                                             unsigned code, int cubic, double p[3])
{
    double r[8], sum[3] = {0, 0, 0};
    int n = 0;
    c->mc.kernel->cell_values(&c->mc, i, j, k, r);
    for (int q = 0; q < 8; q++) {
        for (int a = 0; a < 3; a++) {
            int q1 = q | 1 << a;
            if (q1 == q || ((code >> q) & 1) == ((code >> q1) & 1))
                continue;
            double t;
            if (cubic)
                c->mc.kernel->edge_crossing(&c->mc, i + (size_t)(q & 1), j + (size_t)((q >> 1) & 1),
                                            k + (size_t)(q >> 2), a, &t, NULL);
            else
                t = grid_edge_clamp(r[q] / (r[q] - r[q1]));
            for (int b = 0; b < 3; b++)
                sum[b] += b == a ? t : (double)((q >> b) & 1);
            n++;
        }
    }
    for (int b = 0; b < 3; b++)
        p[b] = sum[b] / n;
}

/*
 * Constrained relaxation (see the header comment).
 *
 * Vertex v's cell: the vertices are the active cells in raster order, layer
 * by layer, so one more scan of the masks numbers them again (exactly; the
 * cell is not guessed from the rounded position). Neighbours: the triangles
 * come in pairs, the two of one quad, sharing its split diagonal; the other
 * four edges of the pair are the quad's, and each adds its ends to each
 * other's list (CSR, then sorted and deduplicated per vertex, so a vertex's
 * mean sums its neighbours in index order whatever the thread count).
 */

/* cell[v] = i + cx*(j + cy*k) of vertex v's cell. Returns the vertices found. */
static size_t sn_vertex_cells(const dual_ctx *c, uint8_t *m0, uint8_t *m1, uint8_t *col,
                              size_t *cell, size_t vertex_count)
{
    size_t nx = c->mc.nx, ny = c->mc.ny, nz = c->mc.nz, cx = nx - 1, cy = ny - 1, v = 0;
    c->mc.kernel->mask_plane(&c->mc, 0, m0);
    for (size_t k = 0; k + 1 < nz; k++) {
        c->mc.kernel->mask_plane(&c->mc, k + 1, m1);
        for (size_t j = 0; j < cy; j++) {
            column_codes(m0, m1, j, nx, col);
            for (size_t i = next_active_cell(col, 0, cx); i < cx;
                 i = next_active_cell(col, i + 1, cx)) {
                if (v < vertex_count)
                    cell[v] = i + cx * (j + cy * k);
                v++;
            }
        }
        uint8_t *t = m0;
        m0 = m1;
        m1 = t;
    }
    return v;
}

/* The quad edges of triangle pair t0 = 2q, t1 = 2q + 1: each triangle's
 * edges except the one both share. Calls add(a, b) for each. */
#define SN_QUAD_EDGES(idx, q, ADD)                                                                \
    do {                                                                                           \
        const uint32_t *t_ = (idx) + 6 * (q);                                                      \
        for (int h_ = 0; h_ < 2; h_++)                                                             \
            for (int e_ = 0; e_ < 3; e_++) {                                                       \
                uint32_t a_ = t_[3 * h_ + e_], b_ = t_[3 * h_ + (e_ + 1) % 3];                     \
                const uint32_t *o_ = t_ + 3 * (1 - h_);                                            \
                int ina_ = a_ == o_[0] || a_ == o_[1] || a_ == o_[2];                              \
                int inb_ = b_ == o_[0] || b_ == o_[1] || b_ == o_[2];                              \
                if (!(ina_ && inb_))                                                               \
                    ADD(a_, b_);                                                                   \
            }                                                                                      \
    } while (0)

static isosurf_status sn_relax(const dual_ctx *c, unsigned iterations, int threads,
                               const isosurf_allocator *alloc, isosurf_mesh *m,
                               isosurf_error *err)
{
    size_t nv = m->vertex_count, quads = m->triangle_count / 2;
    if (iterations == 0 || nv == 0 || quads == 0)
        return ISOSURF_OK;
    ISOSURF_ASSERT(m->triangle_count % 2 == 0);
    size_t nx = c->mc.nx, cx = nx - 1, cy = c->mc.ny - 1, plane = nx * c->mc.ny;
    size_t *cell = isosurf__alloc(alloc, nv * sizeof *cell);
    size_t *off = isosurf__calloc(alloc, nv + 1, sizeof *off);
    uint32_t *adj = isosurf__alloc(alloc, 8 * quads * sizeof *adj);
    size_t *fill = isosurf__alloc(alloc, nv * sizeof *fill);
    float *buf = isosurf__alloc(alloc, 3 * nv * sizeof *buf);
    uint8_t *m0 = isosurf__alloc(alloc, plane), *m1 = isosurf__alloc(alloc, plane);
    uint8_t *col = isosurf__alloc(alloc, nx + 8);
    isosurf_status st = ISOSURF_OK;
    if (!cell || !off || !adj || !fill || !buf || !m0 || !m1 || !col) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "extract: out of memory (relaxation)");
        goto done;
    }
    size_t found = sn_vertex_cells(c, m0, m1, col, cell, nv);
    ISOSURF_ASSERT(found == nv);
    (void)found;

    /* CSR of the quad edges, both directions, in quad order. */
    const uint32_t *idx = m->indices;
#define SN_COUNT(a, b) (off[(a) + 1]++, off[(b) + 1]++)
    for (size_t q = 0; q < quads; q++)
        SN_QUAD_EDGES(idx, q, SN_COUNT);
#undef SN_COUNT
    for (size_t v = 0; v < nv; v++) {
        off[v + 1] += off[v];
        fill[v] = off[v];
    }
#define SN_FILL(a, b) (adj[fill[(a)]++] = (b), adj[fill[(b)]++] = (a))
    for (size_t q = 0; q < quads; q++)
        SN_QUAD_EDGES(idx, q, SN_FILL);
#undef SN_FILL
    /* Sort and deduplicate each list in place; fill[v] = its new end. */
    ptrdiff_t snv = (ptrdiff_t)nv;
#ifdef _OPENMP
#pragma omp parallel for num_threads(threads) schedule(static)
#endif
    for (ptrdiff_t sv = 0; sv < snv; sv++) {
        size_t v = (size_t)sv, b = off[v], e = off[v + 1], n = b;
        for (size_t x = b + 1; x < e; x++) { /* insertion sort: a handful each */
            uint32_t key = adj[x];
            size_t y = x;
            while (y > b && adj[y - 1] > key) {
                adj[y] = adj[y - 1];
                y--;
            }
            adj[y] = key;
        }
        for (size_t x = b; x < e; x++)
            if (x == b || adj[x] != adj[n - 1])
                adj[n++] = adj[x];
        fill[v] = n;
    }

    float *cur = m->positions, *next = buf;
    for (unsigned it = 0; it < iterations; it++) {
#ifdef _OPENMP
#pragma omp parallel for num_threads(threads) schedule(static)
#endif
        for (ptrdiff_t sv = 0; sv < snv; sv++) {
            size_t v = (size_t)sv, b = off[v], e = fill[v];
            size_t at[3] = {cell[v] % cx, cell[v] / cx % cy, cell[v] / cx / cy};
            for (int a = 0; a < 3; a++) {
                double p = cur[3 * v + (size_t)a];
                if (e > b) {
                    double sum = 0;
                    for (size_t x = b; x < e; x++)
                        sum += cur[3 * (size_t)adj[x] + (size_t)a];
                    p = sum / (double)(e - b);
                }
                double s = c->mc.spacing[a], o = c->mc.origin[a];
                double lo = o + ((double)at[a] + ISOSURF_EDGE_MARGIN) * s;
                double hi = o + ((double)at[a] + 1.0 - ISOSURF_EDGE_MARGIN) * s;
                p = p < lo ? lo : p > hi ? hi : p;
                next[3 * v + (size_t)a] = (float)p;
            }
        }
        float *t = cur;
        cur = next;
        next = t;
    }
    if (cur != m->positions)
        memcpy(m->positions, cur, 3 * nv * sizeof *cur);
done:
    isosurf__free(alloc, cell);
    isosurf__free(alloc, off);
    isosurf__free(alloc, adj);
    isosurf__free(alloc, fill);
    isosurf__free(alloc, buf);
    isosurf__free(alloc, m0);
    isosurf__free(alloc, m1);
    isosurf__free(alloc, col);
    return st;
}
#undef SN_QUAD_EDGES

/* What sn_relax allocates for a mesh of that size (dual_grid.h). */
size_t isosurf__sn_relax_bytes(const void *vctx, const isosurf_extract_options *o, size_t vertices,
                      size_t triangles)
{
    const dual_ctx *c = vctx;
    if (o->sn.relax_iterations == 0)
        return 0;
    size_t per_vertex = 3 * sizeof(size_t) + 3 * sizeof(float), per_triangle = 4 * sizeof(uint32_t);
    size_t a, b, total;
    if (!isosurf_mul_size(vertices + 1, per_vertex, &a) ||
        !isosurf_mul_size(triangles, per_triangle, &b) || !isosurf_add_size(a, b, &total) ||
        !isosurf_add_size(total, 2 * c->mc.nx * c->mc.ny + c->mc.nx + 8, &total))
        return SIZE_MAX;
    return total;
}

/* Surface nets' vertex: the mean of the edge crossings, with the trilinear
 * blend of the corners' gradients as normal. */
static void sn_place(const dual_ctx *c, size_t i, size_t j, size_t k, unsigned code,
                     unsigned edges, double p[3], float normal[3])
{
    (void)edges; /* one vertex per cell: all of them */
    cell_point(c, i, j, k, code, 0, p);
    if (normal)
        isosurf__grid_cell_normal(&c->mc, i, j, k, p, normal);
}

/* The same with ISOSURF_INTERP_CUBIC's crossings (and, through the cubic
 * kernel's gradient, fourth-order corner gradients for the normal). */
static void sn_place_cubic(const dual_ctx *c, size_t i, size_t j, size_t k, unsigned code,
                           unsigned edges, double p[3], float normal[3])
{
    (void)edges;
    cell_point(c, i, j, k, code, 1, p);
    if (normal)
        isosurf__grid_cell_normal(&c->mc, i, j, k, p, normal);
}

isosurf_status isosurf__extract_sn(const isosurf_volume *v, double level, const extract_call *call,
                                  isosurf_mesh *out, isosurf_error *err)
{
    const isosurf_extract_options *o = &call->options;
    isosurf_allocator alloc = isosurf__allocator_resolve(o->allocator);
    dual_ctx *sc = isosurf__calloc(&alloc, 1, sizeof *sc);
    ISOSURF_RETURN_IF(!sc, err, ISOSURF_ERR_NO_MEMORY, "extract: out of memory");
    sc->place = o->interp == ISOSURF_INTERP_CUBIC ? sn_place_cubic : sn_place;
    isosurf_status st = isosurf__dual_grid_run(sc, v, level, call, out, err);
    if (st == ISOSURF_OK && out->vertex_count > 0 && o->sn.relax_iterations > 0) {
        st = sn_relax(sc, o->sn.relax_iterations, isosurf_thread_count(o->threads), &alloc, out,
                      err);
        if (st != ISOSURF_OK)
            isosurf_mesh_free(out);
    }
    isosurf__free(&alloc, sc);
    return st;
}

/*
 * dual_grid.c - the grid driver of the dual methods (dual_grid.h) on the
 * slab driver: the polygons dual to the crossed grid edges, as in surface
 * nets (Gibson 1998) and dual contouring (Ju et al. 2002). Surface nets
 * (surface_nets.c), dual contouring and manifold dual contouring
 * (dual_contouring.c) supply only where a cell's vertices go.
 *
 * One vertex per active cell (a cell whose eight corners are not all on one
 * side), or with components one per vertex slot of the cell. Every crossed
 * grid edge whose four surrounding cells are in the grid gives a quad of
 * those cells' vertices, split into two triangles along the diagonal that
 * maximises the worse triangle's quality (area over the sum of squared
 * sides, a smooth stand-in for the smallest angle), or with components a
 * fan of the dual polygon (emit_fan).
 *
 * Output order (what makes it thread-count independent): the vertices of
 * layer k (cells between planes k and k+1) are its active cells in raster
 * order (with components, each cell's slots in order: isosurf__dual_cell_slots_of).
 * Layer k's triangles are those of the quads of plane k's crossed x and y
 * edges (cells of layers k-1 and k; x edge before y edge at each sample,
 * samples in raster order), then of the crossed z edges between planes k and
 * k+1 (cells of layer k only), two per quad (n - 2 for a dual polygon of
 * n > 4 vertices, with components). A slab recomputes the ids and positions
 * of the layer below its first layer (owned by the previous slab) instead of
 * waiting for it: they follow from the pass-1 counts and the samples alone.
 */
#include "cell_rows.h"
#include "dual_grid.h"
#include "tri_quality.h"

#include <math.h>

/* One layer of cells: per vertex slot (cell i + j*(nx-1) times the slots per
 * cell, plus the component) a vertex id and a position relative to the grid
 * origin; with components, each cell's case code. */
typedef struct dual_layer {
    uint32_t *id;
    float *pos;
    uint8_t *code;
    size_t k; /* the layer's z index, with components */
} dual_layer;

/* Per thread: inside masks of three planes (k-1, k, k+1), one row of column
 * codes, and two layers of cells (k-1, k). */
typedef struct dual_scratch {
    uint8_t *col;
    uint8_t *mask[3];
    dual_layer layer[2];
} dual_scratch;

/* Vertex slots per cell: 1, or DUAL_MAX_SLOTS with components. */
static size_t slots_per_cell(const dual_ctx *c) { return c->components ? DUAL_MAX_SLOTS : 1; }

/*
 * The slots of the vertices that serve edge e of cell `cell` in layer l, the
 * cell at position r (0..3) of the edge's ring (plane_quads): one, or two
 * where the crossing lies in two pieces (dual_grid.h), in the order of the
 * ring. Ring positions 1 and 3 follow the cell before them across their face
 * normal to u, positions 0 and 2 across their face normal to v, so the piece
 * on that face comes first. Returns the number of slots.
 */
static inline int ring_slots(const dual_ctx *c, const dual_layer *l, size_t cell, int e, int r,
                             size_t out[2])
{
    if (!c->components) {
        out[0] = cell;
        return 1;
    }
    const dual_components *d = c->components;
    unsigned code = l->code[cell];
    size_t base = cell * DUAL_MAX_SLOTS, cx = c->mc.nx - 1;
    size_t pu = base + d->of_edge_u[code][e], pv = base + d->of_edge_v[code][e];
    unsigned b = isosurf__dual_border_mask(c, cell % cx, cell / cx, l->k);
    if (b) {
        dual_cell_slots s;
        isosurf__dual_cell_slots_of(d, code, b, &s);
        pu = base + s.slot_u[e];
        pv = base + s.slot_v[e];
    }
    out[0] = (r & 1) ? pu : pv;
    out[1] = (r & 1) ? pv : pu;
    return pu == pv ? 1 : 2;
}

static void dual_scratch_free(void *vctx, void *vs, const isosurf_allocator *a)
{
    (void)vctx;
    dual_scratch *s = vs;
    for (int p = 0; p < 3; p++)
        isosurf__free(a, s->mask[p]);
    for (int p = 0; p < 2; p++) {
        isosurf__free(a, s->layer[p].id);
        isosurf__free(a, s->layer[p].pos);
        isosurf__free(a, s->layer[p].code);
    }
    isosurf__free(a, s->col);
    isosurf__free(a, s);
}

static void *dual_scratch_new(void *vctx, const isosurf_allocator *a)
{
    const dual_ctx *c = vctx;
    size_t plane = c->mc.nx * c->mc.ny, cells = (c->mc.nx - 1) * (c->mc.ny - 1);
    size_t slots = cells * slots_per_cell(c);
    dual_scratch *s = isosurf__calloc(a, 1, sizeof *s);
    if (!s)
        return NULL;
    int ok = (s->col = isosurf__alloc(a, c->mc.nx + 8)) != NULL;
    for (int p = 0; p < 3; p++)
        ok &= (s->mask[p] = isosurf__alloc(a, plane)) != NULL;
    for (int p = 0; p < 2; p++) {
        /* zeroed: a cell a quad reads is a vertex of the mesh even where the
         * input changed under pass 2 (slab.h's emit) */
        ok &= (s->layer[p].id = isosurf__calloc(a, slots, sizeof(uint32_t))) != NULL;
        ok &= (s->layer[p].pos = isosurf__calloc(a, slots * 3, sizeof(float))) != NULL;
        if (c->components)
            ok &= (s->layer[p].code = isosurf__calloc(a, cells, 1)) != NULL;
    }
    if (!ok) { /* the struct was zeroed, so freeing the NULLs is fine */
        dual_scratch_free(vctx, s, a);
        return NULL;
    }
    return s;
}

/* Vertices of layer k: its active cells (times their components); with
 * components, also its extra triangles (count_split_edges). */
static size_t count_cells(const dual_ctx *c, size_t k, const uint8_t *m0, const uint8_t *m1,
                          uint8_t *col, size_t *here, size_t *above)
{
    size_t nx = c->mc.nx, ny = c->mc.ny, cx = nx - 1, n = 0;
    for (size_t j = 0; j + 1 < ny; j++) {
        column_codes(m0, m1, j, nx, col);
        if (!c->components) {
            for (size_t i = 0; i < cx; i++)
                n += (size_t)cell_is_active(col, i);
            continue;
        }
        for (size_t i = next_active_cell(col, 0, cx); i < cx; i = next_active_cell(col, i + 1, cx)) {
            unsigned code = column_pair_code(col, i);
            n += (size_t)isosurf__dual_cell_vertex_count(c, i, j, k, code);
            if (c->components->two_pieces[code])
                isosurf__dual_count_split_edges(c, i, j, k, code, here, above);
        }
    }
    return n;
}

/* Quads of plane k's crossed x edges (rows 1..ny-2) and y edges (columns
 * 1..nx-2): those with cells on both sides in y and z, or z and x. */
static size_t count_plane_quads(const dual_ctx *c, const uint8_t *m)
{
    size_t nx = c->mc.nx, ny = c->mc.ny, n = 0;
    for (size_t j = 0; j < ny; j++) {
        const uint8_t *r = m + j * nx;
        if (j >= 1 && j + 1 < ny)
            for (size_t i = 0; i + 1 < nx; i++)
                n += r[i] != r[i + 1];
        if (j + 1 < ny)
            for (size_t i = 1; i + 1 < nx; i++)
                n += r[i] != r[i + nx];
    }
    return n;
}

/* Quads of the crossed z edges between two planes, away from the x and y
 * borders. */
static size_t count_z_quads(const dual_ctx *c, const uint8_t *m0, const uint8_t *m1)
{
    size_t nx = c->mc.nx, ny = c->mc.ny, n = 0;
    for (size_t j = 1; j + 1 < ny; j++)
        for (size_t i = 1; i + 1 < nx; i++)
            n += m0[j * nx + i] != m1[j * nx + i];
    return n;
}

static void dual_count(void *vctx, void *vs, size_t k0, size_t k1, slab_counts *counts)
{
    const dual_ctx *c = vctx;
    dual_scratch *s = vs;
    uint8_t *m0 = s->mask[0], *m1 = s->mask[1];
    size_t below = 0; /* the layer below's extra triangles that are this layer's */
    c->mc.kernel->mask_plane(&c->mc, k0, m0);
    if (c->components && k0 > 0) {
        size_t unused = 0;
        c->mc.kernel->mask_plane(&c->mc, k0 - 1, s->mask[2]);
        count_cells(c, k0 - 1, s->mask[2], m0, s->col, &unused, &below);
    }
    for (size_t k = k0; k < k1; k++) {
        c->mc.kernel->mask_plane(&c->mc, k + 1, m1);
        size_t quads = count_z_quads(c, m0, m1), here = 0, above = 0;
        if (k >= 1)
            quads += count_plane_quads(c, m0);
        counts[k].vertices = count_cells(c, k, m0, m1, s->col, &here, &above);
        counts[k].triangles = 2 * quads + here + below;
        below = above;
        uint8_t *t = m0;
        m0 = m1;
        m1 = t;
    }
}

/*
 * Numbers the active cells of layer k (masks m0 = plane k, m1 = plane k+1)
 * from `first` in raster order, and fills id[] and pos[] for them. pos[] is
 * the vertex relative to sample (0, 0, 0), in world units: the diagonals are
 * chosen from it, so translating the grid changes no triangle (world
 * positions, rounded to float after adding the origin, would flip near-ties).
 * With `mesh`, also writes the vertices (and normals). This is the only place
 * positions are computed, so a layer recomputed by the slab above it gets
 * the same floats as its owner.
 */
static int layer_cells(const dual_ctx *c, size_t k, const uint8_t *m0, const uint8_t *m1,
                       uint8_t *col, size_t first, size_t end, dual_layer *l, isosurf_mesh *mesh)
{
    size_t nx = c->mc.nx, ny = c->mc.ny, cx = nx - 1, v = first, per = slots_per_cell(c);
    l->k = k;
    for (size_t j = 0; j + 1 < ny; j++) {
        if (v > end) /* more than pass 1 counted: at most a row past (dual_spare) */
            return 0;
        column_codes(m0, m1, j, nx, col);
        for (size_t i = next_active_cell(col, 0, cx); i < cx; i = next_active_cell(col, i + 1, cx)) {
            unsigned code = column_pair_code(col, i);
            size_t cell = j * cx + i, at[3] = {i, j, k};
            int parts = 1;
            dual_cell_slots border; /* filled where b != 0 */
            unsigned b = c->components ? isosurf__dual_border_mask(c, i, j, k) : 0;
            if (c->components) {
                l->code[cell] = (uint8_t)code;
                parts = c->components->count[code];
            }
            if (b) {
                isosurf__dual_cell_slots_of(c->components, code, b, &border);
                parts = border.count;
            }
            for (int part = 0; part < parts; part++) {
                unsigned edges = b ? border.edges[part]
                                 : c->components ? c->components->edges[code][part] : 0xfffu;
                double p[3];
                float *normal = mesh && c->mc.with_normals ? mesh->normals + 3 * v : NULL;
                c->place(c, i, j, k, code, edges, p, normal);
                size_t slot = cell * per + (size_t)part;
                double rel[3];
                for (int a = 0; a < 3; a++) {
                    rel[a] = ((double)at[a] + p[a]) * c->mc.spacing[a];
                    l->pos[3 * slot + (size_t)a] = (float)rel[a];
                }
                l->id[slot] = (uint32_t)v;
                if (mesh) {
                    float *out = mesh->positions + 3 * v;
                    for (int a = 0; a < 3; a++)
                        out[a] = (float)(c->mc.origin[a] + rel[a]);
                }
                v++;
            }
        }
    }
    return v == end;
}

/* Writes the two triangles of quad (q0, q1, q2, q3), counter-clockwise seen
 * from outside when `forward`, split along the better diagonal. */
static uint32_t *emit_quad(const uint32_t id[4], const float *p[4], int forward, uint32_t *out)
{
    uint32_t v[4];
    const float *x[4];
    for (int q = 0; q < 4; q++) {
        int s = forward ? q : 3 - q;
        v[q] = id[s];
        x[q] = p[s];
    }
    double a = tri_quality(x[0], x[1], x[2]), b = tri_quality(x[0], x[2], x[3]);
    double e = tri_quality(x[0], x[1], x[3]), f = tri_quality(x[1], x[2], x[3]);
    double d02 = a < b ? a : b, d13 = e < f ? e : f;
    /* At most one split can have a zero-area triangle (the four cells sit in
     * the four quadrants around the edge, so the points are never all on one
     * line), and that split is never chosen. Ties go to the diagonal from the
     * quad's first cell (x[0]). */
    if (d13 > d02) {
        out[0] = v[0], out[1] = v[1], out[2] = v[3];
        out[3] = v[1], out[4] = v[2], out[5] = v[3];
    } else {
        out[0] = v[0], out[1] = v[1], out[2] = v[2];
        out[3] = v[0], out[4] = v[2], out[5] = v[3];
    }
    return out + 6;
}

/* Writes the n - 2 triangles of the dual polygon id[0..n-1] (4 < n <= 8),
 * counter-clockwise seen from outside when `forward`: the fan from the
 * vertex whose worst triangle is best (ties to the first). Any fan keeps the
 * mesh manifold: a diagonal joins two pieces that share only this crossing,
 * so no other polygon has that edge. */
static uint32_t *emit_fan(const uint32_t *id, const float *const *p, int n, int forward,
                          uint32_t *out)
{
    uint32_t v[8];
    const float *x[8];
    for (int q = 0; q < n; q++) {
        int s = forward ? q : n - 1 - q;
        v[q] = id[s];
        x[q] = p[s];
    }
    int apex = 0;
    double best = -1;
    for (int a = 0; a < n; a++) {
        double worst = INFINITY;
        for (int t = 1; t + 1 < n; t++) {
            double q = tri_quality(x[a], x[(a + t) % n], x[(a + t + 1) % n]);
            worst = q < worst ? q : worst;
        }
        if (worst > best) {
            best = worst;
            apex = a;
        }
    }
    for (int t = 1; t + 1 < n; t++) {
        *out++ = v[apex];
        *out++ = v[(apex + t) % n];
        *out++ = v[(apex + t + 1) % n];
    }
    return out;
}

/* The dual polygon of one crossed edge: the slots of its ring's four cells
 * (layers l[r], cells cell[r], the edge numbered e[r] in each), as a quad or
 * (with pieces split at its crossing) a fan. */
static uint32_t *emit_ring(const dual_ctx *c, const dual_layer *const l[4], const size_t cell[4],
                           const int e[4], int forward, uint32_t *out)
{
    uint32_t id[8];
    const float *p[8];
    int n = 0;
    if (!c->components) { /* one vertex per cell: the quad of sn and dc */
        for (int r = 0; r < 4; r++) {
            id[r] = l[r]->id[cell[r]];
            p[r] = l[r]->pos + 3 * cell[r];
        }
        return emit_quad(id, p, forward, out);
    }
    for (int r = 0; r < 4; r++) {
        size_t q[2];
        int got = ring_slots(c, l[r], cell[r], e[r], r, q);
        for (int g = 0; g < got; g++, n++) {
            id[n] = l[r]->id[q[g]];
            p[n] = l[r]->pos + 3 * q[g];
        }
    }
    return n == 4 ? emit_quad(id, p, forward, out) : emit_fan(id, p, n, forward, out);
}

/*
 * The quads of plane k (mask m, cells of layer k-1 in id0/pos0 and of layer k
 * in id1/pos1). For an edge along axis a with u = a+1, v = a+2 (mod 3), the
 * quad's cells sit at (du, dv) = (-1,-1), (0,-1), (0,0), (-1,0) from the
 * edge's start: counter-clockwise around +a, which is outward when the start
 * sample is inside.
 */
static uint32_t *plane_quads(const dual_ctx *c, const uint8_t *m, const dual_layer *l0,
                             const dual_layer *l1, uint32_t *out, const uint32_t *end)
{
    size_t nx = c->mc.nx, ny = c->mc.ny, cx = nx - 1;
    for (size_t j = 0; j < ny && out <= end; j++) {
        const uint8_t *r = m + j * nx;
        int has_next_row = j + 1 < ny;
        for (size_t i = 0; i + 1 < nx; i++) {
            if (i + 9 <= nx && !differ8(r + i, r + i + 1) &&
                (!has_next_row || !differ8(r + i, r + i + nx))) {
                i += 7; /* no crossed x or y edge at samples i .. i+7 */
                continue;
            }
            if (j >= 1 && has_next_row && r[i] != r[i + 1]) {
                /* x edge: (dy, dz) -> cells (i, j-1, k-1), (i, j, k-1), (i, j, k), (i, j-1, k) */
                size_t lo = (j - 1) * cx + i, hi = j * cx + i;
                /* the edge is x edge (y, z) = (1,1), (0,1), (0,0), (1,0) of those cells */
                const dual_layer *ls[4] = {l0, l0, l1, l1};
                const size_t cells[4] = {lo, hi, hi, lo};
                static const int edges[4] = {3, 2, 0, 1};
                out = emit_ring(c, ls, cells, edges, r[i], out);
            }
            if (i >= 1 && has_next_row && r[i] != r[i + nx]) {
                /* y edge: (dz, dx) -> cells (i-1, j, k-1), (i-1, j, k), (i, j, k), (i, j, k-1) */
                size_t lo = j * cx + i - 1, hi = j * cx + i;
                /* y edge (x, z) = (1,1), (1,0), (0,0), (0,1) of those cells */
                const dual_layer *ls[4] = {l0, l1, l1, l0};
                const size_t cells[4] = {lo, lo, hi, hi};
                static const int edges[4] = {7, 5, 4, 6};
                out = emit_ring(c, ls, cells, edges, r[i], out);
            }
        }
    }
    return out;
}

/* The quads of the z edges between planes k (m0) and k+1 (m1), cells of
 * layer k: (dx, dy) -> (i-1, j-1), (i, j-1), (i, j), (i-1, j). */
static uint32_t *z_quads(const dual_ctx *c, const uint8_t *m0, const uint8_t *m1,
                         const dual_layer *l, uint32_t *out, const uint32_t *end)
{
    size_t nx = c->mc.nx, ny = c->mc.ny, cx = nx - 1;
    for (size_t j = 1; j + 1 < ny && out <= end; j++)
        for (size_t i = 1; i + 1 < nx; i++) {
            size_t at = j * nx + i;
            if (i + 9 <= nx && !differ8(m0 + at, m1 + at)) {
                i += 7;
                continue;
            }
            if (m0[at] == m1[at])
                continue;
            size_t c00 = (j - 1) * cx + i - 1, c10 = c00 + 1, c01 = c00 + cx, c11 = c01 + 1;
            /* z edge (x, y) = (1,1), (0,1), (0,0), (1,0) of those cells */
            const dual_layer *ls[4] = {l, l, l, l};
            const size_t cells[4] = {c00, c10, c11, c01};
            static const int edges[4] = {11, 10, 8, 9};
            out = emit_ring(c, ls, cells, edges, m0[at], out);
        }
    return out;
}

/* slab.h's spare: the checks above are once a row, in which a cell has at
 * most DUAL_MAX_SLOTS vertices and a sample's x, y and z edges six
 * triangles each (a fan of up to eight slots). */
static void dual_spare(const void *vctx, size_t *vertices, size_t *triangles)
{
    const dual_ctx *c = vctx;
    *vertices = c->mc.nx * DUAL_MAX_SLOTS;
    *triangles = c->mc.nx * 3 * 6;
}

/* Emits layers [k0, k1); returns nonzero where a layer is not what pass 1
 * counted (slab.h). */
static int dual_emit(void *vctx, void *vs, size_t k0, size_t k1, const size_t *voff,
                     const size_t *toff, isosurf_mesh *mesh)
{
    const dual_ctx *c = vctx;
    dual_scratch *s = vs;
    /* m[0], m[1], m[2]: planes k-1, k, k+1; l[0], l[1]: layers k-1, k. */
    uint8_t *m[3] = {s->mask[0], s->mask[1], s->mask[2]};
    dual_layer *l[2] = {&s->layer[0], &s->layer[1]};

    c->mc.kernel->mask_plane(&c->mc, k0, m[1]);
    if (k0 > 0) { /* the layer below belongs to the previous slab: recompute it */
        c->mc.kernel->mask_plane(&c->mc, k0 - 1, m[0]);
        if (voff[k0] > voff[k0 - 1] &&
            !layer_cells(c, k0 - 1, m[0], m[1], s->col, voff[k0 - 1], voff[k0], l[0], NULL))
            return 1;
    }
    for (size_t k = k0; k < k1; k++) {
        c->mc.kernel->mask_plane(&c->mc, k + 1, m[2]);
        /* Pass 1's counts say which layers are empty: no quad of an empty
         * layer's triangles can refer to a cell of an empty layer. */
        if (voff[k + 1] > voff[k] &&
            !layer_cells(c, k, m[1], m[2], s->col, voff[k], voff[k + 1], l[1], mesh))
            return 1;
        if (toff[k + 1] > toff[k]) {
            uint32_t *out = mesh->indices + 3 * toff[k], *end = mesh->indices + 3 * toff[k + 1];
            if (k >= 1)
                out = plane_quads(c, m[1], l[0], l[1], out, end);
            out = z_quads(c, m[1], m[2], l[1], out, end);
            if (out != end) /* not pass 1's count: the input changed */
                return 1;
        }
        uint8_t *tm = m[0];
        m[0] = m[1];
        m[1] = m[2];
        m[2] = tm;
        dual_layer *tl = l[0];
        l[0] = l[1];
        l[1] = tl;
    }
    return 0;
}

static const slab_method dual_slab_method = {
    .scratch_new = dual_scratch_new,
    .scratch_free = dual_scratch_free,
    .count = dual_count,
    .emit = dual_emit,
    .spare = dual_spare,
    .scratch_per_plane_sample = 35,
    .ctx_size = sizeof(dual_ctx),
    /* surface nets' relaxation, where the options ask for it (dc and mdc
     * ignore relax_iterations, but their estimate has always counted it) */
    .after_bytes = isosurf__sn_relax_bytes,
};

isosurf_status isosurf__dual_grid_run(dual_ctx *c, const isosurf_volume *v, double level,
                             const extract_call *call, isosurf_mesh *out, isosurf_error *err)
{
    const isosurf_extract_options *o = &call->options;
    isosurf_allocator alloc = isosurf__allocator_resolve(o->allocator);
    int with_normals = !(o->flags & ISOSURF_EXTRACT_NO_NORMALS);
    if (isosurf__grid_setup(&c->mc, v, level, o))
        return isosurf_mesh_alloc(out, 0, 0, with_normals, &alloc, err);
    isosurf__grid_part(&c->mc, call);
    return isosurf__slab_run(&dual_slab_method, c, c->mc.nz - 1, v->dims[0] * v->dims[1], with_normals,
                    call, out, err);
}


/*
 * mc.c - marching cubes (Lorensen & Cline 1987) on the slab driver, with the
 * face-consistent table of mc_table.c, and the cell loop that mc33 shares:
 * with `topological` set, cells whose case has an ambiguous face or several
 * cycles are analysed (mc33_topology.c, mc33_plan.c) instead of looked up.
 *
 * Output order (what makes it thread-count independent): vertices of plane
 * k's x edges in raster order, then its y edges in raster order, then the z
 * edges between planes k and k+1 in raster order, then (mc33) the
 * vertices inside the cells of layer k in cell order, for k = 0, 1, ...; the
 * last layer also owns the x and y edges of the last plane, before its
 * interior vertices. Triangles follow the cells in raster order, each cell's
 * in table (or plan) order.
 *
 * Per thread the emit pass keeps, for the two planes of the current layer,
 * the inside masks as bit rows (bit_rows.h) and a vertex id per x, y and z
 * edge (u32, in one block of MC_ID_STRIDE ids per plane sample, mc_cells.h),
 * so a cell's twelve edge ids sit at fixed offsets from its sample's ids. A
 * slab recomputes the ids of the plane above its last layer (owned by the
 * next slab) instead of waiting for it: the ids follow from the pass-1
 * counts alone.
 *
 * Pass 1 counts a layer's triangles without visiting its cells: a cell
 * with no ambiguous face and not two lone opposite corners has its crossed
 * edges less two triangles, so the layer's count is the sum of its cells'
 * crossed edges (from the edge counts) less two per active cell, corrected
 * at the few other cells (bit_slow_cells, one word expression per 64 cells),
 * which mc33 works out there.
 *
 * Pass 2's cell loop: a cell row's active cells are one word
 * expression of the four sample rows around it (bit_active_cells, made for
 * a whole layer at once by layer_active), and an active cell's case code,
 * in pair order (mc_cells.h), is two nibbles of the pair rows of its planes
 * (bit_rows.h: rows j and j + 1 interleaved, made once per plane with pdep
 * where it is fast), or else gathered from the four bit rows and permuted.
 * The table in pair order gives the triangle count, and each triangle
 * corner as an offset into the id block. Layers without a crossed edge are
 * skipped.
 *
 * Pass 1 also notes which plane rows lie wholly on one side (row_kind,
 * ny bytes per plane), so pass 2 masks those without reading the volume
 * again, and the per-row loops of both passes (edge counts and ids, pair
 * rows, cells) skip the rows and cell rows with nothing crossed: like Flying
 * Edges' trimmed rows, it pays where the surface is small.
 */
#include "bit_rows.h"
#include "cap.h"
#include "mc33_cells.h"
#include "mc_cells.h"
#include "mc_edges.h"
#include "methods.h"

#include <string.h>

/* mc and mc33's context: the kernels' (first, so that the kernels and the
 * cap take it as an mc_ctx) and the cell loop's tables. */
typedef struct cube_ctx {
    mc_ctx mc;
    int pair_rows; /* case codes from pair rows (pdep), else per cell */
    int emit_avx512; /* with pair rows: table cells by emit_avx512.c */
    mc_cells cells;
    slow_cache slow; /* mc33 */
    mc33_case cases[256]; /* mc33: what each code's decisions need (mc33.h) */
} cube_ctx;

/* What the cell loops below are specialised for: each is inlined
 * once per combination, with the flags a constant there, so the tests fold
 * away. */
enum loop_flags {
    LOOP_TOPOLOGICAL = 1u, /* mc33: slow cells get their plans (mc33_cells.h) */
    LOOP_PAIR_ROWS = 2u,   /* case codes from the pair rows (bit_rows.h) */
    LOOP_AVX512 = 4u,      /* table cells by emit_avx512.c (with pair rows only) */
};

/* Rows [first, end) (empty: first == end). */
typedef struct row_range {
    size_t first, end;
} row_range;

typedef struct mc_scratch {
    uint8_t *bytes;    /* one row of 0/1 bytes, nx + 8 (masks without AVX2) */
    edge_list pending[2]; /* x and y edges of a plane, or z edges of a layer */
    uint64_t *bits[2]; /* inside masks of the layer's two planes (bit_rows.h) */
    uint64_t *pairs[2]; /* their pair rows (bit_rows.h), with pair_rows */
    uint64_t *active;  /* the layer's active cells (layer_active) */
    uint64_t *slow;    /* pass 1: its slow cells (bit_slow_cells) */
    const uint8_t *kind[2]; /* the ROW_* of each row of the two planes */
    uint8_t *own_kind[2];   /* where pass 1 keeps those of a plane it does not own */
    uint8_t *live;     /* per cell row of the layer: can hold an active cell */
    row_range span;    /* the cell rows from the first live one to the last */
    uint32_t *ids;     /* vertex ids, MC_ID_STRIDE per plane sample (mc_cells.h) */
    plan_memo *memo;   /* mc33 only */
    /* mc33, pass 1: the records of the layer being counted (slow_cache) */
    layer_records records;
    const isosurf_allocator *alloc;
} mc_scratch;

static void mc_scratch_free(void *vctx, void *vs, const isosurf_allocator *a)
{
    (void)vctx;
    mc_scratch *s = vs;
    for (int p = 0; p < 2; p++) {
        isosurf__free(a, s->bits[p]);
        isosurf__free(a, s->pairs[p]);
    }
    isosurf__free(a, s->active);
    isosurf__free(a, s->slow);
    for (int p = 0; p < 2; p++)
        isosurf__free(a, s->own_kind[p]);
    isosurf__free(a, s->live);
    isosurf__free(a, s->ids);
    isosurf__free(a, s->bytes);
    isosurf__free(a, s->memo);
    isosurf__free(a, s->records.bytes);
    isosurf__free(a, s);
}

static void *mc_scratch_new(void *vctx, const isosurf_allocator *a)
{
    const cube_ctx *x = vctx;
    const mc_ctx *c = &x->mc;
    size_t plane = c->nx * c->ny, words = bit_row_words(c->nx) * c->ny;
    size_t pair_words = bit_pair_words(c->nx) * c->ny;
    mc_scratch *s = isosurf__calloc(a, 1, sizeof *s);
    if (!s)
        return NULL;
    s->alloc = a;
    int ok = (s->bytes = isosurf__alloc(a, c->nx + 8)) != NULL;
    for (int p = 0; p < 2; p++) {
        /* one word past the plane, 0, read by layer_active */
        ok &= (s->bits[p] = isosurf__alloc(a, (words + 1) * sizeof(uint64_t))) != NULL;
        if (s->bits[p])
            s->bits[p][words] = 0;
        if (x->pair_rows)
            ok &= (s->pairs[p] = isosurf__alloc(a, pair_words * sizeof(uint64_t))) != NULL;
        ok &= (s->own_kind[p] = isosurf__alloc(a, c->ny)) != NULL;
    }
    ok &= (s->live = isosurf__alloc(a, c->ny)) != NULL;
    /* emit_avx512.c loads 16 ids from a cell's sample in row j + 1 */
    ok &= (s->ids = isosurf__alloc(a, (MC_ID_STRIDE * plane + 16) * sizeof(uint32_t))) != NULL;
    ok &= (s->active = isosurf__alloc(a, words * sizeof(uint64_t))) != NULL;
    ok &= (s->slow = isosurf__alloc(a, words * sizeof(uint64_t))) != NULL;
    if (c->topological)
        ok &= (s->memo = isosurf__mc33_memo_new(a)) != NULL;
    if (!ok) { /* the struct was zeroed, so freeing the NULLs is fine */
        mc_scratch_free(vctx, s, a);
        return NULL;
    }
    return s;
}

/* The ROW_* of each row of a plane's mask. */
static void classify_rows(const mc_ctx *c, const uint64_t *bits, uint8_t *kind)
{
    size_t nx = c->nx, rw = bit_row_words(nx), nw = (nx + 63) / 64;
    uint64_t last = bit_cell_mask(nx + 1, nw - 1); /* the samples of the last word */
    for (size_t j = 0; j < c->ny; j++) {
        const uint64_t *r = bits + j * rw;
        uint64_t any = r[nw - 1], all = ~0ull;
        for (size_t w = 0; w + 1 < nw; w++) {
            any |= r[w];
            all &= r[w];
        }
        kind[j] = !any ? ROW_OUTSIDE : all == ~0ull && r[nw - 1] == last ? ROW_INSIDE : ROW_MIXED;
    }
}

/* Plane k's mask in pass 2, from its row kinds: rows on one side are set
 * without reading the volume, each run of crossed rows is masked in one
 * call. The same bits as pass 1's. */
static void mask_known_plane(const mc_ctx *c, mc_scratch *s, size_t k, int b)
{
    size_t nx = c->nx, ny = c->ny, rw = bit_row_words(nx);
    const uint8_t *kind = c->row_kind + k * ny;
    uint64_t *bits = s->bits[b];
    s->kind[b] = kind;
    for (size_t j = 0; j < ny;) {
        if (kind[j] == ROW_MIXED) {
            size_t end = j + 1;
            while (end < ny && kind[end] == ROW_MIXED)
                end++;
            c->kernel->mask_bits(c, k, j, end, s->bytes, bits);
            j = end;
            continue;
        }
        bit_row_fill(bits + j * rw, nx, rw, kind[j] == ROW_INSIDE);
        j++;
    }
}

/* Pass 1's mask of plane k into buffer b, and its row kinds: into row_kind
 * if this slab owns the plane (`owned`: each plane's kinds are written by
 * one slab only), else into the scratch. */
static void mask_counted_plane(const mc_ctx *c, mc_scratch *s, size_t k, int owned, int b)
{
    uint8_t *kind = owned ? c->row_kind + k * c->ny : s->own_kind[b];
    c->kernel->mask_bits(c, k, 0, c->ny, s->bytes, s->bits[b]);
    classify_rows(c, s->bits[b], kind);
    s->kind[b] = kind;
}

/* live[j] = 0 where the cells between rows j and j + 1 of planes with row
 * kinds k0 and k1 all lie on one side (all four rows on the same side);
 * returns the cell rows from the first live one to the last. */
static row_range layer_live(const mc_ctx *c, const uint8_t *k0, const uint8_t *k1, uint8_t *live)
{
    row_range span = {0, 0};
    for (size_t j = 0; j + 1 < c->ny; j++) {
        live[j] = !(rows_same_side(k0[j], k0[j + 1]) && rows_same_side(k0[j], k1[j]) &&
                    rows_same_side(k1[j], k1[j + 1]));
        if (live[j]) {
            span.first = span.end ? span.first : j;
            span.end = j + 1;
        }
    }
    return span;
}

/* Crossed edges of row d = a ^ b (the samples that differ) at its two ends:
 * sample 0 and sample nx - 1 (the same one, twice, if nx = 1). */
static inline size_t row_end_bits(const uint64_t *a, const uint64_t *b, size_t nx)
{
    size_t last = nx - 1;
    return ((a[0] ^ b[0]) & 1u) + (((a[last / 64] ^ b[last / 64]) >> (last % 64)) & 1u);
}

/* The crossed x and y edges of one plane, and those on its border: x edges
 * of rows 0 and ny - 1, y edges of columns 0 and nx - 1 (a row or column
 * that is both counts twice). Pass 1 needs the border ones for
 * layer_edge_incidences. */
typedef struct plane_edges {
    size_t x, y, x_border, y_border;
} plane_edges;

/* The plane_edges of a plane (rows of kinds `kind`). */
ISOSURF_HOT static plane_edges count_plane_edges(const mc_ctx *c, const uint64_t *p,
                                                 const uint8_t *kind)
{
    plane_edges e = {0, 0, 0, 0};
    size_t nx = c->nx, ny = c->ny, rw = bit_row_words(nx);
    for (size_t j = 0; j < ny; j++) {
        const uint64_t *r = p + j * rw;
        if (kind[j] == ROW_MIXED) {
            size_t n = 0;
            for (size_t w = 0; w + 1 < rw; w++)
                n += bit_count(bit_x_crossings(r, w, bit_cell_mask(nx, w)));
            e.x += n;
            e.x_border += n * ((size_t)(j == 0) + (size_t)(j + 1 == ny));
        }
        if (j + 1 < ny && !rows_same_side(kind[j], kind[j + 1])) {
            for (size_t w = 0; w + 1 < rw; w++)
                e.y += bit_count(r[w] ^ r[w + rw]);
            e.y_border += row_end_bits(r, r + rw, nx);
        }
    }
    return e;
}

/* Samples that differ between two planes (rows of kinds k0, k1): the
 * crossed z edges, and in *cell_sum the sum over the layer's cells of the
 * z edges that each has (cells i - 1 and i of cell rows j - 1 and j). */
ISOSURF_HOT static size_t count_plane_diff(const mc_ctx *c, const uint64_t *p0, const uint64_t *p1,
                                           const uint8_t *k0, const uint8_t *k1,
                                           size_t *cell_sum)
{
    size_t n = 0, sum = 0, nx = c->nx, ny = c->ny, rw = bit_row_words(nx);
    for (size_t j = 0; j < ny; j++) {
        if (rows_same_side(k0[j], k1[j]))
            continue;
        size_t row = 0;
        for (size_t w = j * rw; w < (j + 1) * rw; w++)
            row += bit_count(p0[w] ^ p1[w]);
        n += row;
        size_t cell_rows = (size_t)(j > 0) + (size_t)(j + 1 < ny);
        sum += cell_rows * (2 * row - row_end_bits(p0 + j * rw, p1 + j * rw, nx));
    }
    *cell_sum = sum;
    return n;
}

/* The sum over the cells of a layer of their crossed edges, each crossed
 * edge once per cell of the layer that it bounds: an x edge of row j is in
 * cell rows j - 1 and j, a y edge of column i in cells i - 1 and i, so
 * twice each but on the border (z edges: z_cell_sum of count_plane_diff). */
static size_t layer_edge_incidences(const plane_edges *e0, const plane_edges *e1,
                                    size_t z_cell_sum)
{
    return 2 * (e0->x + e0->y + e1->x + e1->y) - e0->x_border - e0->y_border - e1->x_border -
           e1->y_border + z_cell_sum;
}

/* The sample rows around cell row j of the layer between planes m0, m1. */
static inline bit_cell_rows cell_rows_at(const uint64_t *m0, const uint64_t *m1, size_t j,
                                         size_t rw)
{
    bit_cell_rows q = {{m0 + j * rw, m0 + (j + 1) * rw, m1 + j * rw, m1 + (j + 1) * rw}};
    return q;
}

/* bit_active_cells of the cell rows `span` of the layer between planes m0
 * and m1 into act[j * rw + w], and with `slow` (a constant where it is
 * inlined) bit_slow_cells into slow[j * rw + w]: one flat pass over the
 * planes (x fastest, across the row ends) that vectorises, then the words
 * past each row's cells cleared. Reads the zero word after each plane. */
static ISOSURF_ALWAYS_INLINE void layer_cells(const mc_ctx *c, const uint64_t *restrict m0,
                                              const uint64_t *restrict m1, row_range span,
                                              uint64_t *restrict act, uint64_t *restrict slow)
{
    size_t nx = c->nx, rw = bit_row_words(nx), n = (span.end - span.first) * rw;
    const uint64_t *a = m0 + span.first * rw, *b = a + rw, *d = m1 + span.first * rw, *e = d + rw;
    act += span.first * rw;
    if (slow)
        slow += span.first * rw;
    for (size_t f = 0; f < n; f++) {
        uint64_t any = a[f] | b[f] | d[f] | e[f], all = a[f] & b[f] & d[f] & e[f];
        uint64_t any_n = a[f + 1] | b[f + 1] | d[f + 1] | e[f + 1];
        uint64_t all_n = a[f + 1] & b[f + 1] & d[f + 1] & e[f + 1];
        act[f] = (any | (any >> 1) | (any_n << 63)) & ~(all & ((all >> 1) | (all_n << 63)));
        if (slow) {
            const uint64_t v[2][4] = {
                {a[f], b[f], d[f], e[f]},
                {(a[f] >> 1) | (a[f + 1] << 63), (b[f] >> 1) | (b[f + 1] << 63),
                 (d[f] >> 1) | (d[f + 1] << 63), (e[f] >> 1) | (e[f + 1] << 63)}};
            slow[f] = bit_slow_cells(v);
        }
    }
    uint64_t last = bit_cell_mask(nx, rw - 2);
    for (size_t j = 0; j < span.end - span.first; j++) {
        act[j * rw + rw - 2] &= last;
        act[j * rw + rw - 1] = 0;
        if (slow) {
            slow[j * rw + rw - 2] &= last;
            slow[j * rw + rw - 1] = 0;
        }
    }
}

ISOSURF_HOT static void layer_active(const mc_ctx *c, const uint64_t *restrict m0,
                                     const uint64_t *restrict m1, row_range span,
                                     uint64_t *restrict act)
{
    layer_cells(c, m0, m1, span, act, NULL);
}

ISOSURF_HOT static void layer_active_slow(const mc_ctx *c, const uint64_t *restrict m0,
                                          const uint64_t *restrict m1, row_range span,
                                          uint64_t *restrict act, uint64_t *restrict slow)
{
    layer_cells(c, m0, m1, span, act, slow);
}

/* Pair rows [first, end) of buffer b's plane. */
static void pair_rows(const mc_ctx *c, mc_scratch *s, int b, size_t first, size_t end)
{
    size_t rw = bit_row_words(c->nx), pw = bit_pair_words(c->nx);
    if (first < end)
        isosurf__mc_pair_plane_bmi2(s->bits[b] + first * rw, s->kind[b] + first, c->nx, end - first + 1,
                           s->pairs[b] + first * pw);
}

/* Makes the pair rows of buffer b's plane for the layer's span, those of
 * made[b] being made (the span of the other layer the plane is in). */
static void make_pairs(const mc_ctx *c, mc_scratch *s, int b, row_range made[2])
{
    row_range want = s->span, *have = &made[b];
    if (have->first == have->end) {
        pair_rows(c, s, b, want.first, want.end);
        *have = want;
        return;
    }
    /* the rows below and above what is made (both ranges, and any gap) */
    if (want.first < have->first)
        pair_rows(c, s, b, want.first, have->first);
    if (want.end > have->end)
        pair_rows(c, s, b, have->end, want.end);
    have->first = want.first < have->first ? want.first : have->first;
    have->end = want.end > have->end ? want.end : have->end;
}

/* The pair-order case code of the active cell at bit b of word w of a cell
 * row: from the pair rows of its planes (pw0, pw1: their bytes of word w),
 * or from its bit rows q. */
static ISOSURF_ALWAYS_INLINE unsigned cell_code(int pairs, const bit_cell_rows *q,
                                                const uint8_t *pw0, const uint8_t *pw1, size_t w,
                                                unsigned b)
{
    if (pairs)
        return bit_pair_code(pw0, pw1, b);
    return mc_pair_order(bit_cell_code(q, w, b));
}

/* Byte of pair row pr at the start of word w's cells. */
static inline const uint8_t *pair_bytes(const uint64_t *pr, size_t w)
{
    return (const uint8_t *)pr + 16 * w;
}

/*
 * Pass 1's triangle count of layer k (planes in buffers below and below ^ 1), from
 * the layer's edge `incidences` (layer_edge_incidences), and mc33's
 * interior vertices in *interior. Without an ambiguous face or two
 * lone opposite corners (bit_slow_cells), a cell's surface is one polygon
 * through its crossed edges, so the table gives it those edges less two
 * triangles (test_mc_cells checks every case of both tables). The layer's
 * count is then the sum over its cells of their crossed edges, less two per
 * active cell, corrected at the few slow cells: no loop over the active
 * cells. Slow cells are visited in raster order, so mc33's plans are
 * recorded in the order pass 2 reads them (their codes from the bit rows:
 * pass 1 makes no pair rows). `flags`: LOOP_TOPOLOGICAL or 0.
 */
static ISOSURF_ALWAYS_INLINE size_t count_cells(const cube_ctx *x, mc_scratch *s, size_t k,
                                                int below, unsigned flags, size_t incidences,
                                                size_t *interior)
{
    const int topological = (flags & LOOP_TOPOLOGICAL) != 0;
    const mc_ctx *c = &x->mc;
    size_t nx = c->nx, rw = bit_row_words(nx), active = 0;
    const uint64_t *m0 = s->bits[below], *m1 = s->bits[below ^ 1];
    for (size_t f = s->span.first * rw; f < s->span.end * rw; f++)
        active += bit_count(s->active[f]);
    /* the slow cells' triangles less their (edges - 2), counted below */
    ptrdiff_t excess = 0;
    const uint8_t *count = x->cells.triangle_count, *edges = x->cells.edge_count;
    for (size_t j = s->span.first; j < s->span.end; j++) {
        if (!s->live[j])
            continue;
        bit_cell_rows q = cell_rows_at(m0, m1, j, rw);
        for (size_t w = 0; w + 1 < rw; w++) {
            for (uint64_t slow = s->slow[j * rw + w]; slow; slow &= slow - 1) {
                unsigned b = bit_lowest(slow);
                unsigned code = mc_pair_order(bit_cell_code(&q, w, b));
                ptrdiff_t n = count[code];
                if (topological && !n) {
                    mc33_plan plan;
                    isosurf__mc33_cell_plan(c, x->cases, s->memo, 64 * w + b, j, k, mc_pair_order(code),
                                   &plan);
                    if (s->records.complete)
                        isosurf__mc33_record_plan(&s->records, s->alloc, nx * c->ny, &plan);
                    n = plan.triangle_count;
                    *interior += (size_t)plan.interior_count;
                }
                excess += n - ((ptrdiff_t)edges[code] - 2);
            }
        }
    }
    return (size_t)((ptrdiff_t)(incidences - 2 * active) + excess);
}

/* With the index's slab classes: the ROW_* of every row of layer k's two
 * planes if both lie in slabs of blocks wholly on one side, the same side
 * (nothing in the layer is crossed), else -1. */
static int uniform_layer(const mc_ctx *c, size_t k)
{
    if (!c->slab_class)
        return -1;
    int a = c->slab_class[k / VOLUME_INDEX_BZ], b = c->slab_class[(k + 1) / VOLUME_INDEX_BZ];
    if (a != b || a == BLOCK_MIXED)
        return -1;
    return a == BLOCK_INSIDE ? ROW_INSIDE : ROW_OUTSIDE;
}

ISOSURF_HOT static void mc_count(void *vctx, void *vs, size_t k0, size_t k1, slab_counts *counts)
{
    cube_ctx *x = vctx;
    mc_ctx *c = &x->mc;
    mc_scratch *s = vs;
    int below = 0;                            /* buffer of plane k */
    size_t held[2] = {SIZE_MAX, SIZE_MAX}; /* the plane in each buffer */
    plane_edges edges[2];                  /* and its crossed edges */
    /* this slab owns planes k0 .. k1 - 1, and the last plane if it has it */
    for (size_t k = k0; k < k1; k++) {
        int last = k + 2 == c->nz, top_owned = k + 1 < k1 || last;
        int side = uniform_layer(c, k);
        if (side >= 0) { /* nothing to mask or count: the row kinds are known */
            if (k == k0)
                memset(c->row_kind + k * c->ny, side, c->ny);
            if (top_owned)
                memset(c->row_kind + (k + 1) * c->ny, side, c->ny);
            c->plane_xy[k] = c->plane_x[k] = c->layer_z[k] = 0;
            counts[k].vertices = counts[k].triangles = 0;
            if (last)
                c->plane_xy[k + 1] = c->plane_x[k + 1] = 0;
            continue;
        }
        if (held[below] != k) { /* the first layer, or one after skipped layers */
            mask_counted_plane(c, s, k, 1, below);
            edges[below] = count_plane_edges(c, s->bits[below], s->kind[below]);
            held[below] = k;
        }
        int above = below ^ 1;
        mask_counted_plane(c, s, k + 1, top_owned, above);
        edges[above] = count_plane_edges(c, s->bits[above], s->kind[above]);
        held[above] = k + 1;
        const uint64_t *m0 = s->bits[below], *m1 = s->bits[above];
        size_t xy = edges[below].x + edges[below].y, z_cells, tris = 0, interior = 0;
        size_t z = count_plane_diff(c, m0, m1, s->kind[below], s->kind[above], &z_cells);
        /* No crossed edge in plane k nor between k and k + 1 (so none in
         * k + 1 either): every cell is on one side. */
        if (xy + z) {
            s->span = layer_live(c, s->kind[below], s->kind[above], s->live);
            layer_active_slow(c, m0, m1, s->span, s->active, s->slow);
        }
        s->records.length = 0;
        s->records.complete = x->slow.block != NULL;
        if (xy + z) {
            size_t incidences = layer_edge_incidences(&edges[below], &edges[above], z_cells);
            tris = c->topological
                       ? count_cells(x, s, k, below, LOOP_TOPOLOGICAL, incidences, &interior)
                       : count_cells(x, s, k, below, 0, incidences, &interior);
        }
        if (s->records.complete)
            isosurf__mc33_keep_records(&x->slow, &s->records, k);
        c->plane_x[k] = edges[below].x;
        c->plane_xy[k] = xy;
        c->layer_z[k] = z;
        counts[k].vertices = xy + z + interior;
        counts[k].triangles = tris;
        if (last) { /* the last layer also owns the top plane */
            c->plane_x[k + 1] = edges[above].x;
            c->plane_xy[k + 1] = edges[above].x + edges[above].y;
            counts[k].vertices += c->plane_xy[k + 1];
        }
        below = above;
    }
}

/* Whether a whole record of pass 1 (mc33_record_read) lies at rec, before
 * `end`, with counts a plan can have: pass 2 may find more slow cells than
 * pass 1 kept where the input changed. */
static int record_fits(const uint8_t *rec, const uint8_t *end)
{
    if (end - rec < 2 || rec[0] > MC33_MAX_TRIANGLES || rec[1] > MC33_MAX_INTERIOR)
        return 0;
    size_t bytes = 2 + 3 * (size_t)rec[0] + 3 * sizeof(double) * rec[1];
    return (size_t)(end - rec) >= bytes;
}

/* mc33's slow cell (64 w + b, j) of layer k, case `code`: its plan (pass 1's
 * record at *rec, else worked out again), interior vertices and triangles.
 * NULL where it disagrees with pass 1 (the input changed). Out of line: slow
 * cells are few, and the table cells' loop keeps its registers. */
static __attribute__((noinline)) uint32_t *
slow_cell(const cube_ctx *x, mc_scratch *s, size_t w, unsigned b, size_t j, size_t k,
          unsigned code, const uint32_t *word_ids, const uint8_t **rec, const uint8_t *rec_end,
          size_t *interior_first, size_t vertex_end, isosurf_mesh *mesh, uint32_t *out)
{
    size_t i = 64 * w + b;
    const uint32_t *at = word_ids + MC_ID_STRIDE * b;
    const mc_ctx *c = &x->mc;
    const ptrdiff_t *edge = x->cells.edge[k & 1];
    mc33_plan plan;
    const uint8_t *tri; /* 3 refs a triangle */
    unsigned nt, ni;
    if (*rec) {
        if (!record_fits(*rec, rec_end))
            return NULL;
        *rec = mc33_record_read(*rec, &plan, &nt, &ni, &tri);
    } else {
        isosurf__mc33_cell_plan(c, x->cases, s->memo, i, j, k, mc_pair_order(code), &plan);
        nt = (unsigned)plan.triangle_count;
        ni = (unsigned)plan.interior_count;
        tri = plan.triangles[0];
    }
    size_t first = *interior_first;
    if (ni > vertex_end - first) /* more than pass 1 counted */
        return NULL;
    for (unsigned t = 0; t < ni; t++)
        isosurf__mc33_interior_vertex(c, i, j, k, plan.interior[t], first + t, mesh);
    *interior_first = first + ni;
    for (unsigned t = 0; t < 3 * nt; t++) {
        unsigned ref = tri[t];
        if (ref >= 12 + ni) /* not a plan: past pass 1's records */
            return NULL;
        *out++ = ref < 12 ? at[edge[ref]] : (uint32_t)(first + (ref - 12));
    }
    return out;
}

/* Emits the triangles of layer k (planes in buffers below and below ^ 1)
 * from the id block from `out` on, up to `end` (the layer's last), and
 * returns the end of what it wrote. `flags`: LOOP_PAIR_ROWS, LOOP_AVX512
 * and LOOP_TOPOLOGICAL. Where the input changed under pass 2 (slab.h) it
 * stops within a cell row past `end` (mc_spare), or returns NULL where mc33's
 * interior vertices would pass the layer's (`vertex_end`) or pass 1's
 * records run out. */
static ISOSURF_ALWAYS_INLINE uint32_t *emit_cells(const cube_ctx *x, mc_scratch *s, size_t k,
                                                  int below, unsigned flags,
                                                  size_t interior_first, size_t vertex_end,
                                                  isosurf_mesh *mesh, uint32_t *out,
                                                  const uint32_t *end)
{
    const int pairs = (flags & LOOP_PAIR_ROWS) != 0, simd = (flags & LOOP_AVX512) != 0;
    const int topological = (flags & LOOP_TOPOLOGICAL) != 0;
    const mc_ctx *c = &x->mc;
    size_t nx = c->nx, rw = bit_row_words(nx), pw = bit_pair_words(nx);
    const uint64_t *m0 = s->bits[below], *m1 = s->bits[below ^ 1];
    const mc_cell_ids *table = x->cells.ids[k & 1];
    /* pass 1's plans of this layer's slow cells, if kept (slow_cache) */
    const uint8_t *rec = topological ? mc33_kept_records(&x->slow, k) : NULL;
    const uint8_t *rec_end = rec ? x->slow.block + x->slow.capacity : NULL;
    for (size_t j = s->span.first; j < s->span.end; j++) {
        if (!s->live[j])
            continue;
        const uint32_t *row = s->ids + MC_ID_STRIDE * j * nx;
        bit_cell_rows q = cell_rows_at(m0, m1, j, rw);
        const uint64_t *pr0 = pairs ? s->pairs[below] + j * pw : NULL;
        const uint64_t *pr1 = pairs ? s->pairs[below ^ 1] + j * pw : NULL;
        for (size_t w = 0; w + 1 < rw; w++) {
            uint64_t act = s->active[j * rw + w];
            if (!act)
                continue;
            const uint8_t *pw0 = pairs ? pair_bytes(pr0, w) : NULL;
            const uint8_t *pw1 = pairs ? pair_bytes(pr1, w) : NULL;
            const uint32_t *word_ids = row + MC_ID_STRIDE * 64 * w;
            while (act) {
                if (simd) { /* the table's cells up to the next slow one */
                    act = isosurf__mc_emit_word_avx512(&x->cells, (int)(k & 1), word_ids,
                                              MC_ID_STRIDE * nx, pw0, pw1, act, &out, end);
                } else {
                    /* The cells the table is right for, in a loop without
                     * calls (so that its values can stay in registers). */
                    do {
                        unsigned b = bit_lowest(act), code = cell_code(pairs, &q, pw0, pw1, w, b);
                        const mc_cell_ids *t = &table[code];
                        if (topological && !t->count)
                            break; /* a case the table is not right for */
                        /* an active cell has at least one triangle */
                        const uint32_t *at = word_ids + MC_ID_STRIDE * b;
                        const ptrdiff_t *e = t->off;
                        uint32_t *stop = out + t->count;
                        do {
                            out[0] = at[e[0]];
                            out[1] = at[e[1]];
                            out[2] = at[e[2]];
                            out += 3;
                            e += 3;
                        } while (out < stop);
                        act &= act - 1;
                    } while (act);
                }
                if (!act)
                    break;
                /* a slow cell (mc33) */
                unsigned b = bit_lowest(act), code = cell_code(pairs, &q, pw0, pw1, w, b);
                out = slow_cell(x, s, w, b, j, k, code, word_ids, &rec, rec_end, &interior_first,
                                vertex_end, mesh, out);
                if (!out)
                    return NULL;
                act &= act - 1;
            }
        }
        if (out > end) /* more than pass 1 counted: at most a row past end (mc_spare) */
            return out;
    }
    return out;
}

ISOSURF_HOT static uint32_t *layer_triangles(const cube_ctx *x, mc_scratch *s, size_t k, int below,
                                             row_range made[2], size_t interior_first,
                                             size_t vertex_end, isosurf_mesh *mesh, uint32_t *out,
                                             const uint32_t *end)
{
    s->span = layer_live(&x->mc, s->kind[below], s->kind[below ^ 1], s->live);
    layer_active(&x->mc, s->bits[below], s->bits[below ^ 1], s->span, s->active);
    /* one inlined loop per combination (loop_flags) */
    const unsigned topological = x->mc.topological ? LOOP_TOPOLOGICAL : 0;
    const unsigned pairs = LOOP_PAIR_ROWS, avx512 = LOOP_AVX512 | LOOP_PAIR_ROWS;
    if (x->pair_rows) {
        make_pairs(&x->mc, s, below, made);
        make_pairs(&x->mc, s, below ^ 1, made);
        if (x->emit_avx512)
            return topological
                       ? emit_cells(x, s, k, below, avx512 | LOOP_TOPOLOGICAL, interior_first,
                                    vertex_end, mesh, out, end)
                       : emit_cells(x, s, k, below, avx512, interior_first, vertex_end, mesh, out, end);
        return topological ? emit_cells(x, s, k, below, pairs | LOOP_TOPOLOGICAL, interior_first,
                                        vertex_end, mesh, out, end)
                           : emit_cells(x, s, k, below, pairs, interior_first, vertex_end, mesh, out, end);
    }
    return topological
               ? emit_cells(x, s, k, below, LOOP_TOPOLOGICAL, interior_first, vertex_end, mesh, out, end)
               : emit_cells(x, s, k, below, 0, interior_first, vertex_end, mesh, out, end);
}

ISOSURF_HOT static int mc_emit(void *vctx, void *vs, size_t k0, size_t k1, const size_t *voff,
                               const size_t *toff, isosurf_mesh *mesh)
{
    const cube_ctx *x = vctx;
    const mc_ctx *c = &x->mc;
    mc_scratch *s = vs;
    int below = 0;                            /* buffer of plane k */
    row_range made[2] = {{0, 0}, {0, 0}};  /* pair rows made, per buffer */
    size_t held[2] = {SIZE_MAX, SIZE_MAX}; /* the plane in each buffer */
    /* Plane k's x and y ids are in slot k & 1 of the id block. */
    uint32_t *ids = s->ids;

    /* Pass 1's counts say which planes and layers are empty: their scans
     * are skipped (no triangle can refer to an edge of an empty plane), and
     * a layer with nothing of its own is not even masked. */
    if (c->plane_xy[k0]) {
        mask_known_plane(c, s, k0, below);
        held[below] = k0;
        if (!isosurf__mc_plane_edge_ids(c, s->bits[below], s->kind[below], s->pending, k0,
                                        ids + MC_ID_X(k0 & 1), ids + MC_ID_Y(k0 & 1), voff[k0],
                                        1, mesh))
            return 1;
    }
    for (size_t k = k0; k < k1; k++) {
        size_t top = k + 1;
        if (!c->layer_z[k] && !c->plane_xy[top] && toff[k + 1] == toff[k])
            continue; /* no vertex nor triangle of layer k, no id of plane k + 1 */
        if (held[below] != k) {
            mask_known_plane(c, s, k, below);
            held[below] = k;
            made[below].first = made[below].end = 0;
        }
        int above = below ^ 1;
        mask_known_plane(c, s, top, above);
        held[above] = top;
        made[above].first = made[above].end = 0;
        /* Each scan's crossings must be the ones pass 1 counted (slab.h's
         * emit), so that every id the cells read is one of this pass's. A
         * plane pass 1 found uncrossed is not scanned: its rows are all of
         * one kind, which pass 2 takes from pass 1 (mask_known_plane), so
         * it is uncrossed here too. Its z edges are scanned where the layer
         * has cells, as their rows may be read again. */
        if ((c->layer_z[k] || toff[k + 1] > toff[k]) &&
            !isosurf__mc_layer_edge_ids(c, s->bits[below], s->bits[above], s->kind[below],
                                        s->kind[above], &s->pending[0], k, ids + MC_ID_Z,
                                        voff[k] + c->plane_xy[k], mesh))
            return 1;
        /* Plane k+1 belongs to layer k+1, or to this layer if it is the last. */
        int last = top + 1 == c->nz;
        size_t first = last ? voff[k] + c->plane_xy[k] + c->layer_z[k] : voff[top];
        if (c->plane_xy[top] &&
            !isosurf__mc_plane_edge_ids(c, s->bits[above], s->kind[above], s->pending, top,
                                        ids + MC_ID_X(top & 1), ids + MC_ID_Y(top & 1), first,
                                        last || top < k1, mesh))
            return 1;
        size_t interior_first =
            voff[k] + c->plane_xy[k] + c->layer_z[k] + (last ? c->plane_xy[top] : 0);
        if (toff[k + 1] > toff[k]) {
            uint32_t *first_tri = mesh->indices + 3 * toff[k];
            uint32_t *end = mesh->indices + 3 * toff[k + 1];
            uint32_t *done = layer_triangles(x, s, k, below, made, interior_first, voff[k + 1],
                                             mesh, first_tri, end);
            if (done != end) /* not pass 1's count */
                return 1;
        } else if (interior_first != voff[k + 1]) {
            return 1; /* interior vertices counted where now are no triangles */
        }
        below = above;
    }
    return 0;
}

/* slab.h's spare: emit_cells checks its triangles once a cell row, so it
 * may write one row's worth (and AVX-512's 16 ids) past a layer's end. */
static void mc_spare(const void *vctx, size_t *vertices, size_t *triangles)
{
    const cube_ctx *x = vctx;
    size_t per_cell = x->mc.topological ? MC33_MAX_TRIANGLES : 5;
    *vertices = 0;
    *triangles = (x->mc.nx - 1) * per_cell + 6;
}

/* What mc_scratch_new allocates, with 16 bytes of allocator overhead per
 * block (the grid is known to fit: the volume exists). */
static size_t mc_scratch_bytes(const void *vctx)
{
    const cube_ctx *x = vctx;
    const mc_ctx *c = &x->mc;
    size_t plane = c->nx * c->ny, words = bit_row_words(c->nx) * c->ny;
    size_t pair_words = x->pair_rows ? bit_pair_words(c->nx) * c->ny : 0;
    size_t bytes = sizeof(mc_scratch) + (c->nx + 8) +
                   (2 * (words + 1 + pair_words) + 2 * words) * sizeof(uint64_t) +
                   (MC_ID_STRIDE * plane + 16) * sizeof(uint32_t) + 3 * c->ny + 10 * 16;
    return bytes + (c->topological
                        ? isosurf__mc33_memo_bytes() + MC33_LAYER_RECORDS_PER_SAMPLE * plane + 32
                        : 0);
}

/* mc33's slow_cache: the block and its per-layer offsets. */
static size_t mc_after_bytes(const void *vctx, const isosurf_extract_options *o, size_t vertices,
                             size_t triangles)
{
    (void)o, (void)vertices, (void)triangles;
    const cube_ctx *x = vctx;
    const mc_ctx *c = &x->mc;
    if (!c->topological)
        return 0;
    return isosurf__mc33_slow_cache_bytes(c->nx, c->ny, c->nz);
}

static const slab_method mc_slab_method = {
    .scratch_new = mc_scratch_new,
    .scratch_free = mc_scratch_free,
    .count = mc_count,
    .emit = mc_emit,
    .spare = mc_spare,
    .scratch_per_plane_sample = 24,
    .ctx_size = sizeof(cube_ctx),
    .after_bytes = mc_after_bytes,
    .scratch_bytes = mc_scratch_bytes,
};

/* isosurf__mc_cap_mesh, reporting the number of cap triangles to the caller. */
static isosurf_status cap_counted(const mc_ctx *c, const isosurf_extract_options *o,
                                  isosurf_mesh *out, const isosurf_allocator *a,
                                  isosurf_error *err)
{
    size_t before = out->triangle_count;
    isosurf_status st = isosurf__mc_cap_mesh(c, out, a, err);
    if (st == ISOSURF_OK && o->cap_triangles)
        *o->cap_triangles = out->triangle_count - before;
    return st;
}

static isosurf_status extract_cubes(const isosurf_volume *v, double level,
                                    const extract_call *call, int topological, isosurf_mesh *out,
                                    isosurf_error *err)
{
    const isosurf_extract_options *o = &call->options;
    isosurf_allocator alloc = isosurf__allocator_resolve(o->allocator);
    int with_normals = !(o->flags & ISOSURF_EXTRACT_NO_NORMALS);
    size_t nz = v->dims[2];

    cube_ctx *x = isosurf__calloc(&alloc, 1, sizeof *x);
    ISOSURF_RETURN_IF(!x, err, ISOSURF_ERR_NO_MEMORY, "extract: out of memory");
    mc_ctx *c = &x->mc;
    int one_sided = isosurf__grid_setup(c, v, level, o);
    isosurf__grid_part(c, call);
    nz = c->nz; /* a part's: the whole grid's */
    isosurf__mc_table_build(&c->table);
    c->topological = topological;
    isosurf__mc_cells_build(&x->cells, &c->table, v->dims[0], topological);
    for (unsigned code = 0; topological && code < 256; code++)
        isosurf__mc33_case_build(code, &x->cases[code]);
    x->pair_rows = !call->portable_cells && isosurf__mc_cpu_has_fast_pdep();
    x->emit_avx512 = x->pair_rows && !call->scalar_emit && isosurf__mc_cpu_has_avx512();

    isosurf_status st;
    if (one_sided) {
        st = isosurf_mesh_alloc(out, 0, 0, with_normals, &alloc, err);
        /* every sample inside: the cap is the whole grid's boundary */
        if (st == ISOSURF_OK && (o->flags & ISOSURF_EXTRACT_CAP) && !call->estimate)
            st = cap_counted(c, o, out, &alloc, err);
    } else {
        c->plane_xy = isosurf__calloc(&alloc, nz, sizeof(size_t));
        c->plane_x = isosurf__calloc(&alloc, nz, sizeof(size_t));
        c->layer_z = isosurf__calloc(&alloc, nz, sizeof(size_t));
        c->row_kind = isosurf__alloc(&alloc, nz * v->dims[1]);
        uint8_t *bands = NULL;
        if (c->index) { /* the classes of the index's bands, then of its slabs */
            size_t nby = c->index->blocks[1], nbz = c->index->blocks[2];
            bands = isosurf__alloc(&alloc, nbz * (nby + 1));
            if (bands) {
                double t;
                const double *keys = volume_index_keys(c->index, c->flip, c->thr_value, &t);
                isosurf__volume_index_bands(c->index, keys, t, bands, bands + nbz * nby);
                c->band_class = bands;
                c->slab_class = bands + nbz * nby;
            }
        }
        slow_cache *sc = &x->slow;
        atomic_init(&sc->used, 0);
        if (topological && !call->estimate && !call->fresh_plans) {
            isosurf__mc33_slow_cache_alloc(sc, &alloc, v->dims[0], v->dims[1], nz);
        }
        if (!c->plane_xy || !c->plane_x || !c->layer_z || !c->row_kind || (c->index && !bands))
            st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "extract: out of memory");
        else
            st = isosurf__slab_run(&mc_slab_method, x, nz - 1, v->dims[0] * v->dims[1], with_normals,
                          call, out, err);
        isosurf__mc33_slow_cache_free(sc, &alloc);
        c->band_class = c->slab_class = NULL;
        isosurf__free(&alloc, bands);
        if (st == ISOSURF_OK && (o->flags & ISOSURF_EXTRACT_CAP) && !call->estimate)
            st = cap_counted(c, o, out, &alloc, err);
        isosurf__free(&alloc, c->plane_xy);
        isosurf__free(&alloc, c->plane_x);
        isosurf__free(&alloc, c->layer_z);
        isosurf__free(&alloc, c->row_kind);
    }
    isosurf__free(&alloc, x);
    return st;
}

isosurf_status isosurf__extract_mc(const isosurf_volume *v, double level, const extract_call *call,
                                  isosurf_mesh *out, isosurf_error *err)
{
    return extract_cubes(v, level, call, 0, out, err);
}

isosurf_status isosurf__extract_mc33(const isosurf_volume *v, double level,
                                    const extract_call *call, isosurf_mesh *out,
                                    isosurf_error *err)
{
    return extract_cubes(v, level, call, 1, out, err);
}

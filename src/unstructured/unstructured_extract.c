/*
 * unstructured_extract.c - isosurf_extract_unstructured (isosurf.h): the
 * level set of point values on a grid of tetrahedra, hexahedra, wedges and
 * pyramids, cell by cell (unstructured_cells.c).
 *
 * Welding by global edge ids, not a map: a crossed edge is the 64-bit key
 * (smaller point index << 32 | larger one). The cells are cut into blocks of
 * BLOCK cells; the passes run over blocks on any number of threads, each
 * block writing only its own range, the ranges fixed by prefix sums of the
 * counts, so the output does not depend on the thread count:
 *   PASS 1  per block: the crossed-edge incidences, triangles and interior
 *           vertices of its cells (each cell's plan worked out), and a bit
 *           per cell the level crosses, so that the later passes read only
 *           those cells (a few percent of a large grid);
 *   PASS 2  per block: its cells' crossed edges' keys, at the block's range;
 *           then all keys sorted (radix) and made unique: vertex v is the
 *           v-th smallest key, so the numbering is that of the sorted pairs;
 *   PASS 3  per vertex: its position; per block: its cells' triangles (each
 *           edge ref found by binary search among the keys) and interior
 *           vertices, after all edge vertices in block order.
 * A cell's plan is worked out in passes 1 and 3 (it is a table look-up but
 * for mc33's slow hexahedra and for wedges and pyramids) rather than kept.
 */
#include "unstructured_cells.h"
#include "../extract/grid.h"
#include "../mesh/adjacency.h"

#include <math.h>
#include <string.h>

#define BLOCK 4096

typedef struct ux_counts {
    size_t keys, triangles, interior;
} ux_counts;

typedef struct ux_ctx {
    const isosurf_unstructured_grid *g;
    const double *values;
    double level;
    int invert;
    ucell_tables *tables;
    size_t blocks;
    ux_counts *count; /* per block, then exclusive prefix sums */
    uint64_t *active; /* pass 1: bit c of the cells the level crosses (BLOCK / 64 words a block) */
    uint64_t *keys;   /* pass 2: every incidence; then unique */
    size_t key_count; /* unique keys (edge vertices) */
    const isosurf_point_attribute *attr; /* carried onto the surface */
    size_t attr_count;
} ux_ctx;

static uint64_t edge_key(int64_t a, int64_t b)
{
    uint64_t lo = (uint64_t)(a < b ? a : b), hi = (uint64_t)(a < b ? b : a);
    return lo << 32 | hi;
}

static int edge_crossed(const ucell *cell, int e)
{
    int c0, c1;
    isosurf__ucell_edge_corners(cell, e, &c0, &c1);
    return ((cell->code >> c0) ^ (cell->code >> c1)) & 1u;
}

static int cell_active(const ucell *cell)
{
    unsigned all = cell->is_tet ? 15u : 255u;
    return cell->code != 0 && cell->code != all;
}

/* The end of block b's cells. */
static size_t block_end(const ux_ctx *x, size_t b)
{
    return (b + 1) * BLOCK < x->g->cell_count ? (b + 1) * BLOCK : x->g->cell_count;
}

/* Loads the first cell from *c on (below end) that the level crosses;
 * 0 when there is none. Pass 1 (mark set) tests every cell and marks the
 * ones it finds; passes 2 and 3 visit only the marked ones. */
static int next_active(const ux_ctx *x, size_t *c, size_t end, ucell *cell, int mark)
{
    for (; *c < end; (*c)++) {
        uint64_t *word = &x->active[*c / 64], bit = (uint64_t)1 << (*c % 64);
        if (!mark) {
            uint64_t left = *word & ~(bit - 1);
            if (!left) { /* on to the next word */
                *c = (*c | 63);
                continue;
            }
            *c = (*c & ~(size_t)63) + (size_t)__builtin_ctzll(left);
            if (*c >= end)
                return 0;
        }
        isosurf__ucell_load(x->g, x->values, *c, x->level, x->invert, cell);
        if (!mark)
            return 1;
        if (cell_active(cell)) {
            *word |= bit;
            return 1;
        }
    }
    return 0;
}

static void block_count(const ux_ctx *x, size_t b)
{
    ux_counts n = {0, 0, 0};
    ucell cell;
    for (size_t c = b * BLOCK, end = block_end(x, b); next_active(x, &c, end, &cell, 1); c++) {
        int edges = cell.is_tet ? 6 : 12;
        for (int e = 0; e < edges; e++)
            n.keys += (size_t)edge_crossed(&cell, e);
        ucell_plan plan;
        isosurf__ucell_plan(x->tables, x->g, &cell, x->level, x->invert, &plan);
        n.triangles += (size_t)plan.triangle_count;
        n.interior += (size_t)plan.interior_count;
    }
    x->count[b] = n;
}

static void block_keys(const ux_ctx *x, size_t b)
{
    uint64_t *out = x->keys + x->count[b].keys;
    ucell cell;
    for (size_t c = b * BLOCK, end = block_end(x, b); next_active(x, &c, end, &cell, 0); c++) {
        int edges = cell.is_tet ? 6 : 12;
        for (int e = 0; e < edges; e++) {
            if (!edge_crossed(&cell, e))
                continue;
            int64_t p, q;
            isosurf__ucell_edge_nodes(&cell, e, &p, &q);
            *out++ = edge_key(p, q);
        }
    }
}

/* The vertex of a key (present by construction). */
static uint32_t key_vertex(const ux_ctx *x, uint64_t key)
{
    size_t lo = 0, hi = x->key_count;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (x->keys[mid] <= key)
            lo = mid;
        else
            hi = mid;
    }
    return (uint32_t)lo;
}

/* Vertex v's position, and its attributes mixed with the same weight. */
static void edge_vertex(const ux_ctx *x, size_t v, isosurf_mesh *mesh)
{
    uint64_t key = x->keys[v];
    size_t a = (size_t)(key >> 32), b = (size_t)(key & 0xffffffffu);
    double va = x->values[a], vb = x->values[b];
    double t = grid_edge_clamp((x->level - va) / (vb - va));
    const double *pa = x->g->points + 3 * a, *pb = x->g->points + 3 * b;
    float *out = mesh->positions + 3 * v;
    for (int k = 0; k < 3; k++)
        out[k] = (float)(pa[k] + t * (pb[k] - pa[k]));
    for (size_t i = 0; i < x->attr_count; i++) {
        unsigned n = x->attr[i].components;
        const double *fa = x->attr[i].values + n * a, *fb = x->attr[i].values + n * b;
        float *o = mesh->attributes[i].values + n * v;
        for (unsigned k = 0; k < n; k++)
            o[k] = (float)(fa[k] + t * (fb[k] - fa[k]));
    }
}

/* The attributes of interior vertex v, at local point p of `cell`. */
static void interior_attributes(const ux_ctx *x, const ucell *cell, const double p[3], size_t v,
                                isosurf_mesh *mesh)
{
    for (size_t i = 0; i < x->attr_count; i++) {
        unsigned n = x->attr[i].components;
        double w[4];
        isosurf__ucell_interior_mix(x->attr[i].values, n, cell, p, w);
        for (unsigned k = 0; k < n; k++)
            mesh->attributes[i].values[n * v + k] = (float)w[k];
    }
}

static void block_emit(const ux_ctx *x, size_t b, isosurf_mesh *mesh)
{
    uint32_t *out = mesh->indices + 3 * x->count[b].triangles;
    size_t interior = x->key_count + x->count[b].interior;
    ucell cell;
    for (size_t c = b * BLOCK, end = block_end(x, b); next_active(x, &c, end, &cell, 0); c++) {
        ucell_plan plan;
        isosurf__ucell_plan(x->tables, x->g, &cell, x->level, x->invert, &plan);
        uint32_t ids[12];
        int edges = cell.is_tet ? 6 : 12;
        for (int e = 0; e < edges; e++) {
            if (!edge_crossed(&cell, e))
                continue;
            int64_t p, q;
            isosurf__ucell_edge_nodes(&cell, e, &p, &q);
            ids[e] = key_vertex(x, edge_key(p, q));
        }
        size_t first = interior;
        for (int i = 0; i < plan.interior_count; i++) {
            double w[3];
            isosurf__ucell_interior_point(x->g, &cell, plan.interior[i], w);
            interior_attributes(x, &cell, plan.interior[i], interior, mesh);
            float *pos = mesh->positions + 3 * interior++;
            for (int k = 0; k < 3; k++)
                pos[k] = (float)w[k];
        }
        for (int t = 0; t < plan.triangle_count; t++)
            for (int k = 0; k < 3; k++) {
                unsigned ref = plan.triangles[t][k];
                *out++ = ref < 12 ? ids[ref] : (uint32_t)(first + (ref - 12));
            }
    }
}

/* Exclusive prefix sums of the block counts; the totals in *total. */
static int prefix_sums(ux_counts *count, size_t blocks, ux_counts *total)
{
    ux_counts s = {0, 0, 0};
    for (size_t b = 0; b < blocks; b++) {
        ux_counts n = count[b];
        count[b] = s;
        if (n.keys > SIZE_MAX - s.keys || n.triangles > SIZE_MAX - s.triangles)
            return 0;
        s.keys += n.keys;
        s.triangles += n.triangles;
        s.interior += n.interior;
    }
    *total = s;
    return 1;
}

/* The mesh's attributes, one per point attribute, named and sized. */
static isosurf_status alloc_attributes(const ux_ctx *x, const isosurf_allocator *alloc,
                                       isosurf_mesh *out, isosurf_error *err)
{
    if (!x->attr_count)
        return ISOSURF_OK;
    out->attributes = isosurf__calloc(alloc, x->attr_count, sizeof *out->attributes);
    ISOSURF_RETURN_IF(!out->attributes, err, ISOSURF_ERR_NO_MEMORY,
                      "extract_unstructured: out of memory for the attributes");
    out->attribute_count = x->attr_count;
    size_t n = out->vertex_count ? out->vertex_count : 1;
    for (size_t i = 0; i < x->attr_count; i++) {
        isosurf_vertex_attribute *a = &out->attributes[i];
        memcpy(a->name, x->attr[i].name, strlen(x->attr[i].name) + 1);
        a->components = x->attr[i].components;
        ISOSURF_RETURN_IF(n > SIZE_MAX / sizeof(float) / a->components, err,
                          ISOSURF_ERR_TOO_LARGE, "extract_unstructured: attribute '%s' too large",
                          a->name);
        a->values = isosurf__alloc(alloc, n * a->components * sizeof(float));
        ISOSURF_RETURN_IF(!a->values, err, ISOSURF_ERR_NO_MEMORY,
                          "extract_unstructured: out of memory for attribute '%s'", a->name);
    }
    return ISOSURF_OK;
}

/* INVALID_ARGUMENT unless every point attribute is well formed. */
static isosurf_status check_attributes(const isosurf_extract_options *o, size_t points,
                                       isosurf_error *err)
{
    ISOSURF_RETURN_IF(o->point_attribute_count && !o->point_attributes, err,
                      ISOSURF_ERR_INVALID_ARGUMENT,
                      "extract_unstructured: point_attributes is NULL");
    for (size_t i = 0; i < o->point_attribute_count; i++) {
        const isosurf_point_attribute *a = &o->point_attributes[i];
        size_t len = a->name ? strlen(a->name) : 0;
        ISOSURF_RETURN_IF(len == 0 || len >= 64, err, ISOSURF_ERR_INVALID_ARGUMENT,
                          "extract_unstructured: point attribute %zu: the name must have 1 to "
                          "63 bytes",
                          i);
        ISOSURF_RETURN_IF(a->components < 1 || a->components > 4, err,
                          ISOSURF_ERR_INVALID_ARGUMENT,
                          "extract_unstructured: point attribute '%s' has %u components (1 to "
                          "4 are carried)",
                          a->name, a->components);
        ISOSURF_RETURN_IF(!a->values && points, err, ISOSURF_ERR_INVALID_ARGUMENT,
                          "extract_unstructured: point attribute '%s': values is NULL", a->name);
    }
    return ISOSURF_OK;
}

static isosurf_status run(ux_ctx *x, int threads, const isosurf_extract_options *o,
                          const isosurf_allocator *alloc, isosurf_mesh *out, isosurf_error *err)
{
    long long nb = (long long)x->blocks;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (long long b = 0; b < nb; b++)
        block_count(x, (size_t)b);
    ux_counts total;
    ISOSURF_RETURN_IF(!prefix_sums(x->count, x->blocks, &total), err, ISOSURF_ERR_TOO_LARGE,
                      "extract_unstructured: the counts overflow");
    x->keys = isosurf__alloc(alloc, (total.keys ? total.keys : 1) * sizeof *x->keys);
    ISOSURF_RETURN_IF(!x->keys, err, ISOSURF_ERR_NO_MEMORY,
                      "extract_unstructured: out of memory for %zu edge keys", total.keys);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (long long b = 0; b < nb; b++)
        block_keys(x, (size_t)b);
    isosurf_status st = isosurf__mesh_sort_u64(x->keys, total.keys, alloc, err);
    if (st)
        return st;
    size_t unique = 0;
    for (size_t i = 0; i < total.keys; i++)
        if (!unique || x->keys[i] != x->keys[unique - 1])
            x->keys[unique++] = x->keys[i];
    x->key_count = unique;
    size_t vertices = unique + total.interior;
    ISOSURF_RETURN_IF(vertices > UINT32_MAX, err, ISOSURF_ERR_TOO_LARGE,
                      "extract_unstructured: %zu vertices, more than 2^32 - 1 (uint32 indices)",
                      vertices);
    if ((st = isosurf_mesh_alloc(out, vertices, total.triangles, 0, alloc, err)))
        return st;
    if ((st = alloc_attributes(x, alloc, out, err)))
        return st;
    long long nv = (long long)unique;
#pragma omp parallel for schedule(static) num_threads(threads)
    for (long long v = 0; v < nv; v++)
        edge_vertex(x, (size_t)v, out);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (long long b = 0; b < nb; b++)
        block_emit(x, (size_t)b, out);
    if (!(o->flags & ISOSURF_EXTRACT_NO_NORMALS) &&
        (st = isosurf_mesh_compute_normals(out, threads, alloc, err))) {
        isosurf_mesh_free(out);
        return st;
    }
    return ISOSURF_OK;
}

isosurf_status isosurf_extract_unstructured(const isosurf_unstructured_grid *grid,
                                            const double *values, double level,
                                            const isosurf_extract_options *options,
                                            isosurf_mesh *out, isosurf_error *err)
{
    ISOSURF_REQUIRE(grid && out, err);
    memset(out, 0, sizeof *out);
    isosurf_extract_options defaults;
    memset(&defaults, 0, sizeof defaults);
    const isosurf_extract_options *o = options ? options : &defaults;
    ISOSURF_RETURN_IF(!values && grid->point_count, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "extract_unstructured: values is NULL");
    ISOSURF_RETURN_IF(isnan(level), err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "extract_unstructured: the level is NaN");
    ISOSURF_RETURN_IF(o->method != ISOSURF_METHOD_DEFAULT && o->method != ISOSURF_METHOD_MC33, err,
                      ISOSURF_ERR_UNSUPPORTED,
                      "extract_unstructured: method '%s': unstructured grids are cut by "
                      "marching tetrahedra and mc33's hexahedra only (the default method)",
                      isosurf_method_name(o->method) ? isosurf_method_name(o->method) : "?");
    ISOSURF_RETURN_IF(o->flags & ISOSURF_EXTRACT_CAP, err, ISOSURF_ERR_UNSUPPORTED,
                      "extract_unstructured: capping at the grid's boundary is not supported");
    isosurf_status st = check_attributes(o, grid->point_count, err);
    if (st)
        return st;
    if ((st = isosurf_unstructured_validate(grid, err)))
        return st;
    isosurf_allocator alloc = isosurf__allocator_resolve(o->allocator);
    ux_ctx x;
    memset(&x, 0, sizeof x);
    x.g = grid;
    x.values = values;
    x.level = level;
    x.invert = (o->flags & ISOSURF_EXTRACT_INVERT) != 0;
    x.attr = o->point_attributes;
    x.attr_count = o->point_attribute_count;
    x.blocks = (grid->cell_count + BLOCK - 1) / BLOCK;
    x.tables = isosurf__alloc(&alloc, sizeof *x.tables);
    x.count = isosurf__calloc(&alloc, x.blocks ? x.blocks : 1, sizeof *x.count);
    x.active = isosurf__calloc(&alloc, x.blocks ? x.blocks * (BLOCK / 64) : 1, sizeof *x.active);
    if (!x.tables || !x.count || !x.active) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "extract_unstructured: out of memory");
    } else {
        isosurf__ucell_tables_build(x.tables);
        st = run(&x, isosurf_thread_count(o->threads), o, &alloc, out, err);
    }
    isosurf__free(&alloc, x.keys);
    isosurf__free(&alloc, x.count);
    isosurf__free(&alloc, x.active);
    isosurf__free(&alloc, x.tables);
    if (st)
        isosurf_mesh_free(out);
    return st;
}

/*
 * mc33_cells.c - mc33's slow cells in marching cubes' cell loop
 * (mc33_cells.h): the plan cache, the records pass 1 keeps for pass 2, and
 * the vertices inside cells. The topology and the triangulation are
 * mc33_topology.c's and mc33_plan.c's (Marching Cubes 33: Chernyaev 1995;
 * Lewiner et al. 2003; Custodio et al. 2013, 2019).
 */
#include "mc33_cells.h"

#include <math.h>
#include <string.h>

/*
 * mc33's slow cells repeat a few hundred configurations: the plan is a
 * function of the case code and the value-dependent decisions
 * (isosurf__mc33_decisions), except for the geometry of interior vertices and of
 * tunnel bands. A small two-way cache per thread keeps the topology of each
 * configuration seen, and its triangles when the plan has neither, so that
 * a repeat costs the decisions only. Two ways per set, the one not used
 * last replaced: fewer plans are worked out again than direct-mapped or
 * with a much larger table (bench/README.md). Reuse is exact: the
 * same input gives the same plan, so the output does not depend on what
 * was cached.
 */
#define PLAN_MEMO_BITS 10 /* sets of two entries */
#define PLAN_MEMO_SIZE (2u << PLAN_MEMO_BITS)

typedef struct plan_memo_entry {
    mc33_topology topo;
    uint8_t reusable; /* triangles hold for every cell with this key */
    uint8_t triangle_count;
    uint8_t triangles[MC33_MAX_TRIANGLES][3];
} plan_memo_entry;

struct plan_memo {
    uint32_t key[PLAN_MEMO_SIZE]; /* 1 + code + 256 * decisions; 0: empty */
    uint8_t recent[PLAN_MEMO_SIZE / 2]; /* per set: the way used last */
    /* 1 + the number of cycles of each code with each set of face joins
     * (those of its ambiguous faces, below 64); 0: not traced yet */
    uint8_t cycles[256][64];
    plan_memo_entry entry[PLAN_MEMO_SIZE];
};

plan_memo *isosurf__mc33_memo_new(const isosurf_allocator *a)
{
    plan_memo *m = isosurf__alloc(a, sizeof *m);
    if (m) {
        memset(m->key, 0, sizeof m->key); /* the entries stay untouched */
        memset(m->recent, 0, sizeof m->recent);
        memset(m->cycles, 0, sizeof m->cycles);
    }
    return m;
}

size_t isosurf__mc33_memo_bytes(void) { return sizeof(plan_memo); }

/* isosurf__mc33_cell_plan (mc33_cells.h). */
void isosurf__mc33_cell_plan(const mc_ctx *c, const mc33_case *cases, plan_memo *memo, size_t i, size_t j,
                    size_t k, unsigned code, mc33_plan *plan)
{
    double r[8], pos[12][3];
    c->kernel->cell_values(c, i, j, k, r);
    /* The slice deciders only where the face joins leave two cycles or
     * more (the topology does not look at them otherwise). */
    double rs[8];
    unsigned joins = isosurf__mc33_joins_for(&cases[code], r, c->ties_inside, rs);
    uint8_t *cycles = &memo->cycles[code][joins];
    if (!*cycles) {
        mc_cycles traced;
        isosurf__mc_trace_cycles(code, joins, &traced);
        *cycles = (uint8_t)(1 + traced.count);
    }
    unsigned decisions =
        joins | (*cycles > 2 ? isosurf__mc33_links_for(&cases[code], rs, joins, c->ties_inside) : 0);
    uint32_t key = 1u + code + 256u * decisions;
    uint32_t set = (key * 2654435761u) >> (32 - PLAN_MEMO_BITS);
    uint32_t way = memo->key[2 * set + 1] == key ? 1 : memo->key[2 * set] == key ? 0
                                                                                : !memo->recent[set];
    uint32_t slot = 2 * set + way;
    memo->recent[set] = (uint8_t)way;
    plan_memo_entry *e = &memo->entry[slot];
    int hit = memo->key[slot] == key;
    if (hit && e->reusable) {
        plan->triangle_count = e->triangle_count;
        plan->interior_count = 0;
        memcpy(plan->triangles, e->triangles, 3 * (size_t)e->triangle_count);
        return;
    }
    if (!hit) {
        isosurf__mc33_topology_from_decisions(code, decisions, &e->topo);
        memo->key[slot] = key;
        e->reusable = 0;
    }
    for (int q = 0; q < 12; q++) {
        int c0, c1;
        mc_edge_corners(q, &c0, &c1);
        double t = grid_edge_clamp(r[c0] / (r[c0] - r[c1]));
        for (int a = 0; a < 3; a++)
            pos[q][a] = (double)((c0 >> a) & 1);
        pos[q][q >> 2] = t;
    }
    /* A tube's triangles are checked for crossings in the cell's local
     * coordinates (mc33_plan.c): the world map, origin + (cell + p) *
     * spacing, scales each axis by a positive factor, so it keeps which
     * triangles meet (up to the rounding to float). */
    isosurf__mc33_plan_build_checked(&e->topo, r, pos, c->spacing, NULL, plan);
    if (!hit && plan->interior_count == 0 && e->topo.piece_count == e->topo.cycles.count) {
        /* disks only, each triangulated from its cycle alone */
        e->reusable = 1;
        e->triangle_count = (uint8_t)plan->triangle_count;
        memcpy(e->triangles, plan->triangles, 3 * (size_t)plan->triangle_count);
    }
}

/* The block, in bytes a plane sample (and MC33_LAYER_RECORDS_PER_SAMPLE
 * for one thread's layer): sized so that the records of smooth data fit
 * (a few slow cells a layer), while noise, with records in nearly every
 * cell, is worked out again in pass 2. */
#define SLOW_CACHE_PER_SAMPLE 8

void isosurf__mc33_slow_cache_alloc(slow_cache *sc, const isosurf_allocator *a, size_t nx, size_t ny,
                           size_t nz)
{
    sc->capacity = SLOW_CACHE_PER_SAMPLE * nx * ny;
    sc->block = isosurf__alloc(a, sc->capacity);
    sc->layer_offset = isosurf__calloc(a, nz, sizeof(size_t));
    if (!sc->block || !sc->layer_offset)
        isosurf__mc33_slow_cache_free(sc, a);
}

void isosurf__mc33_slow_cache_free(slow_cache *sc, const isosurf_allocator *a)
{
    isosurf__free(a, sc->block);
    isosurf__free(a, sc->layer_offset);
    sc->block = NULL;
    sc->layer_offset = NULL;
}

size_t isosurf__mc33_slow_cache_bytes(size_t nx, size_t ny, size_t nz)
{
    return SLOW_CACHE_PER_SAMPLE * nx * ny + nz * sizeof(size_t) + 32;
}

/* A plan's record (slow_cache, mc33_cells.h). */
static size_t plan_record_size(const mc33_plan *p)
{
    return 2 + 3 * (size_t)p->triangle_count + 3 * sizeof(double) * (size_t)p->interior_count;
}

static void plan_record_put(const mc33_plan *p, uint8_t *r)
{
    r[0] = (uint8_t)p->triangle_count;
    r[1] = (uint8_t)p->interior_count;
    memcpy(r + 2, p->triangles, 3 * (size_t)p->triangle_count);
    memcpy(r + 2 + 3 * (size_t)p->triangle_count, p->interior,
           3 * sizeof(double) * (size_t)p->interior_count);
}

void isosurf__mc33_record_plan(layer_records *r, const isosurf_allocator *a, size_t plane,
                      const mc33_plan *p)
{
    size_t n = plan_record_size(p), cap = MC33_LAYER_RECORDS_PER_SAMPLE * plane;
    if (!r->bytes && !(r->bytes = isosurf__alloc(a, cap))) {
        r->complete = 0;
        return;
    }
    if (n > cap - r->length) {
        r->complete = 0;
        return;
    }
    plan_record_put(p, r->bytes + r->length);
    r->length += n;
}

void isosurf__mc33_keep_records(slow_cache *sc, const layer_records *r, size_t k)
{
    if (!r->complete || !r->length)
        return;
    size_t at = atomic_fetch_add(&sc->used, r->length);
    if (at > sc->capacity || r->length > sc->capacity - at)
        return;
    memcpy(sc->block + at, r->bytes, r->length);
    sc->layer_offset[k] = at + 1;
}

void isosurf__mc33_interior_vertex(const mc_ctx *c, size_t i, size_t j, size_t k, const double p[3],
                          size_t v, isosurf_mesh *mesh)
{
    size_t cell[3] = {i, j, k};
    float *out = mesh->positions + 3 * v;
    for (int a = 0; a < 3; a++)
        out[a] = (float)(c->origin[a] + ((double)cell[a] + p[a]) * c->spacing[a]);
    if (c->with_normals)
        isosurf__grid_cell_normal(c, i, j, k, p, mesh->normals + 3 * v);
}


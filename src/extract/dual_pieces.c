/*
 * dual_pieces.c - the dual grid driver's bookkeeping for several vertices
 * per cell (dual_grid.h's components, used by mdc): which vertex slots a
 * cell has, where the level set reaches the grid border, and how many extra
 * triangles the dual polygons of five or more vertices add to a layer.
 */
#include "dual_grid.h"

/* Which grid boundaries cell (i, j, k) touches: bit 2a at the low end of
 * axis a, bit 2a + 1 at the high end; 0 for an interior cell. */
unsigned isosurf__dual_border_mask(const dual_ctx *c, size_t i, size_t j, size_t k)
{
    const size_t at[3] = {i, j, k}, n[3] = {c->mc.nx, c->mc.ny, c->mc.nz};
    unsigned b = 0;
    for (int a = 0; a < 3; a++)
        b |= (unsigned)(at[a] == 0) << (2 * a) | (unsigned)(at[a] + 2 == n[a]) << (2 * a + 1);
    return b;
}

/* The edges of a cell with border mask b that have a dual polygon (their
 * four cells in the grid): those not on a boundary face of the grid. */
static unsigned ringed_edges(unsigned b)
{
    unsigned ringed = 0;
    for (int e = 0; e < 12; e++) {
        int a = e >> 2, r = e & 3, m = 0, on = 0;
        for (int x = 0; x < 3; x++) {
            if (x == a)
                continue;
            int d = (r >> m++) & 1; /* the other coordinates, in increasing axis order */
            on |= (b >> (2 * x + d)) & 1;
        }
        ringed |= (unsigned)!on << e;
    }
    return ringed;
}

/* The crossed edges of case `code`: those of its pieces. */
static unsigned crossed_edges(const dual_components *d, unsigned code)
{
    unsigned e = 0;
    for (int p = 0; p < d->count[code]; p++)
        e |= d->edges[code][p];
    return e;
}

/*
 * One slot per piece whose crossings all have dual polygons (every piece of
 * an interior cell); else one per run of consecutive crossings with a dual
 * polygon around the piece, or none for a piece with no such crossing.
 */
void isosurf__dual_cell_slots_of(const dual_components *d, unsigned code, unsigned border,
                        dual_cell_slots *s)
{
    unsigned ringed = ringed_edges(border) & crossed_edges(d, code);
    uint8_t piece_slot[MC_MAX_CYCLES][12];
    s->count = 0;
    for (int p = 0; p < d->count[code]; p++) {
        const uint8_t *e = d->cycle[code][p];
        int n = d->cycle_length[code][p], first = -1;
        for (int t = n - 1; t >= 0; t--)
            if (((ringed >> e[t]) & 1) && !((ringed >> e[(t + n - 1) % n]) & 1))
                first = t;
        if (first < 0) { /* all ringed (one slot for the piece) or none (no slot) */
            if (!((ringed >> e[0]) & 1))
                continue;
            for (int t = 0; t < n; t++)
                piece_slot[p][e[t]] = (uint8_t)s->count;
            s->edges[s->count++] = d->edges[code][p];
            continue;
        }
        /* runs from `first`, each followed by its gap of unringed crossings */
        uint16_t run[12], gap[12];
        int runs = 0;
        for (int t = first, walked = 0; walked < n; runs++) {
            run[runs] = gap[runs] = 0;
            for (; walked < n && ((ringed >> e[t]) & 1); t = (t + 1) % n, walked++) {
                run[runs] |= (uint16_t)(1u << e[t]);
                piece_slot[p][e[t]] = (uint8_t)(s->count + runs);
            }
            for (; walked < n && !((ringed >> e[t]) & 1); t = (t + 1) % n, walked++)
                gap[runs] |= (uint16_t)(1u << e[t]);
        }
        ISOSURF_ASSERT(s->count + runs <= DUAL_MAX_SLOTS);
        for (int r = 0; r < runs; r++)
            s->edges[s->count + r] = run[r] | gap[r] | gap[(r + runs - 1) % runs];
        s->count += runs;
    }
    for (unsigned bits = ringed; bits; bits &= bits - 1) {
        int e = __builtin_ctz(bits);
        s->slot_u[e] = piece_slot[d->of_edge_u[code][e]][e];
        s->slot_v[e] = piece_slot[d->of_edge_v[code][e]][e];
    }
}

/* Vertices of cell (i, j, k) with case `code` (with components). */
int isosurf__dual_cell_vertex_count(const dual_ctx *c, size_t i, size_t j, size_t k, unsigned code)
{
    unsigned b = isosurf__dual_border_mask(c, i, j, k);
    if (!b)
        return c->components->count[code];
    dual_cell_slots s;
    isosurf__dual_cell_slots_of(c->components, code, b, &s);
    return s.count;
}

/* Extra triangles from cell (i, j, k) with case code `code` whose crossings
 * lie in two pieces: one for each such crossed edge that has a ring (its four
 * cells in the grid), added to *here when the edge's triangles are layer k's
 * (an edge in plane k, or along z) and to *above when they are layer k+1's. */
void isosurf__dual_count_split_edges(const dual_ctx *c, size_t i, size_t j, size_t k, unsigned code,
                            size_t *here, size_t *above)
{
    const size_t at[3] = {i, j, k}, n[3] = {c->mc.nx, c->mc.ny, c->mc.nz};
    for (unsigned bits = c->components->two_pieces[code]; bits; bits &= bits - 1) {
        int e = __builtin_ctz(bits), a = e >> 2, r = e & 3, dz = 0, inside = 1, m = 0;
        for (int b = 0; b < 3; b++) {
            if (b == a)
                continue;
            int d = (r >> m++) & 1; /* the other coordinates, in increasing axis order */
            size_t s = at[b] + (size_t)d;
            inside &= s >= 1 && s + 2 <= n[b];
            if (b == 2)
                dz = d;
        }
        if (inside)
            *(dz ? above : here) += 1;
    }
}


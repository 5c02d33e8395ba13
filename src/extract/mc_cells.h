/*
 * mc_cells.h - the marching-cubes table as the cell loop of mc.c reads it:
 * indexed by case codes in pair order, and with each triangle corner given
 * as the offset of its vertex id in the emit pass's id block.
 *
 * Pair order: bit 2x + y + 4z of a code is corner (x, y, z), where the case
 * code of mc_table.h has it at bit x + 2y + 4z (bits 1 and 2, and 5 and 6,
 * swapped). It is the order in which the corners come out of the pair rows
 * of bit_rows.h (row j's sample, row j+1's sample, then the same at x + 1),
 * so the fast cell loop never permutes a code; the portable one permutes
 * (mc_pair_order, its own inverse) and so does mc33's slow path, which
 * wants the real code.
 *
 * Id block: per thread one array of u32 vertex ids, MC_ID_STRIDE per plane
 * sample (j * nx + i): the x and y edge ids of the plane in slot 0, the same
 * for slot 1, and the z edge id of the layer. Plane k lives in slot k & 1, so
 * for layer k the twelve edges of the cell at (i, j) sit at fixed offsets
 * from sample (i, j)'s ids, one set per parity of k: a triangle corner is one
 * table read and one id read.
 */
#ifndef ISOSURF_MC_CELLS_H
#define ISOSURF_MC_CELLS_H

#include "mc_table.h"

#include <stddef.h>
#include <stdint.h>

#define MC_ID_STRIDE 5       /* u32 ids per plane sample */
#define MC_ID_X(slot) (2 * (slot))
#define MC_ID_Y(slot) (2 * (slot) + 1)
#define MC_ID_Z 4
#define MC_CELL_IDS 15       /* the face rule gives at most 5 triangles */

typedef struct mc_cell_ids {
    ptrdiff_t off[MC_CELL_IDS]; /* id offsets of the triangle corners, in table order */
    ptrdiff_t count;            /* 3 * triangles */
} mc_cell_ids;

typedef struct mc_cells {
    /* By pair-order code. For mc33 the cases the table is not right for
     * (isosurf__mc33_case_is_simple, mc33.h) have no triangles here and in ids: an
     * active cell always has some, so 0 sends it to the slow path. */
    uint8_t triangle_count[256];
    uint8_t edge_count[256];     /* crossed edges, by pair-order code */
    ptrdiff_t edge[2][12];       /* id offset of each cell edge, by parity of k */
    mc_cell_ids ids[2][256];     /* by parity of k, then pair-order code */
    /* The same corners as lanes of the two 16-id vectors at the cell's
     * sample in rows j (lanes 0-15) and j + 1 (16-31), for emit_avx512.c;
     * unused lanes 0. */
    uint8_t lanes[2][256][16];
} mc_cells;

/* Case code <-> pair order (the same swap both ways). */
static inline unsigned mc_pair_order(unsigned code)
{
    return (code & 0x99u) | ((code & 0x22u) << 1) | ((code >> 1) & 0x22u);
}

/* pairs_bmi2.c: the pair rows of a plane of bit rows (bit_rows.h), rows
 * 0 .. ny - 2, with pdep, where isosurf__mc_cpu_has_fast_pdep says it pays (never
 * off x86-64 with GCC or clang). */
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define ISOSURF_HAVE_PAIR_ROWS 1
#else
#define ISOSURF_HAVE_PAIR_ROWS 0
#endif
int isosurf__mc_cpu_has_fast_pdep(void);
/* kind: the plane's row kinds (ROW_* of mc.h: a pair row of two
 * ROW_OUTSIDE rows is set to 0 without pdep), or NULL. */
void isosurf__mc_pair_plane_bmi2(const uint64_t *plane, const uint8_t *kind, size_t nx, size_t ny,
                        uint64_t *pairs);

/* emit_avx512.c: the triangles of the cells of `act` (a word of a cell
 * row, in pair-order codes from its pair bytes pw0 and pw1) from *out on,
 * in order, while the table is right for them (triangle_count > 0); `ids`:
 * the word's first sample in the id block (16 ids readable past any
 * sample of row j + 1), `row` the id block's row stride, `end` the end of
 * the layer's triangles (nothing is written past it). Returns the cells
 * left: none, or a slow one first. Only where isosurf__mc_cpu_has_avx512 says so. */
int isosurf__mc_cpu_has_avx512(void);
uint64_t isosurf__mc_emit_word_avx512(const mc_cells *cells, int parity, const uint32_t *ids, size_t row,
                             const uint8_t *pw0, const uint8_t *pw1, uint64_t act,
                             uint32_t **out, const uint32_t *end);

/* Fills `cells` from the table for rows of nx samples; `topological`: with
 * mc33's slow cases at 0 triangles. */
void isosurf__mc_cells_build(mc_cells *cells, const mc_table *table, size_t nx, int topological);

#endif /* ISOSURF_MC_CELLS_H */

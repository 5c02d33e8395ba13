/*
 * mc_cells.c - the cell loop's form of the marching-cubes table (mc_cells.h).
 */
#include "mc_cells.h"
#include "common.h"
#include "mc33.h"

#include <string.h>

void isosurf__mc_cells_build(mc_cells *cells, const mc_table *table, size_t nx, int topological)
{
    memset(cells, 0, sizeof *cells);
    ptrdiff_t row = (ptrdiff_t)(MC_ID_STRIDE * nx), next = MC_ID_STRIDE;
    for (int parity = 0; parity < 2; parity++) {
        int z0 = parity, z1 = 1 - parity; /* slots of the layer's planes k, k + 1 */
        ptrdiff_t *e = cells->edge[parity];
        /* edge numbering of mc_table.h: 4 * axis + r */
        e[0] = MC_ID_X(z0);
        e[1] = row + MC_ID_X(z0);
        e[2] = MC_ID_X(z1);
        e[3] = row + MC_ID_X(z1);
        e[4] = MC_ID_Y(z0);
        e[5] = next + MC_ID_Y(z0);
        e[6] = MC_ID_Y(z1);
        e[7] = next + MC_ID_Y(z1);
        e[8] = MC_ID_Z;
        e[9] = next + MC_ID_Z;
        e[10] = row + MC_ID_Z;
        e[11] = row + next + MC_ID_Z;
    }
    for (unsigned code = 0; code < 256; code++) {
        unsigned pc = mc_pair_order(code), n = 3u * table->triangle_count[code];
        ISOSURF_ASSERT(n <= MC_CELL_IDS);
        if (n > MC_CELL_IDS)
            n = MC_CELL_IDS; /* cannot happen: tests/test_mc_table.c checks the bound */
        /* mc33: a case the table is not right for reads as no triangles */
        if (topological && !isosurf__mc33_case_is_simple(code))
            n = 0;
        cells->triangle_count[pc] = (uint8_t)(n / 3);
        unsigned crossed = 0;
        for (int e = 0; e < 12; e++) {
            int c0, c1;
            mc_edge_corners(e, &c0, &c1);
            crossed += ((code >> c0) ^ (code >> c1)) & 1u;
        }
        cells->edge_count[pc] = (uint8_t)crossed;
        for (int parity = 0; parity < 2; parity++) {
            mc_cell_ids *t = &cells->ids[parity][pc];
            t->count = (ptrdiff_t)n;
            for (unsigned v = 0; v < n; v++) {
                ptrdiff_t o = cells->edge[parity][table->triangles[code][v]];
                t->off[v] = o;
                /* sample i's ids and i + 1's are the first ten of each row */
                ISOSURF_ASSERT((o >= 0 && o < 16) || (o >= row && o < row + 16));
                cells->lanes[parity][pc][v] = (uint8_t)(o < row ? o : o - row + 16);
            }
        }
    }
}

/*
 * cell_rows.h - byte-mask helpers of the methods still on byte masks (mt and
 * the dual grid of sn, dc, mdc; mc and mc33 use the bit rows of bit_rows.h):
 * counting differing 0/1 bytes eight at a time, and walking a row of cells
 * through packed column codes, skipping one-sided cells.
 */
#ifndef ISOSURF_CELL_ROWS_H
#define ISOSURF_CELL_ROWS_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* Number of positions where the 0/1 bytes a[i] and b[i] differ. Eight bytes
 * at a time: their XOR has 0x01 in each differing byte, so up to 255 words
 * are summed lane by lane before the lanes are added up. */
static inline size_t count_diff(const uint8_t *a, const uint8_t *b, size_t n)
{
    size_t total = 0, i = 0;
    while (i + 8 <= n) {
        uint64_t acc = 0;
        for (int r = 0; r < 255 && i + 8 <= n; r++, i += 8) {
            uint64_t x, y;
            memcpy(&x, a + i, 8);
            memcpy(&y, b + i, 8);
            acc += x ^ y;
        }
        acc = (acc & 0x00ff00ff00ff00ffull) + ((acc >> 8) & 0x00ff00ff00ff00ffull);
        total += (size_t)((acc * 0x0001000100010001ull) >> 48);
    }
    for (; i < n; i++)
        total += a[i] != b[i];
    return total;
}

/*
 * Cell rows are walked through "column codes": for the x position i of a row
 * of cells, col[i] packs the four samples (i, j..j+1, k..k+1) into bits 0-3.
 * A cell's case code interleaves the columns at i (even bits) and i + 1 (odd
 * bits). Building col is a branch-free, vectorisable pass over four mask rows;
 * cells whose two columns are both all-outside (0) or all-inside (15) have no
 * surface, and runs of them are skipped eight at a time.
 */
static inline void column_codes(const uint8_t *m0, const uint8_t *m1, size_t j, size_t nx,
                         uint8_t *restrict col)
{
    const uint8_t *restrict a = m0 + j * nx, *restrict b = a + nx;
    const uint8_t *restrict c = m1 + j * nx, *restrict d = c + nx;
    for (size_t i = 0; i < nx; i++)
        col[i] = (uint8_t)(a[i] | b[i] << 1 | c[i] << 2 | d[i] << 3);
    memset(col + nx, col[nx - 1], 8); /* padding for the 8-wide skip */
}

/* Bits 0-3 moved to 0, 2, 4, 6. */
static const uint8_t spread4[16] = {0x00, 0x01, 0x04, 0x05, 0x10, 0x11, 0x14, 0x15,
                                    0x40, 0x41, 0x44, 0x45, 0x50, 0x51, 0x54, 0x55};

static inline unsigned column_pair_code(const uint8_t *col, size_t i)
{
    return (unsigned)spread4[col[i]] | (unsigned)spread4[col[i + 1]] << 1;
}

/* Does the cell between columns i and i + 1 have corners on both sides? */
static inline int cell_is_active(const uint8_t *col, size_t i)
{
    return col[i] != col[i + 1] || (col[i] != 0 && col[i] != 15);
}

/* Returns the next cell index >= i (< ncells) that may hold surface, or
 * ncells. */
static inline size_t next_active_cell(const uint8_t *col, size_t i, size_t ncells)
{
    while (i + 8 <= ncells) {
        uint64_t w, w1;
        memcpy(&w, col + i, 8);
        memcpy(&w1, col + i + 1, 8);
        if (w != w1 || (w != 0 && w != 0x0f0f0f0f0f0f0f0full))
            break;
        i += 8;
    }
    while (i < ncells && !cell_is_active(col, i))
        i++;
    return i;
}

/* Do the 8 bytes at a and b differ anywhere? (a word compare) */
static inline int differ8(const uint8_t *a, const uint8_t *b)
{
    uint64_t x, y;
    memcpy(&x, a, 8);
    memcpy(&y, b, 8);
    return x != y;
}

#endif /* ISOSURF_CELL_ROWS_H */

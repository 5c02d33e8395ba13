/*
 * bit_rows.h - inside masks as bits, 64 samples a word, for the marching
 * cubes cell loop (mc.c). A plane of ny rows keeps row j in words
 * [j*rw, j*rw + rw) with rw = bit_row_words(nx): bit i%64 of word i/64 is
 * sample i, bits from nx on are 0, and the last word is always 0, so the
 * word after any data word can be read. Crossed edges are then XORs of
 * words, counted with popcount and walked with count-trailing-zeros; a
 * cell row's active cells (corners on both sides) are one word expression.
 */
#ifndef ISOSURF_BIT_ROWS_H
#define ISOSURF_BIT_ROWS_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* Words per row: the data words plus the zero word. */
static inline size_t bit_row_words(size_t nx)
{
    return (nx + 63) / 64 + 1;
}

static inline unsigned bit_count(uint64_t w)
{
    return (unsigned)__builtin_popcountll(w);
}

static inline unsigned bit_lowest(uint64_t w)
{
    return (unsigned)__builtin_ctzll(w);
}

/* Bit 0 of each of the eight bytes at p, in order. The multiply gathers
 * byte g's bit 0 onto bit 56 + g (each lands on its own bit, with no
 * carries into the top byte). */
static inline uint64_t bit_pack8(const uint8_t *p)
{
    uint64_t x;
    memcpy(&x, p, 8);
    return (x * 0x0102040810204080ull) >> 56;
}

/* Packs a row of 0/1 bytes (n of them, zero-padded to a multiple of 8) into
 * rw words, the words past the data zeroed. */
static inline void bit_row_pack(const uint8_t *bytes, size_t n, uint64_t *words, size_t rw)
{
    size_t groups = (n + 7) / 8, full = groups / 8, w = 0;
    for (; w < full; w++) {
        const uint8_t *p = bytes + 64 * w;
        words[w] = bit_pack8(p) | bit_pack8(p + 8) << 8 | bit_pack8(p + 16) << 16 |
                   bit_pack8(p + 24) << 24 | bit_pack8(p + 32) << 32 | bit_pack8(p + 40) << 40 |
                   bit_pack8(p + 48) << 48 | bit_pack8(p + 56) << 56;
    }
    if (groups % 8) {
        uint64_t acc = 0;
        for (size_t g = 0; g < groups % 8; g++)
            acc |= bit_pack8(bytes + 64 * w + 8 * g) << (8 * g);
        words[w++] = acc;
    }
    for (; w < rw; w++)
        words[w] = 0;
}

/* Bits 64w+1 .. 64w+64 of a row: the row shifted down by one sample. */
static inline uint64_t bit_next(const uint64_t *row, size_t w)
{
    return (row[w] >> 1) | (row[w + 1] << 63);
}

/* The cells (or x edges) of word w that exist: i < nx - 1. */
static inline uint64_t bit_cell_mask(size_t nx, size_t w)
{
    size_t lo = 64 * w, n = nx - 1;
    if (n >= lo + 64)
        return ~0ull;
    return n > lo ? (1ull << (n - lo)) - 1 : 0;
}

/* A bit row of nx samples all inside (or all outside): its rw words, the
 * bits past nx and the words past the row's 0. */
static inline void bit_row_fill(uint64_t *words, size_t nx, size_t rw, int inside)
{
    size_t nw = (nx + 63) / 64;
    uint64_t fill = inside ? ~0ull : 0;
    for (size_t w = 0; w + 1 < nw; w++)
        words[w] = fill;
    words[nw - 1] = fill & bit_cell_mask(nx + 1, nw - 1);
    for (size_t w = nw; w < rw; w++)
        words[w] = 0;
}

/* x edges of word w with a sign change: samples i and i + 1 differ. */
static inline uint64_t bit_x_crossings(const uint64_t *row, size_t w, uint64_t cells)
{
    return (row[w] ^ bit_next(row, w)) & cells;
}

/*
 * The four sample rows around a row of cells: (y, z) = (j, k), (j+1, k),
 * (j, k+1), (j+1, k+1). Cell i has corners q = x + 2y + 4z at bit i + x of
 * row (y, z).
 */
typedef struct bit_cell_rows {
    const uint64_t *r[4];
} bit_cell_rows;

/* Cells of word w with corners on both sides: not all eight 0, not all 1. */
static inline uint64_t bit_active_cells(const bit_cell_rows *q, size_t w, uint64_t cells)
{
    const uint64_t *a = q->r[0], *b = q->r[1], *c = q->r[2], *d = q->r[3];
    uint64_t any = a[w] | b[w] | c[w] | d[w], any_n = a[w + 1] | b[w + 1] | c[w + 1] | d[w + 1];
    uint64_t all = a[w] & b[w] & c[w] & d[w], all_n = a[w + 1] & b[w + 1] & c[w + 1] & d[w + 1];
    uint64_t any1 = (any >> 1) | (any_n << 63), all1 = (all >> 1) | (all_n << 63);
    return (any | any1) & ~(all & all1) & cells;
}

/*
 * The cells of a word whose triangles are not simply their crossed edges
 * less two (mc.c's count): those with an ambiguous face, which is a face
 * with all four edges crossed, and those with two opposite corners each cut
 * off alone (case 4 and its complement). Every other active cell's surface
 * is one polygon: an inside set and an outside set split into several
 * pieces must meet diagonally on a face, unless each is a lone corner
 * opposite the other. The same cells as !isosurf__mc33_case_is_simple.
 *
 * v[x][y + 2z]: the word of corner (x, y, z) of 64 cells. Inactive cells
 * have no crossed edge, so they are never in the result.
 */
static inline uint64_t bit_slow_cells(const uint64_t v[2][4])
{
    uint64_t ex[4], ey[2][2], ez[2][2]; /* crossed edges: ex[y + 2z], ey[x][z], ez[x][y] */
    for (int r = 0; r < 4; r++)
        ex[r] = v[0][r] ^ v[1][r];
    for (int x = 0; x < 2; x++)
        for (int u = 0; u < 2; u++) {
            ey[x][u] = v[x][2 * u] ^ v[x][2 * u + 1];
            ez[x][u] = v[x][u] ^ v[x][u + 2];
        }
    uint64_t faces = 0;
    for (int s = 0; s < 2; s++) {
        faces |= ey[s][0] & ey[s][1] & ez[s][0] & ez[s][1];     /* x = s */
        faces |= ex[s] & ex[s + 2] & ez[0][s] & ez[1][s];       /* y = s */
        faces |= ex[2 * s] & ex[2 * s + 1] & ey[0][s] & ey[1][s]; /* z = s */
    }
    /* corner (0, y, z) alone, and the opposite one (1, 1 - y, 1 - z) */
    uint64_t opposite = 0;
    for (int y = 0; y < 2; y++)
        for (int z = 0; z < 2; z++)
            opposite |= ex[y + 2 * z] & ey[0][z] & ez[0][y] & ex[(1 - y) + 2 * (1 - z)] &
                        ey[1][1 - z] & ez[1][1 - y];
    return faces | opposite;
}

/* Case code (bit q = corner q inside) of the cell at bit s of word w. */
static inline unsigned bit_cell_code(const bit_cell_rows *q, size_t w, unsigned s)
{
    unsigned code = 0;
    for (int y = 0; y < 4; y++) {
        const uint64_t *r = q->r[y];
        unsigned pair = s < 63 ? (unsigned)(r[w] >> s) & 3u
                               : (unsigned)(r[w] >> 63) | ((unsigned)r[w + 1] & 1u) << 1;
        code |= pair << (2 * y);
    }
    return code;
}

/*
 * Pair rows, for the case codes of the cell loop (mc.c). Pair row j of a
 * plane interleaves rows j and j + 1: sample i of row j at bit 2i, of row
 * j + 1 at bit 2i + 1, in bit_pair_words(nx) words (the last two 0). The
 * four corners of cell i in the plane are then the nibble at bit 2i, in the
 * order (x, y) = (0, 0), (0, 1), (1, 0), (1, 1): one unaligned load from byte
 * i / 4 (little-endian: x86-64 only, where the pairs are made) and a shift.
 * The interleave is made with BMI2's pdep (pairs_bmi2.c), once per plane;
 * bit_pair_row is the same in portable C, for the tests.
 */
static inline size_t bit_pair_words(size_t nx)
{
    return 2 * bit_row_words(nx);
}

/* Bits 0..31 of x spread to the even bits. */
static inline uint64_t bit_spread_even(uint64_t x)
{
    x &= 0xffffffffull;
    x = (x | x << 16) & 0x0000ffff0000ffffull;
    x = (x | x << 8) & 0x00ff00ff00ff00ffull;
    x = (x | x << 4) & 0x0f0f0f0f0f0f0f0full;
    x = (x | x << 2) & 0x3333333333333333ull;
    return (x | x << 1) & 0x5555555555555555ull;
}

/* Pair row of rows a and b (rw words each) into 2 * rw words. */
static inline void bit_pair_row(const uint64_t *a, const uint64_t *b, size_t rw, uint64_t *out)
{
    for (size_t w = 0; w < rw; w++) {
        out[2 * w] = bit_spread_even(a[w]) | bit_spread_even(b[w]) << 1;
        out[2 * w + 1] = bit_spread_even(a[w] >> 32) | bit_spread_even(b[w] >> 32) << 1;
    }
}

/* The corners of cell i of a pair row (as bytes, from any multiple of 4
 * cells on): corner (x, y) at bit 2x + y. */
static inline unsigned bit_pair_nibble(const uint8_t *pair_bytes, size_t i)
{
    uint64_t x;
    memcpy(&x, pair_bytes + (i >> 2), 8);
    return (unsigned)(x >> (2 * (i & 3))) & 15u;
}

/* The pair-order case code of cell b of a word from the pair bytes of the
 * word in its two planes (pw0: plane k, pw1: plane k + 1): both nibbles,
 * with the shift shared. */
static inline unsigned bit_pair_code(const uint8_t *pw0, const uint8_t *pw1, unsigned b)
{
    uint64_t n0, n1;
    memcpy(&n0, pw0 + (b >> 2), 8);
    memcpy(&n1, pw1 + (b >> 2), 8);
    unsigned sh = 2 * (b & 3);
    return ((unsigned)(n0 >> sh) & 15u) | ((unsigned)(n1 >> sh) & 15u) << 4;
}

#endif /* ISOSURF_BIT_ROWS_H */

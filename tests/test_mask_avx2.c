/*
 * test_mask_avx2.c - the AVX2 row masks (src/extract/mask_avx2.c) give the
 * same bits as the plain comparison, for every sample type, both sides
 * (flip), thresholds at and around the extremes of each type, NaN for the
 * float types, and row lengths around the 64-sample word and the vector
 * widths (tails included); and a block of rows in one call
 * (isosurf__mc_mask_rows_avx2: row stride, wider bit rows with their extra words
 * zeroed) the same as row by row. Skipped (and said so) on a CPU without
 * AVX2.
 */
#include "bit_rows.h"
#include "mc.h"
#include "test_util.h"

#include <stdint.h>

static uint64_t rng_state = 0x9e3779b97f4a7c15ull;

static uint64_t rng(void)
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/* Sample i of a row as a double (exact for every type here but u64). */
static double sample_at(isosurf_dtype t, const unsigned char *row, size_t i)
{
    switch (t) {
    case ISOSURF_U8: return ((const uint8_t *)row)[i];
    case ISOSURF_I8: return ((const int8_t *)row)[i];
    case ISOSURF_U16: return ((const uint16_t *)(const void *)row)[i];
    case ISOSURF_I16: return ((const int16_t *)(const void *)row)[i];
    case ISOSURF_U32: return ((const uint32_t *)(const void *)row)[i];
    case ISOSURF_I32: return ((const int32_t *)(const void *)row)[i];
    case ISOSURF_F32: return ((const float *)(const void *)row)[i];
    default: return ((const double *)(const void *)row)[i];
    }
}

static double thr_of(const mc_ctx *c)
{
    switch (c->dtype) {
    case ISOSURF_U8: return c->thr.u8;
    case ISOSURF_I8: return c->thr.i8;
    case ISOSURF_U16: return c->thr.u16;
    case ISOSURF_I16: return c->thr.i16;
    case ISOSURF_U32: return c->thr.u32;
    case ISOSURF_I32: return c->thr.i32;
    case ISOSURF_F32: return c->thr.f32;
    default: return c->thr.f64;
    }
}

/* Sets the threshold of type t to v (clamped into the type's range). */
static void set_thr(mc_ctx *c, double v)
{
    switch (c->dtype) {
    case ISOSURF_U8: c->thr.u8 = (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v); break;
    case ISOSURF_I8: c->thr.i8 = (int8_t)(v < -128 ? -128 : v > 127 ? 127 : v); break;
    case ISOSURF_U16: c->thr.u16 = (uint16_t)(v < 0 ? 0 : v > 65535 ? 65535 : v); break;
    case ISOSURF_I16: c->thr.i16 = (int16_t)(v < -32768 ? -32768 : v > 32767 ? 32767 : v); break;
    case ISOSURF_U32: c->thr.u32 = (uint32_t)(v < 0 ? 0 : v > 4294967295.0 ? 4294967295.0 : v); break;
    case ISOSURF_I32:
        c->thr.i32 = (int32_t)(v < -2147483648.0 ? -2147483648.0 : v > 2147483647.0 ? 2147483647.0 : v);
        break;
    case ISOSURF_F32: c->thr.f32 = (float)v; break;
    default: c->thr.f64 = v; break;
    }
}

/* Random samples: the type's extremes, values next to the threshold, NaN. */
static void fill_row(isosurf_dtype t, unsigned char *row, size_t n, double thr)
{
    size_t size = isosurf_dtype_size(t);
    for (size_t i = 0; i < n; i++) {
        uint64_t r = rng();
        double v;
        switch (r % 4) {
        case 0: v = thr; break;
        case 1: v = thr + (double)((int)(r >> 8) % 3 - 1); break;
        default: v = (double)(int64_t)(r >> 16) * 1e-6; break;
        }
        unsigned char *p = row + i * size;
        switch (t) {
        case ISOSURF_U8: *p = (r >> 40) % 7 == 0 ? (uint8_t)(r >> 48) : (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v); break;
        case ISOSURF_I8: *(int8_t *)p = (int8_t)(r >> 48); if ((r >> 40) % 2) *(int8_t *)p = (int8_t)(v < -128 ? -128 : v > 127 ? 127 : v); break;
        case ISOSURF_U16: { uint16_t x = (r >> 40) % 2 ? (uint16_t)(r >> 48) : (uint16_t)(v < 0 ? 0 : v > 65535 ? 65535 : v); memcpy(p, &x, 2); break; }
        case ISOSURF_I16: { int16_t x = (r >> 40) % 2 ? (int16_t)(r >> 48) : (int16_t)(v < -32768 ? -32768 : v > 32767 ? 32767 : v); memcpy(p, &x, 2); break; }
        case ISOSURF_U32: { uint32_t x = (r >> 40) % 2 ? (uint32_t)(r >> 32) : (uint32_t)(v < 0 ? 0 : v > 4294967295.0 ? 4294967295.0 : v); memcpy(p, &x, 4); break; }
        case ISOSURF_I32: { int32_t x = (r >> 40) % 2 ? (int32_t)(r >> 32) : (int32_t)(v < -2147483648.0 ? -2147483648.0 : v > 2147483647.0 ? 2147483647.0 : v); memcpy(p, &x, 4); break; }
        case ISOSURF_F32: { float x = (r >> 40) % 13 == 0 ? NAN : (float)v; memcpy(p, &x, 4); break; }
        default: { double x = (r >> 40) % 13 == 0 ? NAN : v; memcpy(p, &x, 8); break; }
        }
    }
}

int main(void)
{
    if (!isosurf__mc_cpu_has_avx2()) {
        printf("test_mask_avx2: this CPU has no AVX2; the portable masks are tested elsewhere\n");
        return test_finish("test_mask_avx2");
    }
    static const size_t lengths[] = {1, 2, 7, 8, 15, 16, 31, 32, 33, 63, 64, 65, 100, 127, 128, 129, 200, 257};
    static const double extremes[] = {0, 1, -1, 127, 128, 255, -128, 32767, -32768, 65535, 2147483647.0,
                                      -2147483648.0, 4294967295.0, 0.5, -0.25};
    unsigned char row[257 * 8];
    uint64_t got[8], want[8];
    for (int t = 0; t < ISOSURF_DTYPE_COUNT; t++) {
        for (size_t li = 0; li < sizeof lengths / sizeof *lengths; li++) {
            size_t n = lengths[li], rw = bit_row_words(n);
            for (int trial = 0; trial < 40; trial++) {
                mc_ctx c;
                memset(&c, 0, sizeof c);
                c.dtype = (isosurf_dtype)t;
                c.nx = n;
                c.flip = trial & 1;
                set_thr(&c, trial < 2 * 15 ? extremes[trial / 2] : (double)(int64_t)(rng() >> 40) - 8e6);
                double thr = thr_of(&c);
                fill_row(c.dtype, row, n, thr);
                memset(want, 0, sizeof want);
                for (size_t i = 0; i < n; i++) {
                    double v = sample_at(c.dtype, row, i);
                    if (c.flip ? v <= thr : v >= thr)
                        want[i / 64] |= 1ull << (i % 64);
                }
                memset(got, 0xa5, sizeof got);
                CHECK(isosurf__mc_mask_rows_avx2(&c, (const char *)row, 0, 1, n, got, rw) == 1);
                int same = 1;
                for (size_t w = 0; w < rw; w++)
                    same &= got[w] == want[w];
                CHECK_MSG(same, "%s n %zu flip %d threshold %g", isosurf_dtype_name(c.dtype), n,
                          c.flip, thr);
            }
        }
    }
    /* Several rows in one call: rows 3 samples apart beyond their length,
     * bit rows two words wider than needed (those must come back 0). */
    enum { ROWS = 5, GAP = 3 };
    static const size_t block_lengths[] = {1, 63, 64, 65, 130, 256};
    static unsigned char block[ROWS * (256 + GAP) * 8];
    uint64_t rows_got[ROWS * 8], row_want[8];
    /* in_place: the block is the volume (mc_ctx.end), so the partial words
     * of all but the last rows are read past their row's end */
    for (int t = 0; t < ISOSURF_DTYPE_COUNT; t++)
        for (size_t li = 0; li < sizeof block_lengths / sizeof *block_lengths; li++)
            for (int variant = 0; variant < 4; variant++) {
                int flip = variant & 1, in_place = variant >> 1;
                size_t n = block_lengths[li], size = isosurf_dtype_size((isosurf_dtype)t);
                size_t rw = (n + 63) / 64 + 2, stride = (n + GAP) * size;
                mc_ctx c;
                memset(&c, 0, sizeof c);
                c.dtype = (isosurf_dtype)t;
                c.nx = n;
                c.flip = flip;
                c.end = in_place ? (const char *)block + ROWS * stride : NULL;
                set_thr(&c, 1.0);
                for (int r = 0; r < ROWS; r++)
                    fill_row(c.dtype, block + r * stride, n + GAP, thr_of(&c));
                memset(rows_got, 0xa5, sizeof rows_got);
                CHECK(isosurf__mc_mask_rows_avx2(&c, (const char *)block, (ptrdiff_t)stride, ROWS, n,
                                        rows_got, rw) == 1);
                int same = 1;
                for (int r = 0; r < ROWS; r++) {
                    memset(row_want, 0, sizeof row_want);
                    for (size_t i = 0; i < n; i++) {
                        double v = sample_at(c.dtype, block + r * stride, i);
                        if (flip ? v <= thr_of(&c) : v >= thr_of(&c))
                            row_want[i / 64] |= 1ull << (i % 64);
                    }
                    for (size_t w = 0; w < rw; w++)
                        same &= rows_got[r * rw + w] == row_want[w];
                }
                CHECK_MSG(same, "rows: %s n %zu flip %d in place %d", isosurf_dtype_name(c.dtype),
                          n, flip, in_place);
            }
    return test_finish("test_mask_avx2");
}

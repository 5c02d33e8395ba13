/*
 * mask_avx2.c - the inside mask of one contiguous row straight into bit
 * words (bit_rows.h) with AVX2 compares and movemask: 8 to 32 samples per
 * instruction pair instead of a byte per sample and a pack. Chosen at run
 * time where the CPU has AVX2 (isosurf__mc_mask_rows_avx2); elsewhere, and for
 * strided rows, mc_kernel.h's portable loop gives the same bits.
 *
 * Inside is v >= thr, or v <= thr with `flip`; NaN is never inside. A row's
 * last partial word is read in place, past the row's end, where the volume
 * goes on for a whole word (mc_ctx.end), its extra bits then cleared; else
 * it goes through the same code from a padded copy. Signed
 * integers compare with cmpgt (v >= t is !(t > v)); unsigned ones are moved
 * to signed order by flipping the sign bit first.
 */
#include "bit_rows.h"
#include "mc.h"

#if ISOSURF_HAVE_AVX2_MASK

#include <immintrin.h>
#include <string.h>

#define AVX2 __attribute__((target("avx2")))

/* The rows the type kernels below mask: `rows` rows from `row`, `row_stride`
 * bytes apart, their first `full` words (64 samples each) into words[r * rw],
 * the words from `full` to `rw` of each zeroed. */
typedef struct mask_rows {
    const char *row;
    ptrdiff_t row_stride;
    size_t rows, full;
    uint64_t *words;
    size_t rw;
    int flip;
} mask_rows;

static inline void zero_tail(uint64_t *words, size_t from, size_t rw)
{
    for (size_t w = from; w < rw; w++)
        words[w] = 0;
}

/* 32 floats at p: bit q set if p[q] is inside (v >= t, or v <= t with
 * flip; the compares are written t <= v and t >= v so that they read
 * memory directly). The four compares' lanes are narrowed to bytes (packs
 * works within 128-bit halves, so the dwords are put back in order) and
 * read with one movemask. */
AVX2 static inline uint32_t inside_f32x32(const float *p, __m256 t, int flip)
{
    __m256 m[4];
    for (int g = 0; g < 4; g++)
        m[g] = flip ? _mm256_cmp_ps(t, _mm256_loadu_ps(p + 8 * g), _CMP_GE_OQ)
                    : _mm256_cmp_ps(t, _mm256_loadu_ps(p + 8 * g), _CMP_LE_OQ);
    __m256i ab = _mm256_packs_epi32(_mm256_castps_si256(m[0]), _mm256_castps_si256(m[1]));
    __m256i cd = _mm256_packs_epi32(_mm256_castps_si256(m[2]), _mm256_castps_si256(m[3]));
    __m256i bytes = _mm256_packs_epi16(ab, cd); /* dwords a0 b0 c0 d0 | a1 b1 c1 d1 */
    bytes = _mm256_permutevar8x32_epi32(bytes, _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7));
    return (uint32_t)_mm256_movemask_epi8(bytes);
}

/* One side's loop (flip a constant where it is inlined). */
AVX2 static inline void rows_f32_side(const mask_rows *r, __m256 t, int flip)
{
    for (size_t q = 0; q < r->rows; q++) {
        const float *p = (const float *)(const void *)(r->row + (ptrdiff_t)q * r->row_stride);
        uint64_t *words = r->words + q * r->rw;
        for (size_t w = 0; w < r->full; w++, p += 64)
            words[w] = (uint64_t)inside_f32x32(p, t, flip) |
                       (uint64_t)inside_f32x32(p + 32, t, flip) << 32;
        zero_tail(words, r->full, r->rw);
    }
}

AVX2 static void rows_f32(const mask_rows *r, float thr)
{
    const __m256 t = _mm256_set1_ps(thr);
    if (r->flip)
        rows_f32_side(r, t, 1);
    else
        rows_f32_side(r, t, 0);
}

AVX2 static void rows_f64(const mask_rows *r, double thr)
{
    const __m256d t = _mm256_set1_pd(thr);
    for (size_t q = 0; q < r->rows; q++) {
        const char *row = r->row + (ptrdiff_t)q * r->row_stride;
        uint64_t *words = r->words + q * r->rw;
        for (size_t w = 0; w < r->full; w++) {
            uint64_t acc = 0;
            for (int g = 0; g < 16; g++) {
                __m256d v =
                    _mm256_loadu_pd((const double *)(const void *)(row + 8 * (64 * w + 4 * g)));
                __m256d m =
                    r->flip ? _mm256_cmp_pd(v, t, _CMP_LE_OQ) : _mm256_cmp_pd(v, t, _CMP_GE_OQ);
                acc |= (uint64_t)(unsigned)_mm256_movemask_pd(m) << (4 * g);
            }
            words[w] = acc;
        }
        zero_tail(words, r->full, r->rw);
    }
}

/* 32 signed bytes: mask of inside lanes. */
AVX2 static inline uint32_t inside8(__m256i v, __m256i t, int flip)
{
    /* v >= t  <=>  !(t > v);  v <= t  <=>  !(v > t) */
    __m256i out = flip ? _mm256_cmpgt_epi8(v, t) : _mm256_cmpgt_epi8(t, v);
    return ~(uint32_t)_mm256_movemask_epi8(out);
}

AVX2 static void rows_8(const mask_rows *r, int8_t thr, int is_unsigned)
{
    const __m256i bias = _mm256_set1_epi8(is_unsigned ? (char)0x80 : 0);
    const __m256i t = _mm256_set1_epi8((char)thr);
    for (size_t q = 0; q < r->rows; q++) {
        const char *row = r->row + (ptrdiff_t)q * r->row_stride;
        uint64_t *words = r->words + q * r->rw;
        for (size_t w = 0; w < r->full; w++) {
            const char *p = row + 64 * w;
            __m256i a =
                _mm256_xor_si256(_mm256_loadu_si256((const __m256i *)(const void *)p), bias);
            __m256i b = _mm256_xor_si256(
                _mm256_loadu_si256((const __m256i *)(const void *)(p + 32)), bias);
            words[w] = (uint64_t)inside8(a, t, r->flip) | (uint64_t)inside8(b, t, r->flip) << 32;
        }
        zero_tail(words, r->full, r->rw);
    }
}

/* 32 samples of 16 bits at p (biased to signed order): mask of inside lanes. */
AVX2 static inline uint32_t inside16x32(const char *p, __m256i bias, __m256i t, int flip)
{
    __m256i a = _mm256_xor_si256(_mm256_loadu_si256((const __m256i *)(const void *)p), bias);
    __m256i b =
        _mm256_xor_si256(_mm256_loadu_si256((const __m256i *)(const void *)(p + 32)), bias);
    __m256i oa = flip ? _mm256_cmpgt_epi16(a, t) : _mm256_cmpgt_epi16(t, a);
    __m256i ob = flip ? _mm256_cmpgt_epi16(b, t) : _mm256_cmpgt_epi16(t, b);
    /* packs works per 128-bit lane: a0 b0 a1 b1 -> reorder to a0 a1 b0 b1 */
    __m256i packed = _mm256_permute4x64_epi64(_mm256_packs_epi16(oa, ob), 0xD8);
    return ~(uint32_t)_mm256_movemask_epi8(packed);
}

AVX2 static void rows_16(const mask_rows *r, int16_t thr, int is_unsigned)
{
    const __m256i bias = _mm256_set1_epi16(is_unsigned ? (short)0x8000 : 0);
    const __m256i t = _mm256_set1_epi16(thr);
    for (size_t q = 0; q < r->rows; q++) {
        const char *row = r->row + (ptrdiff_t)q * r->row_stride;
        uint64_t *words = r->words + q * r->rw;
        for (size_t w = 0; w < r->full; w++) {
            const char *p = row + 2 * 64 * w;
            words[w] = (uint64_t)inside16x32(p, bias, t, r->flip) |
                       (uint64_t)inside16x32(p + 64, bias, t, r->flip) << 32;
        }
        zero_tail(words, r->full, r->rw);
    }
}

AVX2 static void rows_32(const mask_rows *r, int32_t thr, int is_unsigned)
{
    const __m256i bias = _mm256_set1_epi32(is_unsigned ? (int)0x80000000u : 0);
    const __m256i t = _mm256_set1_epi32(thr);
    for (size_t q = 0; q < r->rows; q++) {
        const char *row = r->row + (ptrdiff_t)q * r->row_stride;
        uint64_t *words = r->words + q * r->rw;
        for (size_t w = 0; w < r->full; w++) {
            uint64_t acc = 0;
            for (int g = 0; g < 8; g++) {
                const char *p = row + 4 * (64 * w + 8 * g);
                __m256i v =
                    _mm256_xor_si256(_mm256_loadu_si256((const __m256i *)(const void *)p), bias);
                __m256i out = r->flip ? _mm256_cmpgt_epi32(v, t) : _mm256_cmpgt_epi32(t, v);
                unsigned m = ~(unsigned)_mm256_movemask_ps(_mm256_castsi256_ps(out)) & 0xffu;
                acc |= (uint64_t)m << (8 * g);
            }
            words[w] = acc;
        }
        zero_tail(words, r->full, r->rw);
    }
}

/* The full words of the rows with the vector code; returns 0 for an
 * unknown type. */
static int rows_words(const mc_ctx *c, const mask_rows *r)
{
    switch (c->dtype) {
    case ISOSURF_F32: rows_f32(r, c->thr.f32); return 1;
    case ISOSURF_F64: rows_f64(r, c->thr.f64); return 1;
    case ISOSURF_U8: rows_8(r, (int8_t)(c->thr.u8 ^ 0x80u), 1); return 1;
    case ISOSURF_I8: rows_8(r, c->thr.i8, 0); return 1;
    case ISOSURF_U16: rows_16(r, (int16_t)(c->thr.u16 ^ 0x8000u), 1); return 1;
    case ISOSURF_I16: rows_16(r, c->thr.i16, 0); return 1;
    case ISOSURF_U32: rows_32(r, (int32_t)(c->thr.u32 ^ 0x80000000u), 1); return 1;
    case ISOSURF_I32: rows_32(r, c->thr.i32, 0); return 1;
    default: return 0;
    }
}

/* The last n % 64 samples of the row at p through the same code, from a copy
 * padded to a whole word, into *word (the padding's bits cleared). */
static void mask_tail(const mc_ctx *c, const char *p, size_t n, uint64_t *word)
{
    size_t full = n / 64, rest = n % 64, size = isosurf_dtype_size(c->dtype);
    unsigned char pad[64 * 8];
    uint64_t last;
    memcpy(pad, p + full * 64 * size, rest * size);
    memset(pad + rest * size, 0, (64 - rest) * size);
    mask_rows r = {(const char *)pad, 0, 1, 1, &last, 1, c->flip};
    rows_words(c, &r);
    *word = last & ((1ull << rest) - 1);
}

int isosurf__mc_mask_rows_avx2(const mc_ctx *c, const char *row, ptrdiff_t row_stride, size_t rows,
                      size_t n, uint64_t *words, size_t rw)
{
    size_t full = n / 64, rest = n % 64, size = isosurf_dtype_size(c->dtype);
    /* The rows whose partial word is read in place: the first `direct`
     * ones, rows going up in memory, whose last word's 64 samples lie in
     * the volume. */
    size_t direct = 0;
    if (rest && c->end && row_stride >= 0) {
        size_t need = (full + 1) * 64 * size;
        direct = rows;
        while (direct > 0) {
            const char *p = row + (ptrdiff_t)(direct - 1) * row_stride;
            if (p <= c->end && (size_t)(c->end - p) >= need)
                break;
            direct--;
        }
    }
    if (direct) {
        mask_rows d = {row, row_stride, direct, full + 1, words, rw, c->flip};
        if (!rows_words(c, &d))
            return 0;
        for (size_t q = 0; q < direct; q++)
            words[q * rw + full] &= (1ull << rest) - 1;
    }
    if (direct == rows)
        return 1;
    /* the others' partial words are zeroed here and set below */
    mask_rows r = {row + (ptrdiff_t)direct * row_stride, row_stride, rows - direct, full,
                   words + direct * rw, rw, c->flip};
    if (!rows_words(c, &r))
        return 0;
    if (rest)
        for (size_t q = direct; q < rows; q++)
            mask_tail(c, row + (ptrdiff_t)q * row_stride, n, words + q * rw + full);
    return 1;
}

int isosurf__mc_mask_run_avx2(const mc_ctx *c, const char *p, size_t n, uint64_t *words)
{
    return isosurf__mc_mask_rows_avx2(c, p, 0, 1, n, words, (n + 63) / 64);
}

int isosurf__mc_cpu_has_avx2(void)
{
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2");
}

#else

int isosurf__mc_mask_run_avx2(const mc_ctx *c, const char *p, size_t n, uint64_t *words)
{
    (void)c;
    (void)p;
    (void)n;
    (void)words;
    return 0;
}

int isosurf__mc_mask_rows_avx2(const mc_ctx *c, const char *row, ptrdiff_t row_stride, size_t rows,
                      size_t n, uint64_t *words, size_t rw)
{
    (void)c;
    (void)row;
    (void)row_stride;
    (void)rows;
    (void)n;
    (void)words;
    (void)rw;
    return 0;
}

int isosurf__mc_cpu_has_avx2(void)
{
    return 0;
}

#endif

/*
 * emit_avx512.c - pass 2's triangles of the cells the table is right for,
 * with AVX-512 (mc.c's emit_cells): a cell's twelve edge ids lie in the
 * first ten ids of its sample in rows j and j + 1 of the id block
 * (mc_cells.h), so two 16-id loads, one two-source permute by the case's
 * lanes and one store write all its triangles, with no loop over them. The
 * scalar copy's loop exit, taken after one to five triangles, is
 * mispredicted about once a cell. The store is all 16 lanes, the ones past
 * the cell's triangles overwritten by the next cells', except within 16
 * ids of the layer's end (`end`: the next slab's may be past it), where it
 * is masked, because a masked store for every cell is slower
 * (bench/README.md). Chosen at run time where the CPU has AVX-512
 * (isosurf__mc_cpu_has_avx512); the same ids in the same order as the scalar copy,
 * so the same bytes.
 */
#include "bit_rows.h"
#include "mc_cells.h"

#if ISOSURF_HAVE_PAIR_ROWS

#include <immintrin.h>

int isosurf__mc_cpu_has_avx512(void)
{
    return __builtin_cpu_supports("avx512f");
}

__attribute__((target("avx512f,bmi,bmi2"))) uint64_t
isosurf__mc_emit_word_avx512(const mc_cells *cells, int parity, const uint32_t *ids, size_t row,
                    const uint8_t *pw0, const uint8_t *pw1, uint64_t act, uint32_t **out,
                    const uint32_t *end)
{
    const uint8_t(*lanes)[16] = cells->lanes[parity];
    const uint8_t *count = cells->triangle_count;
    uint32_t *o = *out;
    for (; act; act &= act - 1) {
        unsigned b = (unsigned)__builtin_ctzll(act), code = bit_pair_code(pw0, pw1, b);
        unsigned n = 3u * count[code];
        if (!n)
            break; /* mc33's slow case: back to the caller */
        const uint32_t *at = ids + MC_ID_STRIDE * b;
        __m512i lo = _mm512_loadu_si512(at), hi = _mm512_loadu_si512(at + row);
        __m512i lane = _mm512_cvtepu8_epi32(_mm_loadu_si128((const __m128i *)lanes[code]));
        __m512i tri = _mm512_permutex2var_epi32(lo, lane, hi);
        if (o + 16 <= end) /* past the cell's ids: overwritten by the next cells' */
            _mm512_storeu_si512(o, tri);
        else
            _mm512_mask_storeu_epi32(o, (__mmask16)((1u << n) - 1), tri);
        o += n;
    }
    *out = o;
    return act;
}

#else

int isosurf__mc_cpu_has_avx512(void)
{
    return 0;
}

uint64_t isosurf__mc_emit_word_avx512(const mc_cells *cells, int parity, const uint32_t *ids, size_t row,
                             const uint8_t *pw0, const uint8_t *pw1, uint64_t act,
                             uint32_t **out, const uint32_t *end)
{
    (void)cells, (void)parity, (void)ids, (void)row, (void)pw0, (void)pw1, (void)out, (void)end;
    return act;
}

#endif

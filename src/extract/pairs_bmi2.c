/*
 * pairs_bmi2.c - a plane's pair rows (bit_rows.h) with BMI2's pdep: each
 * 32 bits of a row deposited on the even or odd bits of a word, four pdeps
 * per 64 samples of a row pair. Chosen at run time where pdep is fast
 * (isosurf__mc_cpu_has_fast_pdep): Intel since Haswell and AMD since Zen 3; AMD
 * before that (and Hygon) runs it in microcode, tens of cycles each, and
 * keeps the per-cell codes. Elsewhere (other compilers and targets) there
 * are no pair rows.
 */
#include "bit_rows.h"
#include "mc.h"
#include "mc_cells.h"

#if ISOSURF_HAVE_PAIR_ROWS

#include <cpuid.h>
#include <immintrin.h>
#include <string.h>

int isosurf__mc_cpu_has_fast_pdep(void)
{
    unsigned a, b, c, d;
    if (!__get_cpuid(0, &a, &b, &c, &d) || a < 7)
        return 0;
    char vendor[12];
    memcpy(vendor, &b, 4);
    memcpy(vendor + 4, &d, 4);
    memcpy(vendor + 8, &c, 4);
    unsigned max_leaf = a;
    if (!__get_cpuid(1, &a, &b, &c, &d))
        return 0;
    unsigned family = (a >> 8) & 15u;
    if (family == 15)
        family += (a >> 20) & 255u;
    int slow = (!memcmp(vendor, "AuthenticAMD", 12) || !memcmp(vendor, "HygonGenuine", 12)) &&
               family < 0x19;
    if (slow || max_leaf < 7)
        return 0;
    __cpuid_count(7, 0, a, b, c, d);
    return (b >> 8) & 1u; /* BMI2 */
}

__attribute__((target("bmi2"))) void isosurf__mc_pair_plane_bmi2(const uint64_t *plane,
                                                        const uint8_t *kind, size_t nx,
                                                        size_t ny, uint64_t *pairs)
{
    const uint64_t even = 0x5555555555555555ull, odd = 0xaaaaaaaaaaaaaaaaull;
    size_t rw = bit_row_words(nx), pw = bit_pair_words(nx);
    for (size_t j = 0; j + 1 < ny; j++) {
        const uint64_t *a = plane + j * rw, *b = a + rw;
        uint64_t *o = pairs + j * pw;
        if (kind && kind[j] == ROW_OUTSIDE && kind[j + 1] == ROW_OUTSIDE) {
            memset(o, 0, pw * sizeof *o);
            continue;
        }
        for (size_t w = 0; w + 1 < rw; w++) {
            o[2 * w] = _pdep_u64(a[w], even) | _pdep_u64(b[w], odd);
            o[2 * w + 1] = _pdep_u64(a[w] >> 32, even) | _pdep_u64(b[w] >> 32, odd);
        }
        o[pw - 2] = o[pw - 1] = 0; /* from the zero word */
    }
}

#else

int isosurf__mc_cpu_has_fast_pdep(void)
{
    return 0;
}

void isosurf__mc_pair_plane_bmi2(const uint64_t *plane, const uint8_t *kind, size_t nx, size_t ny,
                        uint64_t *pairs)
{
    (void)kind;
    (void)plane;
    (void)nx;
    (void)ny;
    (void)pairs;
}

#endif

/*
 * decimate_sort.c - the partial sort of decimate.c's passes: the cheapest
 * candidates (cost bits << 32 | corner) by a histogram of the top cost bits
 * that selects them, then an LSD radix sort of the cost bits.
 */
#include "decimate_sort.h"

#include <string.h>

/* The radix sort: digits of 11 bits, three of them over the 32 cost bits. */
#define DIGIT_BITS 11
#define DIGITS (1u << DIGIT_BITS)
_Static_assert(ISOSURF__DECIMATE_HISTOGRAM == 3 * DIGITS, "decimate_sort.h");

size_t isosurf__decimate_sort_cheapest(uint64_t **keys, uint64_t **keys_tmp, uint32_t *h,
                                       size_t count, size_t want)
{
    uint64_t *src = *keys, *dst = *keys_tmp;
    size_t n = count;
    if (want < count) {
        /* Keep the keys whose top digit (cost bits 20..30) is at most that
         * of the want-th smallest. */
        memset(h, 0, DIGITS * sizeof *h);
        for (size_t i = 0; i < count; i++)
            h[(src[i] >> 52) & (DIGITS - 1)]++;
        size_t sum = 0, top = 0;
        while (sum + h[top] < want)
            sum += h[top++];
        n = 0;
        for (size_t i = 0; i < count; i++)
            if (((src[i] >> 52) & (DIGITS - 1)) <= top)
                dst[n++] = src[i];
        src = dst;
        dst = *keys;
    }
    /* LSD radix sort of src[0, n) by the cost bits 32..63. */
    memset(h, 0, 3 * DIGITS * sizeof *h);
    for (size_t i = 0; i < n; i++) {
        uint64_t k = src[i];
        h[(k >> 32) & (DIGITS - 1)]++;
        h[DIGITS + ((k >> (32 + DIGIT_BITS)) & (DIGITS - 1))]++;
        h[2 * DIGITS + (k >> (32 + 2 * DIGIT_BITS))]++;
    }
    for (int d = 0; d < 3; d++) {
        uint32_t *hd = h + d * DIGITS;
        int shift = 32 + d * DIGIT_BITS;
        if (n == 0 || hd[(src[0] >> shift) & (DIGITS - 1)] == n)
            continue; /* one digit value: nothing to move */
        uint32_t sum = 0;
        for (size_t b = 0; b < DIGITS; b++) {
            uint32_t x = hd[b];
            hd[b] = sum;
            sum += x;
        }
        for (size_t i = 0; i < n; i++)
            dst[hd[(src[i] >> shift) & (DIGITS - 1)]++] = src[i];
        uint64_t *t = src;
        src = dst;
        dst = t;
    }
    /* Both buffers are the same size: the sorted one becomes *keys. */
    if (src != *keys) {
        *keys_tmp = *keys;
        *keys = src;
    }
    return n;
}


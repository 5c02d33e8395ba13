/* base64.c - base64 of little-endian 32-bit words (base64.h). */
#include "base64.h"

#include <string.h>

static const char alphabet[] =
    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

size_t isosurf__base64_length(size_t count)
{
    return (4 * count + 2) / 3 * 4;
}

/* Encodes `n` bytes into 4 * ceil(n / 3) characters at `out`. */
static size_t encode(const uint8_t *in, size_t n, char *out)
{
    size_t o = 0, i = 0;
    for (; i + 3 <= n; i += 3) {
        uint32_t v = (uint32_t)in[i] << 16 | (uint32_t)in[i + 1] << 8 | in[i + 2];
        out[o++] = alphabet[v >> 18];
        out[o++] = alphabet[(v >> 12) & 63];
        out[o++] = alphabet[(v >> 6) & 63];
        out[o++] = alphabet[v & 63];
    }
    if (i < n) {
        uint32_t v = (uint32_t)in[i] << 16 | (i + 1 < n ? (uint32_t)in[i + 1] << 8 : 0);
        out[o++] = alphabet[v >> 18];
        out[o++] = alphabet[(v >> 12) & 63];
        out[o++] = i + 1 < n ? alphabet[(v >> 6) & 63] : '=';
        out[o++] = '=';
    }
    return o;
}

isosurf_status isosurf__base64_write_words(isosurf_atomic_file *f, const void *words,
                                          size_t count, isosurf_error *err)
{
    /* 3072 words are 12288 bytes, a multiple of 3, so only the last chunk
     * is padded and the chunks concatenate into one valid encoding. */
    enum { CHUNK = 3072 };
    uint8_t bytes[4 * CHUNK];
    char text[4 * CHUNK / 3 * 4];
    for (size_t start = 0; start < count; start += CHUNK) {
        size_t n = count - start < CHUNK ? count - start : CHUNK;
        for (size_t i = 0; i < n; i++) {
            uint32_t w; /* a float's or an index's bits (no aliasing through a cast) */
            memcpy(&w, (const uint8_t *)words + 4 * (start + i), 4);
            bytes[4 * i] = (uint8_t)w;
            bytes[4 * i + 1] = (uint8_t)(w >> 8);
            bytes[4 * i + 2] = (uint8_t)(w >> 16);
            bytes[4 * i + 3] = (uint8_t)(w >> 24);
        }
        isosurf_status st = isosurf__atomic_write(f, text, encode(bytes, 4 * n, text), err);
        if (st)
            return st;
    }
    return ISOSURF_OK;
}

isosurf_status isosurf__base64_write_bytes(isosurf_atomic_file *f, const void *bytes, size_t size,
                                          isosurf_error *err)
{
    enum { CHUNK = 12288 }; /* a multiple of 3: only the last chunk is padded */
    char text[CHUNK / 3 * 4];
    for (size_t start = 0; start < size; start += CHUNK) {
        size_t n = size - start < CHUNK ? size - start : CHUNK;
        isosurf_status st =
            isosurf__atomic_write(f, text, encode((const uint8_t *)bytes + start, n, text), err);
        if (st)
            return st;
    }
    return ISOSURF_OK;
}

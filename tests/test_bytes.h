/*
 * test_bytes.h - building files byte by byte in the tests (not with the
 * library's writers): a growable byte string, integers and floats appended
 * or overwritten in either byte order, and a gzip member of any bytes.
 */
#ifndef ISOSURF_TEST_BYTES_H
#define ISOSURF_TEST_BYTES_H

#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

typedef struct bytes {
    unsigned char *p;
    size_t n, cap;
} bytes;

static inline void b_put(bytes *b, const void *data, size_t n)
{
    if (b->n + n > b->cap) {
        b->cap = (b->n + n) * 2 + 64;
        b->p = realloc(b->p, b->cap);
    }
    if (n)
        memcpy(b->p + b->n, data, n);
    b->n += n;
}

static inline void b_str(bytes *b, const char *s)
{
    b_put(b, s, strlen(s));
}

/* Appends n bytes of value c. */
static inline void b_fill(bytes *b, int c, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        unsigned char x = (unsigned char)c;
        b_put(b, &x, 1);
    }
}

/* Appends the low n bytes of v, most significant first when `be`. */
static inline void b_uint(bytes *b, uint64_t v, int n, int be)
{
    unsigned char t[8];
    for (int i = 0; i < n; i++)
        t[be ? n - 1 - i : i] = (unsigned char)(v >> (8 * i));
    b_put(b, t, (size_t)n);
}

static inline void b_f32(bytes *b, float f, int be)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    b_uint(b, u, 4, be);
}

static inline void b_f64(bytes *b, double d, int be)
{
    uint64_t u;
    memcpy(&u, &d, 8);
    b_uint(b, u, 8, be);
}

/* Overwrites n bytes at offset `at` with the low n bytes of v. */
static inline void b_set_uint(bytes *b, size_t at, uint64_t v, int n, int be)
{
    for (int i = 0; i < n; i++)
        b->p[at + (size_t)(be ? n - 1 - i : i)] = (unsigned char)(v >> (8 * i));
}

static inline void b_set_f32(bytes *b, size_t at, float f, int be)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    b_set_uint(b, at, u, 4, be);
}

static inline void b_set_f64(bytes *b, size_t at, double d, int be)
{
    uint64_t u;
    memcpy(&u, &d, 8);
    b_set_uint(b, at, u, 8, be);
}

static inline void b_free(bytes *b)
{
    free(b->p);
    memset(b, 0, sizeof *b);
}

/* A NIfTI-1 header (348 bytes + 4 extension bytes) in byte order `be`; the
 * fields not named here stay zero. */
static inline bytes b_nifti1_header(int be, int datatype, int bitpix, const int dim[8],
                                    const float pixdim[8], float vox_offset)
{
    bytes b = {0};
    b_fill(&b, 0, 352);
    b_set_uint(&b, 0, 348, 4, be);
    for (int i = 0; i < 8; i++) {
        b_set_uint(&b, 40 + 2 * (size_t)i, (uint64_t)(int64_t)dim[i], 2, be);
        b_set_f32(&b, 76 + 4 * (size_t)i, pixdim[i], be);
    }
    b_set_uint(&b, 70, (uint64_t)datatype, 2, be);
    b_set_uint(&b, 72, (uint64_t)bitpix, 2, be);
    b_set_f32(&b, 108, vox_offset, be);
    memcpy(b.p + 344, "n+1", 4);
    return b;
}

/* A NIfTI-2 header (540 bytes + 4 extension bytes) in byte order `be`, the
 * samples at vox_offset 544; the fields not named here stay zero. */
static inline bytes b_nifti2_header(int be, int datatype, int bitpix, const int64_t dim[8],
                                    const double pixdim[8])
{
    bytes b = {0};
    b_fill(&b, 0, 544);
    b_set_uint(&b, 0, 540, 4, be);
    memcpy(b.p + 4, "n+2\0\r\n\032\n", 8);
    b_set_uint(&b, 12, (uint64_t)datatype, 2, be);
    b_set_uint(&b, 14, (uint64_t)bitpix, 2, be);
    for (int i = 0; i < 8; i++) {
        b_set_uint(&b, 16 + 8 * (size_t)i, (uint64_t)dim[i], 8, be);
        b_set_f64(&b, 104 + 8 * (size_t)i, pixdim[i], be);
    }
    b_set_uint(&b, 168, 544, 8, be);
    return b;
}

/* A gzip member of data[0..n). */
static inline bytes gzip_of(const void *data, size_t n)
{
    bytes out = {0};
    z_stream zs;
    memset(&zs, 0, sizeof zs);
    deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
    out.cap = deflateBound(&zs, (uLong)n) + 64;
    out.p = malloc(out.cap);
    zs.next_in = (Bytef *)data;
    zs.avail_in = (uInt)n;
    zs.next_out = out.p;
    zs.avail_out = (uInt)out.cap;
    deflate(&zs, Z_FINISH);
    out.n = out.cap - zs.avail_out;
    deflateEnd(&zs);
    return out;
}

#endif /* ISOSURF_TEST_BYTES_H */

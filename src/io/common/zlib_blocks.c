/*
 * zlib_blocks.c - bounded inflation of zlib streams of known sizes (see
 * zlib_blocks.h), through zlib's inflate with the caller's allocator.
 */
#include "zlib_blocks.h"
#include "gzip.h"

#include <string.h>
#include <zlib.h>

#define ZB_IN_CAP 16384

uint64_t isosurf__zlib_max_inflated(uint64_t compressed)
{
    return isosurf__gzip_max_inflated(compressed);
}

/* The inflate loop. The output goes into `out` in pieces of at most 1 GiB
 * (zlib counts in uInt); once `out` is full, one spare byte tells a stream
 * that ends exactly there from one that would write past it. */
static isosurf_status inflate_all(isosurf_byte_source *src, z_stream *zs, unsigned char *in,
                                  uint64_t compressed, unsigned char *out, size_t out_size,
                                  int allow_trailing, const char *what, isosurf_error *err)
{
    const char *path = src->f->path;
    uint64_t left = compressed; /* compressed bytes not yet read from src */
    size_t handed = 0;          /* bytes of `out` given to zlib so far */
    unsigned char spill;
    for (;;) {
        if (zs->avail_in == 0 && left > 0) {
            size_t want = left < ZB_IN_CAP ? (size_t)left : ZB_IN_CAP, got;
            isosurf_status st = isosurf__byte_source_read(src, in, want, &got, err);
            if (st)
                return st;
            ISOSURF_RETURN_IF(got < want, err, ISOSURF_ERR_FORMAT,
                              "%s: %s: the data ends %llu bytes into %llu bytes of zlib data", path,
                              what, (unsigned long long)(compressed - left + got),
                              (unsigned long long)compressed);
            left -= got;
            zs->next_in = in;
            zs->avail_in = (uInt)got;
        }
        if (zs->avail_out == 0) {
            size_t k = out_size - handed;
            if (k > ((size_t)1 << 30))
                k = (size_t)1 << 30;
            zs->next_out = k ? out + handed : &spill;
            zs->avail_out = k ? (uInt)k : 1;
            handed += k;
        }
        int ret = inflate(zs, Z_NO_FLUSH);
        ISOSURF_RETURN_IF(zs->total_out > out_size, err, ISOSURF_ERR_FORMAT,
                          "%s: %s: zlib data inflates past the declared %zu bytes", path, what,
                          out_size);
        if (ret == Z_STREAM_END)
            break;
        ISOSURF_RETURN_IF(ret == Z_MEM_ERROR, err, ISOSURF_ERR_NO_MEMORY,
                          "%s: %s: out of memory while inflating", path, what);
        ISOSURF_RETURN_IF(ret != Z_OK && ret != Z_BUF_ERROR, err, ISOSURF_ERR_FORMAT,
                          "%s: %s: zlib data is corrupt after %llu bytes: %s", path, what,
                          (unsigned long long)zs->total_out, zs->msg ? zs->msg : "invalid stream");
        ISOSURF_RETURN_IF(left == 0 && zs->avail_in == 0 && zs->avail_out > 0, err,
                          ISOSURF_ERR_FORMAT,
                          "%s: %s: zlib data is truncated: %llu compressed bytes inflate to %llu "
                          "of %zu bytes without reaching the stream's end",
                          path, what, (unsigned long long)compressed,
                          (unsigned long long)zs->total_out, out_size);
    }
    ISOSURF_RETURN_IF(zs->total_out < out_size, err, ISOSURF_ERR_FORMAT,
                      "%s: %s: zlib data inflates to %llu bytes, less than the declared %zu", path,
                      what, (unsigned long long)zs->total_out, out_size);
    ISOSURF_RETURN_IF(!allow_trailing && (left > 0 || zs->avail_in > 0), err, ISOSURF_ERR_FORMAT,
                      "%s: %s: the zlib stream ends %llu bytes before its declared %llu "
                      "compressed bytes",
                      path, what, (unsigned long long)(left + zs->avail_in),
                      (unsigned long long)compressed);
    return ISOSURF_OK;
}

isosurf_status isosurf__zlib_inflate_exact(isosurf_byte_source *src, uint64_t compressed,
                                          void *out, size_t out_size, int allow_trailing,
                                          const char *what, const isosurf_allocator *allocator,
                                          isosurf_error *err)
{
    const char *path = src->f->path;
    isosurf_allocator a = isosurf__allocator_resolve(allocator);
    unsigned char *in = isosurf__alloc(&a, ZB_IN_CAP);
    ISOSURF_RETURN_IF(!in, err, ISOSURF_ERR_NO_MEMORY, "%s: %s: out of memory for zlib input",
                      path, what);
    z_stream zs;
    memset(&zs, 0, sizeof zs);
    zs.zalloc = isosurf__zlib_alloc;
    zs.zfree = isosurf__zlib_free;
    zs.opaque = &a;
    int ret = inflateInit(&zs);
    if (ret != Z_OK) {
        isosurf__free(&a, in);
        return isosurf__fail(err, ret == Z_MEM_ERROR ? ISOSURF_ERR_NO_MEMORY : ISOSURF_ERR_IO,
                            "%s: %s: cannot start inflating: zlib error %d", path, what, ret);
    }
    isosurf_status st =
        inflate_all(src, &zs, in, compressed, out, out_size, allow_trailing, what, err);
    inflateEnd(&zs);
    isosurf__free(&a, in);
    return st;
}

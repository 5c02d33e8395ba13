/*
 * out_buffer.c - the writers' buffered output (out_buffer.h).
 */
#include "out_buffer.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* ---- buffered output ----------------------------------------------------- */

isosurf_status isosurf__out_flush(isosurf_out *o)
{
    isosurf_status st = isosurf__atomic_write(o->file, o->buf, o->len, o->err);
    o->len = 0;
    return st;
}

unsigned char *isosurf__out_reserve(isosurf_out *o, size_t n)
{
    ISOSURF_ASSERT(n <= ISOSURF_OUT_CHUNK);
    if (ISOSURF_OUT_CHUNK - o->len < n && isosurf__out_flush(o) != ISOSURF_OK)
        return NULL;
    unsigned char *p = o->buf + o->len;
    o->len += n;
    return p;
}

isosurf_status isosurf__out_write(isosurf_out *o, const void *data, size_t n)
{
    const unsigned char *src = data;
    if (n >= ISOSURF_OUT_CHUNK) { /* a big block goes to the file as it is, not chunk by chunk */
        isosurf_status st = isosurf__out_flush(o);
        return st != ISOSURF_OK ? st : isosurf__atomic_write(o->file, src, n, o->err);
    }
    while (n > 0) {
        if (o->len == ISOSURF_OUT_CHUNK) {
            isosurf_status st = isosurf__out_flush(o);
            if (st != ISOSURF_OK)
                return st;
        }
        size_t room = ISOSURF_OUT_CHUNK - o->len;
        size_t k = n < room ? n : room;
        memcpy(o->buf + o->len, src, k);
        o->len += k;
        src += k;
        n -= k;
    }
    return ISOSURF_OK;
}

isosurf_status isosurf__out_printf(isosurf_out *o, const char *fmt, ...)
{
    for (int attempt = 0; attempt < 2; attempt++) {
        size_t room = ISOSURF_OUT_CHUNK - o->len;
        va_list ap;
        va_start(ap, fmt);
        int n = vsnprintf((char *)o->buf + o->len, room, fmt, ap);
        va_end(ap);
        if (n < 0)
            return isosurf__fail(o->err, ISOSURF_ERR_IO, "%s: cannot format output",
                                o->file->final_path);
        if ((size_t)n < room) {
            o->len += (size_t)n;
            return ISOSURF_OK;
        }
        isosurf_status st = isosurf__out_flush(o);
        if (st != ISOSURF_OK)
            return st;
    }
    return isosurf__fail(o->err, ISOSURF_ERR_IO, "%s: output line longer than %zu bytes",
                        o->file->final_path, ISOSURF_OUT_CHUNK);
}

isosurf_status isosurf__out_le32(isosurf_out *o, const void *values, size_t n)
{
    if (isosurf_host_little_endian())
        return isosurf__out_write(o, values, 4 * n);
    const unsigned char *src = values;
    for (size_t i = 0, k; i < n; i += k) {
        unsigned char *p = isosurf_out_records(o, n - i, 4, &k);
        if (!p)
            return ISOSURF_ERR_IO;
        for (size_t q = 0; q < k; q++) {
            uint32_t v;
            memcpy(&v, src + 4 * (i + q), 4);
            isosurf_put_u32le(p + 4 * q, v);
        }
    }
    return ISOSURF_OK;
}

/*
 * out_buffer.h - the writers' buffered output over an atomic file
 * (file_io.h), and the little-endian byte helpers of the binary formats.
 * Writers fill a 1 MiB chunk (ISOSURF_OUT_CHUNK) in memory and hand it to
 * the file when it is full, so large meshes are written in a few big writes
 * instead of one per value.
 */
#ifndef ISOSURF_OUT_BUFFER_H
#define ISOSURF_OUT_BUFFER_H

#include "file_io.h"

#include <string.h>

/* The writers' staging buffer: large enough that a big mesh goes to the file
 * in a few large writes, far past stdio's 4 KiB buffer (bench/README.md). */
#define ISOSURF_OUT_CHUNK ((size_t)1024 * 1024)

typedef struct isosurf_out {
    isosurf_atomic_file *file;
    unsigned char *buf; /* ISOSURF_OUT_CHUNK bytes */
    size_t len;
    isosurf_error *err;
} isosurf_out;

/* Room for n (<= ISOSURF_OUT_CHUNK) bytes at the end of the chunk, flushing
 * first if needed; the caller fills all n. NULL after a write error (err
 * filled). */
unsigned char *isosurf__out_reserve(isosurf_out *o, size_t n);
/* Room for the next k = min(left, a chunk's worth) records of `record`
 * bytes each, in *k; the caller fills them all. NULL after a write error. */
static inline unsigned char *isosurf_out_records(isosurf_out *o, size_t left, size_t record,
                                                 size_t *k)
{
    size_t batch = ISOSURF_OUT_CHUNK / record;
    *k = left < batch ? left : batch;
    return isosurf__out_reserve(o, *k * record);
}
/* Appends bytes; any size. */
isosurf_status isosurf__out_write(isosurf_out *o, const void *data, size_t n);
/* Appends formatted text (one call must produce less than a chunk). */
isosurf_status isosurf__out_printf(isosurf_out *o, const char *fmt, ...) ISOSURF_PRINTF(2, 3);
/* Hands the buffered bytes to the file. */
isosurf_status isosurf__out_flush(isosurf_out *o);
/* Appends n 32-bit values (floats or integers) little endian. */
isosurf_status isosurf__out_le32(isosurf_out *o, const void *values, size_t n);

static inline void isosurf_put_u16le(unsigned char *p, uint16_t v)
{
    p[0] = (unsigned char)v;
    p[1] = (unsigned char)(v >> 8);
}

/* 1 on a little-endian host, where the binary formats' records are the
 * mesh's arrays as they are. */
static inline int isosurf_host_little_endian(void)
{
    const uint16_t one = 1;
    unsigned char first;
    memcpy(&first, &one, 1);
    return first == 1;
}

static inline void isosurf_put_u32le(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)v;
    p[1] = (unsigned char)(v >> 8);
    p[2] = (unsigned char)(v >> 16);
    p[3] = (unsigned char)(v >> 24);
}

static inline void isosurf_put_u64le(unsigned char *p, uint64_t v)
{
    for (int i = 0; i < 8; i++)
        p[i] = (unsigned char)(v >> (8 * i));
}

static inline void isosurf_put_f32le(unsigned char *p, float v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    isosurf_put_u32le(p, u);
}

static inline uint32_t isosurf_get_u32le(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static inline float isosurf_get_f32le(const unsigned char *p)
{
    uint32_t u = isosurf_get_u32le(p);
    float v;
    memcpy(&v, &u, sizeof v);
    return v;
}

/* Appends one little-endian 32- or 64-bit value. */
static inline isosurf_status isosurf_out_u32le(isosurf_out *o, uint32_t v)
{
    unsigned char *p = isosurf__out_reserve(o, 4);
    if (!p)
        return ISOSURF_ERR_IO;
    isosurf_put_u32le(p, v);
    return ISOSURF_OK;
}

static inline isosurf_status isosurf_out_u64le(isosurf_out *o, uint64_t v)
{
    unsigned char *p = isosurf__out_reserve(o, 8);
    if (!p)
        return ISOSURF_ERR_IO;
    isosurf_put_u64le(p, v);
    return ISOSURF_OK;
}

#endif /* ISOSURF_OUT_BUFFER_H */

/*
 * sample_write.c - the volume writers' shared sample output: walks any view
 * (strides of any sign) and emits little-endian rows, raw, through gzip or
 * as text (volume_formats.h).
 */
#include "volume_formats.h"

#include <string.h>

/* Samples gathered per write; bounds the row buffer for very wide volumes. */
#define SAMPLE_CHUNK ((size_t)1 << 16)

isosurf_status isosurf__vol_write_bytes(isosurf_atomic_file *f, isosurf_gzip_writer *gz,
                                       const void *data, size_t size, isosurf_error *err)
{
    return gz ? isosurf__gzip_writer_write(gz, data, size, err)
              : isosurf__atomic_write(f, data, size, err);
}

static void view_strides(const isosurf_volume *v, ptrdiff_t s[3])
{
    size_t size = isosurf_dtype_size(v->dtype);
    if (v->strides[0] == 0 && v->strides[1] == 0 && v->strides[2] == 0) {
        s[0] = (ptrdiff_t)size;
        s[1] = (ptrdiff_t)(size * v->dims[0]);
        s[2] = (ptrdiff_t)(size * v->dims[0] * v->dims[1]);
    } else {
        for (int a = 0; a < 3; a++)
            s[a] = v->strides[a];
    }
}

/* Copies n samples starting at src with step `step` into dst, little endian. */
static void gather(unsigned char *dst, const unsigned char *src, ptrdiff_t step, size_t n,
                   size_t size, int swap)
{
    if (step == (ptrdiff_t)size) {
        memcpy(dst, src, n * size);
    } else {
        for (size_t i = 0; i < n; i++)
            memcpy(dst + i * size, src + (ptrdiff_t)i * step, size);
    }
    if (swap && size > 1)
        isosurf__vol_swap(dst, n, size);
}

isosurf_status isosurf__vol_write_samples(isosurf_atomic_file *f, isosurf_gzip_writer *gz,
                                         const isosurf_volume *v, isosurf_error *err)
{
    size_t size = isosurf_dtype_size(v->dtype), nx = v->dims[0];
    size_t chunk = nx < SAMPLE_CHUNK ? nx : SAMPLE_CHUNK;
    ptrdiff_t s[3];
    view_strides(v, s);
    int swap = isosurf__vol_host_big_endian();
    isosurf_allocator a = isosurf__allocator_resolve(NULL);
    unsigned char *row = isosurf__alloc(&a, chunk * size);
    ISOSURF_RETURN_IF(!row, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", f->final_path);
    const unsigned char *base = v->data;
    isosurf_status st = ISOSURF_OK;
    for (size_t k = 0; k < v->dims[2] && !st; k++) {
        for (size_t j = 0; j < v->dims[1] && !st; j++) {
            const unsigned char *line = base + (ptrdiff_t)j * s[1] + (ptrdiff_t)k * s[2];
            for (size_t i = 0; i < nx && !st; i += chunk) {
                size_t n = nx - i < chunk ? nx - i : chunk;
                gather(row, line + (ptrdiff_t)i * s[0], s[0], n, size, swap);
                st = isosurf__vol_write_bytes(f, gz, row, n * size, err);
            }
        }
    }
    isosurf__free(&a, row);
    return st;
}

isosurf_status isosurf__vol_write_gzip(isosurf_atomic_file *f, const void *head, size_t head_size,
                                      const isosurf_volume *v, isosurf_error *err)
{
    isosurf_gzip_writer gz;
    isosurf_status st = isosurf__gzip_writer_open(&gz, f, err);
    if (!st)
        st = isosurf__gzip_writer_write(&gz, head, head_size, err);
    if (!st)
        st = isosurf__vol_write_samples(f, &gz, v, err);
    if (st) {
        isosurf__gzip_writer_abort(&gz);
        return st;
    }
    return isosurf__gzip_writer_finish(&gz, err);
}

isosurf_status isosurf__vol_write_ascii(isosurf_atomic_file *f, const isosurf_volume *v,
                                       isosurf_error *err)
{
    /* value_scale is 1 and value_offset 0 here, so samples are raw values;
     * %.9g and %.17g are the shortest formats that round-trip f32 and f64. */
    const char *fmt = v->dtype == ISOSURF_F64 ? "%.17g" : v->dtype == ISOSURF_F32 ? "%.9g" : "%.0f";
    isosurf_status st = ISOSURF_OK;
    for (size_t k = 0; k < v->dims[2] && !st; k++) {
        for (size_t j = 0; j < v->dims[1] && !st; j++) {
            for (size_t i = 0; i < v->dims[0] && !st; i++) {
                if (i)
                    st = isosurf__atomic_write(f, " ", 1, err);
                if (!st)
                    st = isosurf__atomic_printf(f, err, fmt, isosurf_volume_sample(v, i, j, k));
            }
            if (!st)
                st = isosurf__atomic_write(f, "\n", 1, err);
        }
    }
    return st;
}

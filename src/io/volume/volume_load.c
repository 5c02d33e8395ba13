/*
 * volume_load.c - the shared sample loader (isosurf__vol_load): loads the
 * samples a parsed layout describes: bounded reads of just the needed byte
 * range for raw data, capped inflation for gzip, a checked number parser for
 * ASCII, zlib and VTK XML blocks. Every size is checked against the file and
 * for overflow before the sample buffer is allocated.
 */
#include "sample.h"
#include "volume_formats.h"
#include "zlib_blocks.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- the loader ----------------------------------------------------------- */

/* Advances *pos past `lines` newline characters. */
static isosurf_status skip_lines(isosurf_vol_file *f, uint64_t *pos, uint64_t lines,
                                 isosurf_error *err)
{
    unsigned char buf[4096];
    uint64_t seen = 0;
    while (seen < lines) {
        size_t got;
        isosurf_status st = isosurf__vol_file_read_at(f, *pos, buf, sizeof buf, &got, err);
        if (st)
            return st;
        ISOSURF_RETURN_IF(got == 0, err, ISOSURF_ERR_FORMAT,
                          "%s: line skip: %llu lines, but the file has only %llu", f->path,
                          (unsigned long long)lines, (unsigned long long)seen);
        size_t i = 0;
        for (; i < got && seen < lines; i++)
            seen += buf[i] == '\n';
        *pos += i;
    }
    return ISOSURF_OK;
}

/* Where raw samples start; checks that they fit in the file. */
static isosurf_status raw_start(const isosurf_vol_layout *L, const isosurf_vol_file *f,
                                uint64_t pos, size_t bytes, uint64_t *start, isosurf_error *err)
{
    if (L->data_at_end) {
        ISOSURF_RETURN_IF(f->size < pos || f->size - pos < bytes, err, ISOSURF_ERR_FORMAT,
                          "%s: data needs %zu bytes at the end of the file but it has %llu after "
                          "byte %llu",
                          f->path, bytes, (unsigned long long)(f->size > pos ? f->size - pos : 0),
                          (unsigned long long)pos);
        *start = f->size - bytes;
        return ISOSURF_OK;
    }
    ISOSURF_RETURN_IF(f->size < pos || f->size - pos < bytes, err, ISOSURF_ERR_FORMAT,
                      "%s: data needs %zu bytes at offset %llu but the file has %llu bytes",
                      f->path, bytes, (unsigned long long)pos, (unsigned long long)f->size);
    *start = pos;
    return ISOSURF_OK;
}

static isosurf_status read_raw(isosurf_vol_file *f, uint64_t start, void *buf, size_t bytes,
                               isosurf_error *err)
{
    size_t got;
    isosurf_status st = isosurf__vol_file_read_at(f, start, buf, bytes, &got, err);
    if (st)
        return st;
    ISOSURF_RETURN_IF(got != bytes, err, ISOSURF_ERR_IO,
                      "%s: read ended after %zu of %zu bytes (file changed?)", f->path, got, bytes);
    return ISOSURF_OK;
}

static isosurf_status read_gzip(isosurf_vol_file *f, const isosurf_vol_layout *L, uint64_t pos,
                                void *buf, size_t bytes, const isosurf_allocator *allocator,
                                isosurf_error *err)
{
    uint64_t declared = L->skip_after_decode + bytes + L->after_samples;
    isosurf_gzip_reader r;
    isosurf_status st = isosurf__gzip_reader_open(&r, f->fp, pos, f->path, allocator, err);
    if (!st)
        st = isosurf__gzip_skip(&r, L->skip_after_decode, declared, err);
    if (!st)
        st = isosurf__gzip_read_exact(&r, buf, bytes, declared, err);
    if (!st && !L->after_samples) /* later time steps are not inflated to check the end */
        st = isosurf__gzip_expect_end(&r, declared, err);
    isosurf__gzip_reader_close(&r);
    return st;
}

/* Converts one parsed number to a sample; integers must be whole and in range. */
static int store_ascii(double v, isosurf_dtype dtype, unsigned char *dst)
{
    static const double lo[] = {0, -128, 0, -32768, 0, -2147483648.0};
    static const double hi[] = {255, 127, 65535, 32767, 4294967295.0, 2147483647.0};
    if (dtype != ISOSURF_F32 && dtype != ISOSURF_F64) {
        if ((unsigned)dtype > ISOSURF_I32 || !(v >= lo[dtype] && v <= hi[dtype]) || v != floor(v))
            return 0;
    }
    isosurf_store_sample(dtype, dst, v);
    return 1;
}

/* Parses `count` numbers from text[0..n) (NUL at text[n]) into native samples. */
static isosurf_status parse_ascii(const char *path, const char *text, size_t n, isosurf_dtype dtype,
                                  size_t count, unsigned char *out, isosurf_error *err)
{
    size_t size = isosurf_dtype_size(dtype), pos = 0;
    for (size_t i = 0; i < count; i++) {
        while (pos < n &&
               (text[pos] == ' ' || text[pos] == '\t' || text[pos] == '\n' || text[pos] == '\r' ||
                text[pos] == ',' || text[pos] == '\f' || text[pos] == '\v'))
            pos++;
        ISOSURF_RETURN_IF(pos >= n, err, ISOSURF_ERR_FORMAT,
                          "%s: ascii data ends after %zu of %zu samples", path, i, count);
        char *end = NULL;
        double v = strtod(text + pos, &end);
        ISOSURF_RETURN_IF(end == text + pos, err, ISOSURF_ERR_FORMAT,
                          "%s: ascii sample %zu: cannot parse '%.20s'", path, i, text + pos);
        ISOSURF_RETURN_IF(!store_ascii(v, dtype, out + i * size), err, ISOSURF_ERR_FORMAT,
                          "%s: ascii sample %zu: '%.*s' is not a %s value", path, i,
                          (int)(end - (text + pos) < 40 ? end - (text + pos) : 40), text + pos,
                          isosurf_dtype_name(dtype));
        pos = (size_t)(end - text);
    }
    return ISOSURF_OK;
}

static isosurf_status read_ascii(isosurf_vol_file *f, uint64_t pos, const isosurf_vol_layout *L,
                                 void *buf, size_t count, const isosurf_allocator *allocator,
                                 isosurf_error *err)
{
    uint64_t left = f->size > pos ? f->size - pos : 0;
    ISOSURF_RETURN_IF(left >= SIZE_MAX, err, ISOSURF_ERR_TOO_LARGE, "%s: ascii data too large",
                      f->path);
    char *text = isosurf__alloc(allocator, (size_t)left + 1);
    ISOSURF_RETURN_IF(!text, err, ISOSURF_ERR_NO_MEMORY, "%s: cannot allocate %llu bytes", f->path,
                      (unsigned long long)left + 1);
    size_t got = 0;
    isosurf_status st = isosurf__vol_file_read_at(f, pos, text, (size_t)left, &got, err);
    if (!st) {
        text[got] = '\0';
        st = parse_ascii(f->path, text, got, L->dtype, count, buf, err);
    }
    isosurf__free(allocator, text);
    return st;
}

/* One zlib stream of L->compressed_size bytes (or the rest of the file). */
static isosurf_status read_zlib(isosurf_vol_file *f, const isosurf_vol_layout *L, uint64_t pos,
                                void *buf, size_t bytes, const isosurf_allocator *allocator,
                                isosurf_error *err)
{
    uint64_t left = f->size > pos ? f->size - pos : 0;
    isosurf_byte_source src;
    isosurf__byte_source_init(&src, f, pos, 0);
    return isosurf__zlib_inflate_exact(&src, L->compressed_size ? L->compressed_size : left, buf,
                                      bytes, L->compressed_size == 0, "compressed data",
                                      allocator, err);
}

static isosurf_status check_zlib(const isosurf_vol_layout *L, const isosurf_vol_file *f,
                                 uint64_t pos, size_t bytes, isosurf_error *err)
{
    uint64_t left = f->size > pos ? f->size - pos : 0;
    ISOSURF_RETURN_IF(L->compressed_size > left, err, ISOSURF_ERR_FORMAT,
                      "%s: the header declares %llu compressed bytes but the file has %llu after "
                      "byte %llu",
                      f->path, (unsigned long long)L->compressed_size, (unsigned long long)left,
                      (unsigned long long)pos);
    uint64_t comp = L->compressed_size ? L->compressed_size : left;
    ISOSURF_RETURN_IF(bytes > isosurf__zlib_max_inflated(comp), err, ISOSURF_ERR_FORMAT,
                      "%s: the header declares %zu bytes, far more than %llu bytes of zlib data "
                      "can hold",
                      f->path, bytes, (unsigned long long)comp);
    return ISOSURF_OK;
}

/* Checks, before anything is allocated, that the data can be in the file. */
static isosurf_status check_fits(const isosurf_vol_layout *L, isosurf_vol_file *f, uint64_t pos,
                                 size_t bytes, size_t count, const isosurf_allocator *allocator,
                                 isosurf_error *err)
{
    uint64_t left = f->size > pos ? f->size - pos : 0;
    uint64_t start;
    switch (L->encoding) {
    case ISOSURF_VOL_ENC_RAW:
        return raw_start(L, f, pos, bytes, &start, err);
    case ISOSURF_VOL_ENC_GZIP: {
        uint64_t declared = L->skip_after_decode + bytes + L->after_samples;
        ISOSURF_RETURN_IF(declared < bytes || declared > isosurf__gzip_max_inflated(left), err,
                          ISOSURF_ERR_FORMAT,
                          "%s: the header declares %llu bytes, far more than %llu bytes of gzip "
                          "data can hold",
                          f->path, (unsigned long long)declared, (unsigned long long)left);
        return ISOSURF_OK;
    }
    case ISOSURF_VOL_ENC_ASCII:
        /* Every sample takes at least one digit and one separator. */
        ISOSURF_RETURN_IF(count > left / 2 + 1, err, ISOSURF_ERR_FORMAT,
                          "%s: ascii data of %llu bytes cannot hold %zu samples", f->path,
                          (unsigned long long)left, count);
        return ISOSURF_OK;
    case ISOSURF_VOL_ENC_ZLIB:
        return check_zlib(L, f, pos, bytes, err);
    case ISOSURF_VOL_ENC_VTK:
        return isosurf__vtk_data_check(f, pos, L, bytes, allocator, err);
    }
    return isosurf__fail(err, ISOSURF_ERR_INVALID_ARGUMENT, "%s: unknown encoding", f->path);
}

static isosurf_status open_data(const isosurf_vol_layout *L, isosurf_vol_file *f,
                                isosurf_error *err)
{
    if (strcmp(L->data_path, L->header_path) == 0)
        return isosurf__vol_file_open(f, L->data_path, err);
    isosurf_error inner;
    isosurf_status st = isosurf__vol_file_open(f, L->data_path, &inner);
    if (st)
        return isosurf__fail(err, st, "%s: data file: %s", L->header_path, inner.message);
    return ISOSURF_OK;
}

static isosurf_status load_samples(const isosurf_vol_layout *L, isosurf_vol_file *f, void *buf,
                                   size_t bytes, size_t count, uint64_t pos,
                                   const isosurf_allocator *allocator, isosurf_error *err)
{
    uint64_t start;
    isosurf_status st;
    switch (L->encoding) {
    case ISOSURF_VOL_ENC_RAW:
        st = raw_start(L, f, pos, bytes, &start, err);
        return st ? st : read_raw(f, start, buf, bytes, err);
    case ISOSURF_VOL_ENC_GZIP:
        return read_gzip(f, L, pos, buf, bytes, allocator, err);
    case ISOSURF_VOL_ENC_ASCII:
        return read_ascii(f, pos, L, buf, count, allocator, err);
    case ISOSURF_VOL_ENC_ZLIB:
        return read_zlib(f, L, pos, buf, bytes, allocator, err);
    case ISOSURF_VOL_ENC_VTK:
        return isosurf__vtk_data_read(f, pos, L, buf, bytes, allocator, err);
    }
    return isosurf__fail(err, ISOSURF_ERR_INVALID_ARGUMENT, "%s: unknown encoding", f->path);
}

/* volume_formats.h */
void isosurf__vol_set_view(const isosurf_vol_layout *L, size_t planes, isosurf_volume_data *out)
{
    isosurf_volume_init(&out->view, out->data, L->dtype, L->dims[0], L->dims[1], planes);
    for (int i = 0; i < 3; i++) {
        out->view.spacing[i] = L->spacing[i];
        out->view.origin[i] = L->origin[i];
    }
    out->view.value_scale = L->value_scale;
    out->view.value_offset = L->value_offset;
    out->space = L->space;
    memcpy(out->direction, L->direction, sizeof out->direction);
}

/* 1 when the samples were mapped in place (ISOSURF_READ_MAP): raw, in the
 * host's byte order, at an offset aligned for the sample type. */
static int try_map(const isosurf_vol_layout *L, isosurf_vol_file *f, uint64_t pos, size_t bytes,
                   isosurf_volume_data *out)
{
    size_t size = isosurf_dtype_size(L->dtype);
    uint64_t start;
    isosurf_error ignored;
    if (L->encoding != ISOSURF_VOL_ENC_RAW ||
        (size > 1 && L->big_endian != isosurf__vol_host_big_endian()) ||
        raw_start(L, f, pos, bytes, &start, &ignored) != ISOSURF_OK || start % size != 0)
        return 0;
    return isosurf__vol_map(f->fp, start, bytes, out);
}

isosurf_status isosurf__vol_load(const isosurf_vol_layout *L, const isosurf_allocator *allocator,
                                size_t max_bytes, unsigned flags, isosurf_volume_data *out,
                                isosurf_error *err)
{
    size_t bytes, size = isosurf_dtype_size(L->dtype);
    isosurf_status st =
        isosurf__vol_byte_count(L->header_path, "dims", L->dims, L->dtype, &bytes, err);
    if (st)
        return st;
    size_t count = bytes / size;
    isosurf_vol_file f;
    if ((st = open_data(L, &f, err)) != ISOSURF_OK)
        return st;
    uint64_t pos = L->data_offset;
    if (L->line_skip)
        st = skip_lines(&f, &pos, L->line_skip, err);
    if (!st && L->encoding != ISOSURF_VOL_ENC_GZIP) {
        if (L->byte_skip > UINT64_MAX - pos)
            st = isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: byte skip %llu is too large", f.path,
                              (unsigned long long)L->byte_skip);
        else
            pos += L->byte_skip;
    }
    if (!st)
        st = check_fits(L, &f, pos, bytes, count, allocator, err);
    if (!st && max_bytes && bytes > max_bytes) /* after check_fits: a lying header is FORMAT */
        st = isosurf__fail(err, ISOSURF_ERR_TOO_LARGE,
                          "%s: dims %zu x %zu x %zu %s: the samples need %zu bytes, more than "
                          "the memory limit of %zu bytes",
                          L->header_path, L->dims[0], L->dims[1], L->dims[2],
                          isosurf_dtype_name(L->dtype), bytes, max_bytes);
    if (st) {
        isosurf__vol_file_close(&f);
        return st;
    }
    isosurf_allocator a = isosurf__allocator_resolve(allocator);
    if ((flags & ISOSURF_READ_MAP) && try_map(L, &f, pos, bytes, out)) {
        isosurf__vol_file_close(&f);
        out->allocator = a;
        isosurf__vol_set_view(L, L->dims[2], out);
        return ISOSURF_OK;
    }
    void *buf = isosurf__alloc(&a, bytes);
    if (!buf) {
        isosurf__vol_file_close(&f);
        return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                            "%s: cannot allocate %zu bytes for the samples", L->header_path, bytes);
    }
    st = load_samples(L, &f, buf, bytes, count, pos, &a, err);
    isosurf__vol_file_close(&f);
    if (st) {
        isosurf__free(&a, buf);
        return st;
    }
    if (L->encoding != ISOSURF_VOL_ENC_ASCII && size > 1 &&
        L->big_endian != isosurf__vol_host_big_endian())
        isosurf__vol_swap(buf, count, size);
    out->data = buf;
    out->data_size = bytes;
    out->allocator = a;
    isosurf__vol_set_view(L, L->dims[2], out);
    return ISOSURF_OK;
}

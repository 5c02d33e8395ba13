/*
 * raw.c - headerless sample files: nx * ny * nz samples, x fastest, after an
 * optional byte offset, in the byte order the caller names. There is no spec
 * beyond that; the layout comes entirely from isosurf_read_options. Bytes
 * after the samples are allowed (a raw file is often a prefix-stripped dump).
 * Written files hold the samples only, little endian.
 */
#include "volume_formats.h"

isosurf_status isosurf__raw_layout(const char *path, const isosurf_read_options *o,
                                  isosurf_vol_layout *layout, isosurf_error *err)
{
    ISOSURF_RETURN_IF(!o->raw_dims[0] && !o->raw_dims[1] && !o->raw_dims[2], err,
                      ISOSURF_ERR_INVALID_ARGUMENT,
                      "%s: raw samples need their dims (raw_dims; --dims NX,NY,NZ on the command "
                      "line)",
                      path);
    for (int a = 0; a < 3; a++)
        ISOSURF_RETURN_IF(o->raw_dims[a] == 0, err, ISOSURF_ERR_INVALID_ARGUMENT,
                          "%s: raw_dims[%d] is 0; every dim must be at least 1 (--dims)", path, a);
    ISOSURF_RETURN_IF(isosurf_dtype_size(o->raw_dtype) == 0, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "%s: raw_dtype %d is not a sample type", path, (int)o->raw_dtype);
    size_t bytes;
    isosurf_status st =
        isosurf__vol_byte_count(path, "raw dims", o->raw_dims, o->raw_dtype, &bytes, err);
    if (st)
        return st;
    isosurf_vol_file f;
    if ((st = isosurf__vol_file_open(&f, path, err)) != ISOSURF_OK)
        return st;
    uint64_t size = f.size;
    isosurf__vol_file_close(&f);
    ISOSURF_RETURN_IF(o->raw_offset > size || size - o->raw_offset < bytes, err, ISOSURF_ERR_FORMAT,
                      "%s: raw data needs %zu bytes (%zu x %zu x %zu %s) at offset %llu but the "
                      "file has %llu bytes",
                      path, bytes, o->raw_dims[0], o->raw_dims[1], o->raw_dims[2],
                      isosurf_dtype_name(o->raw_dtype), (unsigned long long)o->raw_offset,
                      (unsigned long long)size);
    for (int a = 0; a < 3; a++)
        layout->dims[a] = o->raw_dims[a];
    layout->dtype = o->raw_dtype;
    layout->big_endian = o->raw_big_endian != 0;
    layout->data_offset = o->raw_offset;
    return ISOSURF_OK;
}

isosurf_status isosurf__raw_write(isosurf_atomic_file *f, const isosurf_volume *volume,
                                 isosurf_error *err)
{
    return isosurf__vol_write_samples(f, NULL, volume, err);
}

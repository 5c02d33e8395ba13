/*
 * volume_planes.c - isosurf_read_volume_planes: some z-planes of a volume
 * file, for a process that extracts a part of it (isosurf_extract_part).
 *
 * Only formats whose samples lie uncompressed in one run of the file can be
 * read a plane range at a time without reading what is before it: raw,
 * NRRD with raw encoding (attached or detached), uncompressed NIfTI and
 * .npy (C or Fortran order: both keep x fastest and z slowest, so a plane
 * range is one run of bytes). The header is parsed by the format's own
 * parser (volume_formats.h), so dims, type, byte order, spacing, origin and
 * orientation are exactly those isosurf_read_volume gives; only the range
 * of bytes read differs. Each process checks only its own range against
 * the file, so a file cut short fails on the process whose planes are
 * missing, with a message that says which planes.
 */
#include "volume_formats.h"

#include <string.h>

/* The format, from the options, the extension or raw_dims. */
static isosurf_volume_format planes_format(const char *path, const isosurf_read_options *o)
{
    if (o->format != ISOSURF_VOLUME_FORMAT_AUTO)
        return o->format;
    isosurf_volume_format f = isosurf__vol_format_from_path(path);
    if (f == ISOSURF_VOLUME_FORMAT_AUTO && (o->raw_dims[0] || o->raw_dims[1] || o->raw_dims[2]))
        f = ISOSURF_VOLUME_FORMAT_RAW;
    return f;
}

#define PLANES_FORMATS "raw, NRRD with raw encoding, uncompressed NIfTI (.nii) and .npy"

static isosurf_status planes_layout(const char *path, const isosurf_read_options *o,
                                    isosurf_vol_layout *L, isosurf_error *err)
{
    isosurf__vol_layout_init(L, path);
    switch (planes_format(path, o)) {
    case ISOSURF_VOLUME_FORMAT_RAW:
        return isosurf__raw_layout(path, o, L, err);
    case ISOSURF_VOLUME_FORMAT_NRRD:
        return isosurf__nrrd_layout(path, o, L, err);
    case ISOSURF_VOLUME_FORMAT_NIFTI:
        return isosurf__nifti_layout(path, o, L, err);
    case ISOSURF_VOLUME_FORMAT_NPY:
        return isosurf__npy_layout(path, o, L, err);
    default:
        return isosurf__fail(err, ISOSURF_ERR_UNSUPPORTED,
                             "%s: this format is not read in parts; " PLANES_FORMATS " are", path);
    }
}

/* Where the samples start in the data file. */
static isosurf_status planes_start(const isosurf_vol_layout *L, const isosurf_vol_file *f,
                                   size_t bytes, uint64_t *start, isosurf_error *err)
{
    ISOSURF_RETURN_IF(L->encoding != ISOSURF_VOL_ENC_RAW, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: compressed or text samples are not read in parts; " PLANES_FORMATS
                      " are (decompress it first)",
                      L->header_path);
    ISOSURF_RETURN_IF(L->line_skip, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: a NRRD \"line skip\" is not read in parts", L->header_path);
    uint64_t pos = L->data_offset;
    ISOSURF_RETURN_IF(L->byte_skip > UINT64_MAX - pos, err, ISOSURF_ERR_FORMAT,
                      "%s: byte skip %llu is too large", f->path, (unsigned long long)L->byte_skip);
    pos += L->byte_skip;
    if (L->data_at_end) {
        ISOSURF_RETURN_IF(f->size < pos || f->size - pos < bytes, err, ISOSURF_ERR_FORMAT,
                          "%s: data needs %zu bytes at the end of the file but it has %llu",
                          f->path, bytes, (unsigned long long)f->size);
        pos = f->size - bytes;
    }
    *start = pos;
    return ISOSURF_OK;
}

static isosurf_status read_planes(const isosurf_vol_layout *L, size_t p0, size_t p1,
                                  const isosurf_read_options *o, isosurf_volume_data *out,
                                  isosurf_error *err)
{
    size_t bytes, size = isosurf_dtype_size(L->dtype);
    isosurf_status st =
        isosurf__vol_byte_count(L->header_path, "dims", L->dims, L->dtype, &bytes, err);
    if (st)
        return st;
    size_t plane = bytes / L->dims[2], want = plane * (p1 - p0);
    isosurf_vol_file f;
    if ((st = isosurf__vol_file_open(&f, L->data_path, err)) != ISOSURF_OK)
        return st;
    uint64_t start = 0;
    if ((st = planes_start(L, &f, bytes, &start, err)) != ISOSURF_OK)
        goto done;
    uint64_t from = start + (uint64_t)plane * p0, to = from + want;
    if (to > f.size) {
        st = isosurf__fail(err, ISOSURF_ERR_FORMAT,
                           "%s: planes %zu..%zu need bytes up to %llu, but the file has %llu "
                           "bytes (cut short?)",
                           L->header_path, p0, p1 - 1, (unsigned long long)to,
                           (unsigned long long)f.size);
        goto done;
    }
    if (o->max_bytes && want > o->max_bytes) {
        st = isosurf__fail(err, ISOSURF_ERR_TOO_LARGE,
                           "%s: planes %zu..%zu need %zu bytes, more than the memory limit of %zu",
                           L->header_path, p0, p1 - 1, want, o->max_bytes);
        goto done;
    }
    int native = size == 1 || L->big_endian == isosurf__vol_host_big_endian();
    isosurf_allocator a = isosurf__allocator_resolve(o->allocator);
    out->allocator = a;
    if ((o->flags & ISOSURF_READ_MAP) && native && from % size == 0 &&
        isosurf__vol_map(f.fp, from, want, out))
        goto view;
    out->data = isosurf__alloc(&a, want ? want : 1);
    if (!out->data) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                           "%s: cannot allocate %zu bytes for planes "
                           "%zu..%zu",
                           L->header_path, want, p0, p1 - 1);
        goto done;
    }
    out->data_size = want;
    size_t got = 0;
    st = isosurf__vol_file_read_at(&f, from, out->data, want, &got, err);
    if (!st && got < want)
        st = isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: planes %zu..%zu: the file ended early",
                           L->header_path, p0, p1 - 1);
    if (st) {
        isosurf_volume_data_free(out);
        goto done;
    }
    if (!native)
        isosurf__vol_swap(out->data, want / size, size);
view:
    isosurf__vol_set_view(L, p1 - p0, out);
done:
    isosurf__vol_file_close(&f);
    return st;
}

isosurf_status isosurf_read_volume_planes(const char *path, const isosurf_read_options *options,
                                          size_t p0, size_t p1, size_t dims[3],
                                          isosurf_volume_data *out, isosurf_error *err)
{
    ISOSURF_REQUIRE(out != NULL && dims != NULL && path != NULL, err);
    memset(out, 0, sizeof *out);
    const isosurf_read_options defaults = {0};
    const isosurf_read_options *o = options ? options : &defaults;
    ISOSURF_RETURN_IF(strlen(path) >= ISOSURF_VOL_PATH_MAX, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "%.200s...: path longer than %d bytes", path, ISOSURF_VOL_PATH_MAX - 1);
    isosurf_vol_layout L;
    isosurf_status st = planes_layout(path, o, &L, err);
    if (st)
        return st;
    for (int a = 0; a < 3; a++)
        dims[a] = L.dims[a];
    ISOSURF_RETURN_IF(p0 > p1 || p1 > L.dims[2], err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "%s: planes [%zu, %zu) are not within its %zu planes", path, p0, p1,
                      L.dims[2]);
    if (p0 == p1) { /* the header only: the geometry, no samples */
        isosurf__vol_set_view(&L, p1 - p0, out);
        out->view.data = NULL;
        return ISOSURF_OK;
    }
    return read_planes(&L, p0, p1, o, out, err);
}

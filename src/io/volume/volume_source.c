/*
 * volume_source.c - isosurf_volume_source_open and friends (isosurf.h): a
 * volume file read a range of z-planes at a time.
 *
 * Three kinds of source fill the record of volume_source.h: HDF5 datasets
 * (hdf5.c: hyperslab reads), files whose samples lie uncompressed in one
 * run (raw, NRRD raw, .nii, .npy: isosurf_read_volume_planes, mapped and
 * copied), and gzip-compressed NIfTI and NRRD: one gzip stream kept open
 * and inflated forward, plane range after plane range; a request before
 * what was inflated (the next pass) starts the stream again. In every case
 * the header is parsed by the format's own parser, so geometry and errors
 * are those of isosurf_read_volume.
 */
#include "volume_source.h"

#include <stdlib.h>
#include <string.h>

#define SOURCE_FORMATS                                                                             \
    "HDF5, NetCDF, Zarr, SEG-Y, raw, NRRD (raw or gzip), NIfTI (.nii, .nii.gz) and .npy"

/* ---- uncompressed files: isosurf_read_volume_planes ----------------------------- */

typedef struct planes_impl {
    char path[ISOSURF_VOL_PATH_MAX];
    isosurf_read_options options;
} planes_impl;

static isosurf_status planes_read(isosurf_volume_source *s, size_t p0, size_t p1, void *dst,
                                  isosurf_error *err)
{
    planes_impl *p = s->impl;
    p->options.time = s->time; /* a NIfTI's time step */
    isosurf_volume_data part;
    size_t dims[3];
    isosurf_status st = isosurf_read_volume_planes(p->path, &p->options, p0, p1, dims, &part, err);
    if (st)
        return st;
    memcpy(dst, part.view.data, part.view.dims[0] * part.view.dims[1] * part.view.dims[2] *
                               isosurf_dtype_size(part.view.dtype));
    isosurf_volume_data_free(&part);
    return ISOSURF_OK;
}

static void impl_free(isosurf_volume_source *s)
{
    isosurf__free(&s->allocator, s->impl);
    s->impl = NULL;
}

static isosurf_status planes_open(const char *path, const isosurf_read_options *o,
                                  isosurf_volume_source *s, isosurf_error *err)
{
    planes_impl *p = isosurf__calloc(&s->allocator, 1, sizeof *p);
    ISOSURF_RETURN_IF(!p, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", path);
    snprintf(p->path, sizeof p->path, "%s", path);
    p->options = *o;
    p->options.max_bytes = 0;
    p->options.flags |= ISOSURF_READ_MAP;
    size_t dims[3];
    isosurf_status st = isosurf_read_volume_planes(path, &p->options, 0, 0, dims, &s->geometry, err);
    if (st) {
        isosurf__free(&s->allocator, p);
        return st;
    }
    s->geometry.view.dims[2] = dims[2];
    s->impl = p;
    s->read = planes_read;
    s->close = impl_free;
    return ISOSURF_OK;
}

/* ---- gzip: inflated forward ---------------------------------------------------- */

typedef struct gzip_impl {
    isosurf_vol_layout layout;
    isosurf_vol_file file;
    isosurf_gzip_reader reader;
    int reading;      /* reader open */
    uint64_t at;      /* sample bytes inflated so far */
    size_t plane;     /* bytes per plane */
    uint64_t total;   /* skip + all the samples' bytes (every time step) */
    uint64_t skip;    /* inflated bytes before the first step's samples */
    uint64_t step;    /* bytes of one time step (a 4-D NIfTI) */
} gzip_impl;

static isosurf_status gzip_restart(isosurf_volume_source *s, gzip_impl *g, isosurf_error *err)
{
    if (g->reading)
        isosurf__gzip_reader_close(&g->reader);
    g->reading = 0;
    g->at = 0;
    isosurf_status st = isosurf__gzip_reader_open(&g->reader, g->file.fp, g->layout.data_offset,
                                                  g->layout.header_path, &s->allocator, err);
    if (st)
        return st;
    g->reading = 1;
    return isosurf__gzip_skip(&g->reader, g->skip, g->total, err);
}

static isosurf_status gzip_read(isosurf_volume_source *s, size_t p0, size_t p1, void *dst,
                                isosurf_error *err)
{
    gzip_impl *g = s->impl;
    uint64_t from = (uint64_t)s->time * g->step + (uint64_t)p0 * g->plane;
    size_t bytes = (p1 - p0) * g->plane;
    isosurf_status st = ISOSURF_OK;
    if (!g->reading || from < g->at)
        st = gzip_restart(s, g, err);
    if (!st && from > g->at)
        st = isosurf__gzip_skip(&g->reader, from - g->at, g->total, err);
    if (!st)
        st = isosurf__gzip_read_exact(&g->reader, dst, bytes, g->total, err);
    if (st) {
        isosurf__gzip_reader_close(&g->reader);
        g->reading = 0;
        return st;
    }
    g->at = from + bytes;
    size_t size = isosurf_dtype_size(g->layout.dtype);
    if (size > 1 && g->layout.big_endian != isosurf__vol_host_big_endian())
        isosurf__vol_swap(dst, bytes / size, size);
    return ISOSURF_OK;
}

static void gzip_close(isosurf_volume_source *s)
{
    gzip_impl *g = s->impl;
    if (g->reading)
        isosurf__gzip_reader_close(&g->reader);
    isosurf__vol_file_close(&g->file);
    impl_free(s);
}

/* A NIfTI or NRRD whose samples are one gzip stream; *taken 0 (and nothing
 * done) for any other layout. */
static isosurf_status gzip_open(const char *path, const isosurf_read_options *o,
                                isosurf_vol_layout_fn *parse, isosurf_volume_source *s,
                                int *taken, isosurf_error *err)
{
    gzip_impl *g = isosurf__calloc(&s->allocator, 1, sizeof *g);
    ISOSURF_RETURN_IF(!g, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", path);
    isosurf_vol_layout *L = &g->layout;
    isosurf__vol_layout_init(L, path);
    size_t bytes = 0;
    isosurf_status st = parse(path, o, L, err);
    if (!st && (o->flags & ISOSURF_READ_TIME))
        s->time_steps = L->time_steps;
    *taken = !st && L->encoding == ISOSURF_VOL_ENC_GZIP;
    if (st || !*taken)
        goto fail;
    if ((st = isosurf__vol_byte_count(path, "dims", L->dims, L->dtype, &bytes, err)) != ISOSURF_OK)
        goto fail;
    if ((st = isosurf__vol_file_open(&g->file, L->data_path, err)) != ISOSURF_OK)
        goto fail;
    g->plane = bytes / L->dims[2];
    size_t steps = L->time_steps ? L->time_steps : 1;
    size_t t = L->time_steps && (o->flags & ISOSURF_READ_TIME) ? o->time : 0;
    g->step = bytes;
    g->skip = L->skip_after_decode - (uint64_t)t * bytes;
    g->total = g->skip + (uint64_t)steps * bytes;
    if (steps > 1 && g->total / steps < bytes) {
        st = isosurf__fail(err, ISOSURF_ERR_TOO_LARGE, "%s: %zu time steps of %zu bytes are "
                           "more than 2^64 bytes", path, steps, bytes);
        isosurf__vol_file_close(&g->file);
        goto fail;
    }
    uint64_t left = g->file.size > L->data_offset ? g->file.size - L->data_offset : 0;
    if (g->total > isosurf__gzip_max_inflated(left)) {
        st = isosurf__fail(err, ISOSURF_ERR_FORMAT,
                           "%s: the header declares %llu bytes, far more than %llu bytes of gzip "
                           "data can hold",
                           path, (unsigned long long)g->total, (unsigned long long)left);
        isosurf__vol_file_close(&g->file);
        goto fail;
    }
    s->geometry.data = NULL;
    isosurf__vol_set_view(L, L->dims[2], &s->geometry);
    s->geometry.view.data = NULL;
    s->impl = g;
    s->read = gzip_read;
    s->close = gzip_close;
    return ISOSURF_OK;
fail:
    isosurf__free(&s->allocator, g);
    return st;
}

/* ---- a whole read through a source ---------------------------------------------- */

isosurf_status isosurf__vol_read_through_source(const char *path, const isosurf_read_options *o,
                                               isosurf_vol_source_open_fn *open,
                                               isosurf_volume_data *out, isosurf_error *err)
{
    isosurf_volume_source s;
    memset(&s, 0, sizeof s);
    s.allocator = isosurf__allocator_resolve(o->allocator);
    isosurf_status st = open(path, o, &s, err);
    if (st)
        return st;
    if (s.time_steps && (o->flags & ISOSURF_READ_TIME))
        s.time = o->time;
    const isosurf_volume *g = &s.geometry.view;
    size_t bytes = 0;
    void *buf = NULL;
    st = isosurf__vol_byte_count(path, "dims", g->dims, g->dtype, &bytes, err);
    if (!st && o->max_bytes && bytes > o->max_bytes)
        st = isosurf__fail(err, ISOSURF_ERR_TOO_LARGE,
                           "%s: %s%sdims %zu x %zu x %zu %s: the samples need %zu bytes, more "
                           "than the memory limit of %zu bytes",
                           path, s.label, s.label[0] ? ": " : "", g->dims[0], g->dims[1],
                           g->dims[2], isosurf_dtype_name(g->dtype), bytes, o->max_bytes);
    if (!st && !(buf = isosurf__alloc(&s.allocator, bytes)))
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                           "%s: cannot allocate %zu bytes for the samples", path, bytes);
    size_t nz = g->dims[2], run = s.align ? s.align : 64, plane = nz ? bytes / nz : 0;
    for (size_t p0 = 0; !st && p0 < nz; p0 += run)
        st = s.read(&s, p0, p0 + run < nz ? p0 + run : nz, (unsigned char *)buf + p0 * plane, err);
    if (s.close)
        s.close(&s);
    if (st) {
        isosurf__free(&s.allocator, buf);
        return st;
    }
    *out = s.geometry;
    out->data = buf;
    out->data_size = bytes;
    out->allocator = s.allocator;
    out->view.data = buf;
    return ISOSURF_OK;
}

/* ---- the public entry points ---------------------------------------------------- */

static isosurf_volume_format source_format(const char *path, const isosurf_read_options *o)
{
    if (o->format != ISOSURF_VOLUME_FORMAT_AUTO)
        return o->format;
    char file[ISOSURF_VOL_PATH_MAX];
    const char *member;
    isosurf__vol_split_member(path, file, sizeof file, &member);
    isosurf_volume_format f = isosurf__vol_format_from_path(file);
    if (f == ISOSURF_VOLUME_FORMAT_AUTO && (o->raw_dims[0] || o->raw_dims[1] || o->raw_dims[2]))
        f = ISOSURF_VOLUME_FORMAT_RAW;
    if (f == ISOSURF_VOLUME_FORMAT_AUTO) { /* no extension: the HDF5 signature */
        isosurf_vol_file vf;
        isosurf_error ignored;
        unsigned char head[8];
        size_t got = 0;
        if (isosurf__vol_file_open(&vf, file, &ignored) == ISOSURF_OK) {
            if (isosurf__vol_file_read_at(&vf, 0, head, sizeof head, &got, &ignored) ==
                    ISOSURF_OK &&
                isosurf__hdf5_sniff(head, got))
                f = ISOSURF_VOLUME_FORMAT_HDF5;
            isosurf__vol_file_close(&vf);
        }
    }
    return f;
}

isosurf_status isosurf_volume_source_open(const char *path, const isosurf_read_options *options,
                                          isosurf_volume_source **out, isosurf_error *err)
{
    ISOSURF_REQUIRE(path != NULL && out != NULL, err);
    *out = NULL;
    const isosurf_read_options defaults = {0};
    const isosurf_read_options *o = options ? options : &defaults;
    ISOSURF_RETURN_IF(strlen(path) >= ISOSURF_VOL_PATH_MAX, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "%.200s...: path longer than %d bytes", path, ISOSURF_VOL_PATH_MAX - 1);
    isosurf_allocator a = isosurf__allocator_resolve(o->allocator);
    isosurf_volume_source *s = isosurf__calloc(&a, 1, sizeof *s);
    ISOSURF_RETURN_IF(!s, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", path);
    s->allocator = a;
    isosurf_status st;
    int taken = 0;
    switch (source_format(path, o)) {
    case ISOSURF_VOLUME_FORMAT_HDF5:
        st = isosurf__hdf5_source_open(path, o, s, err);
        break;
    case ISOSURF_VOLUME_FORMAT_NETCDF:
        st = isosurf__netcdf_source_open(path, o, s, err);
        break;
    case ISOSURF_VOLUME_FORMAT_SEGY:
        st = isosurf__segy_source_open(path, o, s, err);
        break;
    case ISOSURF_VOLUME_FORMAT_NIFTI:
        st = gzip_open(path, o, isosurf__nifti_layout, s, &taken, err);
        if (!st && !taken)
            st = planes_open(path, o, s, err);
        break;
    case ISOSURF_VOLUME_FORMAT_NRRD:
        st = gzip_open(path, o, isosurf__nrrd_layout, s, &taken, err);
        if (!st && !taken)
            st = planes_open(path, o, s, err);
        break;
    case ISOSURF_VOLUME_FORMAT_RAW:
    case ISOSURF_VOLUME_FORMAT_NPY:
        st = planes_open(path, o, s, err);
        break;
    default:
        st = isosurf__fail(err, ISOSURF_ERR_UNSUPPORTED,
                           "%s: this format is not read plane by plane; " SOURCE_FORMATS " are",
                           path);
    }
    if (st) {
        isosurf__free(&a, s);
        return st;
    }
    if (!s->time_steps && (o->flags & ISOSURF_READ_TIME)) {
        if (s->close)
            s->close(s);
        isosurf__free(&a, s);
        return isosurf__fail(err, ISOSURF_ERR_INVALID_ARGUMENT,
                             "%s: a time step was asked for, but this format has no time axis "
                             "(NetCDF, Zarr, HDF5 and NIfTI inputs do)",
                             path);
    }
    if (!s->time_steps)
        s->time_steps = 1;
    if (o->flags & ISOSURF_READ_TIME)
        s->time = o->time;
    *out = s;
    return ISOSURF_OK;
}

const isosurf_volume_data *isosurf_volume_source_geometry(const isosurf_volume_source *s)
{
    return &s->geometry;
}

static isosurf_status reader_read(void *user, size_t p0, size_t p1, void *dst, isosurf_error *err)
{
    isosurf_volume_source *s = user;
    ISOSURF_RETURN_IF(p0 >= p1 || p1 > s->geometry.view.dims[2], err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "volume source: planes [%zu, %zu) are not within its %zu planes", p0, p1,
                      s->geometry.view.dims[2]);
    return s->read(s, p0, p1, dst, err);
}

isosurf_plane_reader isosurf_volume_source_reader(isosurf_volume_source *s)
{
    isosurf_plane_reader r = {s->geometry.view, s->align, reader_read, s};
    return r;
}

size_t isosurf_volume_source_time_steps(const isosurf_volume_source *s)
{
    return s ? s->time_steps : 0;
}

isosurf_status isosurf_volume_source_set_time(isosurf_volume_source *s, size_t step,
                                              isosurf_error *err)
{
    ISOSURF_REQUIRE(s != NULL, err);
    ISOSURF_RETURN_IF(step >= s->time_steps, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "volume source: time step %zu is past its %zu steps (0..%zu)", step,
                      s->time_steps, s->time_steps - 1);
    s->time = step;
    return ISOSURF_OK;
}

void isosurf_volume_source_close(isosurf_volume_source *s)
{
    if (!s)
        return;
    if (s->close)
        s->close(s);
    isosurf_allocator a = s->allocator;
    isosurf__free(&a, s);
}

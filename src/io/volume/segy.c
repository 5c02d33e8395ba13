/*
 * segy.c - a post-stack SEG-Y cube as a volume, through segyio
 * (segy_lib.h, loaded on first use): isosurf__segy_read and the volume
 * source that reads inline ranges trace by trace (volume_source.h).
 *
 * The cube is inline x crossline x sample, as segyio.tools.cube gives an
 * inline-sorted file and as segyio.tools.from_array takes it: z is the
 * inline (in the file's order), y the crossline, x the sample along the
 * trace; so a SEG-Y file and the .npy of the array it was written from give
 * the same mesh. Inline and crossline numbers are the SEG-Y rev 1 header
 * fields (bytes 189 and 193); the traces may be sorted either way.
 * Geometry from the headers:
 *   - x: the sample interval (binary header, else the first trace header)
 *     in milliseconds (microseconds / 1000, as segyio's samples), origin the
 *     first trace's delay recording time;
 *   - y and z: the distance between the CDP_X/CDP_Y positions of the first
 *     and last crossline (inline) of the first line, over the steps between
 *     them, with SourceGroupScalar applied (negative: a divisor); 1 where
 *     the traces carry no positions; origin 0.
 * Samples: IBM and IEEE 4-byte floats as f32 (segyio converts IBM),
 * 4/2/1-byte integers as i32/i16/i8. Big-endian (standard) files only.
 * Refused, naming the file: pre-stack data (several offsets), traces not
 * sorted by inline or crossline, a trace count that is not inlines x
 * crosslines, a trace whose numbers break the grid, a file cut inside a
 * trace, an unknown sample format.
 */
#define _DEFAULT_SOURCE
#include "segy_lib.h"
#include "volume_source.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define S isosurf__segy

typedef struct segy_volume {
    isosurf_segy_file *fp;
    const char *path;
    int format, samples, trsize, elem;
    long trace0;
    int traces, sorting;
    int nil, nxl; /* inlines, crosslines */
    isosurf_dtype dtype;
    double spacing[3], origin[3];
} segy_volume;

/* The trace holding (inline i, crossline j). */
static int trace_of(const segy_volume *v, int i, int j)
{
    return v->sorting == ISOSURF_SEGY_INLINE_SORTING ? i * v->nxl + j : j * v->nil + i;
}

static isosurf_status load_library(const char *path, isosurf_error *err)
{
    char why[512];
    ISOSURF_RETURN_IF(!isosurf__segy_load(why, sizeof why), err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: SEG-Y support did not load (%s)", path, why);
    return ISOSURF_OK;
}

static isosurf_status header_field(segy_volume *v, int trace, int field, int32_t *value,
                                   isosurf_error *err)
{
    char h[ISOSURF_SEGY_TRACE_HEADER_SIZE];
    int rc = S.traceheader(v->fp, trace, h, v->trace0, v->trsize);
    if (rc == ISOSURF_SEGY_OK)
        rc = S.get_field(h, field, value);
    ISOSURF_RETURN_IF(rc != ISOSURF_SEGY_OK, err, ISOSURF_ERR_FORMAT,
                      "%s: cannot read the header of trace %d (segyio error %d)", v->path, trace,
                      rc);
    return ISOSURF_OK;
}

/* The CDP position of a trace, scaled. */
static isosurf_status cdp(segy_volume *v, int trace, double xy[2], isosurf_error *err)
{
    int32_t x = 0, y = 0, scalar = 0;
    isosurf_status st = header_field(v, trace, ISOSURF_SEGY_TR_CDP_X, &x, err);
    if (!st)
        st = header_field(v, trace, ISOSURF_SEGY_TR_CDP_Y, &y, err);
    if (!st)
        st = header_field(v, trace, ISOSURF_SEGY_TR_SOURCE_GROUP_SCALAR, &scalar, err);
    double s = scalar > 0 ? scalar : scalar < 0 ? 1.0 / -(double)scalar : 1.0;
    xy[0] = x * s;
    xy[1] = y * s;
    return st;
}

/* Spacing of a line direction: first to last over the steps; 1 without
 * positions. */
static isosurf_status line_spacing(segy_volume *v, int last, int steps, double *out,
                                   isosurf_error *err)
{
    *out = 1;
    if (steps < 1)
        return ISOSURF_OK;
    double a[2] = {0, 0}, b[2] = {0, 0};
    isosurf_status st = cdp(v, 0, a, err);
    if (!st)
        st = cdp(v, last, b, err);
    double d = hypot(b[0] - a[0], b[1] - a[1]) / steps;
    if (!st && d > 0 && isfinite(d))
        *out = d;
    return st;
}

/* Every trace's inline and crossline numbers fit the grid: along each line
 * the line number stays, and the numbers across repeat the first line's. */
static isosurf_status check_grid(segy_volume *v, isosurf_error *err)
{
    int by_inline = v->sorting == ISOSURF_SEGY_INLINE_SORTING;
    int lines = by_inline ? v->nil : v->nxl, len = by_inline ? v->nxl : v->nil;
    int line_field = by_inline ? ISOSURF_SEGY_TR_INLINE : ISOSURF_SEGY_TR_CROSSLINE;
    int across_field = by_inline ? ISOSURF_SEGY_TR_CROSSLINE : ISOSURF_SEGY_TR_INLINE;
    int *buf = malloc(3 * (size_t)len * sizeof *buf);
    ISOSURF_RETURN_IF(!buf, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", v->path);
    int *first = buf, *line = buf + len, *across = buf + 2 * len;
    isosurf_status st = ISOSURF_OK;
    for (int l = 0; l < lines && !st; l++) {
        int t0 = l * len, rc = S.field_forall(v->fp, line_field, t0, t0 + len, 1, line, v->trace0,
                                              v->trsize);
        if (rc == ISOSURF_SEGY_OK)
            rc = S.field_forall(v->fp, across_field, t0, t0 + len, 1, l ? across : first,
                                v->trace0, v->trsize);
        if (rc != ISOSURF_SEGY_OK) {
            st = isosurf__fail(err, ISOSURF_ERR_FORMAT,
                               "%s: cannot read the headers of traces %d..%d (segyio error %d)",
                               v->path, t0, t0 + len - 1, rc);
            break;
        }
        for (int k = 0; k < len && !st; k++)
            if (line[k] != line[0] || (l && across[k] != first[k]))
                st = isosurf__fail(
                    err, ISOSURF_ERR_FORMAT,
                    "%s: trace %d (%s %d, %s %d) breaks the grid of %d inlines x %d crosslines "
                    "(%s %d, %s %d expected)",
                    v->path, t0 + k, by_inline ? "inline" : "crossline", line[k],
                    by_inline ? "crossline" : "inline", l ? across[k] : first[k], v->nil, v->nxl,
                    by_inline ? "inline" : "crossline", line[0],
                    by_inline ? "crossline" : "inline", first[k]);
    }
    free(buf);
    return st;
}

static long long file_size(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 ? (long long)sb.st_size : -1;
}

static void segy_close_volume(segy_volume *v)
{
    if (v->fp)
        S.close(v->fp);
    v->fp = NULL;
}

/* Opens the file, finds the cube and its geometry. */
static isosurf_status segy_open_volume(const char *path, segy_volume *v, isosurf_error *err)
{
    memset(v, 0, sizeof *v);
    v->path = path;
    struct stat sb;
    ISOSURF_RETURN_IF(stat(path, &sb) != 0 || !S_ISREG(sb.st_mode), err, ISOSURF_ERR_IO,
                      "%s: cannot open: not a regular file", path);
    v->fp = S.open(path, "rb");
    ISOSURF_RETURN_IF(!v->fp, err, ISOSURF_ERR_IO, "%s: cannot open", path);
    char bin[ISOSURF_SEGY_BINARY_HEADER_MAX];
    ISOSURF_RETURN_IF(S.binheader_size() > (int)sizeof bin ||
                          S.binheader(v->fp, bin) != ISOSURF_SEGY_OK,
                      err, ISOSURF_ERR_FORMAT,
                      "%s: not a SEG-Y file: no binary header (%lld bytes; the textual and binary "
                      "headers take 3600)",
                      path, file_size(path));
    v->format = S.format(bin);
    static const struct { int code, elem; isosurf_dtype dtype; } formats[] = {
        {ISOSURF_SEGY_IBM_FLOAT_4, 4, ISOSURF_F32}, {ISOSURF_SEGY_INT_4, 4, ISOSURF_I32},
        {ISOSURF_SEGY_INT_2, 2, ISOSURF_I16},       {ISOSURF_SEGY_IEEE_FLOAT_4, 4, ISOSURF_F32},
        {ISOSURF_SEGY_INT_1, 1, ISOSURF_I8}};
    for (size_t i = 0; i < sizeof formats / sizeof formats[0]; i++)
        if (formats[i].code == v->format) {
            v->elem = formats[i].elem;
            v->dtype = formats[i].dtype;
        }
    ISOSURF_RETURN_IF(!v->elem, err, ISOSURF_ERR_FORMAT,
                      "%s: sample format code %d (binary header byte 3225) is not one isosurf "
                      "reads (1 IBM float, 2, 3, 8 integers, 5 IEEE float; big endian)",
                      path, v->format);
    v->trace0 = S.trace0(bin);
    v->samples = S.samples(bin);
    if (v->samples <= 0) { /* the first trace header's count */
        int32_t n = 0;
        char h[ISOSURF_SEGY_TRACE_HEADER_SIZE];
        if (S.traceheader(v->fp, 0, h, v->trace0, 0) == ISOSURF_SEGY_OK &&
            S.get_field(h, ISOSURF_SEGY_TR_SAMPLE_COUNT, &n) == ISOSURF_SEGY_OK)
            v->samples = n;
    }
    ISOSURF_RETURN_IF(v->samples <= 0 || v->trace0 < 3600, err, ISOSURF_ERR_FORMAT,
                      "%s: binary header: %d samples per trace, traces from byte %ld", path,
                      v->samples, v->trace0);
    S.set_format(v->fp, v->format);
    v->trsize = S.trsize(v->format, v->samples);
    int rc = S.traces(v->fp, &v->traces, v->trace0, v->trsize);
    ISOSURF_RETURN_IF(rc == ISOSURF_SEGY_TRACE_SIZE_MISMATCH, err, ISOSURF_ERR_FORMAT,
                      "%s: %lld bytes after the headers are not a whole number of %d-byte traces "
                      "(%d samples; cut short?)",
                      path, file_size(path) - v->trace0,
                      v->trsize + ISOSURF_SEGY_TRACE_HEADER_SIZE, v->samples);
    ISOSURF_RETURN_IF(rc != ISOSURF_SEGY_OK || v->traces < 1, err, ISOSURF_ERR_FORMAT,
                      "%s: no traces after the headers", path);
    rc = S.sorting(v->fp, ISOSURF_SEGY_TR_INLINE, ISOSURF_SEGY_TR_CROSSLINE,
                   ISOSURF_SEGY_TR_OFFSET, &v->sorting, v->trace0, v->trsize);
    ISOSURF_RETURN_IF(rc != ISOSURF_SEGY_OK || (v->sorting != ISOSURF_SEGY_INLINE_SORTING &&
                                                v->sorting != ISOSURF_SEGY_CROSSLINE_SORTING),
                      err, ISOSURF_ERR_FORMAT,
                      "%s: the traces are not sorted by inline or crossline (header bytes 189, "
                      "193): not a post-stack cube",
                      path);
    int offsets = 0;
    rc = S.offsets(v->fp, ISOSURF_SEGY_TR_INLINE, ISOSURF_SEGY_TR_CROSSLINE, v->traces, &offsets,
                   v->trace0, v->trsize);
    ISOSURF_RETURN_IF(rc != ISOSURF_SEGY_OK || offsets != 1, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: %d offsets per position (header byte 37): pre-stack data; isosurf "
                      "reads post-stack cubes",
                      path, offsets);
    rc = S.lines_count(v->fp, ISOSURF_SEGY_TR_INLINE, ISOSURF_SEGY_TR_CROSSLINE, v->sorting, 1,
                       &v->nil, &v->nxl, v->trace0, v->trsize);
    ISOSURF_RETURN_IF(rc != ISOSURF_SEGY_OK || v->nil < 1 || v->nxl < 1 ||
                          (long long)v->nil * v->nxl != v->traces,
                      err, ISOSURF_ERR_FORMAT,
                      "%s: inconsistent trace counts: %d traces, but the first %s holds %d, so "
                      "not a cube of whole lines",
                      path, v->traces,
                      v->sorting == ISOSURF_SEGY_INLINE_SORTING ? "inline" : "crossline",
                      v->sorting == ISOSURF_SEGY_INLINE_SORTING ? v->nxl : v->nil);
    isosurf_status st = check_grid(v, err);
    float dt = 0;
    if (!st && S.sample_interval(v->fp, 0, &dt) == ISOSURF_SEGY_OK && dt > 0 && isfinite(dt))
        v->spacing[0] = dt / 1000.0;
    else
        v->spacing[0] = 1;
    if (!st)
        st = line_spacing(v, trace_of(v, 0, v->nxl - 1), v->nxl - 1, &v->spacing[1], err);
    if (!st)
        st = line_spacing(v, trace_of(v, v->nil - 1, 0), v->nil - 1, &v->spacing[2], err);
    int32_t delay = 0;
    if (!st)
        st = header_field(v, 0, ISOSURF_SEGY_TR_DELAY_REC_TIME, &delay, err);
    v->origin[0] = delay;
    return st;
}

/* Inlines [p0, p1) into dst, native samples. */
static isosurf_status segy_read_planes(segy_volume *v, size_t p0, size_t p1, void *dst,
                                       isosurf_error *err)
{
    size_t row = (size_t)v->samples * (size_t)v->elem;
    unsigned char *out = dst;
    for (size_t i = p0; i < p1; i++)
        for (int j = 0; j < v->nxl; j++, out += row) {
            int t = trace_of(v, (int)i, j);
            int rc = S.readtrace(v->fp, t, out, v->trace0, v->trsize);
            if (rc == ISOSURF_SEGY_OK)
                rc = S.to_native(v->format, v->samples, out);
            ISOSURF_RETURN_IF(rc != ISOSURF_SEGY_OK, err, ISOSURF_ERR_FORMAT,
                              "%s: cannot read trace %d (inline %zu, crossline %d; segyio error "
                              "%d)",
                              v->path, t, i, j, rc);
        }
    return ISOSURF_OK;
}

static void set_geometry(const segy_volume *v, isosurf_volume_data *out)
{
    isosurf_volume_init(&out->view, out->data, v->dtype, (size_t)v->samples, (size_t)v->nxl,
                        (size_t)v->nil);
    for (int a = 0; a < 3; a++) {
        out->view.spacing[a] = v->spacing[a];
        out->view.origin[a] = v->origin[a];
    }
}

isosurf_status isosurf__segy_read(const char *path, const isosurf_read_options *o,
                                 isosurf_volume_data *out, isosurf_error *err)
{
    return isosurf__vol_read_through_source(path, o, isosurf__segy_source_open, out, err);
}

static isosurf_status source_read(isosurf_volume_source *s, size_t p0, size_t p1, void *dst,
                                  isosurf_error *err)
{
    return segy_read_planes(s->impl, p0, p1, dst, err);
}

static void source_close(isosurf_volume_source *s)
{
    segy_close_volume(s->impl);
    isosurf__free(&s->allocator, s->impl);
    s->impl = NULL;
}

isosurf_status isosurf__segy_source_open(const char *path, const isosurf_read_options *o,
                                        isosurf_volume_source *s, isosurf_error *err)
{
    (void)o;
    isosurf_status st = load_library(path, err);
    if (st)
        return st;
    segy_volume *v = isosurf__calloc(&s->allocator, 1, sizeof *v);
    ISOSURF_RETURN_IF(!v, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", path);
    st = segy_open_volume(path, v, err);
    if (st) {
        segy_close_volume(v);
        isosurf__free(&s->allocator, v);
        return st;
    }
    s->geometry.data = NULL;
    set_geometry(v, &s->geometry);
    s->align = 0;
    s->read = source_read;
    s->close = source_close;
    s->impl = v;
    return ISOSURF_OK;
}

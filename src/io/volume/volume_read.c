/*
 * volume_read.c - isosurf_read_volume: picks the format (options, extension,
 * folder, raw_dims, magic bytes), then runs that format's reader: a header
 * parser whose layout the shared loader reads (volume_load.c), or the
 * format's own reader (TIFF, DICOM).
 *
 * The formats come from the table of volume_format_table.c: per format its
 * name, extensions, sniffer (tried in row order), header parser or reader,
 * writer and what the writer stores. An unknown format is an error. A new
 * format is a file of its own with a header parser (or reader) and perhaps a
 * writer, and one row there; nothing here changes.
 */
#include "slice_folder.h"
#include "volume_formats.h"

#include <string.h>

/* ---- format detection ----------------------------------------------------- */

/* The first inflated bytes of a gzip stream, in h->inflated. Only running
 * out of memory is an error; a stream that does not inflate gives none. */
static isosurf_status inflate_head(isosurf_vol_file *f, const isosurf_allocator *allocator,
                                   unsigned char buf[4], isosurf_vol_head *h, isosurf_error *err)
{
    isosurf_gzip_reader r;
    isosurf_error inner;
    size_t got = 0;
    isosurf_status st = isosurf__gzip_reader_open(&r, f->fp, 0, f->path, allocator, &inner);
    if (!st)
        st = isosurf__gzip_read(&r, buf, 4, &got, &inner);
    isosurf__gzip_reader_close(&r);
    h->inflated = buf;
    h->inflated_got = st == ISOSURF_OK ? got : 0;
    return st == ISOSURF_ERR_NO_MEMORY ? isosurf__fail(err, st, "%s", inner.message) : ISOSURF_OK;
}

/* A folder is a DICOM series or a TIFF stack, as its first DICOM or TIFF
 * file (in natural order) says; the reader then checks every file, so a
 * stray README is named by the reader's error. */
static isosurf_status sniff_folder(const char *path, const isosurf_allocator *allocator,
                                   isosurf_volume_format *format, isosurf_error *err)
{
    isosurf_slice_list list;
    isosurf_status st = isosurf__slice_folder_list(path, allocator, &list, err);
    if (st)
        return st;
    *format = ISOSURF_VOLUME_FORMAT_AUTO;
    for (size_t i = 0; !st && i < list.count && !*format; i++) {
        isosurf_vol_file f;
        unsigned char head[132];
        size_t got = 0;
        st = isosurf__vol_file_open(&f, list.paths[i], err);
        if (!st) {
            st = isosurf__vol_file_read_at(&f, 0, head, sizeof head, &got, err);
            isosurf__vol_file_close(&f);
        }
        if (!st && isosurf__dicom_sniff(head, got))
            *format = ISOSURF_VOLUME_FORMAT_DICOM;
        else if (!st && isosurf__tiff_sniff(head, got))
            *format = ISOSURF_VOLUME_FORMAT_TIFF;
    }
    if (!st && !*format)
        st = isosurf__fail(err, ISOSURF_ERR_FORMAT,
                          "%s: a folder is read as DICOM or TIFF slices, but none of its %zu "
                          "files is either (no \"DICM\" at byte 128, no TIFF magic)",
                          path, list.count);
    isosurf__slice_list_free(&list);
    return st;
}

static isosurf_status sniff_format(const char *path, const isosurf_allocator *allocator,
                                   isosurf_volume_format *format, isosurf_error *err)
{
    isosurf_vol_file f;
    isosurf_status st = isosurf__vol_file_open(&f, path, err);
    if (st)
        return st;
    unsigned char head[132], inflated[4];
    isosurf_vol_head h = {head, inflated, 0, 0};
    st = isosurf__vol_file_read_at(&f, 0, head, sizeof head, &h.got, err);
    if (!st && isosurf__gzip_magic(head, h.got))
        st = inflate_head(&f, allocator, inflated, &h, err);
    for (size_t i = 0; !st && i < isosurf__volume_format_count && !*format; i++)
        if (isosurf__volume_formats[i].sniff && isosurf__volume_formats[i].sniff(&h))
            *format = isosurf__volume_formats[i].format;
    if (!st && !*format)
        st = isosurf__fail(err, ISOSURF_ERR_FORMAT,
                          "%s: unknown volume format: the extension is none of .nrrd .nhdr "
                          ".nii .nii.gz .npy .mha .mhd .vtk .vti .tif .dcm .h5 .nc .sgy .raw and "
                          "the first bytes "
                          "match no known format "
                          "(raw samples need their dims: raw_dims, --dims on the command "
                          "line)",
                          path);
    isosurf__vol_file_close(&f);
    return st;
}

static isosurf_status detect_format(const char *whole, const isosurf_read_options *o,
                                    isosurf_volume_format *format, isosurf_error *err)
{
    /* "FILE.h5:/dataset": the format is FILE's */
    char path[ISOSURF_VOL_PATH_MAX];
    const char *member;
    isosurf__vol_split_member(whole, path, sizeof path, &member);
    *format = isosurf__vol_format_from_path(path);
    const isosurf_volume_format_entry *e = isosurf__volume_format_find(*format);
    /* A folder is slices, unless its name says it is a one-file format
     * (a folder "x.nrrd" is then "not a regular file"). */
    if ((*format == ISOSURF_VOLUME_FORMAT_AUTO || (e && e->folders)) && isosurf__is_directory(path))
        return sniff_folder(path, o->allocator, format, err);
    if (*format != ISOSURF_VOLUME_FORMAT_AUTO)
        return ISOSURF_OK;
    if (o->raw_dims[0] || o->raw_dims[1] || o->raw_dims[2]) {
        *format = ISOSURF_VOLUME_FORMAT_RAW;
        return ISOSURF_OK;
    }
    return sniff_format(path, o->allocator, format, err);
}

static isosurf_status read_volume(const char *path, const isosurf_read_options *options,
                                  isosurf_volume_data *out, isosurf_error *err)
{
    ISOSURF_REQUIRE(out != NULL, err);
    memset(out, 0, sizeof *out);
    ISOSURF_REQUIRE(path != NULL, err);
    const isosurf_read_options defaults = {0};
    const isosurf_read_options *o = options ? options : &defaults;
    isosurf_volume_format format = o->format;
    isosurf_status st = ISOSURF_OK;
    if (format == ISOSURF_VOLUME_FORMAT_AUTO && (st = detect_format(path, o, &format, err)))
        return st;
    const isosurf_volume_format_entry *fmt = isosurf__volume_format_find(format);
    ISOSURF_RETURN_IF(strlen(path) >= ISOSURF_VOL_PATH_MAX, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "%.200s...: path longer than %d bytes", path, ISOSURF_VOL_PATH_MAX - 1);
    ISOSURF_RETURN_IF(fmt == NULL, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "%s: unknown volume format %d", path, (int)format);
    ISOSURF_RETURN_IF((o->flags & ISOSURF_READ_TIME) && format != ISOSURF_VOLUME_FORMAT_NETCDF &&
                          format != ISOSURF_VOLUME_FORMAT_HDF5 &&
                          format != ISOSURF_VOLUME_FORMAT_NIFTI,
                      err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "%s: a time step was asked for, but %s files have no time axis (NetCDF, "
                      "Zarr, HDF5 and NIfTI inputs do)",
                      path, fmt->name);
    if (fmt->read)
        return fmt->read(path, o, out, err);
    isosurf_vol_layout layout;
    isosurf__vol_layout_init(&layout, path);
    if ((st = fmt->layout(path, o, &layout, err)))
        return st;
    return isosurf__vol_load(&layout, o->allocator, o->max_bytes, o->flags, out, err);
}

/* Every reader's geometry passes the one check of the library
 * (grid_geometry.c), as a FORMAT error naming the file. */
isosurf_status isosurf_read_volume(const char *path, const isosurf_read_options *options,
                                   isosurf_volume_data *out, isosurf_error *err)
{
    isosurf_status st = read_volume(path, options, out, err);
    if (st != ISOSURF_OK)
        return st;
    const isosurf_volume *v = &out->view;
    char why[200];
    if (!isosurf__grid_geometry_problem(v->dims, v->spacing, v->origin, why, sizeof why))
        return ISOSURF_OK;
    isosurf_volume_data_free(out);
    return isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: %s", path, why);
}

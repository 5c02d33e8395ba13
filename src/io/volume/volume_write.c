/*
 * volume_write.c - isosurf_write_volume: validates the view, picks the
 * format from the argument or the extension, refuses what the format cannot
 * store, and runs the format's writer on an atomic output file (temporary
 * name + rename), aborting it on any failure.
 *
 * The formats come from the table of volume_format_table.c: per format its
 * name, extensions ([0] is the one written), writer (NULL: read only), what
 * the writer stores (gzip, ascii samples, value_scale/value_offset) and the
 * extension of a detached header it does not write. An unknown format is an
 * error. A new writer is a function in the format's file and its row's
 * columns there; nothing here changes.
 */
#include "volume_formats.h"

#include <math.h>
#include <string.h>

/* Refuses combinations the format cannot store, before any file is touched. */
static isosurf_status check_writable(const char *path, const isosurf_volume *v,
                                     const isosurf_volume_format_entry *fmt, unsigned flags,
                                     isosurf_error *err)
{
    const char *name = fmt->name;
    double scale = v->value_scale == 0 ? 1.0 : v->value_scale;
    ISOSURF_RETURN_IF(!(fmt->writes & ISOSURF_VOL_WRITES_SCALE) &&
                          (scale != 1.0 || v->value_offset != 0.0),
                      err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: %s files cannot store value_scale %g / value_offset %g (NIfTI can)",
                      path, name, scale, v->value_offset);
    ISOSURF_RETURN_IF((flags & ISOSURF_WRITE_GZIP) && (flags & ISOSURF_WRITE_ASCII), err,
                      ISOSURF_ERR_UNSUPPORTED, "%s: gzip and ascii encodings exclude each other",
                      path);
    ISOSURF_RETURN_IF((flags & ISOSURF_WRITE_GZIP) && !(fmt->writes & ISOSURF_VOL_WRITES_GZIP),
                      err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: %s files cannot be gzip-compressed (NRRD and NIfTI can)", path, name);
    ISOSURF_RETURN_IF((flags & ISOSURF_WRITE_ASCII) && !(fmt->writes & ISOSURF_VOL_WRITES_ASCII),
                      err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: %s files cannot hold ascii samples (NRRD can)", path, name);
    ISOSURF_RETURN_IF(fmt->detached_header && isosurf__vol_ends_with(path, fmt->detached_header),
                      err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: detached %s headers are not written; use %s", path, name,
                      fmt->extensions[0]);
    ISOSURF_RETURN_IF(fmt->write == NULL, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: %s files are read but not written", path, name);
    return ISOSURF_OK;
}

/* `level`: NULL, or the level to store (NRRD only). */
static isosurf_status write_volume(const char *path, const isosurf_volume *volume,
                                   isosurf_volume_format format, unsigned flags,
                                   const double *level, isosurf_error *err)
{
    ISOSURF_REQUIRE(path != NULL, err);
    ISOSURF_REQUIRE(volume != NULL, err);
    isosurf_status st = isosurf_volume_validate(volume, err);
    if (st)
        return st;
    if (format == ISOSURF_VOLUME_FORMAT_AUTO)
        format = isosurf__vol_format_from_path(path);
    ISOSURF_RETURN_IF(format == ISOSURF_VOLUME_FORMAT_AUTO, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "%s: cannot tell the volume format from the extension (use .nrrd, .nii, "
                      ".nii.gz, .npy, .mha or .raw)",
                      path);
    const isosurf_volume_format_entry *fmt = isosurf__volume_format_find(format);
    ISOSURF_RETURN_IF(fmt == NULL, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "%s: unknown volume format %d", path, (int)format);
    if ((fmt->writes & ISOSURF_VOL_WRITES_GZ_NAME) && isosurf__vol_ends_with(path, ".gz"))
        flags |= ISOSURF_WRITE_GZIP;
    if ((st = check_writable(path, volume, fmt, flags, err)) != ISOSURF_OK)
        return st;
    isosurf_atomic_file f;
    if ((st = isosurf__atomic_open(&f, path, flags, err)) != ISOSURF_OK)
        return st;
    if (level && fmt->write == isosurf__nrrd_write)
        st = isosurf__nrrd_write_level(&f, volume, flags, level, err);
    else
        st = fmt->write(&f, volume, flags, err);
    if (st) {
        isosurf__atomic_abort(&f);
        return st;
    }
    return isosurf__atomic_commit(&f, err);
}

isosurf_status isosurf_write_volume(const char *path, const isosurf_volume *volume,
                                    isosurf_volume_format format, unsigned flags,
                                    isosurf_error *err)
{
    return write_volume(path, volume, format, flags, NULL, err);
}

isosurf_status isosurf_write_volume_level(const char *path, const isosurf_volume *volume,
                                          isosurf_volume_format format, unsigned flags,
                                          double level, isosurf_error *err)
{
    ISOSURF_RETURN_IF(!isfinite(level), err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "%s: the level to store is not finite", path ? path : "(null)");
    return write_volume(path, volume, format, flags, &level, err);
}

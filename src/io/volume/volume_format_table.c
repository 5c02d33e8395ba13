/*
 * volume_format_table.c - the volume formats, one row each (the table that
 * volume_read.c and volume_write.c walk; see their top comments).
 *
 * The sniffers are tried in row order on files whose extension says
 * nothing; the first matching row wins.
 */
#include "volume_formats.h"

#include <string.h>
#include <strings.h>

/* ---- sniffers: magic bytes at the start of the file -------------------------- */

/* 1 if head[0..n) starts with `word`, ignoring ASCII case. */
static int starts_with_word(const unsigned char *head, size_t n, const char *word)
{
    size_t m = strlen(word);
    return n >= m && strncasecmp((const char *)head, word, m) == 0;
}

static int sniff_nrrd(const isosurf_vol_head *h)
{
    return h->got >= 4 && memcmp(h->head, "NRRD", 4) == 0;
}

static int sniff_npy(const isosurf_vol_head *h)
{
    return h->got >= 6 && memcmp(h->head, "\x93NUMPY", 6) == 0;
}

static int sniff_nifti(const isosurf_vol_head *h)
{
    return isosurf__nifti_sniff(h->head, h->got) ||
           isosurf__nifti_sniff(h->inflated, h->inflated_got);
}

static int sniff_mha(const isosurf_vol_head *h)
{
    return starts_with_word(h->head, h->got, "ObjectType") ||
           starts_with_word(h->head, h->got, "NDims");
}

static int sniff_vtk(const isosurf_vol_head *h)
{
    return starts_with_word(h->head, h->got, "# vtk DataFile");
}

static int sniff_vti(const isosurf_vol_head *h)
{
    return starts_with_word(h->head, h->got, "<?xml") ||
           starts_with_word(h->head, h->got, "<VTKFile");
}

int isosurf__tiff_sniff(const unsigned char *head, size_t got)
{
    return got >= 4 && (memcmp(head, "II*\0", 4) == 0 || memcmp(head, "MM\0*", 4) == 0 ||
                        memcmp(head, "II+\0", 4) == 0 || memcmp(head, "MM\0+", 4) == 0);
}

static int sniff_tiff(const isosurf_vol_head *h)
{
    return isosurf__tiff_sniff(h->head, h->got);
}

static int sniff_hdf5(const isosurf_vol_head *h)
{
    return isosurf__hdf5_sniff(h->head, h->got);
}

static int sniff_netcdf(const isosurf_vol_head *h)
{
    return isosurf__netcdf_sniff(h->head, h->got);
}

static int sniff_dicom(const isosurf_vol_head *h)
{
    return isosurf__dicom_sniff(h->head, h->got);
}

/* ---- writers, to the table's signature ---------------------- */

static isosurf_status write_raw(isosurf_atomic_file *f, const isosurf_volume *v, unsigned flags,
                                isosurf_error *err)
{
    (void)flags;
    return isosurf__raw_write(f, v, err);
}

static isosurf_status write_npy(isosurf_atomic_file *f, const isosurf_volume *v, unsigned flags,
                                isosurf_error *err)
{
    (void)flags;
    return isosurf__npy_write(f, v, err);
}

static isosurf_status write_mha(isosurf_atomic_file *f, const isosurf_volume *v, unsigned flags,
                                isosurf_error *err)
{
    (void)flags;
    return isosurf__mha_write(f, v, err);
}

/* ---- the table ---------------------------------------------------------------- */

#define GZIP ISOSURF_VOL_WRITES_GZIP
#define ASCII ISOSURF_VOL_WRITES_ASCII
#define SCALE ISOSURF_VOL_WRITES_SCALE
#define GZ_NAME ISOSURF_VOL_WRITES_GZ_NAME

const isosurf_volume_format_entry isosurf__volume_formats[] = {
    {.format = ISOSURF_VOLUME_FORMAT_NRRD, .name = "NRRD", .extensions = {".nrrd", ".nhdr"},
     .sniff = sniff_nrrd, .layout = isosurf__nrrd_layout, .write = isosurf__nrrd_write,
     .writes = GZIP | ASCII, .detached_header = ".nhdr"},
    {.format = ISOSURF_VOLUME_FORMAT_NPY, .name = "npy", .extensions = {".npy"},
     .sniff = sniff_npy, .layout = isosurf__npy_layout, .write = write_npy},
    {.format = ISOSURF_VOLUME_FORMAT_NIFTI, .name = "NIfTI", .extensions = {".nii", ".nii.gz"},
     .sniff = sniff_nifti, .layout = isosurf__nifti_layout, .write = isosurf__nifti_write,
     .writes = GZIP | GZ_NAME | SCALE},
    {.format = ISOSURF_VOLUME_FORMAT_METAIMAGE, .name = "MetaImage", .extensions = {".mha", ".mhd"},
     .sniff = sniff_mha, .layout = isosurf__mha_layout, .write = write_mha,
     .detached_header = ".mhd"},
    {.format = ISOSURF_VOLUME_FORMAT_VTK, .name = "VTK legacy", .extensions = {".vtk"},
     .sniff = sniff_vtk, .layout = isosurf__vtk_layout},
    {.format = ISOSURF_VOLUME_FORMAT_VTI, .name = "VTK XML ImageData", .extensions = {".vti"},
     .sniff = sniff_vti, .layout = isosurf__vti_layout},
    {.format = ISOSURF_VOLUME_FORMAT_TIFF, .name = "TIFF", .extensions = {".tif", ".tiff"},
     .sniff = sniff_tiff, .read = isosurf__tiff_read, .folders = true},
    {.format = ISOSURF_VOLUME_FORMAT_DICOM, .name = "DICOM", .extensions = {".dcm"},
     .sniff = sniff_dicom, .read = isosurf__dicom_read, .folders = true},
    {.format = ISOSURF_VOLUME_FORMAT_HDF5, .name = "HDF5", .extensions = {".h5", ".hdf5"},
     .sniff = sniff_hdf5, .read = isosurf__hdf5_read},
    {.format = ISOSURF_VOLUME_FORMAT_NETCDF, .name = "NetCDF", .extensions = {".nc", ".zarr"},
     .sniff = sniff_netcdf, .read = isosurf__netcdf_read},
    /* SEG-Y has no magic bytes (an EBCDIC or ASCII text header): by extension */
    {.format = ISOSURF_VOLUME_FORMAT_SEGY, .name = "SEG-Y", .extensions = {".sgy", ".segy"},
     .read = isosurf__segy_read},
    /* raw samples have no magic: picked by extension or by raw_dims */
    {.format = ISOSURF_VOLUME_FORMAT_RAW, .name = "raw", .extensions = {".raw"},
     .layout = isosurf__raw_layout, .write = write_raw},
};
const size_t isosurf__volume_format_count =
    sizeof isosurf__volume_formats / sizeof isosurf__volume_formats[0];

const isosurf_volume_format_entry *isosurf__volume_format_find(isosurf_volume_format format)
{
    for (size_t i = 0; i < isosurf__volume_format_count; i++)
        if (isosurf__volume_formats[i].format == format)
            return &isosurf__volume_formats[i];
    return NULL;
}

isosurf_volume_format isosurf__vol_format_from_path(const char *path)
{
    for (size_t i = 0; i < isosurf__volume_format_count; i++)
        for (int e = 0; e < 2 && isosurf__volume_formats[i].extensions[e]; e++)
            if (isosurf__vol_ends_with(path, isosurf__volume_formats[i].extensions[e]))
                return isosurf__volume_formats[i].format;
    return ISOSURF_VOLUME_FORMAT_AUTO;
}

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
    return isosurf_nifti_sniff(h->head, h->got) || isosurf_nifti_sniff(h->inflated, h->inflated_got);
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

int isosurf_tiff_sniff(const unsigned char *head, size_t got)
{
    return got >= 4 && (memcmp(head, "II*\0", 4) == 0 || memcmp(head, "MM\0*", 4) == 0 ||
                        memcmp(head, "II+\0", 4) == 0 || memcmp(head, "MM\0+", 4) == 0);
}

static int sniff_tiff(const isosurf_vol_head *h)
{
    return isosurf_tiff_sniff(h->head, h->got);
}

static int sniff_dicom(const isosurf_vol_head *h)
{
    return isosurf_dicom_sniff(h->head, h->got);
}

/* ---- header parsers and writers, to the table's signatures ---------------------- */

static isosurf_status layout_nrrd(const char *path, const isosurf_read_options *o,
                                  isosurf_vol_layout *layout, isosurf_error *err)
{
    return isosurf_nrrd_layout(path, o->allocator, layout, err);
}

static isosurf_status layout_nifti(const char *path, const isosurf_read_options *o,
                                   isosurf_vol_layout *layout, isosurf_error *err)
{
    return isosurf_nifti_layout(path, o->allocator, layout, err);
}

static isosurf_status layout_npy(const char *path, const isosurf_read_options *o,
                                 isosurf_vol_layout *layout, isosurf_error *err)
{
    return isosurf_npy_layout(path, o->allocator, layout, err);
}

static isosurf_status layout_mha(const char *path, const isosurf_read_options *o,
                                 isosurf_vol_layout *layout, isosurf_error *err)
{
    return isosurf_mha_layout(path, o->allocator, layout, err);
}

static isosurf_status layout_vtk(const char *path, const isosurf_read_options *o,
                                 isosurf_vol_layout *layout, isosurf_error *err)
{
    return isosurf_vtk_layout(path, o->allocator, layout, err);
}

static isosurf_status layout_vti(const char *path, const isosurf_read_options *o,
                                 isosurf_vol_layout *layout, isosurf_error *err)
{
    return isosurf_vti_layout(path, o->allocator, layout, err);
}

static isosurf_status write_raw(isosurf_atomic_file *f, const isosurf_volume *v, unsigned flags,
                                isosurf_error *err)
{
    (void)flags;
    return isosurf_raw_write(f, v, err);
}

static isosurf_status write_npy(isosurf_atomic_file *f, const isosurf_volume *v, unsigned flags,
                                isosurf_error *err)
{
    (void)flags;
    return isosurf_npy_write(f, v, err);
}

static isosurf_status write_mha(isosurf_atomic_file *f, const isosurf_volume *v, unsigned flags,
                                isosurf_error *err)
{
    (void)flags;
    return isosurf_mha_write(f, v, err);
}

/* ---- the table ---------------------------------------------------------------- */

#define WRITES_GZIP ISOSURF_VOL_WRITES_GZIP
#define WRITES_ASCII ISOSURF_VOL_WRITES_ASCII
#define WRITES_SCALE ISOSURF_VOL_WRITES_SCALE

const isosurf_volume_format_entry isosurf_volume_formats[] = {
    {ISOSURF_VOLUME_FORMAT_NRRD, "NRRD", {".nrrd", ".nhdr"}, sniff_nrrd, layout_nrrd, NULL,
     isosurf_nrrd_write, WRITES_GZIP | WRITES_ASCII, ".nhdr", false},
    {ISOSURF_VOLUME_FORMAT_NPY, "npy", {".npy"}, sniff_npy, layout_npy, NULL, write_npy, 0, NULL,
     false},
    {ISOSURF_VOLUME_FORMAT_NIFTI, "NIfTI", {".nii", ".nii.gz"}, sniff_nifti, layout_nifti, NULL,
     isosurf_nifti_write, WRITES_GZIP | ISOSURF_VOL_WRITES_GZ_NAME | WRITES_SCALE, NULL,
     false},
    {ISOSURF_VOLUME_FORMAT_METAIMAGE, "MetaImage", {".mha", ".mhd"}, sniff_mha, layout_mha, NULL,
     write_mha, 0, ".mhd", false},
    {ISOSURF_VOLUME_FORMAT_VTK, "VTK legacy", {".vtk"}, sniff_vtk, layout_vtk, NULL, NULL, 0, NULL,
     false},
    {ISOSURF_VOLUME_FORMAT_VTI, "VTK XML ImageData", {".vti"}, sniff_vti, layout_vti, NULL, NULL, 0,
     NULL, false},
    {ISOSURF_VOLUME_FORMAT_TIFF, "TIFF", {".tif", ".tiff"}, sniff_tiff, NULL, isosurf_tiff_read,
     NULL, 0, NULL, true},
    {ISOSURF_VOLUME_FORMAT_DICOM, "DICOM", {".dcm"}, sniff_dicom, NULL, isosurf_dicom_read, NULL, 0,
     NULL, true},
    {ISOSURF_VOLUME_FORMAT_RAW, "raw", {".raw"}, NULL, isosurf_raw_layout, NULL, write_raw, 0, NULL,
     false},
};
const size_t isosurf_volume_format_count =
    sizeof isosurf_volume_formats / sizeof isosurf_volume_formats[0];

const isosurf_volume_format_entry *isosurf_volume_format_find(isosurf_volume_format format)
{
    for (size_t i = 0; i < isosurf_volume_format_count; i++)
        if (isosurf_volume_formats[i].format == format)
            return &isosurf_volume_formats[i];
    return NULL;
}

isosurf_volume_format isosurf_vol_format_from_path(const char *path)
{
    for (size_t i = 0; i < isosurf_volume_format_count; i++)
        for (int e = 0; e < 2 && isosurf_volume_formats[i].extensions[e]; e++)
            if (isosurf_vol_ends_with(path, isosurf_volume_formats[i].extensions[e]))
                return isosurf_volume_formats[i].format;
    return ISOSURF_VOLUME_FORMAT_AUTO;
}

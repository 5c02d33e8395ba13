/*
 * dicom_series.c - sorts and checks the slices of a DICOM series (see
 * dicom_series.h).
 *
 * Geometry (DICOM PS3.3 C.7.6.2.1.1): the pixel in column i, row j of a
 * slice sits at IPP + i * PixelSpacing[1] * r + j * PixelSpacing[0] * c,
 * where r (the first triple of ImageOrientationPatient) points along a row,
 * towards increasing column index, and c (the second) down a column. So the
 * volume's x is the column index, y the row index, and the slices are
 * stacked along n = r x c, sorted by n . IPP (the file names and
 * InstanceNumber play no part). The slice step is (last - first) / (count -
 * 1) along n; each gap between neighbours must be within
 * ISOSURF_DICOM_SPACING_TOL of the median gap, which finds duplicates (gap
 * 0), missing slices (a gap of about twice the step) and uneven series
 * (refused, not resampled). A stack whose IPP moves within the slice plane
 * from one slice to the next (gantry tilt) is not a grid of this kind and is
 * refused.
 */
#include "dicom_series.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct slice_key {
    double d; /* position along the normal, mm */
    size_t index;
} slice_key;

static int compare_keys(const void *x, const void *y)
{
    const slice_key *a = x, *b = y;
    if (a->d != b->d)
        return a->d < b->d ? -1 : 1;
    return a->index < b->index ? -1 : a->index > b->index;
}

static int compare_doubles(const void *x, const void *y)
{
    double a = *(const double *)x, b = *(const double *)y;
    return a < b ? -1 : a > b;
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static int all_finite(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

/* The sample type and bit layout of one file. */
static isosurf_status check_pixels(const isosurf_dicom_header *h, const char *name,
                                   isosurf_error *err)
{
    ISOSURF_RETURN_IF(!h->has_pixel_data, err, ISOSURF_ERR_FORMAT,
                      "%s: DICOM file without PixelData (7FE0,0010): not an image", name);
    ISOSURF_RETURN_IF(h->samples_per_pixel != 1, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: SamplesPerPixel %u (PhotometricInterpretation %s): only greyscale "
                      "images (1 sample per pixel) are read",
                      name, h->samples_per_pixel, h->photometric);
    ISOSURF_RETURN_IF(h->rows == 0 || h->columns == 0, err, ISOSURF_ERR_FORMAT,
                      "%s: Rows %u, Columns %u: both must be at least 1", name, h->rows,
                      h->columns);
    ISOSURF_RETURN_IF(h->bits_allocated != 8 && h->bits_allocated != 16 &&
                          h->bits_allocated != 32,
                      err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: BitsAllocated %u: 8, 16 and 32 are read", name, h->bits_allocated);
    ISOSURF_RETURN_IF(h->bits_stored < 1 || h->bits_stored > h->bits_allocated ||
                          h->high_bit >= h->bits_allocated || h->high_bit + 1 < h->bits_stored,
                      err, ISOSURF_ERR_FORMAT,
                      "%s: BitsStored %u, HighBit %u do not fit BitsAllocated %u", name,
                      h->bits_stored, h->high_bit, h->bits_allocated);
    ISOSURF_RETURN_IF(h->pixel_representation > 1, err, ISOSURF_ERR_FORMAT,
                      "%s: PixelRepresentation %u: 0 (unsigned) or 1 (signed)", name,
                      h->pixel_representation);
    ISOSURF_RETURN_IF(h->frames < 1, err, ISOSURF_ERR_FORMAT, "%s: NumberOfFrames %ld", name,
                      h->frames);
    ISOSURF_RETURN_IF(h->has_pixel_spacing &&
                          (!all_finite(h->pixel_spacing, 2) || h->pixel_spacing[0] <= 0 ||
                           h->pixel_spacing[1] <= 0),
                      err, ISOSURF_ERR_FORMAT,
                      "%s: PixelSpacing %g\\%g: both must be positive", name, h->pixel_spacing[0],
                      h->pixel_spacing[1]);
    ISOSURF_RETURN_IF(h->has_position && !all_finite(h->position, 3), err, ISOSURF_ERR_FORMAT,
                      "%s: ImagePositionPatient is not finite", name);
    ISOSURF_RETURN_IF(!isfinite(h->slope) || !isfinite(h->intercept) || h->slope == 0, err,
                      ISOSURF_ERR_FORMAT, "%s: RescaleSlope %g, RescaleIntercept %g", name,
                      h->slope, h->intercept);
    return ISOSURF_OK;
}

/* Everything file i must share with file 0. */
static isosurf_status check_same(const isosurf_dicom_header *h, const char *const *names,
                                 size_t i, isosurf_error *err)
{
    const isosurf_dicom_header *a = &h[0], *b = &h[i];
    ISOSURF_RETURN_IF(strcmp(a->series_uid, b->series_uid) != 0, err, ISOSURF_ERR_FORMAT,
                      "%s: the folder holds two series: SeriesInstanceUID %s (%s) and %s (%s); "
                      "put each series in a folder of its own",
                      names[i], b->series_uid[0] ? b->series_uid : "(none)", names[i],
                      a->series_uid[0] ? a->series_uid : "(none)", names[0]);
    ISOSURF_RETURN_IF(a->rows != b->rows || a->columns != b->columns, err, ISOSURF_ERR_FORMAT,
                      "%s: %u rows x %u columns, but %s has %u x %u: every slice must be the same "
                      "size",
                      names[i], b->rows, b->columns, names[0], a->rows, a->columns);
    ISOSURF_RETURN_IF(a->bits_allocated != b->bits_allocated ||
                          a->bits_stored != b->bits_stored || a->high_bit != b->high_bit ||
                          a->pixel_representation != b->pixel_representation,
                      err, ISOSURF_ERR_FORMAT,
                      "%s: BitsAllocated/BitsStored/HighBit/PixelRepresentation %u/%u/%u/%u, but "
                      "%s has %u/%u/%u/%u",
                      names[i], b->bits_allocated, b->bits_stored, b->high_bit,
                      b->pixel_representation, names[0], a->bits_allocated, a->bits_stored,
                      a->high_bit, a->pixel_representation);
    ISOSURF_RETURN_IF(b->frames != 1, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: a multi-frame file (NumberOfFrames %ld) in a folder of several "
                      "files: give it alone",
                      names[i], b->frames);
    ISOSURF_RETURN_IF(b->has_pixel_spacing != a->has_pixel_spacing ||
                          (a->has_pixel_spacing &&
                           (fabs(a->pixel_spacing[0] - b->pixel_spacing[0]) >
                                1e-4 * a->pixel_spacing[0] ||
                            fabs(a->pixel_spacing[1] - b->pixel_spacing[1]) >
                                1e-4 * a->pixel_spacing[1])),
                      err, ISOSURF_ERR_FORMAT, "%s: PixelSpacing %g\\%g, but %s has %g\\%g",
                      names[i], b->pixel_spacing[0], b->pixel_spacing[1], names[0],
                      a->pixel_spacing[0], a->pixel_spacing[1]);
    ISOSURF_RETURN_IF(a->slope != b->slope || a->intercept != b->intercept, err,
                      ISOSURF_ERR_UNSUPPORTED,
                      "%s: RescaleSlope/Intercept %g/%g, but %s has %g/%g: slices rescaled "
                      "differently are not read",
                      names[i], b->slope, b->intercept, names[0], a->slope, a->intercept);
    ISOSURF_RETURN_IF(!b->has_orientation || !b->has_position, err, ISOSURF_ERR_FORMAT,
                      "%s: no ImageOrientationPatient / ImagePositionPatient: the slices of a "
                      "series cannot be placed without them",
                      names[i]);
    for (int c = 0; c < 6; c++)
        ISOSURF_RETURN_IF(!(fabs(a->orientation[c] - b->orientation[c]) <=
                            ISOSURF_DICOM_ORIENTATION_TOL),
                          err, ISOSURF_ERR_FORMAT,
                          "%s: ImageOrientationPatient %g\\%g\\%g\\%g\\%g\\%g differs from that "
                          "of %s: every slice must face the same way",
                          names[i], b->orientation[0], b->orientation[1], b->orientation[2],
                          b->orientation[3], b->orientation[4], b->orientation[5], names[0]);
    return ISOSURF_OK;
}

/* Unit row, column and normal vectors from ImageOrientationPatient. */
static isosurf_status axes(const isosurf_dicom_header *h, const char *name, double r[3],
                           double c[3], double n[3], isosurf_error *err)
{
    memcpy(r, h->orientation, 3 * sizeof *r);
    memcpy(c, h->orientation + 3, 3 * sizeof *c);
    double lr = sqrt(dot3(r, r)), lc = sqrt(dot3(c, c));
    ISOSURF_RETURN_IF(!all_finite(h->orientation, 6) || !(fabs(lr - 1) <= 1e-3) ||
                          !(fabs(lc - 1) <= 1e-3) || !(fabs(dot3(r, c)) <= 1e-3),
                      err, ISOSURF_ERR_FORMAT,
                      "%s: ImageOrientationPatient %g\\%g\\%g\\%g\\%g\\%g is not two "
                      "perpendicular unit vectors",
                      name, h->orientation[0], h->orientation[1], h->orientation[2],
                      h->orientation[3], h->orientation[4], h->orientation[5]);
    for (int a = 0; a < 3; a++) {
        r[a] /= lr;
        c[a] /= lc;
    }
    n[0] = r[1] * c[2] - r[2] * c[1];
    n[1] = r[2] * c[0] - r[0] * c[2];
    n[2] = r[0] * c[1] - r[1] * c[0];
    double ln = sqrt(dot3(n, n));
    for (int a = 0; a < 3; a++)
        n[a] /= ln;
    return ISOSURF_OK;
}

/* Sorts the slices along n and checks the gaps; fills order and the step. */
static isosurf_status stack(const isosurf_dicom_header *h, const char *const *names, size_t count,
                            const isosurf_allocator *a, const double n[3], size_t *order,
                            double *step, isosurf_error *err)
{
    slice_key *keys = isosurf__alloc(a, count * sizeof *keys);
    double *gaps = isosurf__alloc(a, count * sizeof *gaps);
    isosurf_status st = ISOSURF_OK;
    if (!keys || !gaps) {
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory sorting %zu slices",
                          names[0], count);
        goto done;
    }
    for (size_t i = 0; i < count; i++) {
        keys[i].d = dot3(n, h[i].position);
        keys[i].index = i;
    }
    qsort(keys, count, sizeof *keys, compare_keys);
    for (size_t k = 0; k < count; k++)
        order[k] = keys[k].index;
    for (size_t k = 0; k + 1 < count; k++)
        gaps[k] = keys[k + 1].d - keys[k].d;
    qsort(gaps, count - 1, sizeof *gaps, compare_doubles);
    /* The lower median: missing slices only widen gaps, so with few slices
     * the smaller of two middle gaps is the step. */
    double median = gaps[(count - 2) / 2];
    /* Duplicates first: the median below is then of positive gaps. */
    for (size_t k = 0; k + 1 < count && !st; k++) {
        const double *p = h[keys[k].index].position;
        if (keys[k + 1].d - keys[k].d <= 1e-4 + 1e-9 * fabs(keys[k].d))
            st = isosurf__fail(err, ISOSURF_ERR_FORMAT,
                              "%s: two slices at one position: %s and %s are both %.6g mm along "
                              "the slice normal (ImagePositionPatient %g\\%g\\%g)",
                              names[keys[k + 1].index], names[keys[k].index],
                              names[keys[k + 1].index], keys[k].d, p[0], p[1], p[2]);
    }
    for (size_t k = 0; k + 1 < count && !st; k++) {
        const char *lo = names[keys[k].index], *hi = names[keys[k + 1].index];
        double gap = keys[k + 1].d - keys[k].d;
        const double *p = h[keys[k].index].position, *q = h[keys[k + 1].index].position;
        if (fabs(gap - median) > ISOSURF_DICOM_SPACING_TOL * median) {
            if (gap > 1.5 * median)
                st = isosurf__fail(err, ISOSURF_ERR_FORMAT,
                                  "%s: missing slice(s): %s and %s are %.6g mm apart along the "
                                  "normal, the series' slice step is %.6g mm (about %.0f slice(s) "
                                  "missing)",
                                  hi, lo, hi, gap, median, gap / median - 1);
            else
                st = isosurf__fail(err, ISOSURF_ERR_FORMAT,
                                  "%s: uneven slice spacing: %s and %s are %.6g mm apart along "
                                  "the normal, the series' slice step is %.6g mm (more than %g%% "
                                  "apart); unevenly spaced series are not read",
                                  hi, lo, hi, gap, median, 100 * ISOSURF_DICOM_SPACING_TOL);
        } else {
            /* The step from one slice to the next must be along n. */
            double s[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, in_plane[3];
            for (int c = 0; c < 3; c++)
                in_plane[c] = s[c] - gap * n[c];
            double shear = sqrt(dot3(in_plane, in_plane));
            if (shear > ISOSURF_DICOM_SHEAR_TOL * gap + 1e-4)
                st = isosurf__fail(err, ISOSURF_ERR_UNSUPPORTED,
                                  "%s: sheared stack: from %s to %s the position moves %.4g mm "
                                  "within the slice plane for %.4g mm along its normal (gantry "
                                  "tilt of %.2f degrees); only slices stacked perpendicular to "
                                  "their plane are read",
                                  hi, lo, hi, shear, gap, atan2(shear, gap) * 57.29577951308232);
        }
    }
    *step = (keys[count - 1].d - keys[0].d) / (double)(count - 1);
done:
    isosurf__free(a, keys);
    isosurf__free(a, gaps);
    return st;
}

isosurf_status isosurf__dicom_assemble(const isosurf_dicom_header *h, const char *const *names,
                                      size_t count, const isosurf_allocator *allocator,
                                      size_t *order, isosurf_dicom_geometry *g,
                                      isosurf_error *err)
{
    memset(g, 0, sizeof *g);
    ISOSURF_REQUIRE(h && names && order && count > 0, err);
    isosurf_allocator a = isosurf__allocator_resolve(allocator);
    isosurf_status st;
    for (size_t i = 0; i < count; i++)
        if ((st = check_pixels(&h[i], names[i], err)))
            return st;
    ISOSURF_RETURN_IF(count > 1 && h[0].frames != 1, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: a multi-frame file (NumberOfFrames %ld) in a folder of several files: "
                      "give it alone",
                      names[0], h[0].frames);
    for (size_t i = 1; i < count; i++)
        if ((st = check_same(h, names, i, err)))
            return st;
    const isosurf_dicom_header *f = &h[0];
    static const isosurf_dtype types[2][3] = {{ISOSURF_U8, ISOSURF_U16, ISOSURF_U32},
                                              {ISOSURF_I8, ISOSURF_I16, ISOSURF_I32}};
    g->dtype = types[f->pixel_representation][f->bits_allocated == 8 ? 0 : f->bits_allocated == 16 ? 1 : 2];
    g->bits_stored = f->bits_stored;
    g->shift = f->high_bit + 1 - f->bits_stored;
    g->is_signed = (int)f->pixel_representation;
    g->value_scale = f->slope;
    g->value_offset = f->intercept;
    g->dims[0] = f->columns;
    g->dims[1] = f->rows;
    g->dims[2] = count > 1 ? count : (size_t)f->frames;
    g->spacing[0] = f->has_pixel_spacing ? f->pixel_spacing[1] : 1.0;
    g->spacing[1] = f->has_pixel_spacing ? f->pixel_spacing[0] : 1.0;
    g->spacing[2] = 1.0;
    for (int i = 0; i < 3; i++)
        g->direction[i][i] = 1.0;
    double r[3] = {0}, c[3] = {0}, n[3] = {0, 0, 1};
    if (f->has_orientation) {
        if ((st = axes(f, names[0], r, c, n, err)))
            return st;
        for (int i = 0; i < 3; i++) {
            g->direction[i][0] = r[i];
            g->direction[i][1] = c[i];
            g->direction[i][2] = n[i];
        }
        g->space = ISOSURF_SPACE_LPS;
    }
    if (count == 1) {
        order[0] = 0;
        double thick = f->spacing_between_slices > 0 ? f->spacing_between_slices
                       : f->slice_thickness > 0      ? f->slice_thickness
                                                     : 0;
        ISOSURF_RETURN_IF(f->frames > 1 && (!f->has_orientation || !f->has_position ||
                                            !(thick > 0) || !isfinite(thick)),
                          err, ISOSURF_ERR_UNSUPPORTED,
                          "%s: a multi-frame file (NumberOfFrames %ld) without "
                          "ImagePositionPatient, ImageOrientationPatient and "
                          "SpacingBetweenSlices at its top level (an enhanced multi-frame "
                          "image?): its frames cannot be placed",
                          names[0], f->frames);
        if (isfinite(thick) && thick > 0)
            g->spacing[2] = thick;
        if (f->has_position)
            memcpy(g->origin, f->position, sizeof g->origin);
        return ISOSURF_OK;
    }
    ISOSURF_RETURN_IF(!f->has_orientation || !f->has_position, err, ISOSURF_ERR_FORMAT,
                      "%s: no ImageOrientationPatient / ImagePositionPatient: the slices of a "
                      "series cannot be placed without them",
                      names[0]);
    double step = 1;
    if ((st = stack(h, names, count, &a, n, order, &step, err)))
        return st;
    g->spacing[2] = step;
    memcpy(g->origin, h[order[0]].position, sizeof g->origin);
    return ISOSURF_OK;
}

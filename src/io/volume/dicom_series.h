/*
 * dicom_series.h - from the headers of a DICOM series' files to the volume's
 * grid: which file is which slice, the sample type and bit layout, spacing,
 * origin, direction cosines and rescale, every file checked against the
 * others. Pure C over isosurf_dicom_header values (no DCMTK), so the rules
 * are tested and fuzzed in every build.
 */
#ifndef ISOSURF_DICOM_SERIES_H
#define ISOSURF_DICOM_SERIES_H

#include "common.h"
#include "dicom_adapter.h"

/* Relative tolerances of the checks (documented in the README). */
#define ISOSURF_DICOM_SPACING_TOL 0.01     /* slice gaps, against their median */
#define ISOSURF_DICOM_SHEAR_TOL 0.01       /* in-plane step per mm along the normal */
#define ISOSURF_DICOM_ORIENTATION_TOL 1e-4 /* cosines of one slice against another */

typedef struct isosurf_dicom_geometry {
    size_t dims[3];       /* columns, rows, slices (frames for a multi-frame file) */
    isosurf_dtype dtype;  /* from BitsAllocated and PixelRepresentation */
    unsigned bits_stored; /* low bits that hold the value after the shift */
    unsigned shift;       /* HighBit + 1 - BitsStored */
    int is_signed;
    double spacing[3];    /* PixelSpacing[1], PixelSpacing[0], slice step */
    double origin[3];     /* ImagePositionPatient of the first slice, LPS */
    double direction[3][3]; /* columns: row cosines, column cosines, slice normal */
    int space;            /* ISOSURF_SPACE_LPS, or UNKNOWN without orientation */
    double value_scale, value_offset;
} isosurf_dicom_geometry;

/* Checks the `count` headers (h[i] read from names[i], used in messages)
 * against each other and sorts them: order[k] is the index of the file that
 * becomes slice z = k, in increasing position along the slice normal (the
 * cross product of the row and column cosines). One file may be a
 * multi-frame image with ImagePositionPatient, ImageOrientationPatient and
 * SpacingBetweenSlices at its top level (frame k is slice k). Errors
 * (FORMAT unless noted) name the file(s) and the attribute: unreadable
 * geometry, files that disagree on size, sample layout, orientation, pixel
 * spacing, rescale or series (naming both SeriesInstanceUIDs), two slices at
 * one position, missing slices, uneven spacing; UNSUPPORTED for colour
 * images, sheared stacks (gantry tilt), enhanced multi-frame files.
 * Allocates scratch from `allocator`. */
isosurf_status isosurf__dicom_assemble(const isosurf_dicom_header *h, const char *const *names,
                                      size_t count, const isosurf_allocator *allocator,
                                      size_t *order, isosurf_dicom_geometry *geometry,
                                      isosurf_error *err);

#endif /* ISOSURF_DICOM_SERIES_H */

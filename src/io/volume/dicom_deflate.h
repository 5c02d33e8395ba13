/*
 * dicom_deflate.h - a deflated DICOM data set against the memory limit
 * (dicom_deflate.c), checked before DCMTK reads the file.
 */
#ifndef ISOSURF_DICOM_DEFLATE_H
#define ISOSURF_DICOM_DEFLATE_H

#include "volume_formats.h"

/* TOO_LARGE, naming `path` and the limit, when the file's transfer syntax is
 * deflated and its data set inflates to more than `limit` bytes; OK
 * otherwise, and always when limit is 0 (no limit: nothing is read). */
isosurf_status isosurf__dicom_check_deflated(const char *path, size_t limit, isosurf_error *err);

#endif /* ISOSURF_DICOM_DEFLATE_H */

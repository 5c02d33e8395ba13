/*
 * slice_folder.h - a folder of image slices (a DICOM series, a TIFF stack
 * saved one file per slice): its file names in natural order, shared by
 * dicom.c and tiff.c.
 */
#ifndef ISOSURF_SLICE_FOLDER_H
#define ISOSURF_SLICE_FOLDER_H

#include "common.h"

#include <stddef.h>

/* At most this many files in one folder. */
#define ISOSURF_SLICE_FOLDER_MAX 100000u

typedef struct isosurf_slice_list {
    char **paths; /* "FOLDER/NAME", natural order of NAME */
    size_t count;
    isosurf_allocator allocator;
} isosurf_slice_list;

/* 1 when `path` names a folder (following links). */
int isosurf__is_directory(const char *path);

/* Lists the regular files of `folder` (links followed), skipping names that
 * start with '.' (hidden files: .DS_Store, editor backups), files named
 * DICOMDIR (a DICOM media index, not a slice) and subfolders (not searched).
 * Sorted in natural order (isosurf__natural_compare). An empty list is
 * FORMAT ("has no slice files"); IO when the folder cannot be read;
 * TOO_LARGE past ISOSURF_SLICE_FOLDER_MAX files. */
isosurf_status isosurf__slice_folder_list(const char *folder, const isosurf_allocator *allocator,
                                         isosurf_slice_list *out, isosurf_error *err);
void isosurf__slice_list_free(isosurf_slice_list *list);

/* Natural order: runs of digits compare as numbers (slice2 < slice10,
 * leading zeros ignored), everything else byte by byte; names equal in that
 * order (slice01, slice1) fall back to strcmp, so the order is total. */
int isosurf__natural_compare(const char *a, const char *b);

#endif /* ISOSURF_SLICE_FOLDER_H */

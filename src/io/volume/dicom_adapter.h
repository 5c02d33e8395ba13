/*
 * dicom_adapter.h - the C interface of dicom_adapter.cpp, the one file that
 * talks to DCMTK (dcmdata for the attributes, dcmjpeg and dcmjpls for the
 * compressed pixel data). Everything else about DICOM (sorting the slices,
 * checking them against each other, building the volume, rescale) is C, in
 * dicom.c. Built only when CMake finds DCMTK (ISOSURF_HAVE_DICOM).
 *
 * The adapter is a module of its own (libisosurf_dicom.so, linked with
 * DCMTK), loaded by dicom_module.c on the first call, so that a process
 * that reads no DICOM never loads DCMTK's libraries (their cost at every
 * start: bench/README.md). Set ISOSURF_DICOM_MODULE to the
 * module's path to use another; else it is looked for beside the program,
 * then where the build put it.
 *
 * Both calls are reentrant. They leave DCMTK's process-wide state as they
 * found it except for two things done once per process: the JPEG and
 * JPEG-LS decoders are registered with DCMTK's codec list, and DCMTK's
 * "dcmtk" logger is silenced (the library never prints).
 */
#ifndef ISOSURF_DICOM_ADAPTER_H
#define ISOSURF_DICOM_ADAPTER_H

#include "isosurf.h"

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The attributes of one DICOM file that dicom.c needs; has_* is 1 when the
 * file holds the attribute with a usable value. UID strings are empty when
 * absent. */
typedef struct isosurf_dicom_header {
    unsigned rows, columns;
    unsigned bits_allocated, bits_stored, high_bit;
    unsigned pixel_representation; /* 0 unsigned, 1 two's complement */
    unsigned samples_per_pixel;
    long frames; /* NumberOfFrames, 1 when absent */
    int has_position, has_orientation, has_pixel_spacing, has_rescale;
    double position[3];    /* ImagePositionPatient: the first voxel's centre, mm, LPS */
    double orientation[6]; /* ImageOrientationPatient: row then column cosines */
    double pixel_spacing[2]; /* PixelSpacing: between rows (y), between columns (x) */
    double slope, intercept; /* RescaleSlope / RescaleIntercept (1, 0 when absent) */
    double slice_thickness, spacing_between_slices; /* 0 when absent */
    long instance_number;  /* 0 when absent */
    int is_dicomdir;       /* a DICOMDIR (media directory), not an image */
    int compressed;        /* an encapsulated (or deflated) transfer syntax */
    unsigned long long file_size; /* bytes; filled by dicom.c, not the adapter */
    int has_pixel_data;
    char series_uid[68];
    char transfer_syntax[68];
    char transfer_syntax_name[80]; /* DCMTK's name for it, for messages */
    char photometric[20];
} isosurf_dicom_header;

/* Reads the meta header and data set of `path` up to the pixel data (which
 * is not loaded). Files without the 128-byte preamble and "DICM" are not
 * read. Returns ISOSURF_OK, or IO / FORMAT with a message in msg (not
 * naming the file: the caller prefixes it); UNSUPPORTED when the module
 * does not load. */
isosurf_status isosurf__dicom_read_header(const char *path, isosurf_dicom_header *header,
                                         char *msg, size_t msg_size);

/* Decodes every frame of `path` into dst, frame after frame, rows of
 * `columns` samples of bits_allocated / 8 bytes in the host's byte order,
 * samples as stored (no masking, no rescale). dst_size must be exactly the
 * size of all frames; a file whose decoded frames differ from it is FORMAT.
 * Uncompressed transfer syntaxes (implicit and explicit VR little endian,
 * explicit big endian, deflated), JPEG lossless (.57, .70), JPEG baseline
 * and extended, JPEG-LS and RLE; others are UNSUPPORTED. */
isosurf_status isosurf__dicom_read_pixels(const char *path, void *dst, size_t dst_size, char *msg,
                                         size_t msg_size);

/* What the module exports, through its one symbol ISOSURF_DICOM_MODULE_SYMBOL
 * (isosurf_dicom_module). header_size guards against a module built with
 * another layout of isosurf_dicom_header. */
#define ISOSURF_DICOM_MODULE_VERSION 1
#define ISOSURF_DICOM_MODULE_SYMBOL "isosurf_dicom_module"
typedef struct isosurf_dicom_module_api {
    int version;
    size_t header_size;
    isosurf_status (*read_header)(const char *path, isosurf_dicom_header *header, char *msg,
                                  size_t msg_size);
    isosurf_status (*read_pixels)(const char *path, void *dst, size_t dst_size, char *msg,
                                  size_t msg_size);
} isosurf_dicom_module_api;
const isosurf_dicom_module_api *isosurf_dicom_module(void);

/* 1 when this process has loaded the module (for the tests). */
int isosurf__dicom_module_loaded(void);

#ifdef __cplusplus
}
#endif

#endif /* ISOSURF_DICOM_ADAPTER_H */

/*
 * segy_lib.h - libsegyio for segy.c, loaded on the first SEG-Y read
 * (segy_lib.c), as libhdf5 is (hdf5_lib.h): declared here by segyio's own
 * C ABI (segy.h, 1.8 and later: an opaque segy_file, int error codes, the
 * SEGY_FORMAT and SEGY_SORTING codes below), so isosurf builds without
 * libsegyio-dev. Found by SONAME: $ISOSURF_SEGYIO_LIBRARY, else
 * libsegyio.so.1. segyio keeps no global state: one handle per source,
 * used by one thread at a time, needs no lock.
 */
#ifndef ISOSURF_SEGY_LIB_H
#define ISOSURF_SEGY_LIB_H

#include <stddef.h>
#include <stdint.h>

typedef struct isosurf_segy_file isosurf_segy_file; /* segyio's segy_file */

enum {
    ISOSURF_SEGY_OK = 0,
    ISOSURF_SEGY_TRACE_SIZE_MISMATCH = 9,
    /* SEGY_FORMAT */
    ISOSURF_SEGY_IBM_FLOAT_4 = 1,
    ISOSURF_SEGY_INT_4 = 2,
    ISOSURF_SEGY_INT_2 = 3,
    ISOSURF_SEGY_IEEE_FLOAT_4 = 5,
    ISOSURF_SEGY_INT_1 = 8,
    /* SEGY_SORTING */
    ISOSURF_SEGY_CROSSLINE_SORTING = 1,
    ISOSURF_SEGY_INLINE_SORTING = 2,
    /* trace header fields (byte positions, SEG-Y rev 1) */
    ISOSURF_SEGY_TR_OFFSET = 37,
    ISOSURF_SEGY_TR_SOURCE_GROUP_SCALAR = 71,
    ISOSURF_SEGY_TR_DELAY_REC_TIME = 109,
    ISOSURF_SEGY_TR_SAMPLE_COUNT = 115,
    ISOSURF_SEGY_TR_CDP_X = 181,
    ISOSURF_SEGY_TR_CDP_Y = 185,
    ISOSURF_SEGY_TR_INLINE = 189,
    ISOSURF_SEGY_TR_CROSSLINE = 193,
    ISOSURF_SEGY_TRACE_HEADER_SIZE = 240,
    ISOSURF_SEGY_BINARY_HEADER_MAX = 512 /* segy_binheader_size() is 400 */
};

typedef struct isosurf_segy_api {
    isosurf_segy_file *(*open)(const char *path, const char *mode);
    int (*close)(isosurf_segy_file *fp);
    int (*binheader_size)(void);
    int (*binheader)(isosurf_segy_file *fp, char *buf);
    int (*samples)(const char *binheader);
    int (*format)(const char *binheader);
    int (*set_format)(isosurf_segy_file *fp, int format);
    int (*sample_interval)(isosurf_segy_file *fp, float fallback, float *dt);
    int (*get_field)(const char *traceheader, int field, int32_t *value);
    int (*trsize)(int format, int samples);
    long (*trace0)(const char *binheader);
    int (*traces)(isosurf_segy_file *fp, int *traces, long trace0, int trace_bsize);
    int (*traceheader)(isosurf_segy_file *fp, int traceno, char *buf, long trace0,
                       int trace_bsize);
    int (*field_forall)(isosurf_segy_file *fp, int field, int start, int stop, int step, int *buf,
                        long trace0, int trace_bsize);
    int (*sorting)(isosurf_segy_file *fp, int il, int xl, int tr_offset, int *sorting,
                   long trace0, int trace_bsize);
    int (*offsets)(isosurf_segy_file *fp, int il, int xl, int traces, int *out, long trace0,
                   int trace_bsize);
    int (*lines_count)(isosurf_segy_file *fp, int il, int xl, int sorting, int offsets,
                       int *il_count, int *xl_count, long trace0, int trace_bsize);
    int (*readtrace)(isosurf_segy_file *fp, int traceno, void *buf, long trace0, int trace_bsize);
    int (*to_native)(int format, long long size, void *buf);
} isosurf_segy_api;

extern isosurf_segy_api isosurf__segy;

/* Loads libsegyio once per process (any thread); 1 when isosurf__segy is
 * filled, else 0 and the reason in why. */
int isosurf__segy_load(char *why, size_t why_size);

#endif /* ISOSURF_SEGY_LIB_H */

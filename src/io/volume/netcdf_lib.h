/*
 * netcdf_lib.h - libnetcdf for netcdf.c, loaded on the first NetCDF or Zarr
 * read (netcdf_lib.c), as libhdf5 is (hdf5_lib.h): declared here by
 * netCDF-C's own stable ABI (int ids, nc_type codes), so isosurf builds
 * without netcdf.h. Found by SONAME: $ISOSURF_NETCDF_LIBRARY, else
 * libnetcdf.so.19 (4.9), .18, .15 (4.7-4.8). Calls hold isosurf__netcdf_lock.
 */
#ifndef ISOSURF_NETCDF_LIB_H
#define ISOSURF_NETCDF_LIB_H

#include <stddef.h>

enum {
    ISOSURF_NC_NOWRITE = 0,
    ISOSURF_NC_GLOBAL = -1,
    ISOSURF_NC_CHUNKED = 0,
    ISOSURF_NC_BYTE = 1, ISOSURF_NC_CHAR = 2, ISOSURF_NC_SHORT = 3, ISOSURF_NC_INT = 4,
    ISOSURF_NC_FLOAT = 5, ISOSURF_NC_DOUBLE = 6, ISOSURF_NC_UBYTE = 7, ISOSURF_NC_USHORT = 8,
    ISOSURF_NC_UINT = 9, ISOSURF_NC_INT64 = 10, ISOSURF_NC_UINT64 = 11, ISOSURF_NC_STRING = 12,
    ISOSURF_NC_MAX_NAME = 256,
    ISOSURF_NC_MAX_DIMS = 1024
};

typedef struct isosurf_netcdf_api {
    int (*open)(const char *path, int mode, int *ncid);
    int (*close)(int ncid);
    const char *(*strerror)(int status);
    int (*inq_nvars)(int ncid, int *nvars);
    int (*inq_varid)(int ncid, const char *name, int *varid);
    int (*inq_varname)(int ncid, int varid, char *name);
    int (*inq_varndims)(int ncid, int varid, int *ndims);
    int (*inq_vardimid)(int ncid, int varid, int *dimids);
    int (*inq_vartype)(int ncid, int varid, int *type);
    int (*inq_var_chunking)(int ncid, int varid, int *storage, size_t *chunks);
    int (*inq_dimlen)(int ncid, int dimid, size_t *len);
    int (*inq_dimname)(int ncid, int dimid, char *name);
    int (*inq_att)(int ncid, int varid, const char *name, int *type, size_t *len);
    int (*get_att_double)(int ncid, int varid, const char *name, double *values);
    int (*get_vara)(int ncid, int varid, const size_t *start, const size_t *count, void *out);
    int (*get_vara_float)(int ncid, int varid, const size_t *start, const size_t *count,
                          float *out);
    int (*get_vara_double)(int ncid, int varid, const size_t *start, const size_t *count,
                           double *out);
    /* for isosurf_list_variables (netcdf_info.c) */
    int (*inq_varnatts)(int ncid, int varid, int *natts);
    int (*inq_attname)(int ncid, int varid, int attnum, char *name);
    int (*get_att_text)(int ncid, int varid, const char *name, char *out);
    int (*inq_var_deflate)(int ncid, int varid, int *shuffle, int *deflate, int *level);
} isosurf_netcdf_api;

/* netcdf.c, for netcdf_info.c: the name nc_open takes (a Zarr folder as an
 * NCZarr URL); and a Zarr array's compressor id from its .zarray into codec
 * (1), or 0 when the array is stored uncompressed or `file` is no store. */
void isosurf__netcdf_open_name(const char *path, char *out, size_t size);
int isosurf__zarr_compressor(const char *file, const char *var, char *codec, size_t size);

extern isosurf_netcdf_api isosurf__netcdf;

/* Loads libnetcdf once per process; 1 when isosurf__netcdf is filled, else
 * 0 and the reason in why. */
int isosurf__netcdf_load(char *why, size_t why_size);
void isosurf__netcdf_lock(void);
void isosurf__netcdf_unlock(void);

#endif /* ISOSURF_NETCDF_LIB_H */

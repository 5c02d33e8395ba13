/*
 * hdf5_lib.h - libhdf5 for hdf5.c, loaded on the first HDF5 read
 * (hdf5_lib.c), as libtiff is (tiff_lib.h): a program that reads no HDF5
 * file never loads it, and a build machine without libhdf5-dev builds the
 * same library (the declarations below are HDF5's own ABI, 1.10 and later:
 * 64-bit hid_t, and the enum values that have not changed since 1.8).
 *
 * The library is found by its SONAME: $ISOSURF_HDF5_LIBRARY when set, else
 * the serial builds Debian and Fedora ship (libhdf5_serial.so.103 for 1.10,
 * libhdf5.so.103/.200/.310 for 1.10, 1.12, 1.14). Calls into it hold
 * isosurf__hdf5_lock: HDF5 builds without --enable-threadsafe (Debian's
 * serial one) must not be entered by two threads at once.
 */
#ifndef ISOSURF_HDF5_LIB_H
#define ISOSURF_HDF5_LIB_H

#include <stddef.h>
#include <stdint.h>

typedef int64_t hid_t;
typedef int herr_t;
typedef int htri_t;
typedef unsigned long long hsize_t;
typedef int isosurf_h5_enum; /* every HDF5 enum passed or returned by value */

enum {
    ISOSURF_H5F_ACC_RDONLY = 0,
    ISOSURF_H5P_DEFAULT = 0,
    ISOSURF_H5S_ALL = 0,
    ISOSURF_H5E_DEFAULT = 0,
    ISOSURF_H5S_SELECT_SET = 0,
    ISOSURF_H5T_INTEGER = 0,
    ISOSURF_H5T_FLOAT = 1,
    ISOSURF_H5T_STRING = 3,
    ISOSURF_H5T_COMPOUND = 6,
    ISOSURF_H5T_SGN_NONE = 0,
    ISOSURF_H5D_CHUNKED = 2,
    ISOSURF_H5I_DATASET = 5,
    ISOSURF_H5L_TYPE_HARD = 0,
    ISOSURF_H5E_WALK_DOWNWARD = 1
};

/* H5E_error2_t */
typedef struct isosurf_h5_error {
    hid_t cls_id, maj_num, min_num;
    unsigned line;
    const char *func_name, *file_name, *desc;
} isosurf_h5_error;

typedef herr_t (*isosurf_h5_walk_fn)(unsigned n, const isosurf_h5_error *e, void *user);
/* H5L_iterate_t: only the first field of the link info (its type) is read */
typedef herr_t (*isosurf_h5_link_fn)(hid_t group, const char *name, const void *info, void *user);

typedef struct isosurf_hdf5_api {
    herr_t (*open)(void);
    herr_t (*get_libversion)(unsigned *major, unsigned *minor, unsigned *release);
    herr_t (*eset_auto2)(hid_t stack, void *fn, void *data);
    herr_t (*ewalk2)(hid_t stack, isosurf_h5_enum direction, isosurf_h5_walk_fn fn, void *data);
    herr_t (*eclear2)(hid_t stack);
    hid_t (*fopen)(const char *name, unsigned flags, hid_t fapl);
    herr_t (*fclose)(hid_t file);
    htri_t (*lexists)(hid_t loc, const char *name, hid_t lapl);
    herr_t (*lvisit)(hid_t group, isosurf_h5_enum index, isosurf_h5_enum order,
                     isosurf_h5_link_fn fn, void *data);
    hid_t (*oopen)(hid_t loc, const char *name, hid_t lapl);
    herr_t (*oclose)(hid_t obj);
    isosurf_h5_enum (*iget_type)(hid_t id);
    hid_t (*dopen2)(hid_t loc, const char *name, hid_t dapl);
    herr_t (*dclose)(hid_t dset);
    hid_t (*dget_space)(hid_t dset);
    hid_t (*dget_type)(hid_t dset);
    hid_t (*dget_create_plist)(hid_t dset);
    herr_t (*dread)(hid_t dset, hid_t mem_type, hid_t mem_space, hid_t file_space, hid_t xfer,
                    void *buf);
    int (*sget_simple_extent_ndims)(hid_t space);
    int (*sget_simple_extent_dims)(hid_t space, hsize_t *dims, hsize_t *maxdims);
    herr_t (*sselect_hyperslab)(hid_t space, isosurf_h5_enum op, const hsize_t *start,
                                const hsize_t *stride, const hsize_t *count, const hsize_t *block);
    hid_t (*screate_simple)(int rank, const hsize_t *dims, const hsize_t *maxdims);
    herr_t (*sclose)(hid_t space);
    isosurf_h5_enum (*tget_class)(hid_t type);
    size_t (*tget_size)(hid_t type);
    isosurf_h5_enum (*tget_sign)(hid_t type);
    herr_t (*tclose)(hid_t type);
    isosurf_h5_enum (*pget_layout)(hid_t dcpl);
    int (*pget_chunk)(hid_t dcpl, int max_rank, hsize_t *dims);
    int (*pget_nfilters)(hid_t dcpl);
    int (*pget_filter2)(hid_t dcpl, unsigned index, unsigned *flags, size_t *cd_count,
                        unsigned *cd_values, size_t name_size, char *name, unsigned *config);
    herr_t (*pclose)(hid_t plist);
    htri_t (*aexists)(hid_t obj, const char *name);
    hid_t (*aopen)(hid_t obj, const char *name, hid_t aapl);
    hid_t (*aget_space)(hid_t attr);
    herr_t (*aread)(hid_t attr, hid_t mem_type, void *buf);
    herr_t (*aclose)(hid_t attr);
    /* the native types, read from the library's globals after H5open */
    hid_t native[8]; /* by isosurf_dtype: u8 i8 u16 i16 u32 i32 f32 f64 */
} isosurf_hdf5_api;

extern isosurf_hdf5_api isosurf__hdf5;

/* Loads libhdf5 once per process (any thread). 1 when isosurf__hdf5 is
 * filled; else 0, and the reason in why. */
int isosurf__hdf5_load(char *why, size_t why_size);
/* The lock every sequence of HDF5 calls holds (after a successful load). */
void isosurf__hdf5_lock(void);
void isosurf__hdf5_unlock(void);

#endif /* ISOSURF_HDF5_LIB_H */

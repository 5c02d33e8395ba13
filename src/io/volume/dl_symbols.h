/* dl_symbols.h - one symbol of a library loaded with dlopen (tiff_lib.c,
 * hdf5_lib.c, netcdf_lib.c). */
#ifndef ISOSURF_DL_SYMBOLS_H
#define ISOSURF_DL_SYMBOLS_H

#include <stddef.h>

/* Stores dlsym(lib, name) into *slot (a function or variable pointer) and
 * returns 1; 0 when the library lacks it, with "SONAME has no NAME" in why. */
int isosurf__dl_take(void *lib, const char *soname, const char *name, void *slot, char *why,
                     size_t why_size);

/* The one lock around libhdf5 and libnetcdf (hdf5_lib.c, netcdf_lib.c):
 * libnetcdf reads NetCDF-4 files through the same libhdf5, which a build
 * without --enable-threadsafe (Debian's serial one) lets one thread enter at a
 * time. Any thread; not recursive. */
void isosurf__hdf_lock(void);
void isosurf__hdf_unlock(void);

#endif

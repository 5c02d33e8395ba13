/*
 * hdf5_lib.c - isosurf__hdf5_load (hdf5_lib.h): libhdf5 by its SONAME,
 * loaded with dlopen on the first HDF5 read and kept for the process.
 */
#include "hdf5_lib.h"
#include "dl_symbols.h"

#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <threads.h>

isosurf_hdf5_api isosurf__hdf5;

static once_flag load_once = ONCE_FLAG_INIT;
static int loaded;
static char load_error[512];

static const char *const sonames[] = {"libhdf5_serial.so.103", "libhdf5.so.103",
                                      "libhdf5_serial.so.200", "libhdf5.so.200",
                                      "libhdf5_serial.so.310", "libhdf5.so.310"};

/* One symbol of the library into its slot; 0 (and why) when it has none. */
static int take(void *lib, const char *so, const char *name, void *slot)
{
    return isosurf__dl_take(lib, so, name, slot, load_error, sizeof load_error);
}

static int take_all(void *lib, const char *so, isosurf_hdf5_api *f)
{
    int ok = take(lib, so, "H5open", &f->open) &&
             take(lib, so, "H5get_libversion", &f->get_libversion) &&
             take(lib, so, "H5Eset_auto2", &f->eset_auto2) &&
             take(lib, so, "H5Ewalk2", &f->ewalk2) && take(lib, so, "H5Eclear2", &f->eclear2) &&
             take(lib, so, "H5Fopen", &f->fopen) && take(lib, so, "H5Fclose", &f->fclose) &&
             take(lib, so, "H5Lexists", &f->lexists) && take(lib, so, "H5Oopen", &f->oopen) &&
             take(lib, so, "H5Oclose", &f->oclose) && take(lib, so, "H5Iget_type", &f->iget_type) &&
             take(lib, so, "H5Dopen2", &f->dopen2) && take(lib, so, "H5Dclose", &f->dclose) &&
             take(lib, so, "H5Dget_space", &f->dget_space) &&
             take(lib, so, "H5Dget_type", &f->dget_type) &&
             take(lib, so, "H5Dget_create_plist", &f->dget_create_plist) &&
             take(lib, so, "H5Dread", &f->dread) &&
             take(lib, so, "H5Sget_simple_extent_ndims", &f->sget_simple_extent_ndims) &&
             take(lib, so, "H5Sget_simple_extent_dims", &f->sget_simple_extent_dims) &&
             take(lib, so, "H5Sselect_hyperslab", &f->sselect_hyperslab) &&
             take(lib, so, "H5Screate_simple", &f->screate_simple) &&
             take(lib, so, "H5Sclose", &f->sclose) && take(lib, so, "H5Tget_class", &f->tget_class) &&
             take(lib, so, "H5Tget_size", &f->tget_size) &&
             take(lib, so, "H5Tget_sign", &f->tget_sign) && take(lib, so, "H5Tclose", &f->tclose) &&
             take(lib, so, "H5Pget_layout", &f->pget_layout) &&
             take(lib, so, "H5Pget_chunk", &f->pget_chunk) &&
             take(lib, so, "H5Pget_nfilters", &f->pget_nfilters) &&
             take(lib, so, "H5Pget_filter2", &f->pget_filter2) &&
             take(lib, so, "H5Pclose", &f->pclose) && take(lib, so, "H5Aexists", &f->aexists) &&
             take(lib, so, "H5Aopen", &f->aopen) && take(lib, so, "H5Aget_space", &f->aget_space) &&
             take(lib, so, "H5Aread", &f->aread) && take(lib, so, "H5Aclose", &f->aclose);
    /* H5Lvisit2 from 1.12 on; 1.10 has H5Lvisit (its link info starts with
     * the link type too, the only field read). */
    if (ok && !(f->lvisit = dlsym(lib, "H5Lvisit2")))
        ok = take(lib, so, "H5Lvisit", &f->lvisit);
    return ok;
}

/* After H5open: the native type ids, from the library's globals. */
static int take_types(void *lib, const char *so, isosurf_hdf5_api *f)
{
    static const char *const names[8] = {
        "H5T_NATIVE_UINT8_g",  "H5T_NATIVE_INT8_g",  "H5T_NATIVE_UINT16_g", "H5T_NATIVE_INT16_g",
        "H5T_NATIVE_UINT32_g", "H5T_NATIVE_INT32_g", "H5T_NATIVE_FLOAT_g",  "H5T_NATIVE_DOUBLE_g"};
    for (int i = 0; i < 8; i++) {
        hid_t *g = NULL;
        if (!take(lib, so, names[i], &g))
            return 0;
        f->native[i] = *g;
    }
    return 1;
}

static void *open_library(const char **so)
{
    const char *env = getenv("ISOSURF_HDF5_LIBRARY");
    if (env && *env) {
        *so = env;
        void *lib = dlopen(env, RTLD_NOW | RTLD_LOCAL);
        if (!lib)
            snprintf(load_error, sizeof load_error, "%s", dlerror());
        return lib;
    }
    for (size_t i = 0; i < sizeof sonames / sizeof sonames[0]; i++) {
        void *lib = dlopen(sonames[i], RTLD_NOW | RTLD_LOCAL);
        if (lib) {
            *so = sonames[i];
            return lib;
        }
    }
    snprintf(load_error, sizeof load_error,
             "no libhdf5 found (libhdf5_serial.so.103, libhdf5.so.103/.200/.310; install "
             "libhdf5-103 or set ISOSURF_HDF5_LIBRARY)");
    return NULL;
}

static void load(void)
{
    const char *so = NULL;
    void *lib = open_library(&so);
    if (!lib)
        return;
    isosurf_hdf5_api f = {0};
    unsigned major = 0, minor = 0, release = 0;
    if (!take_all(lib, so, &f) || f.open() < 0 || !take_types(lib, so, &f)) {
        dlclose(lib);
        return;
    }
    f.get_libversion(&major, &minor, &release);
    if (major < 1 || (major == 1 && minor < 10)) {
        snprintf(load_error, sizeof load_error, "%s is HDF5 %u.%u; isosurf needs 1.10 or later",
                 so, major, minor);
        dlclose(lib);
        return;
    }
    f.eset_auto2(ISOSURF_H5E_DEFAULT, NULL, NULL); /* errors are reported by isosurf */
    isosurf__hdf5 = f; /* the library stays loaded for the rest of the process */
    loaded = 1;
}

int isosurf__hdf5_load(char *why, size_t why_size)
{
    call_once(&load_once, load);
    if (!loaded && why && why_size)
        snprintf(why, why_size, "%s", load_error);
    return loaded;
}

void isosurf__hdf5_lock(void)
{
    isosurf__hdf_lock();
}

void isosurf__hdf5_unlock(void)
{
    isosurf__hdf_unlock();
}

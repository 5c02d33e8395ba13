/* netcdf_lib.c - isosurf__netcdf_load (netcdf_lib.h). */
#include "netcdf_lib.h"
#include "dl_symbols.h"

#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <threads.h>

isosurf_netcdf_api isosurf__netcdf;

static once_flag load_once = ONCE_FLAG_INIT;
static int loaded;
static char load_error[512];

static const char *const sonames[] = {"libnetcdf.so.19", "libnetcdf.so.18", "libnetcdf.so.15"};

static int take(void *lib, const char *so, const char *name, void *slot)
{
    return isosurf__dl_take(lib, so, name, slot, load_error, sizeof load_error);
}

static void load(void)
{
    const char *env = getenv("ISOSURF_NETCDF_LIBRARY"), *so = NULL;
    void *lib = NULL;
    if (env && *env) {
        so = env;
        if (!(lib = dlopen(env, RTLD_NOW | RTLD_LOCAL)))
            snprintf(load_error, sizeof load_error, "%s", dlerror());
    } else {
        for (size_t i = 0; !lib && i < sizeof sonames / sizeof sonames[0]; i++)
            if ((lib = dlopen(sonames[i], RTLD_NOW | RTLD_LOCAL)))
                so = sonames[i];
        if (!lib)
            snprintf(load_error, sizeof load_error,
                     "no libnetcdf found (libnetcdf.so.19, .18, .15; install libnetcdf19 or set "
                     "ISOSURF_NETCDF_LIBRARY)");
    }
    if (!lib)
        return;
    isosurf_netcdf_api f;
    int ok = take(lib, so, "nc_open", &f.open) && take(lib, so, "nc_close", &f.close) &&
             take(lib, so, "nc_strerror", &f.strerror) &&
             take(lib, so, "nc_inq_nvars", &f.inq_nvars) &&
             take(lib, so, "nc_inq_varid", &f.inq_varid) &&
             take(lib, so, "nc_inq_varname", &f.inq_varname) &&
             take(lib, so, "nc_inq_varndims", &f.inq_varndims) &&
             take(lib, so, "nc_inq_vardimid", &f.inq_vardimid) &&
             take(lib, so, "nc_inq_vartype", &f.inq_vartype) &&
             take(lib, so, "nc_inq_var_chunking", &f.inq_var_chunking) &&
             take(lib, so, "nc_inq_dimlen", &f.inq_dimlen) &&
             take(lib, so, "nc_inq_dimname", &f.inq_dimname) &&
             take(lib, so, "nc_inq_att", &f.inq_att) &&
             take(lib, so, "nc_get_att_double", &f.get_att_double) &&
             take(lib, so, "nc_get_vara", &f.get_vara) &&
             take(lib, so, "nc_get_vara_float", &f.get_vara_float) &&
             take(lib, so, "nc_get_vara_double", &f.get_vara_double) &&
             take(lib, so, "nc_inq_varnatts", &f.inq_varnatts) &&
             take(lib, so, "nc_inq_attname", &f.inq_attname) &&
             take(lib, so, "nc_get_att_text", &f.get_att_text) &&
             take(lib, so, "nc_inq_var_deflate", &f.inq_var_deflate);
    if (!ok) {
        dlclose(lib);
        return;
    }
    isosurf__netcdf = f; /* kept loaded for the rest of the process */
    loaded = 1;
}

int isosurf__netcdf_load(char *why, size_t why_size)
{
    call_once(&load_once, load);
    if (!loaded && why && why_size)
        snprintf(why, why_size, "%s", load_error);
    return loaded;
}

void isosurf__netcdf_lock(void)
{
    isosurf__hdf_lock();
}

void isosurf__netcdf_unlock(void)
{
    isosurf__hdf_unlock();
}

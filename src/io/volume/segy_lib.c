/* segy_lib.c - isosurf__segy_load (segy_lib.h). */
#include "segy_lib.h"
#include "dl_symbols.h"

#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <threads.h>

isosurf_segy_api isosurf__segy;

static once_flag load_once = ONCE_FLAG_INIT;
static int loaded;
static char load_error[512];

static int take(void *lib, const char *so, const char *name, void *slot)
{
    return isosurf__dl_take(lib, so, name, slot, load_error, sizeof load_error);
}

static void load(void)
{
    const char *env = getenv("ISOSURF_SEGYIO_LIBRARY"), *so = env && *env ? env : "libsegyio.so.1";
    void *lib = dlopen(so, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        if (env && *env)
            snprintf(load_error, sizeof load_error, "%s", dlerror());
        else
            snprintf(load_error, sizeof load_error,
                     "no libsegyio found (libsegyio.so.1; install libsegyio1 or set "
                     "ISOSURF_SEGYIO_LIBRARY)");
        return;
    }
    isosurf_segy_api f;
    int ok = take(lib, so, "segy_open", &f.open) && take(lib, so, "segy_close", &f.close) &&
             take(lib, so, "segy_binheader_size", &f.binheader_size) &&
             take(lib, so, "segy_binheader", &f.binheader) &&
             take(lib, so, "segy_samples", &f.samples) && take(lib, so, "segy_format", &f.format) &&
             take(lib, so, "segy_set_format", &f.set_format) &&
             take(lib, so, "segy_sample_interval", &f.sample_interval) &&
             take(lib, so, "segy_get_field", &f.get_field) &&
             take(lib, so, "segy_trsize", &f.trsize) && take(lib, so, "segy_trace0", &f.trace0) &&
             take(lib, so, "segy_traces", &f.traces) &&
             take(lib, so, "segy_traceheader", &f.traceheader) &&
             take(lib, so, "segy_field_forall", &f.field_forall) &&
             take(lib, so, "segy_sorting", &f.sorting) &&
             take(lib, so, "segy_offsets", &f.offsets) &&
             take(lib, so, "segy_lines_count", &f.lines_count) &&
             take(lib, so, "segy_readtrace", &f.readtrace) &&
             take(lib, so, "segy_to_native", &f.to_native);
    if (!ok) {
        dlclose(lib);
        return;
    }
    isosurf__segy = f; /* kept loaded for the rest of the process */
    loaded = 1;
}

int isosurf__segy_load(char *why, size_t why_size)
{
    call_once(&load_once, load);
    if (!loaded && why && why_size)
        snprintf(why, why_size, "%s", load_error);
    return loaded;
}

/*
 * tiff_lib.c - isosurf__tiff_load (tiff_lib.h): libtiff by its SONAME
 * (ISOSURF_TIFF_SONAME, read from the library CMake found), or, built with
 * ISOSURF_TIFF_LINKED, the linked library's own functions.
 */
#define ISOSURF_TIFF_KEEP_NAMES
#ifdef ISOSURF_HAVE_TIFF
#include "tiff_lib.h"

#include <stdio.h>
#include <threads.h>

#ifndef ISOSURF_TIFF_LINKED
#include "dl_symbols.h"

#include <dlfcn.h>
#endif

isosurf_tiff_api isosurf__tiff_fns;

static once_flag load_once = ONCE_FLAG_INIT;
static int loaded;
static char load_error[256];

#ifdef ISOSURF_TIFF_LINKED

static void load(void)
{
    isosurf_tiff_api f = {
        TIFFOpenOptionsAlloc, TIFFOpenOptionsFree, TIFFOpenOptionsSetErrorHandlerExtR,
        TIFFOpenOptionsSetWarningHandlerExtR, TIFFOpenOptionsSetMaxSingleMemAlloc, TIFFOpenExt,
        TIFFClose, TIFFGetField, TIFFGetFieldDefaulted, TIFFIsTiled, TIFFStripSize,
        TIFFTileSize, TIFFReadEncodedStrip, TIFFReadTile, TIFFReadDirectory, TIFFSetDirectory};
    isosurf__tiff_fns = f;
    loaded = 1;
}

#else

/* One function of the library into its slot; 0 (and why) when it has none. */
static int take(void *lib, const char *name, void *slot)
{
    return isosurf__dl_take(lib, ISOSURF_TIFF_SONAME, name, slot, load_error, sizeof load_error);
}

static void load(void)
{
    void *lib = dlopen(ISOSURF_TIFF_SONAME, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        const char *why = dlerror();
        snprintf(load_error, sizeof load_error, "%s", why ? why : ISOSURF_TIFF_SONAME);
        return;
    }
    isosurf_tiff_api f;
    int ok = take(lib, "TIFFOpenOptionsAlloc", &f.OpenOptionsAlloc) &&
             take(lib, "TIFFOpenOptionsFree", &f.OpenOptionsFree) &&
             take(lib, "TIFFOpenOptionsSetErrorHandlerExtR", &f.OpenOptionsSetErrorHandlerExtR) &&
             take(lib, "TIFFOpenOptionsSetWarningHandlerExtR",
                  &f.OpenOptionsSetWarningHandlerExtR) &&
             take(lib, "TIFFOpenOptionsSetMaxSingleMemAlloc",
                  &f.OpenOptionsSetMaxSingleMemAlloc) &&
             take(lib, "TIFFOpenExt", &f.OpenExt) && take(lib, "TIFFClose", &f.Close) &&
             take(lib, "TIFFGetField", &f.GetField) &&
             take(lib, "TIFFGetFieldDefaulted", &f.GetFieldDefaulted) &&
             take(lib, "TIFFIsTiled", &f.IsTiled) && take(lib, "TIFFStripSize", &f.StripSize) &&
             take(lib, "TIFFTileSize", &f.TileSize) &&
             take(lib, "TIFFReadEncodedStrip", &f.ReadEncodedStrip) &&
             take(lib, "TIFFReadTile", &f.ReadTile) &&
             take(lib, "TIFFReadDirectory", &f.ReadDirectory) &&
             take(lib, "TIFFSetDirectory", &f.SetDirectory);
    if (!ok) {
        dlclose(lib);
        return;
    }
    isosurf__tiff_fns = f; /* the library stays loaded for the rest of the process */
    loaded = 1;
}

#endif

int isosurf__tiff_load(char *why, size_t why_size)
{
    call_once(&load_once, load);
    if (!loaded && why && why_size)
        snprintf(why, why_size, "%s", load_error);
    return loaded;
}

int isosurf__tiff_loaded(void)
{
    return loaded;
}

#endif /* ISOSURF_HAVE_TIFF */

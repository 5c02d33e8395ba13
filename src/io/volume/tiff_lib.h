/*
 * tiff_lib.h - libtiff for tiff.c, loaded on the first TIFF read
 * (tiff_lib.c) rather than at every start of every program: linked, it and
 * the libraries it pulls in (jpeg, webp, zstd, lzma, jbig, deflate, Lerc)
 * would be loaded by every start of the CLI (bench/README.md).
 *
 * tiff.c calls libtiff by libtiff's own names: after this header each name
 * is the loaded library's function, through isosurf__tiff_fns, which
 * isosurf__tiff_load fills once (define ISOSURF_TIFF_KEEP_NAMES before this
 * header to call a linked libtiff by its names instead, as tiff_lib.c and
 * test_volume_tiff do). Builds that define ISOSURF_TIFF_LINKED
 * (no SONAME found at configure time; the fuzz targets) link libtiff as
 * before and fill the table with its functions.
 */
#ifndef ISOSURF_TIFF_LIB_H
#define ISOSURF_TIFF_LIB_H

#include <stddef.h>
#include <tiffio.h>

typedef struct isosurf_tiff_api {
    __typeof__(TIFFOpenOptionsAlloc) *OpenOptionsAlloc;
    __typeof__(TIFFOpenOptionsFree) *OpenOptionsFree;
    __typeof__(TIFFOpenOptionsSetErrorHandlerExtR) *OpenOptionsSetErrorHandlerExtR;
    __typeof__(TIFFOpenOptionsSetWarningHandlerExtR) *OpenOptionsSetWarningHandlerExtR;
    __typeof__(TIFFOpenOptionsSetMaxSingleMemAlloc) *OpenOptionsSetMaxSingleMemAlloc;
    __typeof__(TIFFOpenExt) *OpenExt;
    __typeof__(TIFFClose) *Close;
    __typeof__(TIFFGetField) *GetField;
    __typeof__(TIFFGetFieldDefaulted) *GetFieldDefaulted;
    __typeof__(TIFFIsTiled) *IsTiled;
    __typeof__(TIFFStripSize) *StripSize;
    __typeof__(TIFFTileSize) *TileSize;
    __typeof__(TIFFReadEncodedStrip) *ReadEncodedStrip;
    __typeof__(TIFFReadTile) *ReadTile;
    __typeof__(TIFFReadDirectory) *ReadDirectory;
    __typeof__(TIFFSetDirectory) *SetDirectory;
} isosurf_tiff_api;

extern isosurf_tiff_api isosurf__tiff_fns;

/* Loads libtiff once per process (any thread). 1 when isosurf__tiff_fns is
 * filled; else 0, and the reason in why. */
int isosurf__tiff_load(char *why, size_t why_size);

/* 1 when this process has loaded libtiff through isosurf__tiff_load. */
int isosurf__tiff_loaded(void);

#ifndef ISOSURF_TIFF_KEEP_NAMES
#define TIFFOpenOptionsAlloc (isosurf__tiff_fns.OpenOptionsAlloc)
#define TIFFOpenOptionsFree (isosurf__tiff_fns.OpenOptionsFree)
#define TIFFOpenOptionsSetErrorHandlerExtR (isosurf__tiff_fns.OpenOptionsSetErrorHandlerExtR)
#define TIFFOpenOptionsSetWarningHandlerExtR (isosurf__tiff_fns.OpenOptionsSetWarningHandlerExtR)
#define TIFFOpenOptionsSetMaxSingleMemAlloc (isosurf__tiff_fns.OpenOptionsSetMaxSingleMemAlloc)
#define TIFFOpenExt (isosurf__tiff_fns.OpenExt)
#define TIFFClose (isosurf__tiff_fns.Close)
#define TIFFGetField (isosurf__tiff_fns.GetField)
#define TIFFGetFieldDefaulted (isosurf__tiff_fns.GetFieldDefaulted)
#define TIFFIsTiled (isosurf__tiff_fns.IsTiled)
#define TIFFStripSize (isosurf__tiff_fns.StripSize)
#define TIFFTileSize (isosurf__tiff_fns.TileSize)
#define TIFFReadEncodedStrip (isosurf__tiff_fns.ReadEncodedStrip)
#define TIFFReadTile (isosurf__tiff_fns.ReadTile)
#define TIFFReadDirectory (isosurf__tiff_fns.ReadDirectory)
#define TIFFSetDirectory (isosurf__tiff_fns.SetDirectory)
#endif

#endif /* ISOSURF_TIFF_LIB_H */

/*
 * tiff.c - multi-page TIFF stacks through libtiff (built when CMake finds
 * libtiff: ISOSURF_HAVE_TIFF; otherwise reading a TIFF is UNSUPPORTED).
 *
 * Each page (image file directory) is one z slice: nx = ImageWidth, ny =
 * ImageLength (row 0 first), nz = the number of pages. Every page must have
 * the first page's size and sample type: one sample per pixel, 8, 16 or 32
 * bits (unsigned, signed or IEEE float; 64-bit float too), any compression
 * libtiff decodes, strips or tiles. Spacing 1 and origin 0 (TIFF keeps no
 * voxel size a reader can trust; set it with --spacing).
 *
 * A folder is a stack saved one file per slice (or a few pages per file):
 * its files (slice_folder.c: hidden files and subfolders skipped) in the
 * natural order of their names, slice2.tif before slice10.tif, each file's
 * pages in turn; every page the first one's size and type.
 *
 * TIFF does not fit the header-parser/loader split of the other formats
 * (its samples are strips or tiles, each compressed on its own), so this
 * file reads the whole volume itself. Sizes are still checked before the
 * samples are allocated: the page count and page size must fit the file
 * (uncompressed pages byte for byte; compressed ones within a generous
 * ratio). libtiff's own messages are collected through a per-file handler
 * (TIFFOpenOptions, libtiff >= 4.5), never a global one, and its own
 * allocations are capped; the samples come from the caller's allocator.
 */
#include "volume_formats.h"

#ifndef ISOSURF_HAVE_TIFF

isosurf_status isosurf__tiff_read(const char *path, const isosurf_read_options *options,
                                 isosurf_volume_data *out, isosurf_error *err)
{
    (void)options;
    (void)out;
    return isosurf__fail(err, ISOSURF_ERR_UNSUPPORTED,
                        "%s: TIFF: this build of isosurf has no libtiff", path);
}

#else

#include "slice_folder.h"
#include "tiff_lib.h" /* libtiff's functions, loaded on the first read */

#include <stdarg.h>
#include <string.h>

/* Compressed pages may hold at most this many bytes per file byte. */
#define TIFF_MAX_RATIO 4096u
#define TIFF_MAX_PAGES 1000000u

typedef struct tiff_errors {
    char first[256]; /* libtiff's first error message */
} tiff_errors;

static int on_error(TIFF *tif, void *user, const char *module, const char *fmt, va_list ap)
{
    (void)tif;
    (void)module;
    tiff_errors *e = user;
    if (!e->first[0])
        vsnprintf(e->first, sizeof e->first, fmt, ap);
    return 1; /* handled: libtiff's global handler stays silent */
}

static int on_warning(TIFF *tif, void *user, const char *module, const char *fmt, va_list ap)
{
    (void)tif, (void)user, (void)module, (void)fmt, (void)ap;
    return 1;
}

typedef struct tiff_page {
    uint32_t width, height;
    uint16_t bits, samples, format, compression;
    uint32_t depth;
} tiff_page;

static isosurf_status read_page_info(const char *path, TIFF *t, unsigned page, tiff_page *p,
                                     isosurf_error *err)
{
    memset(p, 0, sizeof *p);
    uint16_t planar = PLANARCONFIG_CONTIG;
    ISOSURF_RETURN_IF(!TIFFGetField(t, TIFFTAG_IMAGEWIDTH, &p->width) ||
                          !TIFFGetField(t, TIFFTAG_IMAGELENGTH, &p->height),
                      err, ISOSURF_ERR_FORMAT, "%s: TIFF page %u has no image size", path, page);
    TIFFGetFieldDefaulted(t, TIFFTAG_BITSPERSAMPLE, &p->bits);
    TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLESPERPIXEL, &p->samples);
    TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLEFORMAT, &p->format);
    TIFFGetFieldDefaulted(t, TIFFTAG_COMPRESSION, &p->compression);
    TIFFGetFieldDefaulted(t, TIFFTAG_PLANARCONFIG, &planar);
    if (!TIFFGetField(t, TIFFTAG_IMAGEDEPTH, &p->depth))
        p->depth = 1;
    ISOSURF_RETURN_IF(p->width == 0 || p->height == 0, err, ISOSURF_ERR_FORMAT,
                      "%s: TIFF page %u is %u x %u: every size must be at least 1", path, page,
                      p->width, p->height);
    ISOSURF_RETURN_IF(p->samples != 1, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: TIFF page %u has %u samples per pixel: only one (grey) is read", path,
                      page, p->samples);
    ISOSURF_RETURN_IF(p->depth != 1, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: TIFF page %u has ImageDepth %u: volume tiles are not read", path, page,
                      p->depth);
    return ISOSURF_OK;
}

static isosurf_status page_dtype(const char *path, const tiff_page *p, isosurf_dtype *dtype,
                                 isosurf_error *err)
{
    int f = p->format == SAMPLEFORMAT_INT ? 1 : p->format == SAMPLEFORMAT_IEEEFP ? 2 : 0;
    ISOSURF_RETURN_IF(p->format != SAMPLEFORMAT_UINT && p->format != SAMPLEFORMAT_INT &&
                          p->format != SAMPLEFORMAT_IEEEFP,
                      err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: TIFF SampleFormat %u is not supported (unsigned, signed and IEEE float "
                      "are)",
                      path, p->format);
    static const int table[3][4] = {
        {ISOSURF_U8, ISOSURF_U16, ISOSURF_U32, -1},
        {ISOSURF_I8, ISOSURF_I16, ISOSURF_I32, -1},
        {-1, -1, ISOSURF_F32, ISOSURF_F64},
    };
    int b = p->bits == 8 ? 0 : p->bits == 16 ? 1 : p->bits == 32 ? 2 : p->bits == 64 ? 3 : -1;
    int t = b < 0 ? -1 : table[f][b];
    ISOSURF_RETURN_IF(t < 0, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: TIFF %u-bit %s samples are not supported (8, 16 and 32 bits, and "
                      "64-bit float, are)",
                      path, p->bits, f == 2 ? "float" : f == 1 ? "signed" : "unsigned");
    *dtype = (isosurf_dtype)t;
    return ISOSURF_OK;
}

/* Decodes the current page into dst (width * height samples of `size`). */
static isosurf_status read_page(const char *path, TIFF *t, unsigned page, const tiff_page *p,
                                size_t size, unsigned char *dst, unsigned char *scratch,
                                const tiff_errors *e, isosurf_error *err)
{
    size_t row = (size_t)p->width * size;
    if (!TIFFIsTiled(t)) {
        tmsize_t strip_size = TIFFStripSize(t);
        uint32_t rows_per_strip = p->height;
        TIFFGetFieldDefaulted(t, TIFFTAG_ROWSPERSTRIP, &rows_per_strip);
        if (rows_per_strip == 0 || rows_per_strip > p->height)
            rows_per_strip = p->height;
        for (uint32_t y = 0, s = 0; y < p->height; y += rows_per_strip, s++) {
            uint32_t rows = p->height - y < rows_per_strip ? p->height - y : rows_per_strip;
            tmsize_t want = (tmsize_t)(rows * row);
            ISOSURF_RETURN_IF(want > strip_size, err, ISOSURF_ERR_FORMAT,
                              "%s: TIFF page %u: strip %u is larger than its declared size", path,
                              page, s);
            tmsize_t got = TIFFReadEncodedStrip(t, s, dst + (size_t)y * row, want);
            ISOSURF_RETURN_IF(got != want, err, ISOSURF_ERR_FORMAT,
                              "%s: TIFF page %u: strip %u cannot be read%s%s", path, page, s,
                              e->first[0] ? ": " : "", e->first);
        }
        return ISOSURF_OK;
    }
    uint32_t tw = 0, th = 0;
    TIFFGetField(t, TIFFTAG_TILEWIDTH, &tw);
    TIFFGetField(t, TIFFTAG_TILELENGTH, &th);
    tmsize_t tile_size = TIFFTileSize(t);
    ISOSURF_RETURN_IF(tw == 0 || th == 0 || tile_size != (tmsize_t)((size_t)tw * th * size), err,
                      ISOSURF_ERR_FORMAT, "%s: TIFF page %u: bad tile size %u x %u", path, page,
                      tw, th);
    for (uint32_t y = 0; y < p->height; y += th) {
        for (uint32_t x = 0; x < p->width; x += tw) {
            tmsize_t got = TIFFReadTile(t, scratch, x, y, 0, 0);
            ISOSURF_RETURN_IF(got != tile_size, err, ISOSURF_ERR_FORMAT,
                              "%s: TIFF page %u: the tile at (%u, %u) cannot be read%s%s", path,
                              page, x, y, e->first[0] ? ": " : "", e->first);
            uint32_t w = p->width - x < tw ? p->width - x : tw;
            uint32_t h = p->height - y < th ? p->height - y : th;
            for (uint32_t r = 0; r < h; r++)
                memcpy(dst + (size_t)(y + r) * row + (size_t)x * size,
                       scratch + (size_t)r * tw * size, (size_t)w * size);
        }
    }
    return ISOSURF_OK;
}

/* Counts the pages and checks each against the first; fills dims/dtype. */
static isosurf_status scan_pages(const char *path, TIFF *t, uint64_t file_size,
                                 tiff_page *first, isosurf_dtype *dtype, size_t dims[3],
                                 isosurf_error *err)
{
    isosurf_status st = read_page_info(path, t, 0, first, err);
    if (!st)
        st = page_dtype(path, first, dtype, err);
    if (st)
        return st;
    unsigned pages = 0;
    int all_raw = 1;
    do {
        tiff_page p;
        if (pages > 0 && (st = read_page_info(path, t, pages, &p, err)))
            return st;
        if (pages == 0)
            p = *first;
        ISOSURF_RETURN_IF(p.width != first->width || p.height != first->height ||
                              p.bits != first->bits || p.format != first->format,
                          err, ISOSURF_ERR_FORMAT,
                          "%s: TIFF page %u is %u x %u with %u-bit samples but page 0 is %u x %u "
                          "with %u-bit samples",
                          path, pages, p.width, p.height, p.bits, first->width, first->height,
                          first->bits);
        all_raw &= p.compression == COMPRESSION_NONE;
        pages++;
        ISOSURF_RETURN_IF(pages > TIFF_MAX_PAGES, err, ISOSURF_ERR_TOO_LARGE,
                          "%s: TIFF: more than %u pages", path, TIFF_MAX_PAGES);
    } while (TIFFReadDirectory(t));
    dims[0] = first->width;
    dims[1] = first->height;
    dims[2] = pages;
    size_t bytes;
    if ((st = isosurf__vol_byte_count(path, "TIFF pages", dims, *dtype, &bytes, err)))
        return st;
    uint64_t room = all_raw ? file_size : file_size * TIFF_MAX_RATIO;
    ISOSURF_RETURN_IF(bytes > room, err, ISOSURF_ERR_FORMAT,
                      "%s: TIFF dims %zu x %zu x %zu %s: the pages need %zu bytes, more than a "
                      "file of %llu bytes can hold",
                      path, dims[0], dims[1], dims[2], isosurf_dtype_name(*dtype), bytes,
                      (unsigned long long)file_size);
    return ISOSURF_OK;
}

/* Decodes `pages` pages, from the first, into buf (page_bytes each). */
static isosurf_status read_pages(const char *path, TIFF *t, size_t pages, size_t size,
                                 size_t page_bytes, unsigned char *buf, const tiff_errors *e,
                                 const isosurf_allocator *a, isosurf_error *err)
{
    isosurf_status st = ISOSURF_OK;
    unsigned char *scratch = NULL;
    size_t scratch_cap = 0;
    /* Back to the first page, then page by page (linear in the page count). */
    for (unsigned page = 0; !st && page < pages; page++) {
        if (page == 0 ? !TIFFSetDirectory(t, 0) : !TIFFReadDirectory(t)) {
            st = isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: TIFF page %u cannot be reopened%s%s",
                              path, page, e->first[0] ? ": " : "", e->first);
            break;
        }
        tiff_page p;
        if ((st = read_page_info(path, t, page, &p, err)))
            break;
        /* Pages may tile differently: the scratch tile grows to each one's size. */
        tmsize_t ts = TIFFIsTiled(t) ? TIFFTileSize(t) : 0;
        if (TIFFIsTiled(t) && (ts <= 0 || (size_t)ts > scratch_cap)) {
            isosurf__free(a, scratch);
            scratch_cap = ts > 0 ? (size_t)ts : 0;
            scratch = scratch_cap ? isosurf__alloc(a, scratch_cap) : NULL;
            if (!scratch) {
                st = isosurf__fail(err, ts > 0 ? ISOSURF_ERR_NO_MEMORY : ISOSURF_ERR_FORMAT,
                                  "%s: TIFF page %u: bad tile size, or no memory for a tile",
                                  path, page);
                break;
            }
        }
        st = read_page(path, t, page, &p, size, buf + page * page_bytes, scratch, e, err);
    }
    isosurf__free(a, scratch);
    return st;
}

static isosurf_status check_memory(const char *path, const size_t dims[3], isosurf_dtype dtype,
                                   size_t bytes, size_t max_bytes, isosurf_error *err)
{
    ISOSURF_RETURN_IF(max_bytes && bytes > max_bytes, err, ISOSURF_ERR_TOO_LARGE,
                      "%s: dims %zu x %zu x %zu %s: the samples need %zu bytes, more than the "
                      "memory limit of %zu bytes",
                      path, dims[0], dims[1], dims[2], isosurf_dtype_name(dtype), bytes,
                      max_bytes);
    return ISOSURF_OK;
}

static void set_volume(isosurf_volume_data *out, unsigned char *buf, size_t bytes,
                       const isosurf_allocator *a, isosurf_dtype dtype, const size_t dims[3])
{
    out->data = buf;
    out->data_size = bytes;
    out->allocator = *a;
    isosurf_volume_init(&out->view, buf, dtype, dims[0], dims[1], dims[2]);
}

static isosurf_status read_all(const char *path, TIFF *t, uint64_t file_size,
                               const isosurf_read_options *o, const tiff_errors *e,
                               isosurf_volume_data *out, isosurf_error *err)
{
    tiff_page first;
    isosurf_dtype dtype = ISOSURF_U8;
    size_t dims[3], bytes;
    isosurf_status st = scan_pages(path, t, file_size, &first, &dtype, dims, err);
    if (!st)
        st = isosurf__vol_byte_count(path, "TIFF pages", dims, dtype, &bytes, err);
    if (!st)
        st = check_memory(path, dims, dtype, bytes, o->max_bytes, err);
    if (st)
        return st;
    isosurf_allocator a = isosurf__allocator_resolve(o->allocator);
    unsigned char *buf = isosurf__alloc(&a, bytes);
    ISOSURF_RETURN_IF(!buf, err, ISOSURF_ERR_NO_MEMORY,
                      "%s: cannot allocate %zu bytes for the samples", path, bytes);
    st = read_pages(path, t, dims[2], isosurf_dtype_size(dtype), bytes / dims[2], buf, e, &a, err);
    if (st) {
        isosurf__free(&a, buf);
        return st;
    }
    set_volume(out, buf, bytes, &a, dtype, dims);
    return ISOSURF_OK;
}

/* Opens a TIFF with the per-file error handler `e`; *file_size its size. */
static isosurf_status open_tiff(const char *path, tiff_errors *e, uint64_t *file_size, TIFF **t,
                                isosurf_error *err)
{
    isosurf_vol_file f; /* a regular file, and its size */
    isosurf_status st = isosurf__vol_file_open(&f, path, err);
    if (st)
        return st;
    *file_size = f.size;
    isosurf__vol_file_close(&f);
    memset(e, 0, sizeof *e);
    TIFFOpenOptions *opts = TIFFOpenOptionsAlloc();
    ISOSURF_RETURN_IF(!opts, err, ISOSURF_ERR_NO_MEMORY, "%s: TIFF: out of memory", path);
    TIFFOpenOptionsSetErrorHandlerExtR(opts, on_error, e);
    TIFFOpenOptionsSetWarningHandlerExtR(opts, on_warning, NULL);
    /* libtiff's own buffers (strips, tiles, directories): 256 MiB each at most. */
    TIFFOpenOptionsSetMaxSingleMemAlloc(opts, (tmsize_t)256 << 20);
    *t = TIFFOpenExt(path, "r", opts);
    TIFFOpenOptionsFree(opts);
    ISOSURF_RETURN_IF(!*t, err, ISOSURF_ERR_FORMAT, "%s: not a readable TIFF file%s%s", path,
                      e->first[0] ? ": " : "", e->first);
    return ISOSURF_OK;
}

/* One slice file of a folder, opened and scanned: its handle (`e` lives as
 * long, libtiff reports into it), first page, sample type and dims (pages in
 * dims[2]). */
typedef struct tiff_slice {
    tiff_errors e;
    TIFF *t;
    tiff_page first;
    isosurf_dtype dtype;
    size_t dims[3];
} tiff_slice;

/* Opens one slice file and counts its pages (scan_pages); on success the
 * caller closes s->t. */
static isosurf_status open_scanned(const char *path, tiff_slice *s, isosurf_error *err)
{
    uint64_t size;
    isosurf_status st = open_tiff(path, &s->e, &size, &s->t, err);
    if (st)
        return st;
    st = scan_pages(path, s->t, size, &s->first, &s->dtype, s->dims, err);
    if (st)
        TIFFClose(s->t);
    return st;
}

/* A folder of TIFF files, each one slice or several (pages), stacked in the
 * natural order of their names. Every page of every file must have the
 * first file's size and sample type. Two passes: the page counts and sizes
 * of every file, then the samples. */
static isosurf_status read_folder(const char *path, const isosurf_read_options *o,
                                  isosurf_volume_data *out, isosurf_error *err)
{
    isosurf_slice_list list;
    isosurf_status st = isosurf__slice_folder_list(path, o->allocator, &list, err);
    if (st)
        return st;
    isosurf_allocator a = isosurf__allocator_resolve(o->allocator);
    size_t *pages = isosurf__calloc(&a, list.count, sizeof *pages);
    unsigned char *buf = NULL;
    tiff_page page0;
    isosurf_dtype dtype0 = ISOSURF_U8;
    size_t dims[3] = {0, 0, 0}, bytes = 0;
    if (!pages)
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", path);
    for (size_t i = 0; !st && i < list.count; i++) {
        tiff_slice sl;
        if ((st = open_scanned(list.paths[i], &sl, err)))
            break;
        TIFFClose(sl.t);
        const size_t *d = sl.dims;
        isosurf_dtype dtype = sl.dtype;
        if (i == 0) {
            page0 = sl.first;
            dtype0 = dtype;
            dims[0] = d[0];
            dims[1] = d[1];
        } else if (d[0] != dims[0] || d[1] != dims[1] || dtype != dtype0) {
            st = isosurf__fail(err, ISOSURF_ERR_FORMAT,
                              "%s: %zu x %zu %s slices, but %s has %u x %u %s: every slice must "
                              "be the same size and type",
                              list.paths[i], d[0], d[1], isosurf_dtype_name(dtype), list.paths[0],
                              page0.width, page0.height, isosurf_dtype_name(dtype0));
            break;
        }
        pages[i] = d[2];
        dims[2] += d[2]; /* each d[2] <= TIFF_MAX_PAGES: no overflow */
        if (dims[2] > TIFF_MAX_PAGES)
            st = isosurf__fail(err, ISOSURF_ERR_TOO_LARGE, "%s: more than %u TIFF pages", path,
                              TIFF_MAX_PAGES);
    }
    if (!st)
        st = isosurf__vol_byte_count(path, "TIFF slices", dims, dtype0, &bytes, err);
    if (!st)
        st = check_memory(path, dims, dtype0, bytes, o->max_bytes, err);
    if (!st && !(buf = isosurf__alloc(&a, bytes)))
        st = isosurf__fail(err, ISOSURF_ERR_NO_MEMORY,
                          "%s: cannot allocate %zu bytes for the samples", path, bytes);
    size_t page_bytes = st ? 0 : bytes / dims[2], z = 0;
    for (size_t i = 0; !st && i < list.count; i++) {
        tiff_slice sl;
        /* The file may have changed since the first pass: count again. */
        if ((st = open_scanned(list.paths[i], &sl, err)))
            break;
        const size_t *d = sl.dims;
        if (d[0] != dims[0] || d[1] != dims[1] || sl.dtype != dtype0 || d[2] != pages[i])
            st = isosurf__fail(err, ISOSURF_ERR_IO, "%s: the file changed while it was read",
                              list.paths[i]);
        if (!st)
            st = read_pages(list.paths[i], sl.t, d[2], isosurf_dtype_size(dtype0), page_bytes,
                            buf + z * page_bytes, &sl.e, &a, err);
        TIFFClose(sl.t);
        z += pages[i];
    }
    isosurf__free(&a, pages);
    isosurf__slice_list_free(&list);
    if (st) {
        isosurf__free(&a, buf);
        return st;
    }
    set_volume(out, buf, bytes, &a, dtype0, dims);
    return ISOSURF_OK;
}

isosurf_status isosurf__tiff_read(const char *path, const isosurf_read_options *o,
                                 isosurf_volume_data *out, isosurf_error *err)
{
    char why[256];
    ISOSURF_RETURN_IF(!isosurf__tiff_load(why, sizeof why), err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: TIFF: libtiff did not load (%s)", path, why);
    if (isosurf__is_directory(path))
        return read_folder(path, o, out, err);
    tiff_errors e;
    uint64_t file_size;
    TIFF *t;
    isosurf_status st = open_tiff(path, &e, &file_size, &t, err);
    if (st)
        return st;
    st = read_all(path, t, file_size, o, &e, out, err);
    TIFFClose(t);
    return st;
}

#endif /* ISOSURF_HAVE_TIFF */

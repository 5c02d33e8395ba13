/*
 * test_volume_tiff.c - the multi-page TIFF reader: stacks written here with
 * libtiff's own writer (every sample type, uncompressed, deflate, LZW and
 * PackBits, strips of one row or many, tiles that overhang the image, both
 * byte orders) read back sample for sample; extraction from a TIFF stack
 * equal, byte for byte, to extraction from the .nrrd of the same samples;
 * and bad stacks (pages that differ, RGB pages, a truncated file, a file
 * that only starts like a TIFF) failing with their message; a folder of
 * slices in natural name order, and folders with a slice of another size,
 * a file that is not a TIFF, no files; libtiff loaded by the library on its
 * first TIFF read, not before. Skipped in builds without libtiff.
 */
#include "sample.h"
#include "test_bytes.h"
#include "test_util.h"

#ifndef ISOSURF_HAVE_TIFF
int main(void)
{
    printf("test_volume_tiff: skipped (built without libtiff)\n");
    return 0;
}
#else

#include <tiffio.h>
#define ISOSURF_TIFF_KEEP_NAMES /* libtiff's own names: the stacks are written with it */
#include "tiff_lib.h" /* isosurf__tiff_loaded */

enum { W = 20, H = 18, PAGES = 3 };

typedef struct stack_opts {
    uint16_t compression;
    uint32_t rows_per_strip; /* 0: tiled (16 x 16 tiles) */
    int big_endian;
} stack_opts;

static void tiff_type(isosurf_dtype t, uint16_t *bits, uint16_t *format)
{
    *bits = (uint16_t)(8 * isosurf_dtype_size(t));
    *format = t == ISOSURF_F32 || t == ISOSURF_F64 ? SAMPLEFORMAT_IEEEFP
              : t == ISOSURF_I8 || t == ISOSURF_I16 || t == ISOSURF_I32 ? SAMPLEFORMAT_INT
                                                                         : SAMPLEFORMAT_UINT;
}

/* Writes `pages` pages of w x h samples (native order) as a TIFF stack. */
static int write_stack(const char *path, isosurf_dtype t, const unsigned char *samples,
                       uint32_t w, uint32_t h, uint32_t pages, const stack_opts *o)
{
    TIFF *tif = TIFFOpen(path, o->big_endian ? "wb" : "wl");
    if (!tif)
        return 0;
    size_t size = isosurf_dtype_size(t), row = (size_t)w * size;
    uint16_t bits, format;
    tiff_type(t, &bits, &format);
    int ok = row <= (size_t)W * 8 || o->rows_per_strip == 0;
    for (uint32_t p = 0; p < pages && ok; p++) {
        TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, w);
        TIFFSetField(tif, TIFFTAG_IMAGELENGTH, h);
        TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, bits);
        TIFFSetField(tif, TIFFTAG_SAMPLEFORMAT, format);
        TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 1);
        TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
        TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
        TIFFSetField(tif, TIFFTAG_COMPRESSION, o->compression);
        const unsigned char *page = samples + (size_t)p * h * row;
        if (o->rows_per_strip) {
            TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, o->rows_per_strip);
            /* TIFFWriteScanline may byte-swap its buffer in place: give it a copy. */
            unsigned char copy[W * 8];
            for (uint32_t y = 0; y < h && ok; y++) {
                memcpy(copy, page + y * row, row);
                ok = TIFFWriteScanline(tif, copy, y, 0) == 1;
            }
        } else {
            TIFFSetField(tif, TIFFTAG_TILEWIDTH, 16);
            TIFFSetField(tif, TIFFTAG_TILELENGTH, 16);
            unsigned char tile[16 * 16 * 8];
            for (uint32_t y = 0; y < h && ok; y += 16)
                for (uint32_t x = 0; x < w && ok; x += 16) {
                    memset(tile, 0, sizeof tile);
                    for (uint32_t r = 0; r < 16 && y + r < h; r++)
                        memcpy(tile + r * 16 * size, page + (y + r) * row + x * size,
                               (w - x < 16 ? w - x : 16) * size);
                    ok = TIFFWriteTile(tif, tile, x, y, 0, 0) > 0;
                }
        }
        ok = ok && TIFFWriteDirectory(tif);
    }
    TIFFClose(tif);
    return ok;
}

/* Distinct values per sample, over much of each type's range. */
static unsigned char *ramp(isosurf_dtype t, size_t n)
{
    size_t size = isosurf_dtype_size(t);
    unsigned char *p = malloc(n * size);
    for (size_t i = 0; i < n; i++) {
        /* Each value is exact in a double and in range for its type. */
        double v = 0;
        switch (t) {
        case ISOSURF_U8: v = (uint8_t)(i * 7); break;
        case ISOSURF_I8: v = (int8_t)((int)(i % 251) - 125); break;
        case ISOSURF_U16: v = (uint16_t)(i * 61); break;
        case ISOSURF_I16: v = (int16_t)((int)(i * 29) - 16000); break;
        case ISOSURF_U32: v = (uint32_t)(i * 3000017u); break;
        case ISOSURF_I32: v = (int32_t)(i * 1500007) - 2000000000; break;
        case ISOSURF_F32: v = (float)i * 0.125f - 30.0f; break;
        case ISOSURF_F64: v = (double)i * 1e-3 - 0.5 + 1e-14 * (double)i; break;
        }
        isosurf_store_sample(t, p + i * size, v);
    }
    return p;
}

static void test_round_trips(void)
{
    static const stack_opts variants[] = {
        {COMPRESSION_NONE, 4, 0},         {COMPRESSION_NONE, 1, 1},
        {COMPRESSION_ADOBE_DEFLATE, 5, 0}, {COMPRESSION_LZW, 18, 1},
        {COMPRESSION_PACKBITS, 3, 0},     {COMPRESSION_NONE, 0, 1},
        {COMPRESSION_ADOBE_DEFLATE, 0, 0},
    };
    for (int t = 0; t < ISOSURF_DTYPE_COUNT; t++) {
        size_t n = (size_t)W * H * PAGES, size = isosurf_dtype_size((isosurf_dtype)t);
        unsigned char *s = ramp((isosurf_dtype)t, n);
        for (size_t v = 0; v < sizeof variants / sizeof variants[0]; v++) {
            char name[64];
            snprintf(name, sizeof name, "st_%s_%zu.tif", isosurf_dtype_name((isosurf_dtype)t), v);
            const char *path = test_path(name);
            CHECK_MSG(write_stack(path, (isosurf_dtype)t, s, W, H, PAGES, &variants[v]),
                      "libtiff could not write %s", name);
            isosurf_volume_data d;
            isosurf_error err;
            isosurf_status st = isosurf_read_volume(path, NULL, &d, &err);
            CHECK_MSG(st == ISOSURF_OK, "%s: %s", name, err.message);
            if (st)
                continue;
            CHECK_MSG(d.view.dtype == (isosurf_dtype)t && d.view.dims[0] == W &&
                          d.view.dims[1] == H && d.view.dims[2] == PAGES,
                      "%s: %s %zu x %zu x %zu", name, isosurf_dtype_name(d.view.dtype),
                      d.view.dims[0], d.view.dims[1], d.view.dims[2]);
            CHECK_MSG(d.data_size == n * size && memcmp(d.data, s, n * size) == 0,
                      "%s: samples differ", name);
            CHECK(d.view.spacing[0] == 1 && d.view.spacing[2] == 1 && d.view.origin[1] == 0);
            isosurf_volume_data_free(&d);
        }
        free(s);
    }
    /* Sniffed without an extension; one page is a volume with nz = 1. */
    unsigned char *s = ramp(ISOSURF_U16, W * H);
    stack_opts o = {COMPRESSION_NONE, 2, 0};
    CHECK(write_stack(test_path("st_noext"), ISOSURF_U16, s, W, H, 1, &o));
    isosurf_volume_data d;
    isosurf_error err;
    CHECK_OK(isosurf_read_volume(test_path("st_noext"), NULL, &d, &err), &err);
    CHECK(d.view.dims[2] == 1 && memcmp(d.data, s, W * H * 2) == 0);
    isosurf_volume_data_free(&d);
    free(s);
}

static void test_extract_equal(void)
{
    isosurf_error err;
    isosurf_volume_data field;
    CHECK_OK(isosurf_field_generate(ISOSURF_FIELD_GYROID, 28, 0, &field, NULL, &err), &err);
    for (int a = 0; a < 3; a++) {
        field.view.spacing[a] = 1;
        field.view.origin[a] = 0;
    }
    stack_opts o = {COMPRESSION_ADOBE_DEFLATE, 7, 0};
    CHECK(write_stack(test_path("ex.tif"), ISOSURF_F32, field.data, 28, 28, 28, &o));
    CHECK_OK(isosurf_write_volume(test_path("ex.nrrd"), &field.view, ISOSURF_VOLUME_FORMAT_AUTO, 0,
                                  &err),
             &err);
    isosurf_volume_data a, b;
    CHECK_OK(isosurf_read_volume(test_path("ex.tif"), NULL, &a, &err), &err);
    CHECK_OK(isosurf_read_volume(test_path("ex.nrrd"), NULL, &b, &err), &err);
    isosurf_extract_options eo = {0};
    eo.threads = 1;
    isosurf_mesh ma = {0}, mb = {0};
    CHECK_OK(isosurf_extract(&a.view, 0.1, &eo, &ma, &err), &err);
    CHECK_OK(isosurf_extract(&b.view, 0.1, &eo, &mb, &err), &err);
    CHECK(mb.triangle_count > 1000);
    CHECK_MSG(ma.vertex_count == mb.vertex_count && ma.triangle_count == mb.triangle_count &&
                  memcmp(ma.positions, mb.positions, ma.vertex_count * 12) == 0 &&
                  memcmp(ma.indices, mb.indices, ma.triangle_count * 12) == 0,
              "TIFF mesh %zu triangles, NRRD mesh %zu (or they differ)", ma.triangle_count,
              mb.triangle_count);
    isosurf_mesh_free(&ma);
    isosurf_mesh_free(&mb);
    isosurf_volume_data_free(&a);
    isosurf_volume_data_free(&b);
    isosurf_volume_data_free(&field);
}

static void expect_fail(const char *path, isosurf_status want, const char *piece)
{
    isosurf_volume_data d;
    isosurf_error err;
    isosurf_status st = isosurf_read_volume(path, NULL, &d, &err);
    CHECK_MSG(st == want && strstr(err.message, piece) && strstr(err.message, path),
              "%s: status %d, message '%s', want %d with '%s'", path, (int)st,
              st ? err.message : "", (int)want, piece);
    if (!st)
        isosurf_volume_data_free(&d);
    else
        CHECK(d.data == NULL);
}

static void test_bad(void)
{
    /* Page 1 is smaller than page 0. */
    TIFF *tif = TIFFOpen(test_path("bad_pages.tif"), "w");
    unsigned char row[32] = {0};
    for (int p = 0; p < 2; p++) {
        TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, p ? 8 : 16);
        TIFFSetField(tif, TIFFTAG_IMAGELENGTH, 4);
        TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 8);
        TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 1);
        TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
        for (uint32_t y = 0; y < 4; y++)
            TIFFWriteScanline(tif, row, y, 0);
        TIFFWriteDirectory(tif);
    }
    TIFFClose(tif);
    expect_fail(test_path("bad_pages.tif"), ISOSURF_ERR_FORMAT,
                "TIFF page 1 is 8 x 4 with 8-bit samples but page 0 is 16 x 4");
    /* RGB. */
    tif = TIFFOpen(test_path("rgb.tif"), "w");
    unsigned char rgb[48] = {0};
    TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, 16);
    TIFFSetField(tif, TIFFTAG_IMAGELENGTH, 2);
    TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 8);
    TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 3);
    TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_RGB);
    TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFWriteScanline(tif, rgb, 0, 0);
    TIFFWriteScanline(tif, rgb, 1, 0);
    TIFFWriteDirectory(tif);
    TIFFClose(tif);
    expect_fail(test_path("rgb.tif"), ISOSURF_ERR_UNSUPPORTED,
                "TIFF page 0 has 3 samples per pixel: only one (grey) is read");
    /* A file that only starts like a TIFF. */
    test_write_file(test_path("fake.tif"), "II*\0\x08\0\0\0garbage", 15);
    expect_fail(test_path("fake.tif"), ISOSURF_ERR_FORMAT, "not a readable TIFF file");
    /* A hand-made directory that claims a 1000 x 1000 page in a 122-byte file. */
    bytes b = {0};
    b_put(&b, "II*\0", 4);
    b_uint(&b, 8, 4, 0);
    static const uint16_t tags[9][2] = {{256, 4}, {257, 4}, {258, 3}, {259, 3}, {262, 3},
                                        {273, 4}, {277, 3}, {278, 4}, {279, 4}};
    static const uint32_t values[9] = {1000, 1000, 8, 1, 1, 122, 1, 1000, 1000000};
    b_uint(&b, 9, 2, 0);
    for (int i = 0; i < 9; i++) {
        b_uint(&b, tags[i][0], 2, 0);
        b_uint(&b, tags[i][1], 2, 0);
        b_uint(&b, 1, 4, 0);
        b_uint(&b, values[i], tags[i][1] == 3 ? 2 : 4, 0);
        if (tags[i][1] == 3)
            b_uint(&b, 0, 2, 0);
    }
    b_uint(&b, 0, 4, 0);
    CHECK(b.n == 122);
    test_write_file(test_path("claims.tif"), b.p, b.n);
    expect_fail(test_path("claims.tif"), ISOSURF_ERR_FORMAT,
                "TIFF dims 1000 x 1000 x 1 u8: the pages need 1000000 bytes, more than a file of "
                "122 bytes can hold");
    free(b.p);
}

/* A folder of slices: s1, s2, s10 (natural order, not byte order), s10
 * holding two pages, beside a hidden file that is skipped; then folders
 * with a slice of another size, and with a file that is not a TIFF. */
static void test_folder(void)
{
    const char *dir = test_path("slices");
    mkdir(dir, 0755);
    size_t page = (size_t)W * H * 2;
    unsigned char *s = ramp(ISOSURF_U16, (size_t)W * H * 4);
    stack_opts o = {COMPRESSION_LZW, 5, 0};
    char path[1400];
    static const char *names[3] = {"s1.tif", "s2.tif", "s10.tif"};
    for (int i = 0; i < 3; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        CHECK(write_stack(path, ISOSURF_U16, s + i * page, W, H, i == 2 ? 2 : 1, &o));
    }
    snprintf(path, sizeof path, "%s/.DS_Store", dir);
    test_write_file(path, "junk", 4);
    isosurf_volume_data d;
    isosurf_error err;
    CHECK_OK(isosurf_read_volume(dir, NULL, &d, &err), &err);
    if (d.data) {
        CHECK(d.view.dtype == ISOSURF_U16 && d.view.dims[0] == W && d.view.dims[1] == H &&
              d.view.dims[2] == 4);
        CHECK_MSG(memcmp(d.data, s, 4 * page) == 0, "folder slices out of order");
        isosurf_volume_data_free(&d);
    }
    /* With the format named, and with a trailing slash. */
    isosurf_read_options ro = {0};
    ro.format = ISOSURF_VOLUME_FORMAT_TIFF;
    snprintf(path, sizeof path, "%s/", dir);
    CHECK_OK(isosurf_read_volume(path, &ro, &d, &err), &err);
    CHECK(d.view.dims[2] == 4);
    isosurf_volume_data_free(&d);

    const char *odd = test_path("slices_odd");
    mkdir(odd, 0755);
    snprintf(path, sizeof path, "%s/a1.tif", odd);
    CHECK(write_stack(path, ISOSURF_U16, s, W, H, 1, &o));
    snprintf(path, sizeof path, "%s/a2.tif", odd);
    CHECK(write_stack(path, ISOSURF_U16, s, W, H - 1, 1, &o));
    expect_fail(odd, ISOSURF_ERR_FORMAT, "a2.tif: 20 x 17 u16 slices, but");
    snprintf(path, sizeof path, "%s/a3.txt", odd);
    test_write_file(path, "notes", 5);
    snprintf(path, sizeof path, "%s/a2.tif", odd);
    CHECK(write_stack(path, ISOSURF_U16, s, W, H, 1, &o));
    expect_fail(odd, ISOSURF_ERR_FORMAT, "a3.txt: not a readable TIFF file");
    const char *empty = test_path("slices_empty");
    mkdir(empty, 0755);
    expect_fail(empty, ISOSURF_ERR_FORMAT, "the folder has no slice files");
    free(s);
}

int main(void)
{
    /* The library loads libtiff on its first TIFF read, not before. */
    CHECK(!isosurf__tiff_loaded());
    test_round_trips();
    CHECK(isosurf__tiff_loaded());
    test_extract_equal();
    test_bad();
    test_folder();
    return test_finish("test_volume_tiff");
}
#endif

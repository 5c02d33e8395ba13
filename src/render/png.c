/*
 * png.c - isosurf_write_png: 8-bit RGB PNG through libpng, into an atomic
 * file (a temporary name renamed on success, file_io.h), so a failed write
 * leaves nothing behind. libpng reports errors by longjmp; nothing between
 * the setjmp and the end owns memory that the jump would leak.
 */
#include "../io/common/file_io.h"

#include <png.h>
#include <setjmp.h>
#include <string.h>

static void png_error_fn(png_structp png, png_const_charp message)
{
    char *buf = png_get_error_ptr(png);
    snprintf(buf, 256, "%s", message);
    png_longjmp(png, 1);
}

static void png_warning_fn(png_structp png, png_const_charp message)
{
    (void)png;
    (void)message; /* warnings do not fail the write */
}

isosurf_status isosurf_write_png(const char *path, const isosurf_image *image,
                                 isosurf_error *err)
{
    ISOSURF_REQUIRE(path != NULL, err);
    ISOSURF_REQUIRE(image != NULL && image->rgb != NULL && image->width > 0 && image->height > 0,
                    err);
    isosurf_atomic_file f;
    isosurf_status st = isosurf__atomic_open(&f, path, 0, err);
    if (st)
        return st;
    char message[256] = "";
    png_structp png =
        png_create_write_struct(PNG_LIBPNG_VER_STRING, message, png_error_fn, png_warning_fn);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!png || !info) {
        png_destroy_write_struct(&png, &info);
        isosurf__atomic_abort(&f);
        return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: cannot start libpng", path);
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        isosurf__atomic_abort(&f);
        return isosurf__fail(err, ISOSURF_ERR_IO, "%s: PNG write failed: %s", path, message);
    }
    png_init_io(png, f.fp);
    png_set_IHDR(png, info, (png_uint_32)image->width, (png_uint_32)image->height, 8,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < image->height; y++)
        png_write_row(png, image->rgb + 3 * (size_t)y * (size_t)image->width);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return isosurf__atomic_commit(&f, err);
}

/*
 * volume_file.c - helpers the volume format files share: layout defaults,
 * sample byte counts, byte order, path suffixes and a bounded reader over
 * one regular file (volume_formats.h).
 */
#include "volume_formats.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- small shared helpers ----------------------------------------------- */

void isosurf__vol_layout_init(isosurf_vol_layout *layout, const char *path)
{
    memset(layout, 0, sizeof *layout);
    layout->header_path = path;
    snprintf(layout->data_path, sizeof layout->data_path, "%s", path);
    for (int a = 0; a < 3; a++) {
        layout->dims[a] = 1;
        layout->spacing[a] = 1.0;
    }
    layout->value_scale = 1.0;
}

isosurf_status isosurf__vol_byte_count(const char *path, const char *what, const size_t dims[3],
                                      isosurf_dtype dtype, size_t *bytes, isosurf_error *err)
{
    size_t n = isosurf_dtype_size(dtype);
    ISOSURF_RETURN_IF(n == 0, err, ISOSURF_ERR_INVALID_ARGUMENT, "%s: unknown sample type %d", path,
                      (int)dtype);
    for (int a = 0; a < 3; a++)
        ISOSURF_RETURN_IF(!isosurf_mul_size(n, dims[a], &n), err, ISOSURF_ERR_TOO_LARGE,
                          "%s: %s %zu x %zu x %zu: the byte count overflows", path, what, dims[0],
                          dims[1], dims[2]);
    ISOSURF_RETURN_IF(n > (size_t)PTRDIFF_MAX, err, ISOSURF_ERR_TOO_LARGE,
                      "%s: %s %zu x %zu x %zu: %zu bytes is too large", path, what, dims[0],
                      dims[1], dims[2], n);
    *bytes = n;
    return ISOSURF_OK;
}

int isosurf__vol_host_big_endian(void)
{
    const uint16_t one = 1;
    unsigned char first;
    memcpy(&first, &one, 1);
    return first == 0;
}

void isosurf__vol_swap(void *data, size_t count, size_t size)
{
    unsigned char *p = data;
    for (size_t i = 0; i < count; i++, p += size) {
        for (size_t a = 0, b = size - 1; a < b; a++, b--) {
            unsigned char t = p[a];
            p[a] = p[b];
            p[b] = t;
        }
    }
}

/* ---- bounded file access -------------------------------------------------- */

isosurf_status isosurf__vol_file_open(isosurf_vol_file *f, const char *path, isosurf_error *err)
{
    memset(f, 0, sizeof *f);
    f->path = path;
    /* O_NONBLOCK so that a FIFO never blocks the open; regular files only. */
    int fd = open(path, O_RDONLY | O_NONBLOCK);
    ISOSURF_RETURN_IF(fd < 0, err, ISOSURF_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(fd);
        return isosurf__fail(err, ISOSURF_ERR_IO, "%s: not a regular file", path);
    }
    int flags = fcntl(fd, F_GETFL);
    if (flags >= 0)
        fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
    f->fp = fdopen(fd, "rb");
    if (!f->fp) {
        int e = errno;
        close(fd);
        return isosurf__fail(err, ISOSURF_ERR_IO, "%s: cannot open: %s", path, strerror(e));
    }
    f->size = (uint64_t)st.st_size;
    return ISOSURF_OK;
}

isosurf_status isosurf__vol_file_read_at(isosurf_vol_file *f, uint64_t offset, void *buf, size_t n,
                                        size_t *got, isosurf_error *err)
{
    *got = 0;
    if (n == 0 || offset >= f->size)
        return ISOSURF_OK;
    ISOSURF_RETURN_IF(offset > (uint64_t)INT64_MAX || fseeko(f->fp, (off_t)offset, SEEK_SET) != 0,
                      err, ISOSURF_ERR_IO, "%s: cannot seek to byte %llu: %s", f->path,
                      (unsigned long long)offset, strerror(errno));
    *got = fread(buf, 1, n, f->fp);
    ISOSURF_RETURN_IF(ferror(f->fp), err, ISOSURF_ERR_IO, "%s: read failed at byte %llu: %s",
                      f->path, (unsigned long long)offset, strerror(errno));
    return ISOSURF_OK;
}

void isosurf__vol_file_close(isosurf_vol_file *f)
{
    if (f->fp)
        fclose(f->fp);
    memset(f, 0, sizeof *f);
}

int isosurf__vol_ends_with(const char *path, const char *suffix)
{
    size_t n = strlen(path), m = strlen(suffix);
    return n >= m && strcasecmp(path + n - m, suffix) == 0;
}

isosurf_status isosurf__vol_time_check(const char *path, const char *label, int four_d,
                                      size_t steps, const isosurf_read_options *o,
                                      isosurf_error *err)
{
    int asked = (o->flags & ISOSURF_READ_TIME) != 0;
    if (!four_d) {
        ISOSURF_RETURN_IF(asked, err, ISOSURF_ERR_INVALID_ARGUMENT,
                          "%s: %s has no time axis (3-D); a time step needs 4 dimensions (t, z, "
                          "y, x)",
                          path, label);
        return ISOSURF_OK;
    }
    ISOSURF_RETURN_IF(steps == 0, err, ISOSURF_ERR_FORMAT, "%s: %s has 0 time steps", path,
                      label);
    ISOSURF_RETURN_IF(!asked && steps > 1, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "%s: %s has %zu time steps (dims t, z, y, x); choose one with --time T "
                      "(0..%zu) or --time all",
                      path, label, steps, steps - 1);
    ISOSURF_RETURN_IF(asked && o->time >= steps, err, ISOSURF_ERR_INVALID_ARGUMENT,
                      "%s: %s: time step %zu is past its %zu steps (0..%zu)", path, label,
                      o->time, steps, steps - 1);
    return ISOSURF_OK;
}

/* volume_formats.h: FILE:MEMBER */
int isosurf__vol_split_member(const char *path, char *file, size_t file_size,
                             const char **member)
{
    struct stat st;
    *member = NULL;
    snprintf(file, file_size, "%s", path);
    if (stat(path, &st) == 0)
        return 0;
    for (size_t n = strlen(path); n-- > 1;) {
        if (path[n] != ':' || n >= file_size)
            continue;
        memcpy(file, path, n);
        file[n] = '\0';
        if (stat(file, &st) == 0 &&
            (S_ISREG(st.st_mode) || (S_ISDIR(st.st_mode) && isosurf__vol_ends_with(file, ".zarr")))) {
            *member = path + n + 1;
            return 1;
        }
    }
    snprintf(file, file_size, "%s", path);
    return 0;
}

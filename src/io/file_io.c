/* file_io.c - whole-file reads and atomic (temporary file + rename) output. */
#define _GNU_SOURCE /* sync_file_range */
#include "file_io.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char *copy_string(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

/* A device or FIFO target: opened for writing as it is, never created,
 * truncated or renamed over. */
static isosurf_status open_direct(isosurf_atomic_file *f, const char *path, isosurf_error *err)
{
    f->final_path = copy_string(path);
    ISOSURF_RETURN_IF(!f->final_path, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", path);
    int fd = open(path, O_WRONLY | O_NOCTTY);
    if (fd >= 0)
        f->fp = fdopen(fd, "wb");
    if (!f->fp) {
        int e = errno;
        if (fd >= 0)
            close(fd);
        free(f->final_path);
        memset(f, 0, sizeof *f);
        return isosurf_fail(err, ISOSURF_ERR_IO, "%s: cannot open: %s", path, strerror(e));
    }
    f->direct = 1;
    return ISOSURF_OK;
}

isosurf_status isosurf_atomic_open(isosurf_atomic_file *f, const char *path, isosurf_error *err)
{
    memset(f, 0, sizeof *f);
    ISOSURF_REQUIRE(path != NULL, err);
    const char *slash = strrchr(path, '/');
    size_t dir_len = slash ? (size_t)(slash - path) + 1 : 0;
    const char *name = path + dir_len;
    ISOSURF_RETURN_IF(*name == '\0', err, ISOSURF_ERR_IO, "%s: not a file name", path);
    struct stat target;
    if (stat(path, &target) == 0 && !S_ISREG(target.st_mode) && !S_ISDIR(target.st_mode))
        return open_direct(f, path, err);
    size_t tmp_len = dir_len + 1 + strlen(name) + sizeof ".tmpXXXXXX";
    f->tmp_path = malloc(tmp_len);
    f->final_path = copy_string(path);
    if (!f->tmp_path || !f->final_path) {
        free(f->tmp_path);
        free(f->final_path);
        memset(f, 0, sizeof *f);
        return isosurf_fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", path);
    }
    snprintf(f->tmp_path, tmp_len, "%.*s.%s.tmpXXXXXX", (int)dir_len, path, name);
    int fd = mkstemp(f->tmp_path);
    if (fd < 0) {
        int e = errno;
        free(f->tmp_path);
        free(f->final_path);
        memset(f, 0, sizeof *f);
        return isosurf_fail(err, ISOSURF_ERR_IO, "%s: cannot create: %s", path, strerror(e));
    }
    /* mkstemp makes 0600; give the output the usual umask-derived mode. */
    mode_t mask = umask(0);
    umask(mask);
    fchmod(fd, 0666 & ~mask);
    f->fp = fdopen(fd, "wb");
    if (!f->fp) {
        int e = errno;
        close(fd);
        isosurf_atomic_abort(f);
        return isosurf_fail(err, ISOSURF_ERR_IO, "%s: cannot open: %s", path, strerror(e));
    }
    return ISOSURF_OK;
}

/*
 * The commit's fsync waits until the disk has every byte. Asking the kernel
 * to start writing back each WRITEBACK_STEP as soon as it is written lets
 * the disk work while the rest is formatted, so the fsync waits only for the
 * tail (a hint: errors surface at the fsync).
 */
#define WRITEBACK_STEP ((uint64_t)8 << 20)

static void start_writeback(isosurf_atomic_file *f)
{
#ifdef SYNC_FILE_RANGE_WRITE
    if (f->direct || f->written - f->writeback < WRITEBACK_STEP)
        return;
    sync_file_range(fileno(f->fp), (off_t)f->writeback, (off_t)(f->written - f->writeback),
                    SYNC_FILE_RANGE_WRITE);
    f->writeback = f->written;
#else
    (void)f;
#endif
}

isosurf_status isosurf_atomic_write(isosurf_atomic_file *f, const void *data, size_t size,
                                    isosurf_error *err)
{
    if (f->failed)
        return isosurf_fail(err, ISOSURF_ERR_IO, "%s: write failed", f->final_path);
    if (size && fwrite(data, 1, size, f->fp) != size) {
        f->failed = 1;
        return isosurf_fail(err, ISOSURF_ERR_IO, "%s: write failed: %s", f->final_path,
                            strerror(errno));
    }
    f->written += size;
    start_writeback(f);
    return ISOSURF_OK;
}

isosurf_status isosurf_atomic_printf(isosurf_atomic_file *f, isosurf_error *err, const char *fmt,
                                     ...)
{
    if (f->failed)
        return isosurf_fail(err, ISOSURF_ERR_IO, "%s: write failed", f->final_path);
    va_list ap;
    va_start(ap, fmt);
    int n = vfprintf(f->fp, fmt, ap);
    va_end(ap);
    if (n < 0) {
        f->failed = 1;
        return isosurf_fail(err, ISOSURF_ERR_IO, "%s: write failed: %s", f->final_path,
                            strerror(errno));
    }
    return ISOSURF_OK;
}

isosurf_status isosurf_atomic_commit(isosurf_atomic_file *f, isosurf_error *err)
{
    int ok = !f->failed && fflush(f->fp) == 0 && !ferror(f->fp);
    int e = errno;
    if (ok && !f->direct && fsync(fileno(f->fp)) != 0 && errno != EINVAL && errno != EROFS) {
        ok = 0;
        e = errno;
    }
    if (fclose(f->fp) != 0 && ok) {
        ok = 0;
        e = errno;
    }
    f->fp = NULL;
    if (ok && !f->direct && rename(f->tmp_path, f->final_path) != 0) {
        ok = 0;
        e = errno;
    }
    isosurf_status st = ISOSURF_OK;
    if (!ok) {
        if (f->tmp_path)
            unlink(f->tmp_path);
        st = isosurf_fail(err, ISOSURF_ERR_IO, "%s: write failed: %s", f->final_path,
                          f->failed ? "earlier write error" : strerror(e));
    }
    free(f->tmp_path);
    free(f->final_path);
    memset(f, 0, sizeof *f);
    return st;
}

void isosurf_atomic_abort(isosurf_atomic_file *f)
{
    if (f->fp)
        fclose(f->fp);
    if (f->tmp_path)
        unlink(f->tmp_path);
    free(f->tmp_path);
    free(f->final_path);
    memset(f, 0, sizeof *f);
}

isosurf_status isosurf_read_file(const char *path, size_t max_size,
                                 const isosurf_allocator *allocator, void **data, size_t *size,
                                 isosurf_error *err)
{
    *data = NULL;
    *size = 0;
    FILE *fp = fopen(path, "rb");
    ISOSURF_RETURN_IF(!fp, err, ISOSURF_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(fp), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(fp);
        return isosurf_fail(err, ISOSURF_ERR_IO, "%s: not a regular file", path);
    }
    if ((uint64_t)st.st_size > max_size) {
        fclose(fp);
        return isosurf_fail(err, ISOSURF_ERR_TOO_LARGE, "%s: file size %lld exceeds the limit %zu",
                            path, (long long)st.st_size, max_size);
    }
    size_t n = (size_t)st.st_size;
    void *buf = isosurf_alloc(allocator, n);
    if (!buf) {
        fclose(fp);
        return isosurf_fail(err, ISOSURF_ERR_NO_MEMORY, "%s: cannot allocate %zu bytes", path, n);
    }
    size_t got = fread(buf, 1, n, fp);
    int bad = ferror(fp);
    fclose(fp);
    if (got != n || bad) {
        isosurf_free(allocator, buf);
        return isosurf_fail(err, ISOSURF_ERR_IO, "%s: read failed after %zu of %zu bytes", path,
                            got, n);
    }
    *data = buf;
    *size = n;
    return ISOSURF_OK;
}

/* file_io.c - whole-file reads and atomic (temporary file + rename) output. */
#define _GNU_SOURCE /* sync_file_range, O_TMPFILE, linkat */
#include "file_io.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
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
        return isosurf__fail(err, ISOSURF_ERR_IO, "%s: cannot open: %s", path, strerror(e));
    }
    f->direct = 1;
    return ISOSURF_OK;
}

/*
 * An unnamed file (O_TMPFILE, mode 0666 less the umask) in the folder of
 * `path` (its first dir_len bytes), or -1 where there is none to be had:
 * no O_TMPFILE in this file system or kernel, or no /proc/self/fd to link
 * it by at the commit (AT_EMPTY_PATH needs a privilege). The caller then
 * makes a named one, which also gives the error message if the folder
 * cannot be written.
 */
static int open_unnamed(const char *path, size_t dir_len)
{
#if defined(O_TMPFILE) && defined(AT_SYMLINK_FOLLOW)
    if (access("/proc/self/fd", X_OK) != 0)
        return -1;
    char dir[4096];
    if (dir_len >= sizeof dir)
        return -1;
    if (dir_len) {
        memcpy(dir, path, dir_len);
        dir[dir_len] = '\0';
    } else {
        strcpy(dir, ".");
    }
    return open(dir, O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
#else
    (void)path;
    (void)dir_len;
    return -1;
#endif
}

/* Gives the unnamed temporary its name (f->tmp_path with the XXXXXX made
 * unique) so that the commit can rename it over the target. */
static int link_unnamed(isosurf_atomic_file *f)
{
#if defined(O_TMPFILE) && defined(AT_SYMLINK_FOLLOW)
    char proc[64];
    snprintf(proc, sizeof proc, "/proc/self/fd/%d", fileno(f->fp));
    size_t len = strlen(f->tmp_path);
    static const char digits[] = "abcdefghijklmnopqrstuvwxyz0123456789";
    uint64_t seed = (uint64_t)time(NULL) ^ ((uint64_t)getpid() << 20) ^ (uintptr_t)f;
    for (int attempt = 0; attempt < 100; attempt++) {
        for (size_t i = len - 6; i < len; i++) {
            seed = seed * 6364136223846793005ull + 1442695040888963407ull;
            f->tmp_path[i] = digits[(seed >> 33) % 36];
        }
        if (linkat(AT_FDCWD, proc, AT_FDCWD, f->tmp_path, AT_SYMLINK_FOLLOW) == 0)
            return 0;
        if (errno != EEXIST)
            return -1;
    }
    errno = EEXIST;
#else
    (void)f;
    errno = ENOTSUP;
#endif
    return -1;
}

isosurf_status isosurf__atomic_open(isosurf_atomic_file *f, const char *path, unsigned flags,
                                   isosurf_error *err)
{
    memset(f, 0, sizeof *f);
    f->no_sync = (flags & ISOSURF_WRITE_NO_SYNC) != 0;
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
        return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", path);
    }
    snprintf(f->tmp_path, tmp_len, "%.*s.%s.tmpXXXXXX", (int)dir_len, path, name);
    int fd = open_unnamed(path, dir_len);
    f->unnamed = fd >= 0;
    if (fd < 0)
        fd = mkstemp(f->tmp_path);
    if (fd < 0) {
        int e = errno;
        free(f->tmp_path);
        free(f->final_path);
        memset(f, 0, sizeof *f);
        return isosurf__fail(err, ISOSURF_ERR_IO, "%s: cannot create: %s", path, strerror(e));
    }
    if (!f->unnamed) {
        /* mkstemp makes 0600; give the output the usual umask-derived mode. */
        mode_t mask = umask(0);
        umask(mask);
        fchmod(fd, 0666 & ~mask);
    }
    f->fp = fdopen(fd, "wb");
    if (!f->fp) {
        int e = errno;
        close(fd);
        isosurf__atomic_abort(f);
        return isosurf__fail(err, ISOSURF_ERR_IO, "%s: cannot open: %s", path, strerror(e));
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
    if (f->direct || f->no_sync || f->written - f->writeback < WRITEBACK_STEP)
        return;
    sync_file_range(fileno(f->fp), (off_t)f->writeback, (off_t)(f->written - f->writeback),
                    SYNC_FILE_RANGE_WRITE);
    f->writeback = f->written;
#else
    (void)f;
#endif
}

isosurf_status isosurf__atomic_write(isosurf_atomic_file *f, const void *data, size_t size,
                                    isosurf_error *err)
{
    if (f->failed)
        return isosurf__fail(err, ISOSURF_ERR_IO, "%s: write failed", f->final_path);
    if (size && fwrite(data, 1, size, f->fp) != size) {
        f->failed = 1;
        return isosurf__fail(err, ISOSURF_ERR_IO, "%s: write failed: %s", f->final_path,
                            strerror(errno));
    }
    f->written += size;
    start_writeback(f);
    return ISOSURF_OK;
}

isosurf_status isosurf__atomic_printf(isosurf_atomic_file *f, isosurf_error *err, const char *fmt,
                                     ...)
{
    if (f->failed)
        return isosurf__fail(err, ISOSURF_ERR_IO, "%s: write failed", f->final_path);
    va_list ap;
    va_start(ap, fmt);
    int n = vfprintf(f->fp, fmt, ap);
    va_end(ap);
    if (n < 0) {
        f->failed = 1;
        return isosurf__fail(err, ISOSURF_ERR_IO, "%s: write failed: %s", f->final_path,
                            strerror(errno));
    }
    return ISOSURF_OK;
}

isosurf_status isosurf__atomic_commit(isosurf_atomic_file *f, isosurf_error *err)
{
    int ok = !f->failed && fflush(f->fp) == 0 && !ferror(f->fp);
    int e = errno;
    if (ok && !f->direct && !f->no_sync && fsync(fileno(f->fp)) != 0 && errno != EINVAL &&
        errno != EROFS) {
        ok = 0;
        e = errno;
    }
    if (ok && f->unnamed) {
        if (link_unnamed(f) != 0) {
            ok = 0;
            e = errno;
        } else {
            f->unnamed = 0; /* named now: removed below if the rename fails */
        }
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
        if (f->tmp_path && !f->unnamed)
            unlink(f->tmp_path);
        st = isosurf__fail(err, ISOSURF_ERR_IO, "%s: write failed: %s", f->final_path,
                          f->failed ? "earlier write error" : strerror(e));
    }
    free(f->tmp_path);
    free(f->final_path);
    memset(f, 0, sizeof *f);
    return st;
}

void isosurf__atomic_abort(isosurf_atomic_file *f)
{
    if (f->fp)
        fclose(f->fp);
    if (f->tmp_path && !f->unnamed)
        unlink(f->tmp_path);
    free(f->tmp_path);
    free(f->final_path);
    memset(f, 0, sizeof *f);
}

isosurf_status isosurf__read_file(const char *path, size_t max_size,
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
        return isosurf__fail(err, ISOSURF_ERR_IO, "%s: not a regular file", path);
    }
    if ((uint64_t)st.st_size > max_size) {
        fclose(fp);
        return isosurf__fail(err, ISOSURF_ERR_TOO_LARGE, "%s: file size %lld exceeds the limit %zu",
                            path, (long long)st.st_size, max_size);
    }
    size_t n = (size_t)st.st_size;
    void *buf = isosurf__alloc(allocator, n);
    if (!buf) {
        fclose(fp);
        return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: cannot allocate %zu bytes", path, n);
    }
    size_t got = fread(buf, 1, n, fp);
    int bad = ferror(fp);
    fclose(fp);
    if (got != n || bad) {
        isosurf__free(allocator, buf);
        return isosurf__fail(err, ISOSURF_ERR_IO, "%s: read failed after %zu of %zu bytes", path,
                            got, n);
    }
    *data = buf;
    *size = n;
    return ISOSURF_OK;
}

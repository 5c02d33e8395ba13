/*
 * test_util.h - the few helpers every test program uses: CHECK macros that
 * report file:line and keep going, a temporary folder, writing, reading and
 * sizing files in it, and the exit status.
 */
#ifndef ISOSURF_TEST_UTIL_H
#define ISOSURF_TEST_UTIL_H

#include "isosurf.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int test_failures = 0;
static int test_checks = 0;

#define CHECK(cond)                                                                                \
    do {                                                                                           \
        test_checks++;                                                                             \
        if (!(cond)) {                                                                             \
            test_failures++;                                                                       \
            fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);               \
        }                                                                                          \
    } while (0)

#define CHECK_MSG(cond, ...)                                                                       \
    do {                                                                                           \
        test_checks++;                                                                             \
        if (!(cond)) {                                                                             \
            test_failures++;                                                                       \
            fprintf(stderr, "%s:%d: CHECK failed: %s: ", __FILE__, __LINE__, #cond);               \
            fprintf(stderr, __VA_ARGS__);                                                          \
            fputc('\n', stderr);                                                                   \
        }                                                                                          \
    } while (0)

static inline const char *test_error_message(const isosurf_error *err)
{
    return err ? err->message : "";
}

/* Checks a status is ISOSURF_OK and prints the error message otherwise. */
#define CHECK_OK(expr, errp)                                                                       \
    do {                                                                                           \
        isosurf_status st_ = (expr);                                                               \
        test_checks++;                                                                             \
        if (st_ != ISOSURF_OK) {                                                                   \
            test_failures++;                                                                       \
            fprintf(stderr, "%s:%d: %s returned %s: %s\n", __FILE__, __LINE__, #expr,              \
                    isosurf_status_name(st_), test_error_message(errp));                          \
        }                                                                                          \
    } while (0)

#define CHECK_NEAR(a, b, tol)                                                                      \
    do {                                                                                           \
        double a_ = (a), b_ = (b), t_ = (tol);                                                     \
        test_checks++;                                                                             \
        if (!(fabs(a_ - b_) <= t_)) {                                                              \
            test_failures++;                                                                       \
            fprintf(stderr, "%s:%d: CHECK_NEAR failed: %s = %.9g, %s = %.9g, tol %.3g\n",          \
                    __FILE__, __LINE__, #a, a_, #b, b_, t_);                                       \
        }                                                                                          \
    } while (0)

/* A per-test scratch folder (created); from ISOSURF_TEST_TMP or /tmp. */
static inline const char *test_tmp_dir(void)
{
    static char dir[1024];
    if (!dir[0]) {
        const char *env = getenv("ISOSURF_TEST_TMP");
        snprintf(dir, sizeof dir, "%s", env && *env ? env : "/tmp/isosurf_test");
        mkdir(dir, 0755);
    }
    return dir;
}

/* Builds "<tmp>/<name>" into a static rotating buffer. */
static inline const char *test_path(const char *name)
{
    static char bufs[8][1200];
    static int next = 0;
    char *b = bufs[next++ & 7];
    snprintf(b, sizeof bufs[0], "%s/%s", test_tmp_dir(), name);
    return b;
}

/* Writes data[0..n) to `path`, replacing it; failing to is a failed check. */
static inline void test_write_file(const char *path, const void *data, size_t n)
{
    FILE *fp = fopen(path, "wb");
    CHECK_MSG(fp != NULL, "cannot write %s", path);
    if (fp) {
        CHECK_MSG(n == 0 || fwrite(data, 1, n, fp) == n, "short write to %s", path);
        fclose(fp);
    }
}

/* A file's bytes, malloc'ed with a NUL after them (text reads as a string),
 * and their count in *n; NULL and *n = 0 when the file cannot be read whole.
 * No CHECK inside, so threads may call it. */
static inline unsigned char *test_read_file(const char *path, size_t *n)
{
    *n = 0;
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    unsigned char *buf = NULL;
    long size = fseek(fp, 0, SEEK_END) == 0 ? ftell(fp) : -1;
    if (size >= 0 && fseek(fp, 0, SEEK_SET) == 0)
        buf = malloc((size_t)size + 1);
    if (buf && fread(buf, 1, (size_t)size, fp) != (size_t)size) {
        free(buf);
        buf = NULL;
    }
    fclose(fp);
    if (buf) {
        buf[size] = '\0';
        *n = (size_t)size;
    }
    return buf;
}

/* A file's size in bytes, (size_t)-1 when it does not exist. */
static inline size_t test_file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (size_t)st.st_size : (size_t)-1;
}

static inline int test_file_exists(const char *path)
{
    return test_file_size(path) != (size_t)-1;
}

/* 1 when both files exist and hold the same bytes. */
static inline int test_same_file(const char *a, const char *b)
{
    size_t na = test_file_size(a), nb = test_file_size(b);
    if (na == (size_t)-1 || na != nb)
        return 0;
    FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
    int same = fa && fb;
    char x[65536], y[65536];
    for (size_t n; same && (n = fread(x, 1, sizeof x, fa)) > 0;)
        same = fread(y, 1, n, fb) == n && memcmp(x, y, n) == 0;
    if (fa)
        fclose(fa);
    if (fb)
        fclose(fb);
    return same;
}

/* Prints the summary and returns the process exit status. */
static inline int test_finish(const char *name)
{
    printf("%s: %d checks, %d failed\n", name, test_checks, test_failures);
    return test_failures ? 1 : 0;
}

#endif /* ISOSURF_TEST_UTIL_H */

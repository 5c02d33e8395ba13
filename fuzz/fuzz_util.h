/*
 * fuzz_util.h - shared by the libFuzzer targets in fuzz/. The volume readers
 * parse files (they read bounded ranges, seek, and open detached data files
 * beside the header), so the volume targets write each input to a file in a
 * per-process scratch folder and read it back through the public reader.
 * Every reader must either succeed or fail with a status and a message;
 * the sanitizers catch the rest.
 */
#ifndef ISOSURF_FUZZ_UTIL_H
#define ISOSURF_FUZZ_UTIL_H

#include "isosurf.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <unistd.h>
#include <zlib.h>

/* Aborts with a message (libFuzzer reports it as a crash with the input). */
#define FUZZ_ASSERT(cond, ...)                                                                     \
    do {                                                                                           \
        if (!(cond)) {                                                                             \
            fprintf(stderr, "fuzz assertion failed: %s: ", #cond);                                 \
            fprintf(stderr, __VA_ARGS__);                                                          \
            fprintf(stderr, "\n");                                                                 \
            abort();                                                                               \
        }                                                                                          \
    } while (0)

static char fuzz_dir_path[256];

/* Removes the scratch folder and the few files in it, at exit. */
static inline void fuzz_dir_remove(void)
{
    DIR *d = opendir(fuzz_dir_path);
    struct dirent *e;
    char path[512];
    while (d && (e = readdir(d)))
        if (e->d_name[0] != '.') {
            snprintf(path, sizeof path, "%s/%s", fuzz_dir_path, e->d_name);
            unlink(path);
        }
    if (d)
        closedir(d);
    rmdir(fuzz_dir_path);
}

/* The scratch folder under $TMPDIR, made once per process. */
static inline const char *fuzz_dir(void)
{
    if (!fuzz_dir_path[0]) {
        const char *t = getenv("TMPDIR");
        snprintf(fuzz_dir_path, sizeof fuzz_dir_path, "%s/isosurf-fuzz-XXXXXX",
                 t && *t ? t : "/tmp");
        if (!mkdtemp(fuzz_dir_path))
            abort();
        atexit(fuzz_dir_remove);
    }
    return fuzz_dir_path;
}

/* "<scratch>/<name>" in buf. */
static inline const char *fuzz_path(char buf[512], const char *name)
{
    snprintf(buf, 512, "%s/%s", fuzz_dir(), name);
    return buf;
}

static inline void fuzz_write_file(const char *path, const void *data, size_t size)
{
    FILE *fp = fopen(path, "wb");
    if (!fp || (size && fwrite(data, 1, size, fp) != size) || fclose(fp) != 0)
        abort();
}

/* Writes data as one gzip member (so the fuzzer mutates the inflated bytes). */
static inline void fuzz_write_gzip(const char *path, const void *data, size_t size)
{
    gzFile gz = gzopen(path, "wb1");
    if (!gz || (size && gzwrite(gz, data, (unsigned)size) != (int)size) || gzclose(gz) != Z_OK)
        abort();
}

/* Writes head[0..head_n) and then a zlib stream (RFC 1950) of payload, so
 * the fuzzer mutates the inflated bytes of zlib-compressed formats. */
static inline void fuzz_write_with_zlib(const char *path, const void *head, size_t head_n,
                                        const void *payload, size_t payload_n)
{
    uLongf cap = compressBound((uLong)payload_n);
    unsigned char *z = malloc(cap ? cap : 1);
    if (!z || compress2(z, &cap, payload, (uLong)payload_n, 1) != Z_OK)
        abort();
    FILE *fp = fopen(path, "wb");
    if (!fp || (head_n && fwrite(head, 1, head_n, fp) != head_n) ||
        (cap && fwrite(z, 1, cap, fp) != cap) || fclose(fp) != 0)
        abort();
    free(z);
}

/* Writes head[0..head_n) and then one gzip member of payload into one file
 * (formats whose header is followed by gzipped samples). */
static inline void fuzz_write_with_gzip(const char *path, const void *head, size_t head_n,
                                        const void *payload, size_t payload_n)
{
    char gz_path[512];
    fuzz_write_gzip(fuzz_path(gz_path, "payload.gz"), payload, payload_n);
    FILE *in = fopen(gz_path, "rb");
    FILE *out = fopen(path, "wb");
    if (!in || !out)
        abort();
    if (head_n && fwrite(head, 1, head_n, out) != head_n)
        abort();
    unsigned char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, n, out) != n)
            abort();
    fclose(in);
    if (fclose(out) != 0)
        abort();
}

/* The detached data files a fuzzed header may name, written once per
 * process: `plain` holds a fixed ramp of 4096 bytes (i * step + (i >> 8)),
 * `packed` the same ramp gzipped (gzip = 1) or as a zlib stream. */
static inline void fuzz_write_detached_ramp(const char *plain, const char *packed, unsigned step,
                                            int gzip)
{
    static int done;
    if (done)
        return;
    unsigned char ramp[4096];
    for (size_t i = 0; i < sizeof ramp; i++)
        ramp[i] = (unsigned char)(i * step + (i >> 8));
    char path[512];
    fuzz_write_file(fuzz_path(path, plain), ramp, sizeof ramp);
    if (gzip)
        fuzz_write_gzip(fuzz_path(path, packed), ramp, sizeof ramp);
    else
        fuzz_write_with_zlib(fuzz_path(path, packed), NULL, 0, ramp, sizeof ramp);
    done = 1;
}

/* Splits a target's input into its mode (the first byte modulo `modes`) and
 * the rest. Returns 0 for an empty input (nothing to run). */
static inline int fuzz_split_mode(const uint8_t *data, size_t size, unsigned modes,
                                  unsigned *mode, const uint8_t **rest, size_t *n)
{
    if (size < 1)
        return 0;
    *mode = data[0] % modes;
    *rest = data + 1;
    *n = size - 1;
    return 1;
}

/* Offset just after the first line of data[0..n) that contains `word`
 * (n when none does). */
static inline size_t fuzz_after_line_with(const uint8_t *data, size_t n, const char *word)
{
    size_t m = strlen(word);
    for (size_t start = 0; start < n;) {
        const uint8_t *nl = memchr(data + start, '\n', n - start);
        size_t end = nl ? (size_t)(nl - data) + 1 : n;
        for (size_t i = start; i + m <= end; i++)
            if (memcmp(data + i, word, m) == 0)
                return end;
        start = end;
    }
    return n;
}

/* Every failed read must say something. INVALID_ARGUMENT is the caller's
 * fault, never a file's, unless the target passed bad options on purpose. */
static inline void fuzz_check_error(isosurf_status st, const isosurf_error *err, int allow_invalid)
{
    if (getenv("ISOSURF_FUZZ_VERBOSE")) /* to see why a seed fails */
        fprintf(stderr, "isosurf: %s\n", err->message);
    FUZZ_ASSERT(st == err->status, "status %d but the record says %d", (int)st, (int)err->status);
    FUZZ_ASSERT(err->message[0] != '\0', "status %d with an empty message", (int)st);
    FUZZ_ASSERT(allow_invalid || st != ISOSURF_ERR_INVALID_ARGUMENT,
                "a file gave INVALID_ARGUMENT: %s", err->message);
}

/* A volume a reader returned must be a valid view of exactly its samples;
 * every sample is touched so the sanitizers see any short buffer. */
static inline void fuzz_check_volume(const isosurf_volume_data *v)
{
    isosurf_error err;
    FUZZ_ASSERT(isosurf_volume_validate(&v->view, &err) == ISOSURF_OK, "%s", err.message);
    size_t n = isosurf_dtype_size(v->view.dtype);
    for (int a = 0; a < 3; a++)
        n *= v->view.dims[a];
    FUZZ_ASSERT(n == v->data_size, "%zu sample bytes but data_size %zu", n, v->data_size);
    const unsigned char *p = v->data;
    unsigned sum = 0;
    for (size_t i = 0; i < n; i++)
        sum += p[i];
    (void)sum;
    isosurf_volume_stats stats;
    FUZZ_ASSERT(isosurf_volume_stats_compute(&v->view, &stats, &err) == ISOSURF_OK, "%s",
                err.message);
}

/* Reads `path` as a volume and checks the outcome. */
static inline void fuzz_read_volume(const char *path, const isosurf_read_options *options,
                                    int allow_invalid)
{
    isosurf_volume_data v;
    isosurf_error err;
    isosurf_status st = isosurf_read_volume(path, options, &v, &err);
    if (st == ISOSURF_OK) {
        fuzz_check_volume(&v);
        isosurf_volume_data_free(&v);
    } else {
        fuzz_check_error(st, &err, allow_invalid);
        FUZZ_ASSERT(v.data == NULL, "failed read left data");
    }
}

/* The target of a one-file format: the first byte's low bit picks whether the
 * rest is written as `name` or with no extension (the reader must sniff the
 * format), then it is read back. */
static inline int fuzz_read_named_or_sniffed(const uint8_t *data, size_t size, const char *name)
{
    unsigned mode;
    const uint8_t *rest;
    size_t n;
    if (!fuzz_split_mode(data, size, 2, &mode, &rest, &n))
        return 0;
    char path[512];
    fuzz_write_file(fuzz_path(path, mode ? "input" : name), rest, n);
    fuzz_read_volume(path, NULL, 0);
    return 0;
}

#endif /* ISOSURF_FUZZ_UTIL_H */

/*
 * gzip.h - gzip streams for the volume readers and writers (RFC 1952 members
 * holding RFC 1951 deflate data, through zlib).
 *
 * The reader inflates from a file into caller buffers and never produces a
 * byte more than asked for, so a reader that knows how many bytes a header
 * declared can hold the stream to exactly that size: it reads the declared
 * bytes, then asks isosurf__gzip_expect_end whether anything follows.
 * Concatenated members are read as one stream; bytes after the last member
 * that do not start a new member are ignored, as gzip(1) does.
 */
#ifndef ISOSURF_GZIP_H
#define ISOSURF_GZIP_H

#include "common.h"
#include "file_io.h"

#include <stdio.h>
#include <zlib.h>

/* Deflate cannot expand data by more than about 1032:1; a header that claims
 * more than this from `compressed` bytes is lying (checked before any large
 * allocation). */
uint64_t isosurf__gzip_max_inflated(uint64_t compressed);

/* 1 if p[0..n) starts with the gzip magic 1f 8b. */
int isosurf__gzip_magic(const unsigned char *p, size_t n);

/* zlib's zalloc/zfree over an isosurf_allocator (the `opaque` pointer, resolved),
 * for every z_stream of src/io (gzip.c, zlib_blocks.c). */
voidpf isosurf__zlib_alloc(voidpf opaque, uInt items, uInt size);
void isosurf__zlib_free(voidpf opaque, voidpf ptr);

typedef struct isosurf_gzip_reader {
    z_stream zs;
    FILE *fp;
    const char *path;  /* for messages */
    unsigned char *in; /* input buffer of in_cap bytes */
    size_t in_cap;
    isosurf_allocator allocator;
    uint64_t produced; /* bytes inflated so far */
    int zinit;         /* inflateInit2 succeeded */
    int input_done;    /* the file is exhausted */
    int stream_end;    /* the last member ended */
} isosurf_gzip_reader;

/* Starts inflating the file from `offset` to its end. */
isosurf_status isosurf__gzip_reader_open(isosurf_gzip_reader *r, FILE *fp, uint64_t offset,
                                        const char *path, const isosurf_allocator *allocator,
                                        isosurf_error *err);
/* Inflates up to n bytes into out; *got < n only when the stream ended or
 * the input ran out. Corrupt data is FORMAT naming the file. */
isosurf_status isosurf__gzip_read(isosurf_gzip_reader *r, void *out, size_t n, size_t *got,
                                 isosurf_error *err);
/* Inflates exactly n bytes, or fails with FORMAT "gzip data ends after N of
 * M bytes", where M is `declared` (the total the header promised). */
isosurf_status isosurf__gzip_read_exact(isosurf_gzip_reader *r, void *out, size_t n,
                                       uint64_t declared, isosurf_error *err);
/* Skips n inflated bytes (same errors as isosurf__gzip_read_exact). */
isosurf_status isosurf__gzip_skip(isosurf_gzip_reader *r, uint64_t n, uint64_t declared,
                                 isosurf_error *err);
/* Succeeds only if the stream ends cleanly here: FORMAT "gzip data inflates
 * past the declared M bytes" if more data follows, or a truncation error if
 * the stream stops before its end-of-stream marker and checksum. */
isosurf_status isosurf__gzip_expect_end(isosurf_gzip_reader *r, uint64_t declared,
                                       isosurf_error *err);
/* Releases the reader (not the FILE); safe after a failed open. */
void isosurf__gzip_reader_close(isosurf_gzip_reader *r);

/* A gzip member written into an atomic output file. */
typedef struct isosurf_gzip_writer {
    z_stream zs;
    isosurf_atomic_file *f;
    unsigned char *out;
    size_t out_cap;
    isosurf_allocator allocator;
    int zinit;
} isosurf_gzip_writer;

isosurf_status isosurf__gzip_writer_open(isosurf_gzip_writer *w, isosurf_atomic_file *f,
                                        isosurf_error *err);
isosurf_status isosurf__gzip_writer_write(isosurf_gzip_writer *w, const void *data, size_t n,
                                         isosurf_error *err);
/* Ends the member and releases the writer, whether it fails or not. */
isosurf_status isosurf__gzip_writer_finish(isosurf_gzip_writer *w, isosurf_error *err);
/* Releases the writer without ending the member; safe after a failed open. */
void isosurf__gzip_writer_abort(isosurf_gzip_writer *w);

#endif /* ISOSURF_GZIP_H */

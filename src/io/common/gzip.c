/*
 * gzip.c - gzip (RFC 1952) reading with a hard output cap, and writing,
 * through zlib. zlib allocates through the caller's allocator.
 *
 * Reading: inflateInit2(15 + 32) accepts gzip (and zlib) headers and checks
 * the CRC at the end of each member. The caller passes exact output sizes, so
 * nothing is ever inflated beyond what a header declared; a member that ends
 * is followed into the next one when the next bytes are the gzip magic.
 */
#include "gzip.h"

#include <errno.h>
#include <string.h>

#define GZ_IN_CAP ((size_t)1 << 16)
#define GZ_OUT_CAP ((size_t)1 << 16)
#define GZ_CHUNK_MAX ((size_t)1 << 30) /* zlib counts in uInt */

uint64_t isosurf__gzip_max_inflated(uint64_t compressed)
{
    if (compressed > UINT64_MAX / 1100)
        return UINT64_MAX;
    return compressed * 1032 + 1024;
}

int isosurf__gzip_magic(const unsigned char *p, size_t n)
{
    return n >= 2 && p[0] == 0x1f && p[1] == 0x8b;
}

voidpf isosurf__zlib_alloc(voidpf opaque, uInt items, uInt size)
{
    size_t bytes;
    if (!isosurf_mul_size(items, size, &bytes))
        return Z_NULL;
    return isosurf__alloc((const isosurf_allocator *)opaque, bytes);
}

void isosurf__zlib_free(voidpf opaque, voidpf ptr)
{
    isosurf__free((const isosurf_allocator *)opaque, ptr);
}

/* ---- reading ------------------------------------------------------------ */

isosurf_status isosurf__gzip_reader_open(isosurf_gzip_reader *r, FILE *fp, uint64_t offset,
                                        const char *path, const isosurf_allocator *allocator,
                                        isosurf_error *err)
{
    memset(r, 0, sizeof *r);
    r->fp = fp;
    r->path = path;
    r->allocator = isosurf__allocator_resolve(allocator);
    ISOSURF_RETURN_IF(offset > (uint64_t)INT64_MAX || fseeko(fp, (off_t)offset, SEEK_SET) != 0, err,
                      ISOSURF_ERR_IO, "%s: cannot seek to byte %llu: %s", path,
                      (unsigned long long)offset, strerror(errno));
    r->in_cap = GZ_IN_CAP;
    r->in = isosurf__alloc(&r->allocator, r->in_cap);
    ISOSURF_RETURN_IF(!r->in, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory for gzip input", path);
    r->zs.zalloc = isosurf__zlib_alloc;
    r->zs.zfree = isosurf__zlib_free;
    r->zs.opaque = &r->allocator;
    r->zs.next_in = r->in;
    r->zs.avail_in = 0;
    int ret = inflateInit2(&r->zs, 15 + 32);
    ISOSURF_RETURN_IF(ret != Z_OK, err, ret == Z_MEM_ERROR ? ISOSURF_ERR_NO_MEMORY : ISOSURF_ERR_IO,
                      "%s: cannot start inflating: zlib error %d", path, ret);
    r->zinit = 1;
    return ISOSURF_OK;
}

/* Moves unread input to the front of the buffer and tops it up. */
static isosurf_status gz_fill(isosurf_gzip_reader *r, isosurf_error *err)
{
    size_t keep = r->zs.avail_in;
    if (keep && r->zs.next_in != r->in)
        memmove(r->in, r->zs.next_in, keep);
    size_t want = r->in_cap - keep;
    size_t got = r->input_done ? 0 : fread(r->in + keep, 1, want, r->fp);
    if (got < want) {
        ISOSURF_RETURN_IF(ferror(r->fp), err, ISOSURF_ERR_IO, "%s: read failed: %s", r->path,
                          strerror(errno));
        r->input_done = 1;
    }
    r->zs.next_in = r->in;
    r->zs.avail_in = (uInt)(keep + got);
    return ISOSURF_OK;
}

/* After the end of a member: continue into the next one if it follows. */
static isosurf_status gz_next_member(isosurf_gzip_reader *r, isosurf_error *err)
{
    if (r->zs.avail_in < 2 && !r->input_done) {
        isosurf_status st = gz_fill(r, err);
        if (st)
            return st;
    }
    if (!isosurf__gzip_magic(r->zs.next_in, r->zs.avail_in)) {
        r->stream_end = 1;
        return ISOSURF_OK;
    }
    int ret = inflateReset(&r->zs);
    ISOSURF_RETURN_IF(ret != Z_OK, err, ISOSURF_ERR_FORMAT, "%s: gzip member cannot restart",
                      r->path);
    return ISOSURF_OK;
}

static isosurf_status gz_error(isosurf_gzip_reader *r, int ret, isosurf_error *err)
{
    if (ret == Z_MEM_ERROR)
        return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory while inflating",
                            r->path);
    return isosurf__fail(err, ISOSURF_ERR_FORMAT, "%s: gzip data is corrupt after %llu bytes: %s",
                        r->path, (unsigned long long)r->produced,
                        r->zs.msg ? r->zs.msg : "invalid stream");
}

isosurf_status isosurf__gzip_read(isosurf_gzip_reader *r, void *out, size_t n, size_t *got,
                                 isosurf_error *err)
{
    unsigned char *dst = out;
    size_t done = 0;
    isosurf_status st;
    while (done < n && !r->stream_end) {
        if (r->zs.avail_in == 0) {
            if (r->input_done)
                break; /* the input ran out inside a member */
            if ((st = gz_fill(r, err)) != ISOSURF_OK)
                return st;
            continue;
        }
        size_t want = n - done < GZ_CHUNK_MAX ? n - done : GZ_CHUNK_MAX;
        r->zs.next_out = dst + done;
        r->zs.avail_out = (uInt)want;
        int ret = inflate(&r->zs, Z_NO_FLUSH);
        size_t made = want - r->zs.avail_out;
        done += made;
        r->produced += made;
        if (ret == Z_STREAM_END) {
            if ((st = gz_next_member(r, err)) != ISOSURF_OK)
                return st;
        } else if (ret == Z_BUF_ERROR && r->zs.avail_in == 0) {
            continue; /* needs more input */
        } else if (ret != Z_OK) {
            return gz_error(r, ret, err);
        }
    }
    *got = done;
    return ISOSURF_OK;
}

isosurf_status isosurf__gzip_read_exact(isosurf_gzip_reader *r, void *out, size_t n,
                                       uint64_t declared, isosurf_error *err)
{
    size_t got = 0;
    isosurf_status st = isosurf__gzip_read(r, out, n, &got, err);
    if (st)
        return st;
    ISOSURF_RETURN_IF(got < n, err, ISOSURF_ERR_FORMAT,
                      "%s: gzip data ends after %llu of %llu bytes", r->path,
                      (unsigned long long)r->produced, (unsigned long long)declared);
    return ISOSURF_OK;
}

isosurf_status isosurf__gzip_skip(isosurf_gzip_reader *r, uint64_t n, uint64_t declared,
                                 isosurf_error *err)
{
    unsigned char scratch[4096];
    while (n > 0) {
        size_t step = n < sizeof scratch ? (size_t)n : sizeof scratch;
        isosurf_status st = isosurf__gzip_read_exact(r, scratch, step, declared, err);
        if (st)
            return st;
        n -= step;
    }
    return ISOSURF_OK;
}

isosurf_status isosurf__gzip_expect_end(isosurf_gzip_reader *r, uint64_t declared,
                                       isosurf_error *err)
{
    unsigned char extra;
    size_t got = 0;
    isosurf_status st = isosurf__gzip_read(r, &extra, 1, &got, err);
    if (st)
        return st;
    ISOSURF_RETURN_IF(got != 0, err, ISOSURF_ERR_FORMAT,
                      "%s: gzip data inflates past the declared %llu bytes", r->path,
                      (unsigned long long)declared);
    ISOSURF_RETURN_IF(!r->stream_end, err, ISOSURF_ERR_FORMAT,
                      "%s: gzip data is truncated: the stream stops after %llu bytes without its "
                      "end marker and checksum",
                      r->path, (unsigned long long)r->produced);
    return ISOSURF_OK;
}

void isosurf__gzip_reader_close(isosurf_gzip_reader *r)
{
    if (r->zinit)
        inflateEnd(&r->zs);
    if (r->in)
        isosurf__free(&r->allocator, r->in);
    memset(r, 0, sizeof *r);
}

/* ---- writing ------------------------------------------------------------ */

isosurf_status isosurf__gzip_writer_open(isosurf_gzip_writer *w, isosurf_atomic_file *f,
                                        isosurf_error *err)
{
    memset(w, 0, sizeof *w);
    w->f = f;
    w->allocator = isosurf__allocator_resolve(NULL);
    w->out_cap = GZ_OUT_CAP;
    w->out = isosurf__alloc(&w->allocator, w->out_cap);
    ISOSURF_RETURN_IF(!w->out, err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory for gzip output",
                      f->final_path);
    w->zs.zalloc = isosurf__zlib_alloc;
    w->zs.zfree = isosurf__zlib_free;
    w->zs.opaque = &w->allocator;
    int ret = deflateInit2(&w->zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
    ISOSURF_RETURN_IF(ret != Z_OK, err, ret == Z_MEM_ERROR ? ISOSURF_ERR_NO_MEMORY : ISOSURF_ERR_IO,
                      "%s: cannot start deflating: zlib error %d", f->final_path, ret);
    w->zinit = 1;
    return ISOSURF_OK;
}

/* Runs deflate over the pending input with `flush`, writing all output. */
static isosurf_status gz_deflate(isosurf_gzip_writer *w, int flush, isosurf_error *err)
{
    int ret;
    do {
        w->zs.next_out = w->out;
        w->zs.avail_out = (uInt)w->out_cap;
        ret = deflate(&w->zs, flush);
        ISOSURF_RETURN_IF(ret == Z_STREAM_ERROR, err, ISOSURF_ERR_IO, "%s: deflate failed",
                          w->f->final_path);
        isosurf_status st = isosurf__atomic_write(w->f, w->out, w->out_cap - w->zs.avail_out, err);
        if (st)
            return st;
    } while (w->zs.avail_out == 0 || (flush == Z_FINISH && ret != Z_STREAM_END));
    return ISOSURF_OK;
}

isosurf_status isosurf__gzip_writer_write(isosurf_gzip_writer *w, const void *data, size_t n,
                                         isosurf_error *err)
{
    const unsigned char *p = data;
    while (n > 0) {
        size_t step = n < GZ_CHUNK_MAX ? n : GZ_CHUNK_MAX;
        w->zs.next_in = (Bytef *)p;
        w->zs.avail_in = (uInt)step;
        isosurf_status st = gz_deflate(w, Z_NO_FLUSH, err);
        if (st)
            return st;
        p += step;
        n -= step;
    }
    return ISOSURF_OK;
}

isosurf_status isosurf__gzip_writer_finish(isosurf_gzip_writer *w, isosurf_error *err)
{
    w->zs.next_in = Z_NULL;
    w->zs.avail_in = 0;
    isosurf_status st = gz_deflate(w, Z_FINISH, err);
    isosurf__gzip_writer_abort(w);
    return st;
}

void isosurf__gzip_writer_abort(isosurf_gzip_writer *w)
{
    if (w->zinit)
        deflateEnd(&w->zs);
    if (w->out)
        isosurf__free(&w->allocator, w->out);
    memset(w, 0, sizeof *w);
}

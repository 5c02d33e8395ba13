/*
 * mesh_stream.c - a binary PLY file written while its mesh is extracted
 * (isosurf_mesh_stream_open, isosurf.h).
 *
 * Once the count pass has fixed the mesh's size, every byte's place in the
 * file is known: the header, then vertex v at H + r*v (r = 12 or 24 bytes),
 * then triangle t at F + 13*t. The extraction reports each slab's vertices
 * and triangles as they become final (isosurf_extract_stream); a writer
 * thread keeps the longest reported prefix of each and writes the file as
 * two regions, each in order and in chunks of STREAM_CHUNK:
 *
 *   region 0: [0, split)    the header, the vertices and the first bytes of
 *                           the faces up to `split`, F rounded up to a page
 *                           (or the file's end);
 *   region 1: [split, size) the rest of the faces.
 *
 * So the faces go out while the last vertices are still being made. Each
 * chunk is handed to the disk at once (sync_file_range), and a flusher
 * thread calls fdatasync whenever chunks were written since its last one,
 * so the disk's own cache drains during the extraction and the commit waits
 * for the tail only. With ISOSURF_WRITE_RELEASE_MESH the arrays' pages that
 * hold only written records go back to the system, and the page cache of
 * the chunks after them reuses that memory.
 *
 * Writes go through the page cache: O_DIRECT (no page-cache copy) was
 * slower, one request at a time (bench/README.md).
 */
#define _GNU_SOURCE /* sync_file_range */
#include "mesh_formats.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <threads.h>
#include <unistd.h>
#include <sys/mman.h>
#include <sys/stat.h>

#define STREAM_PAGE ((uint64_t)4096)
#define STREAM_CHUNK ((size_t)4 << 20)
#define STREAM_SMALL_CHUNK ((size_t)4099) /* ISOSURF_WRITE_STREAM_SMALL_CHUNKS */
#define STREAM_STAGE ((size_t)256 << 10) /* bytes converted per pwrite */
#define RELEASE_PAGE ((uintptr_t)2 << 20)  /* a transparent huge page */
#define FACE_RECORD 13

/* One `ready` report; its vertex and triangle parts join the written
 * prefixes separately. */
typedef struct stream_span {
    size_t v0, v1, t0, t1;
    int v_joined, t_joined;
} stream_span;

struct isosurf_mesh_stream {
    isosurf_atomic_file file;
    int fd; /* the file's descriptor */
    isosurf_mesh mesh; /* begin's copy of the struct */
    char header[ISOSURF_PLY_HEADER_MAX];
    uint64_t header_len, vertex_record, faces_at, split, size;
    size_t chunk; /* STREAM_CHUNK, or STREAM_SMALL_CHUNK for tests */
    int release;  /* ISOSURF_WRITE_RELEASE_MESH */
    uint64_t released[3]; /* bytes of positions, normals, indices given back */

    mtx_t lock;
    cnd_t wake;          /* the writer: a report, the end, a stop */
    cnd_t flush_wake;    /* the flusher: bytes written, or the end */
    stream_span *spans;  /* reported, not yet joined to the prefixes */
    size_t span_count, span_cap;
    size_t vertices_ready, triangles_ready; /* the reported prefixes */
    uint64_t region_pos[2]; /* next offset each region writes (writer's) */
    uint64_t written, synced; /* bytes handed to the file and flushed */
    int begun, threads_started, flusher_started, closing, stop, writer_done;
    int error; /* errno of the first failure; 0: none */
    thrd_t writer, flusher;
    unsigned char *stage; /* STREAM_STAGE bytes */
};

static uint64_t page_up(uint64_t n) { return (n + STREAM_PAGE - 1) / STREAM_PAGE * STREAM_PAGE; }

static void record_error(isosurf_mesh_stream *s, int e)
{
    if (!s->error)
        s->error = e ? e : EIO;
}

/* ---- bytes of the file ---------------------------------------------------- */

static void vertex_record(const isosurf_mesh *m, size_t v, unsigned char *p)
{
    for (int k = 0; k < 3; k++)
        isosurf_put_f32le(p + 4 * k, m->positions[3 * v + k]);
    for (int k = 0; m->normals && k < 3; k++)
        isosurf_put_f32le(p + 12 + 4 * k, m->normals[3 * v + k]);
}

static void face_record(const isosurf_mesh *m, size_t t, unsigned char *p)
{
    p[0] = 3;
    for (int k = 0; k < 3; k++)
        isosurf_put_u32le(p + 1 + 4 * k, m->indices[3 * t + k]);
}

/* Bytes [at, at + n) of a stream of `record`-byte records (vertices or
 * faces): whole records straight into dst, a record cut by either end
 * through a copy. */
static void records_copy(const isosurf_mesh *m, int faces, uint64_t record, uint64_t at,
                         size_t n, unsigned char *dst)
{
    unsigned char one[24];
    size_t i = (size_t)(at / record);
    uint64_t skip = at % record;
    if (skip) {
        faces ? face_record(m, i, one) : vertex_record(m, i, one);
        size_t k = (size_t)(record - skip) < n ? (size_t)(record - skip) : n;
        memcpy(dst, one + skip, k);
        dst += k;
        n -= k;
        i++;
    }
    size_t whole = n / (size_t)record;
    if (!faces && !m->normals && isosurf_host_little_endian()) {
        memcpy(dst, m->positions + 3 * i, 12 * whole);
    } else if (faces && isosurf_host_little_endian()) {
        for (size_t t = 0; t < whole; t++) {
            dst[FACE_RECORD * t] = 3;
            memcpy(dst + FACE_RECORD * t + 1, m->indices + 3 * (i + t), 12);
        }
    } else {
        for (size_t r = 0; r < whole; r++)
            faces ? face_record(m, i + r, dst + record * r) : vertex_record(m, i + r, dst + record * r);
    }
    dst += record * whole;
    n -= record * whole;
    if (n) {
        faces ? face_record(m, i + whole, one) : vertex_record(m, i + whole, one);
        memcpy(dst, one, n);
    }
}

/* File bytes [at, at + n) into dst: header, vertex records, face records. */
static void file_bytes(const isosurf_mesh_stream *s, uint64_t at, size_t n, unsigned char *dst)
{
    while (n) {
        size_t k;
        if (at < s->header_len) {
            k = (size_t)(s->header_len - at) < n ? (size_t)(s->header_len - at) : n;
            memcpy(dst, s->header + at, k);
        } else if (at < s->faces_at) {
            k = (size_t)(s->faces_at - at) < n ? (size_t)(s->faces_at - at) : n;
            records_copy(&s->mesh, 0, s->vertex_record, at - s->header_len, k, dst);
        } else {
            k = n;
            records_copy(&s->mesh, 1, FACE_RECORD, at - s->faces_at, k, dst);
        }
        at += k;
        dst += k;
        n -= k;
    }
}

/* ---- the writer thread --------------------------------------------------- */

/* Joins reported spans to the prefixes they continue (lock held). */
static void join_spans(isosurf_mesh_stream *s)
{
    for (int changed = 1; changed;) {
        changed = 0;
        for (size_t i = 0; i < s->span_count; i++) {
            stream_span *p = &s->spans[i];
            if (!p->v_joined && p->v0 == s->vertices_ready) {
                s->vertices_ready = p->v1;
                p->v_joined = changed = 1;
            }
            if (!p->t_joined && p->t0 == s->triangles_ready) {
                s->triangles_ready = p->t1;
                p->t_joined = changed = 1;
            }
            if (p->v_joined && p->t_joined) {
                *p = s->spans[--s->span_count];
                i--;
            }
        }
    }
}

/* The end of the bytes of region r that the reported prefixes make. */
static uint64_t region_ready(const isosurf_mesh_stream *s, int r)
{
    uint64_t end = s->header_len + s->vertex_record * s->vertices_ready;
    if (s->vertices_ready == s->mesh.vertex_count)
        end = s->faces_at + FACE_RECORD * (uint64_t)s->triangles_ready;
    if (r == 0)
        return end < s->split ? end : s->split;
    uint64_t faces = s->faces_at + FACE_RECORD * (uint64_t)s->triangles_ready;
    return faces > s->split ? faces : s->split;
}

/* The next chunk of either region worth writing now: a whole chunk, or
 * the rest of a region that is complete. Returns its length (0: none). */
static size_t next_chunk(const isosurf_mesh_stream *s, int *region)
{
    for (int r = 0; r < 2; r++) {
        uint64_t pos = s->region_pos[r], end = r == 0 ? s->split : s->size;
        uint64_t ready = region_ready(s, r);
        if (pos >= end)
            continue;
        if (ready - pos >= s->chunk || ready == end) {
            *region = r;
            return ready - pos >= s->chunk ? s->chunk : (size_t)(ready - pos);
        }
    }
    return 0;
}

static int write_all(int fd, const unsigned char *p, size_t n, uint64_t at)
{
    while (n) {
        ssize_t w = pwrite(fd, p, n, (off_t)at);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return w < 0 ? errno : EIO;
        p += w;
        n -= (size_t)w;
        at += (uint64_t)w;
    }
    return 0;
}

/* Gives back the whole 2 MiB pages of `array` from *done up to byte `end`
 * (ISOSURF_WRITE_RELEASE_MESH); *done becomes the end of the last one. */
static void release_pages(const void *array, uint64_t *done, uint64_t end)
{
    const uintptr_t page = RELEASE_PAGE, base = (uintptr_t)array;
    uintptr_t lo = (base + *done + page - 1) / page * page, hi = (base + end) / page * page;
    if (hi > lo) {
        madvise((void *)lo, hi - lo, MADV_DONTNEED);
        *done = hi - base;
    }
}

/* After file bytes [at, at + n) are written: the arrays' pages that hold
 * only records written so far. The chunks of each region are written in
 * order, so what lies before the end of this one is written too, but for
 * the faces' first bytes, which region 0 writes last: the release of the
 * indices starts after their triangles. */
static void release_written(isosurf_mesh_stream *s, uint64_t at, size_t n)
{
    uint64_t end = at + n;
    if (at < s->faces_at) {
        uint64_t vend = end < s->faces_at ? end : s->faces_at;
        size_t v = vend > s->header_len ? (size_t)((vend - s->header_len) / s->vertex_record) : 0;
        release_pages(s->mesh.positions, &s->released[0], 12 * (uint64_t)v);
        if (s->mesh.normals)
            release_pages(s->mesh.normals, &s->released[1], 12 * (uint64_t)v);
    }
    if (at >= s->split) {
        uint64_t t = (end - s->faces_at) / FACE_RECORD;
        release_pages(s->mesh.indices, &s->released[2], 12 * t);
    }
}

/* Where the file's bytes from `at` (before `end`) are the positions array
 * as it is: a pointer to them, and *n how many run on; NULL where they are
 * not (the header, faces, normals, a big-endian host), and *n how many
 * bytes up to the next that are. */
static const unsigned char *direct_bytes(const isosurf_mesh_stream *s, uint64_t at, uint64_t end,
                                         size_t *n)
{
    int direct = !s->mesh.normals && isosurf_host_little_endian();
    if (direct && at >= s->header_len && at < s->faces_at) {
        *n = (size_t)((end < s->faces_at ? end : s->faces_at) - at);
        return (const unsigned char *)s->mesh.positions + (at - s->header_len);
    }
    *n = (size_t)(end - at);
    if (direct && at < s->header_len && end > s->header_len)
        *n = (size_t)(s->header_len - at);
    return NULL;
}

/* Bytes [at, at + n) of the file onto the disk: what the positions array
 * holds as it is straight from there, the rest through the stage, a piece
 * of STREAM_STAGE at a time. A stage this small stays in the core's cache
 * from the conversion to the kernel's copy, and its first touch is cheap
 * (a large stage's first fill keeps the disk waiting). */
static int write_chunk(isosurf_mesh_stream *s, uint64_t at, size_t n)
{
    int e = 0;
    for (uint64_t pos = at, end = at + n; pos < end && !e;) {
        size_t k;
        const unsigned char *p = direct_bytes(s, pos, end, &k);
        if (!p) {
            k = k < STREAM_STAGE ? k : STREAM_STAGE;
            file_bytes(s, pos, k, s->stage);
            p = s->stage;
        }
        e = write_all(s->fd, p, k, pos);
        pos += k;
    }
#ifdef SYNC_FILE_RANGE_WRITE
    if (!e && !s->file.no_sync)
        sync_file_range(s->fd, (off_t)at, (off_t)n, SYNC_FILE_RANGE_WRITE);
#endif
    if (!e && s->release)
        release_written(s, at, n);
    return e;
}

static int writer_main(void *arg)
{
    isosurf_mesh_stream *s = arg;
    mtx_lock(&s->lock);
    for (;;) {
        join_spans(s);
        int region = 0;
        size_t n = s->stop || s->error ? 0 : next_chunk(s, &region);
        if (n) {
            uint64_t at = s->region_pos[region];
            mtx_unlock(&s->lock);
            /* Bytes of reported spans only: the extraction writes no more
             * of them, so they are read without the lock. */
            int e = write_chunk(s, at, n);
            mtx_lock(&s->lock);
            if (e)
                record_error(s, e);
            s->region_pos[region] = at + n;
            s->written += n;
            cnd_signal(&s->flush_wake);
            continue;
        }
        int complete = s->region_pos[0] >= s->split && s->region_pos[1] >= s->size;
        if (complete || s->stop || s->error || s->closing)
            break;
        cnd_wait(&s->wake, &s->lock);
    }
    s->writer_done = 1;
    cnd_signal(&s->flush_wake);
    mtx_unlock(&s->lock);
    return 0;
}

/* fdatasync whenever there are unflushed bytes, until the writer ends. */
static int flusher_main(void *arg)
{
    isosurf_mesh_stream *s = arg;
    mtx_lock(&s->lock);
    for (;;) {
        if (s->stop || s->error)
            break;
        if (s->written > s->synced) {
            uint64_t target = s->written;
            mtx_unlock(&s->lock);
            int e = fdatasync(s->fd) == 0 ? 0 : errno;
            mtx_lock(&s->lock);
            if (e && e != EINVAL && e != EROFS)
                record_error(s, e);
            s->synced = target;
            continue;
        }
        if (s->writer_done)
            break;
        cnd_wait(&s->flush_wake, &s->lock);
    }
    mtx_unlock(&s->lock);
    return 0;
}

/* ---- the public calls ------------------------------------------------------ */

isosurf_status isosurf_mesh_stream_open(const char *path, isosurf_mesh_format format,
                                        unsigned flags, isosurf_mesh_stream **out,
                                        isosurf_error *err)
{
    ISOSURF_REQUIRE(out != NULL, err);
    *out = NULL;
    ISOSURF_REQUIRE(path != NULL, err);
    if (format == ISOSURF_MESH_FORMAT_AUTO)
        format = isosurf_mesh_format_from_path(path);
    ISOSURF_RETURN_IF(format != ISOSURF_MESH_FORMAT_PLY, err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: only binary PLY is written while extracting", path);
    ISOSURF_RETURN_IF(flags & (ISOSURF_WRITE_ASCII | ISOSURF_WRITE_GZIP), err,
                      ISOSURF_ERR_UNSUPPORTED,
                      "%s: only binary PLY is written while extracting (not ASCII or gzip)", path);
    /* A FIFO or device is written whole after the extraction, and opened
     * once only: a reader of a FIFO sees end of file at the first close. */
    struct stat target;
    ISOSURF_RETURN_IF(stat(path, &target) == 0 && !S_ISREG(target.st_mode) &&
                          !S_ISDIR(target.st_mode),
                      err, ISOSURF_ERR_UNSUPPORTED,
                      "%s: not a regular file; it is written whole, not while extracting", path);
    isosurf_mesh_stream *s = calloc(1, sizeof *s);
    unsigned char *stage = malloc(STREAM_STAGE);
    if (!s || !stage || mtx_init(&s->lock, mtx_plain) != thrd_success) {
        free(s);
        free(stage);
        return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", path);
    }
    s->stage = stage;
    if (cnd_init(&s->wake) != thrd_success || cnd_init(&s->flush_wake) != thrd_success) {
        mtx_destroy(&s->lock);
        free(stage);
        free(s);
        return isosurf__fail(err, ISOSURF_ERR_NO_MEMORY, "%s: out of memory", path);
    }
    isosurf_status st = isosurf__atomic_open(&s->file, path, flags, err);
    if (st == ISOSURF_OK && s->file.direct) { /* it became one since the stat */
        isosurf__atomic_abort(&s->file);
        st = isosurf__fail(err, ISOSURF_ERR_UNSUPPORTED,
                          "%s: not a regular file; it is written whole, not while extracting",
                          path);
    }
    if (st != ISOSURF_OK) {
        cnd_destroy(&s->wake);
        cnd_destroy(&s->flush_wake);
        mtx_destroy(&s->lock);
        free(stage);
        free(s);
        return st;
    }
    s->fd = fileno(s->file.fp);
    s->chunk = flags & ISOSURF_WRITE_STREAM_SMALL_CHUNKS ? STREAM_SMALL_CHUNK : STREAM_CHUNK;
    s->release = (flags & ISOSURF_WRITE_RELEASE_MESH) != 0;
    *out = s;
    return ISOSURF_OK;
}

int isosurf_mesh_stream_begin(isosurf_mesh_stream *s, const isosurf_mesh *mesh)
{
    if (s->begun || !mesh || (mesh->vertex_count && !mesh->positions) ||
        (mesh->triangle_count && !mesh->indices))
        return 1;
    s->begun = 1;
    s->mesh = *mesh;
    s->header_len = isosurf__ply_header(s->header, sizeof s->header, mesh, 0, NULL);
    s->vertex_record = mesh->normals ? 24 : 12;
    s->faces_at = s->header_len + s->vertex_record * (uint64_t)mesh->vertex_count;
    s->size = s->faces_at + FACE_RECORD * (uint64_t)mesh->triangle_count;
    s->split = page_up(s->faces_at) < s->size ? page_up(s->faces_at) : s->size;
    s->region_pos[0] = 0;
    s->region_pos[1] = s->split;
    /* The triangles that region 0 writes (the faces' first bytes). */
    s->released[2] = 12 * ((s->split - s->faces_at + FACE_RECORD - 1) / FACE_RECORD);
    if (thrd_create(&s->writer, writer_main, s) != thrd_success)
        return 1;
    /* ISOSURF_WRITE_NO_SYNC: no flusher; the writer only fills the page cache. */
    s->flusher_started = !s->file.no_sync;
    if (s->flusher_started && thrd_create(&s->flusher, flusher_main, s) != thrd_success) {
        mtx_lock(&s->lock);
        s->stop = 1;
        cnd_broadcast(&s->wake);
        mtx_unlock(&s->lock);
        thrd_join(s->writer, NULL);
        return 1;
    }
    s->threads_started = 1;
    return 0;
}

void isosurf_mesh_stream_ready(isosurf_mesh_stream *s, size_t v0, size_t v1, size_t t0,
                               size_t t1)
{
    mtx_lock(&s->lock);
    if (s->span_count == s->span_cap) {
        size_t cap = s->span_cap ? 2 * s->span_cap : 64;
        stream_span *p = realloc(s->spans, cap * sizeof *p);
        if (!p) {
            record_error(s, ENOMEM);
            cnd_signal(&s->wake);
            mtx_unlock(&s->lock);
            return;
        }
        s->spans = p;
        s->span_cap = cap;
    }
    s->spans[s->span_count++] = (stream_span){v0, v1, t0, t1, 0, 0};
    cnd_signal(&s->wake);
    mtx_unlock(&s->lock);
}

/* Ends both threads: at once with `stop`, else once the writer has nothing
 * left it can write. */
static void end_threads(isosurf_mesh_stream *s, int stop)
{
    if (!s->threads_started)
        return;
    mtx_lock(&s->lock);
    s->closing = 1;
    s->stop = s->stop || stop;
    cnd_broadcast(&s->wake);
    cnd_broadcast(&s->flush_wake);
    mtx_unlock(&s->lock);
    thrd_join(s->writer, NULL);
    if (s->flusher_started)
        thrd_join(s->flusher, NULL);
    s->threads_started = s->flusher_started = 0;
}

void isosurf_mesh_stream_abandon(isosurf_mesh_stream *s)
{
    end_threads(s, 1);
    s->stop = 1;
}

static void stream_free(isosurf_mesh_stream *s)
{
    cnd_destroy(&s->wake);
    cnd_destroy(&s->flush_wake);
    mtx_destroy(&s->lock);
    free(s->spans);
    free(s->stage);
    free(s);
}

void isosurf_mesh_stream_abort(isosurf_mesh_stream *s)
{
    if (!s)
        return;
    end_threads(s, 1);
    isosurf__atomic_abort(&s->file);
    stream_free(s);
}

isosurf_status isosurf_mesh_stream_commit(isosurf_mesh_stream *s, isosurf_error *err)
{
    ISOSURF_REQUIRE(s != NULL, err);
    end_threads(s, 0);
    const char *path = s->file.final_path;
    isosurf_status st = ISOSURF_OK;
    if (s->error) {
        st = isosurf__fail(err, ISOSURF_ERR_IO, "%s: write failed: %s", path, strerror(s->error));
    } else if (!s->begun || s->stop || s->region_pos[0] < s->split ||
               s->region_pos[1] < s->size) {
        st = isosurf__fail(err, ISOSURF_ERR_INVALID_ARGUMENT,
                          "%s: the extraction did not report the whole mesh (%zu of %zu "
                          "vertices, %zu of %zu triangles)",
                          path, s->vertices_ready, s->mesh.vertex_count, s->triangles_ready,
                          s->mesh.triangle_count);
    }
    if (st != ISOSURF_OK) {
        isosurf__atomic_abort(&s->file);
        stream_free(s);
        return st;
    }
    st = isosurf__atomic_commit(&s->file, err);
    stream_free(s);
    return st;
}

static int hook_begin(void *user, const isosurf_mesh *mesh)
{
    return isosurf_mesh_stream_begin(user, mesh);
}

static void hook_ready(void *user, isosurf_mesh *mesh, size_t v0, size_t v1, size_t t0,
                       size_t t1)
{
    (void)mesh;
    isosurf_mesh_stream_ready(user, v0, v1, t0, t1);
}

static void hook_abandon(void *user) { isosurf_mesh_stream_abandon(user); }

isosurf_extract_stream isosurf_mesh_stream_hooks(isosurf_mesh_stream *s)
{
    isosurf_extract_stream h = {hook_begin, hook_ready, hook_abandon, s};
    return h;
}

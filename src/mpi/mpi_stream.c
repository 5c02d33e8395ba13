/*
 * mpi_stream.c - isosurf_mpi_extract_ply: a rank's part extracted and
 * written into the one output file while it is extracted (isosurf_mpi.h).
 *
 * The part's stream (isosurf_extract_stream) is told when the part's mesh
 * is allocated at its final counts (begin: after the count pass for mc,
 * mc33 and mt, at the end for the others) and then of each slab whose
 * vertices and triangles are final (ready). begin is where the ranks meet:
 * they agree that none failed before it, place their counts (Exscan) and
 * open the file (mpi_file.h); each ready then maps its slab to the world,
 * writes its records at their offsets with independent writes (serialised
 * by a lock: MPI_THREAD_SERIALIZED is enough) and gives the slab's whole
 * pages of the mesh back to the system, so a rank never holds its whole
 * mesh and its planes at once, and the writes overlap the extraction.
 *
 * Every rank calls begin exactly once when its extraction gets that far.
 * A rank that fails before it makes the same agreement afterwards, with its
 * failure, so the others' begin sees it and cancels their extraction; a
 * rank that fails after it reports it when the file is closed, which every
 * rank reaches. Either way every rank makes the same collective calls.
 */
#define _DEFAULT_SOURCE /* madvise */
#include "mpi_file.h"

#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

typedef struct stream_state {
    MPI_Comm comm;
    const char *path;
    int space;
    const isosurf_world_map *map;
    mpi_out out;
    pthread_mutex_t lock;
    int begun, opened, peer_failed, write_failed;
    int keep;          /* the caller keeps the mesh: no pages given back */
    isosurf_error err; /* what begin agreed on */
} stream_state;

static int on_begin(void *user, const isosurf_mesh *mesh)
{
    stream_state *s = user;
    s->begun = 1;
    if (isosurf_mpi_agree(s->comm, ISOSURF_OK, &s->err, NULL) != ISOSURF_OK ||
        mpi_out_open(&s->out, s->comm, s->path, mesh->vertex_count, mesh->triangle_count,
                     mesh->normals != NULL, s->space, &s->err) != ISOSURF_OK) {
        s->peer_failed = 1;
        return 1;
    }
    s->opened = 1;
    return 0;
}

/* Gives the whole pages of [p, p + n) back (their contents are no longer
 * needed: the records are written). */
static void release(const void *p, size_t n)
{
    static long page;
    if (!page)
        page = sysconf(_SC_PAGESIZE);
    if (page <= 0)
        return;
    uintptr_t a = ((uintptr_t)p + (uintptr_t)page - 1) & ~((uintptr_t)page - 1);
    uintptr_t b = ((uintptr_t)p + n) & ~((uintptr_t)page - 1);
    if (b > a)
        madvise((void *)a, b - a, MADV_DONTNEED);
}

static void on_ready(void *user, isosurf_mesh *mesh, size_t v0, size_t v1, size_t t0, size_t t1)
{
    stream_state *s = user;
    if (s->map)
        isosurf_world_map_apply(s->map, mesh, v0, v1, t0, t1);
    unsigned char *buf = malloc(MPI_CHUNK_BYTES);
    if (!buf) {
        pthread_mutex_lock(&s->lock);
        s->write_failed = 1;
        pthread_mutex_unlock(&s->lock);
        return;
    }
    size_t vrec = s->out.vertex_bytes, per = MPI_CHUNK_BYTES / vrec;
    for (size_t a = v0; a < v1; a += per) {
        size_t b = a + per < v1 ? a + per : v1;
        isosurf_ply_part_vertices(mesh, a, b, buf);
        pthread_mutex_lock(&s->lock);
        mpi_out_write_at(&s->out, mpi_out_vertex_at(&s->out, a), buf, (b - a) * vrec);
        pthread_mutex_unlock(&s->lock);
    }
    per = MPI_CHUNK_BYTES / ISOSURF_PLY_PART_FACE_BYTES;
    uint32_t add = (uint32_t)s->out.placed.vertex_offset; /* modulo 2^32 (isosurf.h) */
    for (size_t a = t0; a < t1; a += per) {
        size_t b = a + per < t1 ? a + per : t1;
        isosurf_ply_part_faces(mesh, a, b, add, buf);
        pthread_mutex_lock(&s->lock);
        mpi_out_write_at(&s->out, mpi_out_face_at(&s->out, a), buf,
                         (b - a) * ISOSURF_PLY_PART_FACE_BYTES);
        pthread_mutex_unlock(&s->lock);
    }
    free(buf);
    if (s->keep)
        return;
    release(mesh->positions + 3 * v0, 12 * (v1 - v0));
    if (mesh->normals)
        release(mesh->normals + 3 * v0, 12 * (v1 - v0));
    release(mesh->indices + 3 * t0, 12 * (t1 - t0));
}

static void on_abandon(void *user)
{
    (void)user; /* the writes are independent: nothing waits on them */
}

/* The stream's end: the agreement a rank that failed before begin still
 * owes, or the file closed (and committed or removed). */
static isosurf_status finish_stream(stream_state *ss, MPI_Comm comm, isosurf_status st,
                                    const char *path, unsigned flags, isosurf_mpi_placement *placed,
                                    isosurf_error *err)
{
    if (!ss->begun) /* failed before begin: the agreement the others made there */
        return isosurf_mpi_agree(comm, st, err, NULL);
    if (ss->peer_failed) { /* begin agreed on another rank's failure */
        if (err)
            *err = ss->err;
        return ss->err.status;
    }
    if (placed)
        *placed = ss->out.placed;
    if (st == ISOSURF_OK && ss->write_failed)
        st = mpi_fail(err, ISOSURF_ERR_NO_MEMORY, "%s: cannot allocate the write buffer", path);
    return mpi_out_close(&ss->out, st, flags, err);
}

isosurf_status isosurf_mpi_extract_ply(MPI_Comm comm, const isosurf_volume *view, double level,
                                       const isosurf_extract_options *options,
                                       const isosurf_part *part, const isosurf_world_map *map,
                                       const char *path, unsigned flags,
                                       isosurf_mpi_placement *placed, size_t counts[2],
                                       isosurf_mesh *kept, isosurf_error *err)
{
    int provided = MPI_THREAD_SINGLE;
    MPI_Query_thread(&provided);
    isosurf_extract_options o = {0};
    if (options)
        o = *options;
    isosurf_part p = *part;
    p.vertex_offset = 0; /* the file places the part */
    int space = map ? map->space : 0;
    isosurf_mesh mesh;
    isosurf_status st;
    counts[0] = counts[1] = 0;
    if (provided < MPI_THREAD_SERIALIZED) {
        /* the stream's writes come from the extraction's threads: without
         * that thread level, extract first, then write */
        st = isosurf_extract_part(view, level, &o, &p, &mesh, err);
        if ((st = isosurf_mpi_agree(comm, st, err, NULL)) != ISOSURF_OK)
            return st;
        if (map)
            isosurf_world_map_apply(map, &mesh, 0, mesh.vertex_count, 0, mesh.triangle_count);
        counts[0] = mesh.vertex_count;
        counts[1] = mesh.triangle_count;
        st = isosurf_mpi_write_ply(comm, path, &mesh, space, flags, placed, err);
        if (kept && st == ISOSURF_OK)
            *kept = mesh;
        else
            isosurf_mesh_free(&mesh);
        return st;
    }
    stream_state s;
    memset(&s, 0, sizeof s);
    s.comm = comm;
    s.path = path;
    s.space = space;
    s.map = map;
    s.keep = kept != NULL;
    pthread_mutex_init(&s.lock, NULL);
    isosurf_extract_stream hooks = {on_begin, on_ready, on_abandon, &s};
    o.stream = &hooks;
    st = isosurf_extract_part(view, level, &o, &p, &mesh, err);
    counts[0] = mesh.vertex_count;
    counts[1] = mesh.triangle_count;
    if (!kept)
        isosurf_mesh_free(&mesh);
    pthread_mutex_destroy(&s.lock);
    st = finish_stream(&s, comm, st, path, flags, placed, err);
    if (kept && st == ISOSURF_OK)
        *kept = mesh;
    else if (kept)
        isosurf_mesh_free(&mesh);
    return st;
}

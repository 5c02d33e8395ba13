/*
 * mpi_ply.c - one binary PLY file from every rank's part (isosurf_mpi.h,
 * mpi_file.h).
 *
 * File layout (the bytes isosurf_write_mesh writes for the whole mesh):
 * header | V vertex records | T face records. Rank r's vertices go at
 * header + vertex_bytes * (vertices of ranks < r), its faces at header +
 * vertex_bytes * V + 13 * (triangles of ranks < r): the offsets come from
 * one MPI_Exscan of the counts and one MPI_Allreduce of the totals, and
 * every rank can format the header itself (it depends on the totals only),
 * so no rank waits for another's data.
 *
 * isosurf_mpi_write_ply converts and writes a finished part's records a
 * chunk at a time, so a rank needs its part and one chunk, not a second
 * copy of its records. MPI_File_write_at_all is collective: every rank
 * makes the same number of calls (the most any rank needs, the others
 * writing 0 bytes), which lets MPI-IO aggregate neighbouring ranks' writes.
 *
 * Commit: rank 0 creates a temporary file in the target's folder (mkstemp,
 * so a fresh name; the usual umask mode), every rank opens it, writes, and
 * MPI_File_sync makes it durable; after every rank has closed it, rank 0
 * renames it over the target and syncs the folder. Any failure, on any
 * rank, removes it.
 */
#define _GNU_SOURCE
#include "mpi_file.h"

#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

isosurf_status mpi_fail(isosurf_error *err, isosurf_status st, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
        err->status = st;
    }
    return st;
}

static isosurf_status mpi_io_fail(isosurf_error *err, const char *path, const char *what, int rc)
{
    char text[MPI_MAX_ERROR_STRING];
    int len = 0;
    MPI_Error_string(rc, text, &len);
    return mpi_fail(err, ISOSURF_ERR_IO, "%s: %s: %s", path, what, text);
}

/* Rank 0: a fresh temporary file beside `path`, its name in tmp. */
static isosurf_status make_temp(const char *path, char *tmp, isosurf_error *err)
{
    char dir_buf[MPI_FILE_PATH_BYTES], base_buf[MPI_FILE_PATH_BYTES];
    snprintf(dir_buf, sizeof dir_buf, "%s", path);
    snprintf(base_buf, sizeof base_buf, "%s", path);
    const char *dir = dirname(dir_buf), *base = basename(base_buf);
    int n = snprintf(tmp, MPI_FILE_PATH_BYTES, "%s/.%s.mpi-XXXXXX", dir, base);
    if (n < 0 || n >= MPI_FILE_PATH_BYTES)
        return mpi_fail(err, ISOSURF_ERR_IO, "%s: the path is too long", path);
    int fd = mkstemp(tmp);
    if (fd < 0) {
        tmp[0] = '\0';
        return mpi_fail(err, ISOSURF_ERR_IO, "%s: cannot create a temporary file in %s: %s", path,
                        dir, strerror(errno));
    }
    mode_t mask = umask(0);
    umask(mask);
    fchmod(fd, 0666 & ~mask);
    close(fd);
    return ISOSURF_OK;
}

isosurf_status mpi_out_open(mpi_out *o, MPI_Comm comm, const char *path, size_t vertices,
                            size_t triangles, int with_normals, int space, isosurf_error *err)
{
    memset(o, 0, sizeof *o);
    o->comm = comm;
    o->path = path;
    o->rc = MPI_SUCCESS;
    MPI_Comm_rank(comm, &o->rank);
    unsigned long long mine[2] = {vertices, triangles}, before[2] = {0, 0}, total[2] = {0, 0};
    MPI_Exscan(mine, before, 2, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
    if (o->rank == 0)
        before[0] = before[1] = 0; /* MPI_Exscan leaves rank 0's undefined */
    MPI_Allreduce(mine, total, 2, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
    isosurf_mpi_placement p = {before[0], before[1], total[0], total[1]};
    o->placed = p;
    if (total[0] > UINT32_MAX) /* the same on every rank */
        return mpi_fail(err, ISOSURF_ERR_TOO_LARGE,
                        "%s: the mesh would have %llu vertices, more than the 2^32-1 that "
                        "32-bit indices address",
                        path, total[0]);
    char header[512];
    o->header_bytes = isosurf_ply_part_header(header, sizeof header, p.vertices, p.triangles,
                                              with_normals, space);
    o->vertex_bytes = with_normals ? 24 : 12;

    isosurf_status st = o->rank == 0 ? make_temp(path, o->tmp, err) : ISOSURF_OK;
    if ((st = isosurf_mpi_agree(comm, st, err, NULL)) != ISOSURF_OK)
        return st;
    MPI_Bcast(o->tmp, MPI_FILE_PATH_BYTES, MPI_CHAR, 0, comm);
    int rc = MPI_File_open(comm, o->tmp, MPI_MODE_WRONLY, MPI_INFO_NULL, &o->fh);
    o->open = rc == MPI_SUCCESS;
    st = o->open ? ISOSURF_OK : mpi_io_fail(err, path, "cannot open for writing", rc);
    if (o->open && o->rank == 0)
        mpi_out_write_at(o, 0, header, o->header_bytes);
    if ((st = isosurf_mpi_agree(comm, st, err, NULL)) != ISOSURF_OK) {
        if (o->open)
            MPI_File_close(&o->fh);
        o->open = 0;
        if (o->rank == 0)
            unlink(o->tmp);
    }
    return st;
}

MPI_Offset mpi_out_vertex_at(const mpi_out *o, size_t v)
{
    return (MPI_Offset)(o->header_bytes + o->vertex_bytes * (o->placed.vertex_offset + v));
}

MPI_Offset mpi_out_face_at(const mpi_out *o, size_t t)
{
    return (MPI_Offset)(o->header_bytes + o->vertex_bytes * o->placed.vertices +
                        ISOSURF_PLY_PART_FACE_BYTES * (o->placed.triangle_offset + t));
}

/* A write's outcome into o->rc: its error, or a short write (Open MPI's
 * posix component reports a full disk only by the count it wrote). */
static void note_write(mpi_out *o, int e, MPI_Status *status, int wanted)
{
    int got = 0;
    if (e == MPI_SUCCESS && MPI_Get_count(status, MPI_BYTE, &got) == MPI_SUCCESS && got != wanted)
        o->short_write = 1, e = MPI_ERR_IO;
    if (e != MPI_SUCCESS && o->rc == MPI_SUCCESS)
        o->rc = e;
}

void mpi_out_write_at(mpi_out *o, MPI_Offset at, const void *buf, size_t n)
{
    const char *p = buf;
    while (n > 0 && o->rc == MPI_SUCCESS) { /* counts are ints */
        int k = n > ((size_t)1 << 30) ? 1 << 30 : (int)n;
        MPI_Status status;
        int e = MPI_File_write_at(o->fh, at, p, k, MPI_BYTE, &status);
        note_write(o, e, &status, k);
        at += k;
        p += k;
        n -= (size_t)k;
    }
}

/* Rank 0: the temporary file renamed over `path`, the folder synced. */
static isosurf_status commit(const char *tmp, const char *path, unsigned flags, isosurf_error *err)
{
    if (rename(tmp, path) != 0)
        return mpi_fail(err, ISOSURF_ERR_IO, "%s: cannot rename the written file into place: %s",
                        path, strerror(errno));
    if (!(flags & ISOSURF_WRITE_NO_SYNC)) {
        char dir_buf[MPI_FILE_PATH_BYTES];
        snprintf(dir_buf, sizeof dir_buf, "%s", path);
        int fd = open(dirname(dir_buf), O_RDONLY | O_DIRECTORY);
        if (fd >= 0) {
            fsync(fd);
            close(fd);
        }
    }
    return ISOSURF_OK;
}

isosurf_status mpi_out_close(mpi_out *o, isosurf_status status, unsigned flags, isosurf_error *err)
{
    isosurf_status st = isosurf_mpi_agree(o->comm, status, err, NULL);
    if (st == ISOSURF_OK && !(flags & ISOSURF_WRITE_NO_SYNC)) {
        int e = MPI_File_sync(o->fh);
        if (e != MPI_SUCCESS && o->rc == MPI_SUCCESS)
            o->rc = e;
    }
    int e = MPI_File_close(&o->fh);
    o->open = 0;
    if (e != MPI_SUCCESS && o->rc == MPI_SUCCESS)
        o->rc = e;
    if (st == ISOSURF_OK) {
        if (o->short_write)
            st = mpi_fail(err, ISOSURF_ERR_IO,
                          "%s: write: fewer bytes written than asked (is the disk full?)",
                          o->path);
        else if (o->rc != MPI_SUCCESS)
            st = mpi_io_fail(err, o->path, "write", o->rc);
        st = isosurf_mpi_agree(o->comm, st, err, NULL);
    }
    isosurf_status last = ISOSURF_OK;
    if (o->rank == 0) {
        if (st == ISOSURF_OK)
            last = commit(o->tmp, o->path, flags, err);
        if (st != ISOSURF_OK || last != ISOSURF_OK)
            unlink(o->tmp);
    }
    if (st != ISOSURF_OK)
        return st;
    /* The rename's outcome, to every rank. */
    return isosurf_mpi_agree(o->comm, last, err, NULL);
}

typedef void (*records_fn)(const isosurf_mesh *m, size_t r0, size_t r1, uint32_t add, void *out);

static void vertex_records(const isosurf_mesh *m, size_t r0, size_t r1, uint32_t add, void *out)
{
    (void)add;
    isosurf_ply_part_vertices(m, r0, r1, out);
}

static void face_records(const isosurf_mesh *m, size_t r0, size_t r1, uint32_t add, void *out)
{
    isosurf_ply_part_faces(m, r0, r1, add, out);
}

/* Collective: `count` records of `record` bytes at `at` in rounds of at most
 * MPI_CHUNK_BYTES, as many rounds on every rank (the most any needs). */
static void write_records(mpi_out *o, const isosurf_mesh *m, records_fn fn, size_t count,
                          size_t record, uint32_t add, MPI_Offset at, unsigned char *buf)
{
    size_t per = MPI_CHUNK_BYTES / record;
    unsigned long long mine = (count + per - 1) / per, rounds = 0;
    MPI_Allreduce(&mine, &rounds, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, o->comm);
    for (unsigned long long r = 0; r < rounds; r++) {
        size_t r0 = (size_t)r * per, r1 = r0 + per < count ? r0 + per : count;
        if (r0 > count)
            r0 = r1 = count;
        if (r1 > r0)
            fn(m, r0, r1, add, buf);
        MPI_Status status;
        int k = (int)((r1 - r0) * record);
        int e = MPI_File_write_at_all(o->fh, at + (MPI_Offset)(r0 * record), buf, k, MPI_BYTE,
                                      &status);
        note_write(o, e, &status, k);
    }
}

isosurf_status isosurf_mpi_write_ply(MPI_Comm comm, const char *path, const isosurf_mesh *part,
                                     int space, unsigned flags, isosurf_mpi_placement *placed,
                                     isosurf_error *err)
{
    mpi_out o;
    isosurf_status st = mpi_out_open(&o, comm, path, part->vertex_count, part->triangle_count,
                                     part->normals != NULL, space, err);
    if (placed)
        *placed = o.placed;
    if (st != ISOSURF_OK)
        return st;
    unsigned char *buf = malloc(MPI_CHUNK_BYTES);
    st = buf ? ISOSURF_OK
             : mpi_fail(err, ISOSURF_ERR_NO_MEMORY, "%s: cannot allocate the write buffer", path);
    if ((st = isosurf_mpi_agree(comm, st, err, NULL)) == ISOSURF_OK) {
        write_records(&o, part, vertex_records, part->vertex_count, o.vertex_bytes, 0,
                      mpi_out_vertex_at(&o, 0), buf);
        write_records(&o, part, face_records, part->triangle_count, ISOSURF_PLY_PART_FACE_BYTES,
                      (uint32_t)o.placed.vertex_offset, mpi_out_face_at(&o, 0), buf);
    }
    free(buf);
    return mpi_out_close(&o, st, flags, err);
}

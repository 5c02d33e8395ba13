/*
 * mpi_ply.c - one binary PLY file from every rank's part (isosurf_mpi.h).
 *
 * File layout (the bytes isosurf_write_mesh writes for the whole mesh):
 * header | V vertex records | T face records. Rank r's vertices go at
 * header + vertex_bytes * (vertices of ranks < r), its faces at header +
 * vertex_bytes * V + 13 * (triangles of ranks < r): the offsets come from
 * one MPI_Exscan of the counts and one MPI_Allreduce of the totals, and
 * every rank can format the header itself (it depends on the totals only),
 * so no rank waits for another's data.
 *
 * Records are converted and written a chunk at a time, so a rank needs its
 * part of the mesh and one chunk, not a second copy of its records.
 * MPI_File_write_at_all is collective: every rank makes the same number of
 * calls (the most any rank needs, the others writing 0 bytes), which lets
 * MPI-IO aggregate neighbouring ranks' writes.
 *
 * Commit: rank 0 creates a temporary file in the target's folder (mkstemp,
 * so a fresh name; the usual umask mode), every rank opens it, writes, and
 * MPI_File_sync makes it durable; after every rank has closed it, rank 0
 * renames it over the target and syncs the folder. Any failure, on any
 * rank, removes it.
 */
#define _GNU_SOURCE
#include "isosurf_mpi.h"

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

#define CHUNK_BYTES ((size_t)8 << 20)
#define PATH_BYTES 4096

static isosurf_status fail(isosurf_error *err, isosurf_status st, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static isosurf_status fail(isosurf_error *err, isosurf_status st, const char *fmt, ...)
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
    return fail(err, ISOSURF_ERR_IO, "%s: %s: %s", path, what, text);
}

/* Rank 0: a fresh temporary file beside `path`, its name in tmp. */
static isosurf_status make_temp(const char *path, char tmp[PATH_BYTES], isosurf_error *err)
{
    char dir_buf[PATH_BYTES], base_buf[PATH_BYTES];
    snprintf(dir_buf, sizeof dir_buf, "%s", path);
    snprintf(base_buf, sizeof base_buf, "%s", path);
    const char *dir = dirname(dir_buf), *base = basename(base_buf);
    int n = snprintf(tmp, PATH_BYTES, "%s/.%s.mpi-XXXXXX", dir, base);
    if (n < 0 || n >= PATH_BYTES)
        return fail(err, ISOSURF_ERR_IO, "%s: the path is too long", path);
    int fd = mkstemp(tmp);
    if (fd < 0)
        return fail(err, ISOSURF_ERR_IO, "%s: cannot create a temporary file in %s: %s", path,
                    dir, strerror(errno));
    mode_t mask = umask(0);
    umask(mask);
    fchmod(fd, 0666 & ~mask);
    close(fd);
    return ISOSURF_OK;
}

/* Writes `count` records of `record` bytes from `first` at file offset
 * `at` + record * first... in rounds of at most CHUNK_BYTES; `rounds` is the
 * most any rank needs (every rank calls write_at_all that often). */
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

static int write_records(MPI_File fh, MPI_Comm comm, const isosurf_mesh *m, records_fn fn,
                         size_t count, size_t record, uint32_t add, MPI_Offset at,
                         unsigned char *buf, int *rc)
{
    size_t per = CHUNK_BYTES / record;
    unsigned long long mine = (count + per - 1) / per, rounds = 0;
    MPI_Allreduce(&mine, &rounds, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, comm);
    for (unsigned long long r = 0; r < rounds; r++) {
        size_t r0 = (size_t)r * per, r1 = r0 + per < count ? r0 + per : count;
        if (r0 > count)
            r0 = r1 = count;
        if (r1 > r0)
            fn(m, r0, r1, add, buf);
        MPI_Status status;
        int e = MPI_File_write_at_all(fh, at + (MPI_Offset)(r0 * record), buf,
                                      (int)((r1 - r0) * record), MPI_BYTE, &status);
        if (e != MPI_SUCCESS && *rc == MPI_SUCCESS)
            *rc = e;
    }
    return *rc == MPI_SUCCESS;
}

/* Opens, writes and closes the temporary file (collective). */
static isosurf_status write_file(MPI_Comm comm, const char *tmp, const char *path,
                                 const isosurf_mesh *part, const isosurf_mpi_placement *p,
                                 int space, unsigned flags, isosurf_error *err)
{
    int rank;
    MPI_Comm_rank(comm, &rank);
    int normals = part->normals != NULL;
    char header[512];
    size_t hlen = isosurf_ply_part_header(header, sizeof header, p->vertices, p->triangles,
                                          normals, space);
    size_t vrec = normals ? 24 : 12;
    unsigned char *buf = malloc(CHUNK_BYTES);
    isosurf_status st = buf ? ISOSURF_OK
                            : fail(err, ISOSURF_ERR_NO_MEMORY, "%s: cannot allocate the write "
                                   "buffer", path);
    if (isosurf_mpi_agree(comm, st, err, NULL) != ISOSURF_OK) {
        free(buf);
        return err ? err->status : ISOSURF_ERR_NO_MEMORY;
    }
    MPI_File fh;
    int rc = MPI_File_open(comm, tmp, MPI_MODE_WRONLY, MPI_INFO_NULL, &fh);
    st = rc == MPI_SUCCESS ? ISOSURF_OK : mpi_io_fail(err, path, "cannot open for writing", rc);
    if ((st = isosurf_mpi_agree(comm, st, err, NULL)) != ISOSURF_OK) {
        if (rc == MPI_SUCCESS)
            MPI_File_close(&fh);
        free(buf);
        return st;
    }
    rc = MPI_SUCCESS;
    MPI_Status status;
    int e = MPI_File_write_at_all(fh, 0, header, rank == 0 ? (int)hlen : 0, MPI_BYTE, &status);
    if (e != MPI_SUCCESS)
        rc = e;
    MPI_Offset vat = (MPI_Offset)(hlen + vrec * p->vertex_offset);
    MPI_Offset fat = (MPI_Offset)(hlen + vrec * p->vertices +
                                  ISOSURF_PLY_PART_FACE_BYTES * p->triangle_offset);
    write_records(fh, comm, part, vertex_records, part->vertex_count, vrec, 0, vat, buf, &rc);
    write_records(fh, comm, part, face_records, part->triangle_count,
                  ISOSURF_PLY_PART_FACE_BYTES, (uint32_t)p->vertex_offset, fat, buf, &rc);
    if (!(flags & ISOSURF_WRITE_NO_SYNC) && (e = MPI_File_sync(fh)) != MPI_SUCCESS &&
        rc == MPI_SUCCESS)
        rc = e;
    if ((e = MPI_File_close(&fh)) != MPI_SUCCESS && rc == MPI_SUCCESS)
        rc = e;
    free(buf);
    st = rc == MPI_SUCCESS ? ISOSURF_OK : mpi_io_fail(err, path, "write", rc);
    return isosurf_mpi_agree(comm, st, err, NULL);
}

/* Rank 0: the temporary file renamed over `path`, the folder synced. */
static isosurf_status commit(const char *tmp, const char *path, unsigned flags,
                             isosurf_error *err)
{
    if (rename(tmp, path) != 0)
        return fail(err, ISOSURF_ERR_IO, "%s: cannot rename the written file into place: %s",
                    path, strerror(errno));
    if (!(flags & ISOSURF_WRITE_NO_SYNC)) {
        char dir_buf[PATH_BYTES];
        snprintf(dir_buf, sizeof dir_buf, "%s", path);
        int fd = open(dirname(dir_buf), O_RDONLY | O_DIRECTORY);
        if (fd >= 0) {
            fsync(fd);
            close(fd);
        }
    }
    return ISOSURF_OK;
}

isosurf_status isosurf_mpi_write_ply(MPI_Comm comm, const char *path, const isosurf_mesh *part,
                                     int space, unsigned flags, isosurf_mpi_placement *placed,
                                     isosurf_error *err)
{
    int rank;
    MPI_Comm_rank(comm, &rank);
    unsigned long long mine[2] = {part->vertex_count, part->triangle_count};
    unsigned long long before[2] = {0, 0}, total[2] = {0, 0};
    MPI_Exscan(mine, before, 2, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
    if (rank == 0)
        before[0] = before[1] = 0; /* MPI_Exscan leaves rank 0's undefined */
    MPI_Allreduce(mine, total, 2, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
    isosurf_mpi_placement p = {before[0], before[1], total[0], total[1]};
    if (placed)
        *placed = p;
    if (total[0] > UINT32_MAX)
        return fail(err, ISOSURF_ERR_TOO_LARGE,
                    "%s: the mesh would have %llu vertices, more than the 2^32-1 that 32-bit "
                    "indices address",
                    path, total[0]);

    char tmp[PATH_BYTES] = "";
    isosurf_status st = rank == 0 ? make_temp(path, tmp, err) : ISOSURF_OK;
    if ((st = isosurf_mpi_agree(comm, st, err, NULL)) != ISOSURF_OK)
        return st;
    MPI_Bcast(tmp, PATH_BYTES, MPI_CHAR, 0, comm);
    st = write_file(comm, tmp, path, part, &p, space, flags, err);
    if (rank == 0)
        st = st == ISOSURF_OK ? commit(tmp, path, flags, err) : st;
    if (rank == 0 && st != ISOSURF_OK)
        unlink(tmp);
    /* The rename's outcome, to every rank. */
    return isosurf_mpi_agree(comm, rank == 0 ? st : ISOSURF_OK, err, NULL);
}

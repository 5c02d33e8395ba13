/*
 * mpi_file.h - the one output file every rank writes (mpi_ply.c), shared by
 * the writer of finished parts (isosurf_mpi_write_ply) and the writer that
 * streams slabs as they are extracted (mpi_stream.c).
 */
#ifndef ISOSURF_MPI_FILE_H
#define ISOSURF_MPI_FILE_H

#include "isosurf_mpi.h"

#define MPI_FILE_PATH_BYTES 4096

typedef struct mpi_out {
    MPI_Comm comm;
    int rank;
    const char *path;
    char tmp[MPI_FILE_PATH_BYTES]; /* the temporary file beside path */
    MPI_File fh;
    int open;
    isosurf_mpi_placement placed;
    size_t header_bytes, vertex_bytes;
    int rc; /* the first MPI-IO error of this rank's writes, or MPI_SUCCESS */
    int short_write; /* a write wrote fewer bytes than asked (rc is MPI_ERR_IO) */
} mpi_out;

/* Collective: places this rank's vertices and triangles (Exscan, Allreduce),
 * creates the temporary file (rank 0), opens it on every rank and writes
 * the header (rank 0). On failure every rank returns it and nothing is
 * left behind. */
isosurf_status mpi_out_open(mpi_out *o, MPI_Comm comm, const char *path, size_t vertices,
                            size_t triangles, int with_normals, int space, isosurf_error *err);

/* Where this rank's vertex v and triangle t records go. */
MPI_Offset mpi_out_vertex_at(const mpi_out *o, size_t v);
MPI_Offset mpi_out_face_at(const mpi_out *o, size_t t);

/* Not collective: n bytes at `at` (MPI_File_write_at); errors are kept in
 * o->rc for mpi_out_close. */
void mpi_out_write_at(mpi_out *o, MPI_Offset at, const void *buf, size_t n);

/* Collective: agrees on `status` (this rank's outcome so far, its message
 * in err) and on the writes, syncs (unless ISOSURF_WRITE_NO_SYNC), closes,
 * and renames the file into place (rank 0) or removes it. */
isosurf_status mpi_out_close(mpi_out *o, isosurf_status status, unsigned flags, isosurf_error *err);

/* err's message from a format, with its status (also returned). */
isosurf_status mpi_fail(isosurf_error *err, isosurf_status st, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* The size of the chunks records are converted in. */
#define MPI_CHUNK_BYTES ((size_t)8 << 20)

#endif /* ISOSURF_MPI_FILE_H */

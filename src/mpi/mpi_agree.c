/*
 * mpi_agree.c - the split of a grid's layers over ranks, and agreement on
 * failure (isosurf_mpi.h).
 *
 * A rank that fails must not leave the others waiting in a collective it
 * never reaches, so every step ends with isosurf_mpi_agree: an MPI_Allreduce
 * of the lowest failing rank, then that rank's status and message broadcast
 * to all. Every rank then takes the same branch.
 */
#include "isosurf_mpi.h"

#include <stdio.h>
#include <string.h>

void isosurf_mpi_layers(size_t nz, int rank, int size, size_t *z0, size_t *z1)
{
    size_t layers = nz > 1 ? nz - 1 : 0, n = size > 0 ? (size_t)size : 1;
    size_t r = rank > 0 ? (size_t)rank : 0;
    /* rank r: [r * L / N, (r + 1) * L / N), in exact integer steps */
    size_t base = layers / n, extra = layers % n;
    *z0 = r * base + (r < extra ? r : extra);
    *z1 = *z0 + base + (r < extra ? 1 : 0);
    if (*z1 > layers)
        *z0 = *z1 = layers;
}

isosurf_status isosurf_mpi_agree(MPI_Comm comm, isosurf_status status, isosurf_error *err,
                                 int *failed_rank)
{
    int rank, size;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    int mine = status != ISOSURF_OK ? rank : size, first = size;
    MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
    if (failed_rank)
        *failed_rank = first < size ? first : -1;
    if (first == size)
        return ISOSURF_OK;
    /* The failing rank's status and message, to every rank. */
    struct {
        int status;
        char message[sizeof err->message];
    } what;
    memset(&what, 0, sizeof what);
    if (rank == first) {
        /* "rank R: " once, by the first agreement that sees the failure
         * (a later one, where every rank fails alike, keeps it) */
        const char *msg = err && err->message[0] ? err->message : isosurf_status_name(status);
        what.status = (int)status;
        if (strncmp(msg, "rank ", 5) == 0)
            snprintf(what.message, sizeof what.message, "%s", msg);
        else /* a message cut at the end rather than no message */
            snprintf(what.message, sizeof what.message, "rank %d: %.480s", rank, msg);
    }
    MPI_Bcast(&what, (int)sizeof what, MPI_BYTE, first, comm);
    if (err) {
        err->status = (isosurf_status)what.status;
        memcpy(err->message, what.message, sizeof err->message);
        err->message[sizeof err->message - 1] = '\0';
    }
    return (isosurf_status)what.status;
}

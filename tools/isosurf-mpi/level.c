/*
 * level.c - isosurf-mpi's level when -l is not given for a file: the Otsu
 * level `isosurf extract` picks (its cmd_info.c), from the ranks' planes
 * without gathering them. Each rank summarises the planes it owns (its
 * layers' first planes; the last rank with layers also the grid's last
 * plane), so every plane counts once: the range is an MPI_Allreduce of the
 * ranks' minima and maxima, the histogram over it (MPI_OTSU_BINS bins, the
 * CLI's CLI_OTSU_BINS) a sum of the ranks' histograms. Integers and
 * extrema are exact, so every rank computes the single process's level.
 */
#include "mpi_cli.h"

#include <math.h>
#include <mpi.h>
#include <stdio.h>
#include <string.h>

#define MPI_OTSU_BINS 256 /* tools/isosurf/cli.h's CLI_OTSU_BINS */

/* The view of the planes [z0, z1) of the whole grid, of a rank's planes
 * [view_z, view_z + dims[2]). */
static isosurf_volume owned_view(const isosurf_volume *v, size_t view_z, size_t z0, size_t z1)
{
    isosurf_volume o = *v;
    ptrdiff_t step = v->strides[2];
    if (!v->strides[0] && !v->strides[1] && !step) /* contiguous */
        step = (ptrdiff_t)(isosurf_dtype_size(v->dtype) * v->dims[0] * v->dims[1]);
    o.data = (const char *)v->data + (ptrdiff_t)(z0 - view_z) * step;
    o.dims[2] = z1 - z0;
    return o;
}

isosurf_status mpi_cli_otsu_level(MPI_Comm comm, const isosurf_volume *planes, size_t view_z,
                                  size_t z0, size_t z1, size_t nz, double *level,
                                  isosurf_error *err)
{
    /* the planes this rank counts: its layers' first planes, and the
     * last plane where its layers end there */
    size_t p1 = z1 > z0 && z1 + 1 == nz ? nz : z1;
    int have = p1 > z0 && planes != NULL;
    isosurf_volume v = have ? owned_view(planes, view_z, z0, p1) : (isosurf_volume){0};
    isosurf_volume_stats s = {0};
    isosurf_status st = have ? isosurf_volume_stats_compute(&v, &s, err) : ISOSURF_OK;
    /* count, then min and -max (MPI_MIN); NaN where none */
    unsigned long long count = st == ISOSURF_OK ? s.count : 0;
    double ext[2] = {count ? s.min : INFINITY, count ? -s.max : INFINITY};
    int bad = st != ISOSURF_OK;
    MPI_Allreduce(MPI_IN_PLACE, &bad, 1, MPI_INT, MPI_MAX, comm);
    if (bad) /* the caller's agreement names the failing rank */
        return st;
    MPI_Allreduce(MPI_IN_PLACE, &count, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
    MPI_Allreduce(MPI_IN_PLACE, ext, 2, MPI_DOUBLE, MPI_MIN, comm);
    if (count == 0) {
        snprintf(err->message, sizeof err->message,
                 "cannot suggest a level (no finite samples); give one with -l");
        return err->status = ISOSURF_ERR_INVALID_ARGUMENT;
    }
    double lo = ext[0], hi = -ext[1];
    if (!(hi > lo)) { /* constant: every level is the value */
        *level = lo;
        return ISOSURF_OK;
    }
    uint64_t counts[MPI_OTSU_BINS];
    memset(counts, 0, sizeof counts);
    if (have && s.count)
        st = isosurf_volume_histogram(&v, lo, hi, MPI_OTSU_BINS, counts, err);
    MPI_Allreduce(MPI_IN_PLACE, counts, MPI_OTSU_BINS, MPI_UINT64_T, MPI_SUM, comm);
    if (st != ISOSURF_OK)
        return st;
    st = isosurf_otsu_levels(counts, MPI_OTSU_BINS, lo, hi, 1, level, err);
    if (st != ISOSURF_OK) {
        char why[sizeof err->message];
        snprintf(why, sizeof why, "%s", err->message);
        snprintf(err->message, sizeof err->message,
                 "cannot suggest a level (%.400s); give one with -l", why);
    }
    return st;
}

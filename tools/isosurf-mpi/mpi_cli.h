/*
 * mpi_cli.h - isosurf-mpi: `isosurf extract` on MPI ranks (issue 25). The
 * options (args.c) and the run (extract.c).
 */
#ifndef ISOSURF_MPI_CLI_H
#define ISOSURF_MPI_CLI_H

#include "isosurf.h"

#include <mpi.h>

#include <stdint.h>
#include <stdio.h>

#define MPI_CLI_OK 0
#define MPI_CLI_FAIL 1
#define MPI_CLI_USAGE 2

typedef struct mpi_extract_args {
    const char *input, *out;
    int have_level;
    double level;
    isosurf_method method;
    int threads;
    double dc_threshold;  /* --dc-threshold (0: the library's default) */
    int dc_clamp;         /* --dc-clamp */
    isosurf_interp interp; /* --interp linear|cubic */
    size_t max_memory;    /* --max-memory: per rank, its planes included; 0: no limit */
    unsigned flags;       /* ISOSURF_EXTRACT_* */
    unsigned write_flags; /* ISOSURF_WRITE_NO_SYNC */
    int json, quiet, check;
    int space_index;          /* --space index */
    isosurf_space convention; /* --world-convention; UNKNOWN: LPS (PLY's default) */
    /* gen:NAME[:N] */
    int is_gen;
    isosurf_field_kind kind;
    size_t n;
    uint64_t seed;
    /* raw: --dims, --type, --endian, --offset */
    isosurf_read_options read;
    int have_raw;
} mpi_extract_args;

/* Parses `isosurf-mpi extract ...` (argv[0] is "extract"). Returns -1 to
 * go on, else the exit code; messages only where `loud` (rank 0). */
int mpi_cli_parse(mpi_extract_args *a, int argc, char **argv, int loud);

/* Collective: the Otsu level of the whole grid (nz planes) from every
 * rank's planes (planes: its view of the planes from view_z on; NULL
 * where it has none; layers [z0, z1)), as `isosurf extract` picks it
 * (level.c). */
isosurf_status mpi_cli_otsu_level(MPI_Comm comm, const isosurf_volume *planes, size_t view_z,
                                  size_t z0, size_t z1, size_t nz, double *level,
                                  isosurf_error *err);

/* The usage text. */
void mpi_cli_usage(FILE *fp);

#endif /* ISOSURF_MPI_CLI_H */

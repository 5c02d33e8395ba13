/*
 * isosurf_mpi.h - distributed extraction on MPI (issue 25): libisosurf_mpi,
 * beside libisosurf, for programs that already run on MPI. The core library
 * knows no MPI (isosurf.h: isosurf_extract_part and its helpers); this one
 * adds the collective steps: the split of a grid's layers over the ranks of
 * a communicator, agreement on failure, and one binary PLY file written by
 * every rank at its records' final offsets (MPI-IO), while it extracts
 * (isosurf_mpi_extract_ply) or from its finished part
 * (isosurf_mpi_write_ply).
 *
 * Every function here is collective over `comm`: every rank calls it, in
 * the same order, or the ones that did wait forever. Each one agrees on
 * failure before it returns (an MPI_Allreduce), so a rank that failed
 * still takes part and every rank returns the same status.
 */
#ifndef ISOSURF_MPI_H
#define ISOSURF_MPI_H

#include <mpi.h>

#include "isosurf.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The layers [*z0, *z1) of rank `rank` of `size` for a grid of nz planes
 * (nz - 1 layers): consecutive ranges of as equal lengths as can be, rank 0
 * first; ranks past the number of layers get none (z0 == z1). Not
 * collective. */
void isosurf_mpi_layers(size_t nz, int rank, int size, size_t *z0, size_t *z1);

/*
 * Agrees on the outcome of a step: `status` is this rank's, `err` its
 * message. Returns ISOSURF_OK on every rank when every rank passed
 * ISOSURF_OK; otherwise the status of the lowest failing rank, on every
 * rank, with that rank's message in `err` (when not NULL), prefixed
 * "rank R: " unless it already names a rank, and its number in
 * *failed_rank (when not NULL; -1 when none failed).
 */
isosurf_status isosurf_mpi_agree(MPI_Comm comm, isosurf_status status, isosurf_error *err,
                                 int *failed_rank);

/* What the writer placed: this rank's first vertex and triangle in the
 * whole mesh, and the whole mesh's counts. */
typedef struct isosurf_mpi_placement {
    size_t vertex_offset, triangle_offset;
    size_t vertices, triangles;
} isosurf_mpi_placement;

/*
 * Writes one binary little-endian PLY file at `path` from every rank's
 * part (isosurf_extract_part with vertex_offset 0, ranks in layer order):
 * the counts are placed by an exclusive scan, rank 0 writes the header
 * (naming `space`, an isosurf_space, as isosurf_write_mesh names
 * mesh->space), every rank its vertex and face records at their final
 * offsets (MPI_File_write_at_all), with its vertex offset added to its
 * indices. The bytes are those isosurf_write_mesh writes for the whole
 * mesh. The file is written to a temporary name in the target's folder,
 * synced (unless ISOSURF_WRITE_NO_SYNC is in `flags`) and renamed by rank
 * 0 once every rank has written; on any failure the temporary file is
 * removed and nothing is left at `path`. `placed` (may be NULL) gets the
 * placement. Errors: IO (naming the file and the failing rank),
 * TOO_LARGE (more than 2^32 - 1 vertices), NO_MEMORY.
 */
isosurf_status isosurf_mpi_write_ply(MPI_Comm comm, const char *path, const isosurf_mesh *part,
                                     int space, unsigned flags, isosurf_mpi_placement *placed,
                                     isosurf_error *err);

/*
 * Extracts this rank's part (isosurf_extract_part; part->vertex_offset is
 * ignored) and writes it into the one PLY file at `path` while it is
 * extracted: the same file isosurf_mpi_write_ply writes from the finished
 * parts, with each slab's records written as soon as the slab is final and
 * its mesh pages given back, so a rank never holds its whole part of the
 * mesh. `map` (NULL: none) maps each slab to the world first, as
 * isosurf_world_map_apply; the header names map->space. With a thread
 * level below MPI_THREAD_SERIALIZED (the writes come from the extraction's
 * threads) it extracts first and then writes. `counts` gets this rank's
 * vertex and triangle counts, `placed` (may be NULL) the placement.
 * `kept` NULL: the mesh's pages are given back as they are written; else
 * the part's whole mesh, mapped, is kept and returned there (the caller
 * frees it with isosurf_mesh_free; its indices as isosurf_extract_part's
 * with vertex_offset 0), e.g. for isosurf_mpi_check.
 * Errors: those of isosurf_extract_part and isosurf_mpi_write_ply, agreed
 * on every rank.
 */
isosurf_status isosurf_mpi_extract_ply(MPI_Comm comm, const isosurf_volume *view, double level,
                                       const isosurf_extract_options *options,
                                       const isosurf_part *part, const isosurf_world_map *map,
                                       const char *path, unsigned flags,
                                       isosurf_mpi_placement *placed, size_t counts[2],
                                       isosurf_mesh *kept, isosurf_error *err);

/*
 * isosurf_mesh_check's report of the whole mesh made of every rank's part
 * (ranks in layer order; each part's indices relative to its own first
 * vertex, modulo 2^32, as isosurf_extract_part makes them with
 * vertex_offset 0), on every rank: the same values, to the bit, as
 * isosurf_mesh_check of the whole mesh on one process. Computed from
 * per-rank partial reports (isosurf_mesh_check_part) and small exchanges
 * between the ranks whose parts share vertices (mpi_check.c); no rank
 * gathers the mesh. Errors: TOO_LARGE (past 2^32 - 1 vertices), NO_MEMORY,
 * agreed on every rank.
 */
isosurf_status isosurf_mpi_check(MPI_Comm comm, const isosurf_mesh *part,
                                 isosurf_mesh_report *report, isosurf_error *err);

#ifdef __cplusplus
}
#endif

#endif /* ISOSURF_MPI_H */

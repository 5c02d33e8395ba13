/*
 * unstructured_formats.h - what the unstructured grid readers (vtu.c,
 * vtk_unstructured.c, msh.c) share with unstructured_read.c, which picks
 * the reader, drops the cells of lower dimension, checks the grid and
 * names the file in every message.
 */
#ifndef ISOSURF_UNSTRUCTURED_FORMATS_H
#define ISOSURF_UNSTRUCTURED_FORMATS_H

#include "common.h"

/* What a reader fills in `out` (isosurf_unstructured_data, its allocator
 * set): points, cell_types, connectivity, and offsets with cell_count + 1
 * entries from 0; the arrays; grid.point_count and grid.cell_count. The
 * cell types are VTK's numbers (the .msh reader converts); cells of
 * dimension below 3 may be among them (unstructured_read.c drops them and
 * their cell data). */
typedef isosurf_status isosurf_ugrid_reader(const char *path, isosurf_unstructured_data *out,
                                            isosurf_error *err);
isosurf_ugrid_reader isosurf__vtu_read, isosurf__vtk_ugrid_read, isosurf__msh_read;

/* 1 when the legacy VTK file at `path` says DATASET UNSTRUCTURED_GRID. */
int isosurf__vtk_ugrid_sniff(const char *path);

/* Appends a zeroed array to out->arrays (from out->allocator) and returns
 * it, its data allocated for tuples * components doubles; NULL when out of
 * memory or on size overflow. */
isosurf_unstructured_array *isosurf__ugrid_add_array(isosurf_unstructured_data *out,
                                                     const char *name, size_t components,
                                                     size_t tuples, int cell_data);

#endif /* ISOSURF_UNSTRUCTURED_FORMATS_H */

/*
 * index_check.h - the range check of a mesh's triangle indices against its
 * vertex count, done once here for every function that takes a mesh (the
 * checks, the processing functions, the writers, the renderer, the viewer).
 */
#ifndef ISOSURF_INDEX_CHECK_H
#define ISOSURF_INDEX_CHECK_H

#include "common.h"

/* Returns ISOSURF_OK when every corner of the mesh's triangle_count triangles
 * names a vertex below vertex_count. Otherwise fails with `status` and the
 * message "<what>: triangle T has index I but there are N vertices" for the
 * first bad corner. `what` names the caller or the file.
 *
 * The status is the caller's contract: ISOSURF_ERR_FORMAT where the mesh is
 * data that may come from a file (the checks, processing, the mesh writers);
 * ISOSURF_ERR_INVALID_ARGUMENT where a mesh is only ever built by the caller
 * (render, the HTML viewer). Both are what the tests assert. */
isosurf_status isosurf__check_indices(const isosurf_mesh *mesh, isosurf_status status,
                                     const char *what, isosurf_error *err);

#endif /* ISOSURF_INDEX_CHECK_H */

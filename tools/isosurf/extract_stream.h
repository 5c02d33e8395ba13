/*
 * extract_stream.h - `isosurf extract` writing a binary PLY while it
 * extracts (isosurf_mesh_stream): each slab's vertices and triangles are
 * mapped to world coordinates in the thread that made them and handed to
 * the stream's writer, so the file is mostly on the disk when the
 * extraction ends. The file is the one the whole-mesh writer gives.
 */
#ifndef ISOSURF_CLI_EXTRACT_STREAM_H
#define ISOSURF_CLI_EXTRACT_STREAM_H

#include "world_opts.h"

#include <isosurf.h>

typedef struct cli_extract_stream {
    isosurf_mesh_stream *writer;
    isosurf_world_map map; /* moves nothing with --space index */
    isosurf_extract_stream hooks; /* for isosurf_extract_options.stream */
} cli_extract_stream;

/* Opens the stream for `path` when this output can be written so: binary
 * PLY to a regular file, with the world map the volume has. `flags`:
 * ISOSURF_WRITE_* (ASCII: no stream; RELEASE_MESH: the mesh is not used
 * after it is written, beyond its counts; NO_SYNC). Returns 0 with s->writer set, 0 with
 * s->writer NULL (write the mesh afterwards, as usual), or CLI_FAIL after
 * printing (the file cannot be created). */
int cli_extract_stream_open(cli_extract_stream *s, const char *path, isosurf_mesh_format format,
                            unsigned flags, const cli_world_options *world,
                            const isosurf_volume_data *volume);

/* After a successful extraction: the mesh's space as the stream wrote it,
 * then the wait for the file (0 or CLI_FAIL after printing). */
void cli_extract_stream_finished(const cli_extract_stream *s, isosurf_mesh *mesh);
int cli_extract_stream_commit(cli_extract_stream *s, const char *path);

/* Removes the temporary file (an extraction that failed); NULL writer: a
 * no-op. */
void cli_extract_stream_abort(cli_extract_stream *s);

#endif /* ISOSURF_CLI_EXTRACT_STREAM_H */

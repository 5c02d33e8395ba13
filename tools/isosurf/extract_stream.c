/* extract_stream.c - write while extracting (extract_stream.h). */
#include "extract_stream.h"

#include "cli.h"

#include <string.h>

/* The header names the space the mesh will be in once mapped. */
static int stream_begin(void *user, const isosurf_mesh *mesh)
{
    cli_extract_stream *s = user;
    isosurf_mesh named = *mesh;
    named.space = s->map.space;
    return isosurf_mesh_stream_begin(s->writer, &named);
}

static void stream_ready(void *user, isosurf_mesh *mesh, size_t v0, size_t v1, size_t t0,
                         size_t t1)
{
    cli_extract_stream *s = user;
    isosurf_world_map_apply(&s->map, mesh, v0, v1, t0, t1);
    isosurf_mesh_stream_ready(s->writer, v0, v1, t0, t1);
}

static void stream_abandon(void *user)
{
    cli_extract_stream *s = user;
    isosurf_mesh_stream_abandon(s->writer);
}

int cli_extract_stream_open(cli_extract_stream *s, const char *path, isosurf_mesh_format format,
                            unsigned flags, const cli_world_options *world,
                            const isosurf_volume_data *volume)
{
    memset(s, 0, sizeof *s);
    if (format != ISOSURF_MESH_FORMAT_PLY || (flags & ISOSURF_WRITE_ASCII))
        return 0;
    isosurf_error err = {0};
    /* A map that cannot be made fails after the extraction, as it does
     * without the stream (cli_world_apply). */
    if (!world->index &&
        isosurf_world_map_init(&s->map, volume, cli_world_convention(world, format), &err) !=
            ISOSURF_OK)
        return 0;
    isosurf_status st = isosurf_mesh_stream_open(
        path, format, flags & (ISOSURF_WRITE_RELEASE_MESH | ISOSURF_WRITE_NO_SYNC), &s->writer,
        &err);
    if (st == ISOSURF_ERR_UNSUPPORTED)
        return 0;
    if (st != ISOSURF_OK)
        return cli_fail_error(path, &err);
    isosurf_extract_stream hooks = {stream_begin, stream_ready, stream_abandon, s};
    s->hooks = hooks;
    return 0;
}

void cli_extract_stream_finished(const cli_extract_stream *s, isosurf_mesh *mesh)
{
    mesh->space = s->map.space;
}

int cli_extract_stream_commit(cli_extract_stream *s, const char *path)
{
    isosurf_error err = {0};
    isosurf_status st = isosurf_mesh_stream_commit(s->writer, &err);
    s->writer = NULL;
    return st == ISOSURF_OK ? 0 : cli_fail_error(path, &err);
}

void cli_extract_stream_abort(cli_extract_stream *s)
{
    isosurf_mesh_stream_abort(s->writer);
    s->writer = NULL;
}

/*
 * isosurf_wasm.c - the entry points of the WebAssembly build of the
 * extraction core (wasm/CMakeLists.txt builds it with emcc; the page of
 * `isosurf view VOLUME` calls them from src/view/volume_view.js).
 *
 * One volume per module instance: iso_volume takes the samples (already in
 * the module's memory) and their geometry and makes one isosurf_extractor;
 * iso_extract makes the mesh of one level and method and maps it into the
 * volume's world as the CLI does (isosurf_mesh_to_world, LPS), so the
 * arrays iso_positions/iso_normals/iso_indices point at are what the CLI
 * writes; iso_write writes that mesh with the library's own PLY or GLB
 * writer into the module's in-memory file system, for the page's download
 * buttons. Everything runs on the calling thread (no workers): the mesh is
 * the same bytes for every thread count.
 */
#include <emscripten.h>
#include <isosurf.h>

#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>

/* file_io.c starts the write-back of large outputs with Linux's
 * sync_file_range, which emscripten's libc lacks; the module's files live in
 * memory, where there is nothing to write back. */
int sync_file_range(int fd, off_t offset, off_t nbytes, unsigned int flags);
int sync_file_range(int fd, off_t offset, off_t nbytes, unsigned int flags)
{
    (void)fd, (void)offset, (void)nbytes, (void)flags;
    return 0;
}

static isosurf_volume_data volume;
static isosurf_extractor *extractor;
static isosurf_mesh mesh;
static isosurf_error error;

/* The message of the last failure ("" after a success). */
EMSCRIPTEN_KEEPALIVE const char *iso_error(void) { return error.message; }

/*
 * The volume: `samples` (nx*ny*nz samples of `dtype`, x fastest, in this
 * module's memory, kept until the next iso_volume) and `geometry`:
 * spacing[3], origin[3], value_scale, value_offset, space, direction[9]
 * (row-major, isosurf_volume_data's). Returns an isosurf_status.
 */
EMSCRIPTEN_KEEPALIVE int iso_volume(void *samples, int dtype, int nx, int ny, int nz,
                                    const double *geometry)
{
    isosurf_extractor_free(extractor);
    extractor = NULL;
    isosurf_mesh_free(&mesh);
    memset(&volume, 0, sizeof volume);
    memset(&error, 0, sizeof error);
    isosurf_volume_init(&volume.view, samples, (isosurf_dtype)dtype, (size_t)nx, (size_t)ny,
                        (size_t)nz);
    for (int a = 0; a < 3; a++) {
        volume.view.spacing[a] = geometry[a];
        volume.view.origin[a] = geometry[3 + a];
    }
    volume.view.value_scale = geometry[6];
    volume.view.value_offset = geometry[7];
    volume.space = (isosurf_space)(int)geometry[8];
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            volume.direction[r][c] = geometry[9 + 3 * r + c];
    isosurf_extract_options o = {.threads = 1};
    return (int)isosurf_extractor_new(&volume.view, &o, &extractor, &error);
}

/* The mesh of `level` (a physical value) by `method` (isosurf_method),
 * in world coordinates. Returns an isosurf_status. */
EMSCRIPTEN_KEEPALIVE int iso_extract(double level, int method)
{
    isosurf_mesh_free(&mesh);
    memset(&error, 0, sizeof error);
    isosurf_extract_options o = {.threads = 1, .method = (isosurf_method)method};
    isosurf_status st = isosurf_extractor_extract_with(extractor, level, &o, &mesh, &error);
    if (st == ISOSURF_OK)
        st = isosurf_mesh_to_world(&mesh, &volume, ISOSURF_SPACE_LPS, &error);
    if (st != ISOSURF_OK)
        isosurf_mesh_free(&mesh);
    return (int)st;
}

EMSCRIPTEN_KEEPALIVE double iso_vertex_count(void) { return (double)mesh.vertex_count; }
EMSCRIPTEN_KEEPALIVE double iso_triangle_count(void) { return (double)mesh.triangle_count; }
EMSCRIPTEN_KEEPALIVE float *iso_positions(void) { return mesh.positions; }
EMSCRIPTEN_KEEPALIVE float *iso_normals(void) { return mesh.normals; }
EMSCRIPTEN_KEEPALIVE uint32_t *iso_indices(void) { return mesh.indices; }

/* Writes the current mesh to `path` in the module's file system, in the
 * format its extension names (.ply: binary PLY; .glb). Returns an
 * isosurf_status. */
EMSCRIPTEN_KEEPALIVE int iso_write(const char *path)
{
    memset(&error, 0, sizeof error);
    isosurf_status st = isosurf_write_mesh(path, &mesh, ISOSURF_MESH_FORMAT_AUTO,
                                           ISOSURF_WRITE_NO_SYNC, &error);
    /* file_io.c gives the file the mode 0666 less the umask, which
     * emscripten's file system reports as 0777: the page could not read it. */
    if (st == ISOSURF_OK)
        chmod(path, 0644);
    return (int)st;
}

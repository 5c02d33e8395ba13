/* smooth_decimate.c - reads a mesh, smooths it (Taubin, 10 iterations) and
 * halves its triangles by quadric-error edge collapse, as
 * `isosurf process IN --smooth taubin --decimate 0.5 -o OUT` does.
 *
 *     cc smooth_decimate.c $(pkg-config --cflags --libs isosurf) -o smooth_decimate
 *     ./smooth_decimate head.ply head_small.ply
 */
#include <isosurf.h>
#include <stdio.h>

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: %s IN OUT\n", argv[0]);
        return 2;
    }
    isosurf_mesh mesh = {0};
    isosurf_smooth_options smooth = {0}; /* all zero: Taubin, 10 iterations */
    isosurf_decimate_options decimate = {0};
    isosurf_error err = {0};
    decimate.target_ratio = 0.5;
    int ok = isosurf_read_mesh(argv[1], ISOSURF_MESH_FORMAT_AUTO, NULL, &mesh, &err) ==
                 ISOSURF_OK &&
             isosurf_mesh_smooth(&mesh, &smooth, &err) == ISOSURF_OK &&
             isosurf_mesh_decimate(&mesh, &decimate, &err) == ISOSURF_OK &&
             isosurf_write_mesh(argv[2], &mesh, ISOSURF_MESH_FORMAT_AUTO, 0, &err) == ISOSURF_OK;
    if (ok)
        printf("%s: %zu vertices, %zu triangles\n", argv[2], mesh.vertex_count,
               mesh.triangle_count);
    else
        fprintf(stderr, "%s: %s\n", isosurf_status_name(err.status), err.message);
    isosurf_mesh_free(&mesh);
    return ok ? 0 : 1;
}

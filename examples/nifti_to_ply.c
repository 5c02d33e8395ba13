/* nifti_to_ply.c - the surface of a NIfTI volume at a level, in the
 * scanner's world, as `isosurf extract IN -l LEVEL -o OUT` writes it:
 * extraction in the grid's frame, then isosurf_mesh_to_world (LPS, as 3D
 * Slicer reads PLY, STL and OBJ; RAS for GIfTI), then the writer.
 *
 *     cc nifti_to_ply.c $(pkg-config --cflags --libs isosurf) -o nifti_to_ply
 *     ./nifti_to_ply head.nii.gz 300 head.ply
 */
#include <isosurf.h>
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv)
{
    if (argc != 4) {
        fprintf(stderr, "usage: %s VOLUME LEVEL OUT.ply\n", argv[0]);
        return 2;
    }
    isosurf_read_options read = {0};
    isosurf_extract_options options = {0}; /* all zero: MC33, all cores, normals */
    isosurf_volume_data volume = {0};
    isosurf_mesh mesh = {0};
    isosurf_error err = {0};
    isosurf_mesh_format format = isosurf_mesh_format_from_path(argv[3]);
    isosurf_space world = format == ISOSURF_MESH_FORMAT_GIFTI ? ISOSURF_SPACE_RAS
                                                              : ISOSURF_SPACE_LPS;
    read.flags = ISOSURF_READ_MAP; /* map uncompressed samples instead of copying */
    int ok = isosurf_read_volume(argv[1], &read, &volume, &err) == ISOSURF_OK &&
             isosurf_extract(&volume.view, atof(argv[2]), &options, &mesh, &err) == ISOSURF_OK &&
             isosurf_mesh_to_world(&mesh, &volume, world, &err) == ISOSURF_OK &&
             isosurf_write_mesh(argv[3], &mesh, format, 0, &err) == ISOSURF_OK;
    if (ok)
        printf("%s: %zu vertices, %zu triangles (%s)\n", argv[3], mesh.vertex_count,
               mesh.triangle_count, isosurf_space_name(world));
    else
        fprintf(stderr, "%s: %s\n", isosurf_status_name(err.status), err.message);
    isosurf_mesh_free(&mesh);
    isosurf_volume_data_free(&volume);
    return ok ? 0 : 1;
}

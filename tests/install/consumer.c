/* tests/install/consumer.c - a program of a user's, built against an
 * installed isosurf (tests/install/install.sh): extracts the sphere field's
 * level set and prints the version and the mesh's counts. */
#include <isosurf.h>
#include <stdio.h>
#include <string.h>

int main(void)
{
    isosurf_volume_data volume = {0};
    isosurf_mesh mesh = {0};
    isosurf_extract_options options = {0};
    isosurf_error err = {0};
    const isosurf_field_info *info = isosurf_field_get_info(ISOSURF_FIELD_SPHERE);
    if (strcmp(isosurf_version(), ISOSURF_VERSION_STRING) != 0) {
        fprintf(stderr, "consumer: header %s, library %s\n", ISOSURF_VERSION_STRING,
                isosurf_version());
        return 1;
    }
    isosurf_status st = isosurf_field_generate(ISOSURF_FIELD_SPHERE, 32, 0, &volume, NULL, &err);
    if (st == ISOSURF_OK)
        st = isosurf_extract(&volume.view, info->level, &options, &mesh, &err);
    if (st != ISOSURF_OK) {
        fprintf(stderr, "consumer: %s: %s\n", isosurf_status_name(st), err.message);
        isosurf_volume_data_free(&volume);
        return 1;
    }
    printf("isosurf %s: %zu vertices, %zu triangles\n", isosurf_version(), mesh.vertex_count,
           mesh.triangle_count);
    int ok = mesh.vertex_count > 0 && mesh.triangle_count > 0;
    isosurf_mesh_free(&mesh);
    isosurf_volume_data_free(&volume);
    return ok ? 0 : 1;
}

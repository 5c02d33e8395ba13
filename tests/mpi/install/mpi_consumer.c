/* mpi_consumer.c - a program of its own on MPI, built against the installed
 * libisosurf_mpi (pkg-config isosurf_mpi, mpicc) by tests/mpi/test_install.sh:
 * each rank generates its planes of the gyroid, extracts its part, and all
 * write one PLY file (index space) and check the whole mesh. */
#include <isosurf_mpi.h>
#include <stdio.h>

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    int rank, size;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    size_t n = 32;
    isosurf_part part = {.nz = n};
    isosurf_mpi_layers(n, rank, size, &part.z0, &part.z1);
    isosurf_error err = {0};
    size_t p0, p1;
    isosurf_status st = isosurf_part_planes(ISOSURF_METHOD_MC33, &part, &p0, &p1, &err);
    isosurf_volume_data planes = {0};
    if (st == ISOSURF_OK && p1 > p0)
        st = isosurf_field_generate_planes(ISOSURF_FIELD_GYROID, n, 0, p0, p1, &planes, NULL, &err);
    part.view_z = p0;
    isosurf_mesh mesh = {0};
    if (st == ISOSURF_OK)
        st = isosurf_extract_part(p1 > p0 ? &planes.view : NULL,
                                  isosurf_field_get_info(ISOSURF_FIELD_GYROID)->level, NULL,
                                  &part, &mesh, &err);
    st = isosurf_mpi_agree(MPI_COMM_WORLD, st, &err, NULL);
    isosurf_mesh_report report = {0};
    if (st == ISOSURF_OK)
        st = isosurf_mpi_write_ply(MPI_COMM_WORLD, argc > 1 ? argv[1] : "out.ply", &mesh, 0, 0,
                                   NULL, &err);
    if (st == ISOSURF_OK)
        st = isosurf_mpi_check(MPI_COMM_WORLD, &mesh, &report, &err);
    if (rank == 0) {
        if (st == ISOSURF_OK)
            printf("triangles %zu components %zu euler %lld\n", report.triangles,
                   report.components, report.euler);
        else
            fprintf(stderr, "mpi_consumer: %s\n", err.message);
    }
    isosurf_mesh_free(&mesh);
    isosurf_volume_data_free(&planes);
    MPI_Finalize();
    return st == ISOSURF_OK ? 0 : 1;
}

/* fuzz_vtk_poly.c - the legacy VTK PolyData reader on a file in memory. */
#include "fuzz_mesh.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_read_mesh("input.vtk", data, size, ISOSURF_MESH_FORMAT_VTK);
    return 0;
}

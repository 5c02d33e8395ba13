/* fuzz_ply.c - the PLY reader on a file in memory. */
#include "fuzz_mesh.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_read_mesh("input.ply", data, size, ISOSURF_MESH_FORMAT_PLY);
    return 0;
}

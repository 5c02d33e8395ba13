/* fuzz_stl.c - the STL reader on a file in memory. */
#include "fuzz_mesh.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_read_mesh("input.stl", data, size, ISOSURF_MESH_FORMAT_STL);
    return 0;
}

/* fuzz_obj.c - the OBJ reader on a file in memory. */
#include "fuzz_mesh.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_read_mesh("input.obj", data, size, ISOSURF_MESH_FORMAT_OBJ);
    return 0;
}

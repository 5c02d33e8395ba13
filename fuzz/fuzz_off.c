/* fuzz_off.c - the OFF reader on a file in memory. */
#include "fuzz_mesh.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_read_mesh("input.off", data, size, ISOSURF_MESH_FORMAT_OFF);
    return 0;
}

/*
 * fuzz_vtk.c - VTK legacy STRUCTURED_POINTS files, ASCII and binary. The
 * first byte picks the mode: 0 writes the rest as input.vtk; 1 writes it
 * with no extension (the reader must sniff the "# vtk DataFile" line).
 */
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    return fuzz_read_named_or_sniffed(data, size, "input.vtk");
}

/*
 * fuzz_msh.c - Gmsh .msh 4.1 files, ascii and binary: nodes, element
 * blocks, node and element data, skipped sections, the cell checks, then
 * the extraction of what reads (fuzz_unstructured.h).
 */
#include "fuzz_unstructured.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_unstructured(data, size, "input.msh");
    return 0;
}

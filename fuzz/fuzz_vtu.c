/*
 * fuzz_vtu.c - VTK XML UnstructuredGrid files (.vtu): the XML scan, ascii,
 * inline base64 and appended arrays, block headers and zlib blocks, the
 * cell checks, then the extraction of what reads (fuzz_unstructured.h).
 * The seed corpus holds meshio's and VTK's encodings of one small grid.
 */
#include "fuzz_unstructured.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_unstructured(data, size, "input.vtu");
    return 0;
}
